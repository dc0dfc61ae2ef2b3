#pragma once
// Reads named numeric columns of a CSV file with a header row (recorded traces, accelerometer
// logs). Errors name the file and line.
#include <string>
#include <vector>

#include "ridelab/scenario/scenario.hpp"

namespace ridelab::scenario {

/// The columns `names`, in that order. Throws ScenarioError: unreadable file, a missing column
/// (the message lists the header), a field that is not a finite number (file:line: column).
std::vector<std::vector<double>> read_csv_columns(const std::string& path,
                                                  const std::vector<std::string>& names);

}  // namespace ridelab::scenario
