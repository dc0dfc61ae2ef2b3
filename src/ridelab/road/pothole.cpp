#include "ridelab/road/pothole.hpp"

#include "ridelab/road/detail/checks.hpp"

namespace ridelab::road {

void validate(const Pothole& r) {
  detail::require_positive("depth_m", r.depth_m);
  detail::require_positive("length_m", r.length_m);
  detail::require_edge("edge_m", r.edge_m, r.length_m);
  detail::require_finite("start_m", r.start_m);
  detail::require_positive("speed_m_per_s", r.speed_m_per_s);
}

}  // namespace ridelab::road
