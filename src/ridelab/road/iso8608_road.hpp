#pragma once
// The road kind "iso8608": a generated ISO 8608 profile (iso8608.hpp) driven at a speed, its
// validate() and its road at time t (at(), inline for evaluate_many()'s loop).
#include <memory>

#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/iso8608.hpp"

namespace ridelab::road {

/// An ISO 8608 random road driven at a constant speed (see iso8608.hpp).
struct Iso8608Road {
  double speed_m_per_s = 20.0;
  std::shared_ptr<const Iso8608Profile> profile;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Iso8608Road& r);

/// The road under the tyre at time t (x = speed_m_per_s t). `r.profile` must be set (validate).
inline model::RoadInput at(const Iso8608Road& r, double t) noexcept {
  double h = 0, slope = 0;
  r.profile->at(r.speed_m_per_s * t, h, slope);
  return {h, slope * r.speed_m_per_s};
}

}  // namespace ridelab::road
