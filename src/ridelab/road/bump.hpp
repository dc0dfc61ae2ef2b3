#pragma once
// The road kind "bump": its spec, its validate() and its road at time t (at(), inline for
// evaluate_many()'s loop).
#include <cmath>
#include <numbers>

#include "ridelab/model/quarter_car.hpp"

namespace ridelab::road {

/// One half-cosine bump (negative height: a dip) of `length_m`, starting at `start_m`.
struct Bump {
  double height_m = 0.1;
  double length_m = 1.0;
  double start_m = 1.0;
  double speed_m_per_s = 10.0;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Bump& r);

/// The road under the tyre at time t (x = speed_m_per_s t).
inline model::RoadInput at(const Bump& r, double t) noexcept {
  constexpr double pi = std::numbers::pi;
  const double u = (r.speed_m_per_s * t - r.start_m) / r.length_m;
  if (u <= 0 || u >= 1) return {0.0, 0.0};
  // W = h/2 (1 - cos(2 pi u))
  return {0.5 * r.height_m * (1 - std::cos(2 * pi * u)),
          r.height_m * pi * std::sin(2 * pi * u) * r.speed_m_per_s / r.length_m};
}

}  // namespace ridelab::road
