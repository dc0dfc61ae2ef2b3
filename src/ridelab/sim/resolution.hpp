#pragma once
// Whether a simulation resolves its road: the road's highest significant frequency
// (road/content.hpp) against what the integration and the controllers' sampling resolve. One
// check, run by scenario::read_scenario, so that simulate, sweep, tune, fit, frontier and Python
// all refuse (or warn about) the same scenarios.
//
// The integration: RK4 (rk4, rk4-odeint) meets the road at its step and half steps; the exact
// solver sees it as a cubic over each controller period (sim/exact_zoh.hpp). With N steps of
// either in one period of the road's highest frequency f (N = 1 / (f step)), the deflection of
// the paper's quarter car on a sine road is off its exact steady state by 35% at N = 2 (the
// step's Nyquist frequency), 3.6% at 3, 1.4% at 4, 0.24% at 6, 0.03% at 10 (measured, RK4 at a
// 1 ms step). So:
//   N < kRefuseBelowStepsPerPeriod (3): refused, the figures would be wrong, not inaccurate;
//   N < kWarnBelowStepsPerPeriod (6): a warning, errors of a few tenths of a percent to 4%.
// A csv road is a table of straight lines, which RK4 integrates to its own order as long as its
// stages meet every row: refused only when the rows are closer than half a step (N < 1: rows are
// skipped), warned when closer than a step (N < 2). dopri5 chooses its own steps under its error
// control: it is not checked against step_s.
// The sampling: the controllers and the recorded trace are sampled at controller_rate_hz; road
// content above half of it is seen aliased by both (a warning).
#include <string>
#include <vector>

#include "ridelab/road/profile.hpp"
#include "ridelab/sim/simulate.hpp"

namespace ridelab::sim {

inline constexpr double kRefuseBelowStepsPerPeriod = 3;
inline constexpr double kWarnBelowStepsPerPeriod = 6;

struct RoadResolution {
  enum class Verdict { resolved, marginal, unresolved };
  Verdict verdict = Verdict::resolved;
  double highest_hz = 0;        ///< the road's (road::content); 0: nothing to resolve
  double steps_per_period = 0;  ///< of the integration at highest_hz (0: not checked)
  /// unresolved: the [road] key the refusal is at ("frequency_hz", "speed_m_per_s", ...)
  std::string road_key;
  /// unresolved: why and what to change; marginal: the warnings, one line each
  std::string message;
  std::vector<std::string> warnings;
};

/// The check above for `road` under `config` (both validated).
RoadResolution road_resolution(const road::Profile& road, const SimConfig& config);

}  // namespace ridelab::sim
