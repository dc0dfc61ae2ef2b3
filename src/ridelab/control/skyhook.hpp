#pragma once
// The skyhook family (Karnopp, Crosby & Harwood, "Vibration control using semi-active force
// generators", J. Eng. Ind. 96(2), 1974): dampers hooked to the sky, on the body's and on the
// wheel's absolute velocity, and optionally one between them. One law covers skyhook
// (ground = 0), groundhook (sky = 0) and the hybrid (both).
#include "ridelab/control/controller.hpp"

namespace ridelab::control {

/// The three dampers [N s/m], each >= 0.
struct SkyhookGains {
  double sky_damping_N_s_per_m = 0.0;
  double ground_damping_N_s_per_m = 0.0;
  double passive_damping_N_s_per_m = 0.0;
  /// Throws FieldError naming the field (sky_damping_N_s_per_m, ground_damping_N_s_per_m,
  /// passive_damping_N_s_per_m) unless it is finite and >= 0.
  void validate() const;
};

/// u = -c_sky V1 + c_ground V2 - c_passive (V1 - V2), from the corner's Measurement
/// (body_velocity, wheel_velocity, velocity), no state.
///
/// Signs (+u on the body, -u on the wheel, velocities up positive):
/// - sky: the body gets -c_sky V1, a damper from the body to the sky: a body moving up is
///   pushed down;
/// - ground: the wheel gets -u = -c_ground V2, a damper from the wheel to the ground: a wheel
///   moving up is pushed down (and the body, by reaction, up);
/// - passive: the body gets -c_passive (V1 - V2) and the wheel its opposite, a damper between
///   them beside the vehicle's own.
/// With an ideal actuator this is the active ("ideal") skyhook; on a semi-active damper
/// (actuator.hpp) the damper clips it to the dissipative forces it can give, the continuous
/// ("clipped") semi-active skyhook.
class Skyhook final : public Controller {
 public:
  /// Throws FieldError as SkyhookGains::validate().
  explicit Skyhook(SkyhookGains g);
  void reset() override {}
  double force_N(const Measurement& m, double dt_s) override;
  const SkyhookGains& gains() const noexcept { return g_; }
  std::optional<LinearLaw> linear_law(const model::MechanicalPlant& plant, std::size_t corner,
                                      double dt_s) const override;

 private:
  SkyhookGains g_;
};

}  // namespace ridelab::control
