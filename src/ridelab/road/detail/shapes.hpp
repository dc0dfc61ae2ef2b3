#pragma once
// The half-cosine shapes the pothole and the speed bump are made of (internal to road/): inline,
// so that their at() stays inlinable into evaluate_many()'s loop.
#include <cmath>
#include <numbers>

#include "ridelab/model/quarter_car.hpp"

namespace ridelab::road::detail {

// half-cosine rise from 0 to 1 over [0, 1] and its derivative
inline double rise(double u) noexcept {
  return 0.5 * (1 - std::cos(std::numbers::pi * u));
}
inline double rise_rate(double u) noexcept {
  return 0.5 * std::numbers::pi * std::sin(std::numbers::pi * u);
}

// A plateau of `height` and `length` with half-cosine edges of `edge`, at distance s into it,
// driven at v: height and dW/dt.
inline model::RoadInput plateau(double height, double length, double edge, double s,
                                double v) noexcept {
  if (s <= 0 || s >= length) return {0.0, 0.0};
  if (s < edge) return {height * rise(s / edge), height * rise_rate(s / edge) * v / edge};
  if (s > length - edge) {
    const double u = (length - s) / edge;
    return {height * rise(u), -height * rise_rate(u) * v / edge};
  }
  return {height, 0.0};
}

}  // namespace ridelab::road::detail
