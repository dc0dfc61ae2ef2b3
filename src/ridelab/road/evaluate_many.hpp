#pragma once
// A profile's road at many times in one call: the simulator's RK4 stage times of a controller
// period. Each value is evaluate(p, t)'s, bit for bit (one definition: the kind's inline at(),
// in its header); the profile's kind is dispatched once per call instead of once per time.
#include <cstddef>
#include <span>

#include "ridelab/road/profile.hpp"

namespace ridelab::road {

/// out[i * stride] = evaluate(p, times_s[i]) for every i.
void evaluate_many(const Profile& p, std::span<const double> times_s, model::RoadInput* out,
                   std::size_t stride = 1) noexcept;

}  // namespace ridelab::road
