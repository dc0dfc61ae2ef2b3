#include "ridelab/road/bump.hpp"

#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Bump& r) {
  detail::require_finite("height_m", r.height_m);
  detail::require_positive("length_m", r.length_m);
  detail::require_finite("start_m", r.start_m);
  detail::require_positive("speed_m_per_s", r.speed_m_per_s);
}

}  // namespace ridelab::road
