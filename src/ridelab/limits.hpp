#pragma once
// Limits that keep a typo from turning into a hang or an exhausted machine. Each is stated in
// the message of the error that enforces it.
#include <cstddef>

namespace ridelab {

/// Worker threads of sweep and tune (--threads): 1 ... kMaxThreads; 0 or absent: all cores.
inline constexpr long long kMaxThreads = 1024;

}  // namespace ridelab
