#pragma once
// A controller that is linear and time-invariant at its sample rate, as a discrete state space
// over what it reads at each sample, so that the sampled loop's covariances can be exact
// (analysis/sampled_covariance.hpp) instead of estimated from a simulated road:
//
//   y[n] = Y z[n],   z = [x; u; w; w'] at the sample: the plant's state, the forces held since
//                    the previous sample (what its sensors see, Measurement), each contact's
//                    road height and rate (MechanicalPlant::output_row's layout, without the
//                    unilateral contact's term)
//   xi[n+1] = A xi[n] + B y[n],   u[n] = C xi[n] + D y[n]   (u: this corner's force demand)
//
// From the start-up (the first sample) on, every kind's law is this one; the start differs
// (an integrator or a filter initialised from the first sample), which a steady state forgets.
#include <cstddef>

#include <Eigen/Dense>

#include "ridelab/model/mechanical_plant.hpp"

namespace ridelab::control {

struct LinearLaw {
  Eigen::MatrixXd Y;           ///< inputs x z (z: 2 n + actuators + 2 contacts columns)
  Eigen::MatrixXd A, B, C, D;  ///< states x states, states x inputs, 1 x states, 1 x inputs
};

/// The width of z for `plant`.
std::size_t law_input_width(const model::MechanicalPlant& plant);
/// A plant signal as a row over z (its output_row without the contact term).
Eigen::RowVectorXd signal_row(const model::MechanicalPlant& plant, std::size_t signal);
/// The plant's state i as a row over z.
Eigen::RowVectorXd state_row(const model::MechanicalPlant& plant, std::size_t i);
/// A law without state: u = D y.
LinearLaw static_law(Eigen::MatrixXd Y, Eigen::RowVectorXd D);

}  // namespace ridelab::control
