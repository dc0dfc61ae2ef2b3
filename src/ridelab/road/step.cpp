#include "ridelab/road/step.hpp"

#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Step& r) {
  detail::require_finite("height_m", r.height_m);
  detail::require_non_negative("start_s", r.start_s);
}

}  // namespace ridelab::road
