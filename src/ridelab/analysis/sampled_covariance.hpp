#pragma once
// The exact steady state of a sampled-data loop: a linear plant in continuous time driven by a
// white road velocity, linear controllers at their rate with their zero-order hold and their own
// digital filters (control/linear_law.hpp), and every output measured as a continuous signal
// (a_w through the continuous Wk filter of the design model) averaged over the period.
//
//   1. The design model (control/h2.hpp) is discretised over the period with Van Loan's method:
//      Phi = e^(A T), Gamma = int Phi B, Qd = int Phi(t) W G G' Phi(t)' dt.
//   2. The loop's state is z = [s; xi; u held]: s[n+1] = Phi s + Gamma u + noise, the laws'
//      states and the force held since the previous sample, which the sensors see.
//   3. Its covariance P solves the discrete Lyapunov equation P = F P F' + Qz (SLICOT).
//   4. An output's variance at t_n + tau is L(tau) P L(tau)' + c Qd(tau) c'; its mean over the
//      period is Simpson's rule on sub-steps short against the fastest mode (h |lambda| <= 0.05,
//      error below 1e-7 relative), which is what a continuous measurement sees.
//
// As the period goes to 0 the result goes to h2::closed_loop_rms of the continuous loop.
#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "ridelab/control/controller.hpp"
#include "ridelab/control/h2.hpp"
#include "ridelab/model/mechanical_plant.hpp"

namespace ridelab::analysis {

struct SampledLoop {
  control::h2::Rms rms;        ///< as h2::closed_loop_rms, averaged over the period
  double spectral_radius = 0;  ///< of the sampled loop (< 1)
  std::size_t substeps = 0;    ///< per period, for the average
};

/// The exact RMS values of `controllers` (one per actuator of `plant`, sampled every
/// `period_s`) on the design model `d` of the same plant, under a white road velocity of
/// `intensity_m2_s3`. nullopt with `why` set when it cannot be exact: a controller without a
/// linear law, one that reads the road velocity directly or an absolute height, or an unstable
/// sampled loop. Throws std::invalid_argument for sizes that do not fit (a programming error).
std::optional<SampledLoop> sampled_rms(const model::MechanicalPlant& plant,
                                       const control::h2::DesignModel& d,
                                       std::span<const control::Controller* const> controllers,
                                       double period_s, double intensity_m2_s3, std::string& why);

}  // namespace ridelab::analysis
