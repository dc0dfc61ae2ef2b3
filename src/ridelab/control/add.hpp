#pragma once
// Acceleration-driven damping (ADD): S. M. Savaresi, E. Silani and S. Bittanti,
// "Acceleration-Driven-Damper (ADD): an optimal control algorithm for comfort-oriented
// semiactive suspensions", ASME J. Dyn. Sys., Meas., Control 127(2):218-229, 2005. A two-state
// law for a variable damper, optimal for the body's vertical acceleration without road preview.
#include "ridelab/control/controller.hpp"
#include "ridelab/control/semi_active.hpp"  // validate_damping_range

namespace ridelab::control {

/// The two damper states [N s/m]: 0 <= damping_min <= damping_max, damping_max > 0.
struct AddGains {
  double damping_min_N_s_per_m = 0.0;
  double damping_max_N_s_per_m = 0.0;
  /// Throws FieldError naming damping_min_N_s_per_m or damping_max_N_s_per_m
  /// (control::validate_damping_range).
  void validate() const;
};

/// c = c_max when A1 (V1 - V2) > 0, else c_min; u = -c (V1 - V2). A1 is the body acceleration
/// measured at the sample (with the force held since the previous one), V1 - V2 the corner's
/// relative velocity; no state. The damper is hard while it decelerates the body (its force
/// -c (V1 - V2) opposes A1) and soft while it would accelerate it. The force is always
/// dissipative, so an ideal actuator and a semi-active damper of the same range deliver it
/// alike.
class Add final : public Controller {
 public:
  /// Throws FieldError as AddGains::validate().
  explicit Add(AddGains g);
  void reset() override {}
  double force_N(const Measurement& m, double dt_s) override;
  const AddGains& gains() const noexcept { return g_; }

 private:
  AddGains g_;
};

}  // namespace ridelab::control
