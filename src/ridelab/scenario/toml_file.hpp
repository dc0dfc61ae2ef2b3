#pragma once
// Internal to the scenario readers: the text of a TOML file (a scenario, a shaker test profile),
// refused with a ScenarioError that says why when it is a directory, unreadable, not text or
// larger than a file of its kind can sensibly be.
#include <cstddef>
#include <string>

namespace ridelab::scenario::detail {

/// The whole text of `path`. `kind` names the file in messages ("scenario", "profile"); a file
/// of more than `max_bytes` is refused after reading at most max_bytes + 1 of them. A control
/// character (other than tab, CR and LF) is an error at its line quoting an escaped excerpt.
std::string toml_file_text(const std::string& path, const std::string& kind, std::size_t max_bytes);

/// TOML text as toml++ writes it, with every floating-point value written as the shortest
/// decimal that reads back the same double (0.08, not Debian's libtomlplusplus's
/// 0.080000000000000002: it is built without floating-point to_chars and prints 17 digits).
/// Strings, keys, dates and comments are left as they are.
std::string shortest_floats(const std::string& toml_text);

}  // namespace ridelab::scenario::detail
