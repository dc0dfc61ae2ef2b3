#pragma once
// The road kind "pothole": its spec, its validate() and its road at time t (at(), inline for
// evaluate_many()'s loop).
#include "ridelab/model/quarter_car.hpp"
#include "ridelab/road/detail/shapes.hpp"

namespace ridelab::road {

/// A pothole: a flat-bottomed dip of `depth_m` (> 0) and `length_m`, with half-cosine edges of
/// `edge_m` each.
struct Pothole {
  double depth_m = 0.05;
  double length_m = 0.5;
  double edge_m = 0.05;
  double start_m = 1.0;
  double speed_m_per_s = 10.0;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Pothole& r);

/// The road under the tyre at time t (x = speed_m_per_s t).
inline model::RoadInput at(const Pothole& r, double t) noexcept {
  return detail::plateau(-r.depth_m, r.length_m, r.edge_m, r.speed_m_per_s * t - r.start_m,
                         r.speed_m_per_s);
}

}  // namespace ridelab::road
