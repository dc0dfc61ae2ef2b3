#include "ridelab/road/speed_bump.hpp"

#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const SpeedBump& r) {
  detail::require_finite("height_m", r.height_m);
  detail::require_positive("length_m", r.length_m);
  detail::require_edge("ramp_m", r.ramp_m, r.length_m);
  detail::require_finite("start_m", r.start_m);
  detail::require_positive("speed_m_per_s", r.speed_m_per_s);
}

}  // namespace ridelab::road
