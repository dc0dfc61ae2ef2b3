#pragma once
// The road kind "ramp": its spec, its validate() and its road at time t (at(), inline for
// evaluate_many()'s loop).
#include "ridelab/model/quarter_car.hpp"

namespace ridelab::road {

/// A step smoothed into a ramp of `duration_s` (true dW/dt = height / duration on the ramp).
struct Ramp {
  double height_m = -0.1;
  double start_s = 0.0;
  double duration_s = 0.01;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Ramp& r);

/// The road under the tyre at time t.
inline model::RoadInput at(const Ramp& r, double t) noexcept {
  if (t <= r.start_s) return {0.0, 0.0};
  if (t >= r.start_s + r.duration_s) return {r.height_m, 0.0};
  return {r.height_m * (t - r.start_s) / r.duration_s, r.height_m / r.duration_s};
}

}  // namespace ridelab::road
