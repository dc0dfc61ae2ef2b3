#pragma once
// Internal to sweep/: what the ordered pool (pool.cpp) shares with check() (plan.cpp): how many
// workers, and how often a waiting caller reports progress.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <thread>

namespace ridelab::sweep::detail {

using Clock = std::chrono::steady_clock;
inline constexpr auto kProgressEvery = std::chrono::milliseconds(200);

/// `threads` (0: all cores), at most one per piece of `work`, at least 1.
inline std::size_t worker_count(std::size_t threads, std::size_t work) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  return std::max<std::size_t>(1, std::min(threads, work));
}

}  // namespace ridelab::sweep::detail
