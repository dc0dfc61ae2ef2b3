#pragma once
// The "what the cargo feels" table shown on the terminal and in the report: one row per
// metric, one column per system. Both views print the same rows.
#include <string>
#include <vector>

#include "ridelab/metrics/ride.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::report {

struct CargoRow {
  std::string label;                ///< with its unit
  std::vector<std::string> values;  ///< per system
};

/// The rows for the given systems' metrics, numbers formatted for reading. A non-empty
/// `settling` replaces every settling time (settling_not_applicable's reason).
std::vector<CargoRow> cargo_rows(const std::vector<const metrics::RideMetrics*>& systems,
                                 const std::string& settling = "");

/// What a settling time means on the scenario's road: "" where it means something (a step, a
/// bump: the time the response takes to stay within its band), else what the table shows
/// instead: "n/a (random road)" on an ISO 8608 road, "n/a (periodic road)" on a sine.
std::string settling_not_applicable(const scenario::Scenario& s);

/// One line per chattering force of a run (metrics/chatter.hpp), the terminal's and the
/// report's warning: "fuzzy: the force chatters (flips on 5.28% of samples, 0.025-1.23 s;
/// zig-zags on 21.5% of the samples where it acts; 2.47% of its RMS above 50 Hz)". With several
/// corners, one per chattering corner ("the front force ..."); none when no force chatters.
std::vector<std::string> chatter_warnings(const std::string& system, const metrics::RideMetrics& m);

/// One line when a piezo stack broke its limits in a run (actuator_overstroke_share or
/// actuator_overload_share > 0; control/piezo.hpp), the terminal's and the report's warning:
/// "fuzzy: the piezo stack is driven beyond its limits: its stroke beyond its free stroke on
/// 97.1% of the samples (up to 0.000179 m from rest), its load beyond [...] on 96.9% (-1.78e+04
/// to 1.8e+04 N); ...". None otherwise.
std::vector<std::string> stack_limit_warnings(const std::string& system,
                                              const metrics::RideMetrics& m);

}  // namespace ridelab::report
