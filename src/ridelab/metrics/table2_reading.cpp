#include "ridelab/metrics/table2_reading.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ridelab::metrics {

std::size_t recorded_every(const Table2Reading& r, double controller_rate_hz) {
  return static_cast<std::size_t>(std::max(1.0, std::round(r.record_step_s * controller_rate_hz)));
}

std::array<Peaks, 3> table2_peaks(std::span<const double> d, std::span<const double> v,
                                  std::span<const double> a, double rate, const Table2Reading& r) {
  const std::size_t every = recorded_every(r, rate);
  std::vector<double> dk, vk, ak;
  for (std::size_t k = 0; k < d.size(); k += every) {
    dk.push_back(d[k]);
    vk.push_back(v[k]);
    ak.push_back(a[k]);
  }
  const double h = static_cast<double>(every) / rate;
  if (r.acceleration != "exact") {
    // the relative velocity differenced, at rest (0) before t = 0
    const auto at = [&](std::ptrdiff_t k) { return k < 0 ? 0.0 : vk[static_cast<std::size_t>(k)]; };
    const auto n = static_cast<std::ptrdiff_t>(vk.size());
    for (std::ptrdiff_t k = 0; k < n; ++k)
      ak[static_cast<std::size_t>(k)] = r.acceleration == "backward" || k + 1 == n
                                            ? (at(k) - at(k - 1)) / h
                                            : (at(k + 1) - at(k - 1)) / (2 * h);
  }
  return {peaks(dk), peaks(vk), peaks(ak)};
}

}  // namespace ridelab::metrics
