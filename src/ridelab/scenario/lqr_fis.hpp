#pragma once
// `ridelab fis from-lqr`: a scenario's LQR controller as a FIS that reproduces it (one rule of a
// first-order Sugeno system over the LQR's design states, control::lqr_fis), for a fuzzy
// controller with states_from to start from.
#include <string>

#include "ridelab/fuzzy/fis.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::scenario {

/// The FIS of `s`'s lqr controller `controller` designed for the scenario's vehicle and
/// controller rate. Each input's range is +-range_sigmas times the state's RMS and the output's
/// +-range_sigmas times the force's RMS, from the exact closed loop on the road the design
/// assumes (design_road_intensity). Throws std::invalid_argument naming what is wrong: no such
/// controller, not an lqr one, a vehicle with more than one actuator (a fuzzy kind gives every
/// actuator the same FIS), a range that is not a positive number.
fuzzy::Fis lqr_as_fis(const Scenario& s, const std::string& controller, double range_sigmas);

}  // namespace ridelab::scenario
