#include "ridelab/road/sine.hpp"

#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Sine& r) {
  detail::require_finite("amplitude_m", r.amplitude_m);
  detail::require_positive("frequency_hz", r.frequency_hz);
  detail::require_finite("phase_rad", r.phase_rad);
}

}  // namespace ridelab::road
