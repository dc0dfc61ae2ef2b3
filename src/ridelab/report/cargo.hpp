#pragma once
// The "what the cargo feels" table shown on the terminal and in the report: one row per
// metric, one column per system. Both views print the same rows.
#include <string>
#include <vector>

#include "ridelab/metrics/ride.hpp"

namespace ridelab::report {

struct CargoRow {
  std::string label;                ///< with its unit
  std::vector<std::string> values;  ///< per system
};

/// The rows for the given systems' metrics, numbers formatted for reading.
std::vector<CargoRow> cargo_rows(const std::vector<const metrics::RideMetrics*>& systems);

}  // namespace ridelab::report
