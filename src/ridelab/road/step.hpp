#pragma once
// The road kind "step": its spec, its validate() and its road at time t (at(), inline for
// evaluate_many()'s loop).
#include "ridelab/model/quarter_car.hpp"

namespace ridelab::road {

/// The paper's input: W jumps to `height_m` at `start_s` and stays. It acts through the tyre
/// spring only: dW/dt = 0 (a Simulink Step fed through a Derivative block gives the same).
struct Step {
  double height_m = -0.1;
  double start_s = 0.0;
};

/// Throws FieldError (a std::invalid_argument) naming the bad field.
void validate(const Step& r);

/// The road under the tyre at time t.
inline model::RoadInput at(const Step& r, double t) noexcept {
  return {t >= r.start_s ? r.height_m : 0.0, 0.0};
}

}  // namespace ridelab::road
