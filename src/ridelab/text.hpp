#pragma once
// Small text helpers shared by the readers of command-line values and CSV fields.
#include <string>
#include <string_view>

namespace ridelab {

/// `s` without leading and trailing spaces and tabs.
inline std::string trim_blanks(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

}  // namespace ridelab
