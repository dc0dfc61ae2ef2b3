#pragma once
// The road kind "speed_bump": its spec, its validate() and its road at time t (at(), inline for
// evaluate_many()'s loop).
#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/detail/shapes.hpp"

namespace ridelab::road {

/// A speed bump (road hump): rises by `height_m` over `ramp_m` (half-cosine), stays up, and comes
/// down over `ramp_m`; `length_m` overall, starting at `start_m`.
struct SpeedBump {
  double height_m = 0.08;
  double length_m = 3.0;
  double ramp_m = 1.0;
  double start_m = 1.0;
  double speed_m_per_s = 5.0;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const SpeedBump& r);

/// The road under the tyre at time t (x = speed_m_per_s t).
inline model::RoadInput at(const SpeedBump& r, double t) noexcept {
  return detail::plateau(r.height_m, r.length_m, r.ramp_m, r.speed_m_per_s * t - r.start_m,
                         r.speed_m_per_s);
}

}  // namespace ridelab::road
