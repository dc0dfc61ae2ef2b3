#include "ridelab/road/ramp.hpp"

#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Ramp& r) {
  detail::require_finite("height_m", r.height_m);
  detail::require_non_negative("start_s", r.start_s);
  detail::require_positive("duration_s", r.duration_s);
}

}  // namespace ridelab::road
