#include "ridelab/road/iso8608_road.hpp"

#include "ridelab/field_error.hpp"
#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Iso8608Road& r) {
  detail::require_positive("speed_m_per_s", r.speed_m_per_s);
  if (!r.profile) throw FieldError("class", "the ISO 8608 profile was not generated");
}

}  // namespace ridelab::road
