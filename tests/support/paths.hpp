#pragma once
#include <string>

namespace ridelab::test {
inline std::string source_path(const std::string& rel) {
  return std::string(RIDELAB_SOURCE_DIR) + "/" + rel;
}
inline std::string ridelab_binary() {
  return RIDELAB_BINARY;
}
}  // namespace ridelab::test
