#pragma once
// Limits that keep a typo from turning into a hang or an exhausted machine. Each is stated in
// the message of the error that enforces it.
#include <cstddef>

namespace ridelab {

/// Worker threads of sweep and tune (--threads): 1 ... kMaxThreads; 0 or absent: all cores.
inline constexpr long long kMaxThreads = 1024;

/// The trace of one run (every signal at every controller sample, 8 bytes each): at most this
/// many bytes, checked when the scenario is read and again before the run allocates it. A study
/// keeps one trace per controller. 2 GiB: at 1 kHz, about 5 hours of a quarter car (14 columns).
inline constexpr std::size_t kMaxTraceBytes = std::size_t(2) << 30;

/// Frequencies of `ridelab response` (--points): 2 ... kMaxResponsePoints.
inline constexpr std::size_t kMaxResponsePoints = 100'000;

}  // namespace ridelab
