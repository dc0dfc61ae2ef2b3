#include "ridelab/metrics/peaks.hpp"

#include <algorithm>
#include <limits>

namespace ridelab::metrics {

Peaks peaks(std::span<const double> s) noexcept {
  if (s.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan};
  }
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  return {*hi, *lo, *hi - *lo};
}

double reduction_percent(double wp, double wc) noexcept {
  return 100.0 * (wp - wc) / wp;
}

}  // namespace ridelab::metrics
