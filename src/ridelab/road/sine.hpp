#pragma once
// The road kind "sine": its spec, its validate() and its road at time t (at(), inline for
// evaluate_many()'s loop).
#include <cmath>
#include <numbers>

#include "ridelab/model/quarter_car.hpp"

namespace ridelab::road {

struct Sine {
  double amplitude_m = 0.01;
  double frequency_hz = 1.0;
  double phase_rad = 0.0;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Sine& r);

/// The road under the tyre at time t.
inline model::RoadInput at(const Sine& r, double t) noexcept {
  const double w = 2 * std::numbers::pi * r.frequency_hz;
  return {r.amplitude_m * std::sin(w * t + r.phase_rad),
          r.amplitude_m * w * std::cos(w * t + r.phase_rad)};
}

}  // namespace ridelab::road
