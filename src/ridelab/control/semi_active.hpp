#pragma once
// The "semi_active" actuator (actuator.hpp): a variable damper between body and wheel. It can
// only dissipate: with v = V1 - V2 the corner's relative (deflection) velocity at the sample,
// the forces it can give are u = -c v for c in [damping_min, damping_max], i.e. u in
// [-c_max v, -c_min v] (ordered by the sign of v), and only u = 0 at v = 0. It delivers the
// demanded force where that is in the set and otherwise the nearest force that is (the demand
// clipped into it). With time_constant_s > 0 the lag is on the damping coefficient, as a
// damper's valve (or an MR damper's field) settles: the coefficient that would give the nearest
// force, c* = clamp(-u_demanded / v, c_min, c_max), is followed by
// c_k = c_{k-1} + (1 - e^{-dt/tau}) (c* - c_{k-1}) and the force is -c_k v, dissipative at every
// sample; at v = 0 c* keeps its previous value (any c gives 0 there). The coefficient starts at
// c_min.
//
// The force is held over the period as every actuator's. For the damper this is an
// approximation: the relative velocity changes within the period, so a held force chosen for
// v at the sample is not exactly -c v(t) inside it, and if v changes sign within the period the
// held force briefly does work on the suspension. The error shrinks with the period (1 kHz by
// default, against body and wheel modes of 1-15 Hz).
#include <memory>
#include <string>
#include <vector>

#include "ridelab/control/actuator.hpp"

namespace ridelab::control {

/// Throws FieldError naming damping_min_N_s_per_m or damping_max_N_s_per_m unless
/// 0 <= min <= max < infinity and max > 0: a variable damper's range [N s/m].
void validate_damping_range(double damping_min_N_s_per_m, double damping_max_N_s_per_m);

struct SemiActiveSpec {
  /// The damper's range [N s/m].
  double damping_min_N_s_per_m = 0.0;
  double damping_max_N_s_per_m = 0.0;
  /// The first-order lag of the damping coefficient [s] (0 = none).
  double time_constant_s = 0.0;

  /// Throws FieldError naming time_constant_s, damping_min_N_s_per_m or damping_max_N_s_per_m.
  void validate() const;
  /// One line on it for the report's assumptions.
  std::string summary() const;
};

class SemiActiveDamper final : public Actuator {
 public:
  /// Throws FieldError as SemiActiveSpec::validate().
  explicit SemiActiveDamper(const SemiActiveSpec& s);
  /// Force 0, the coefficient c_min.
  void reset() override;
  /// Reads the motion's velocity only.
  double apply(double demanded_N, const Motion& motion, double dt_s) override;
  /// demand_N and at_limit (the demand outside the damper's range at this velocity).
  std::vector<model::SignalInfo> columns(const std::string& prefix,
                                         const std::string& label) const override;
  void record(double* out) const override;
  bool limited() const noexcept override { return limited_; }
  /// The coefficient [N s/m] at the last sample (its lag's state).
  double damping_N_s_per_m() const noexcept { return damping_; }

 private:
  SemiActiveSpec s_;
  double force_ = 0, demand_ = 0;
  bool limited_ = false;
  double damping_ = 0, target_damping_ = 0;
};

/// The factory's entry for the kind (actuator_spec.hpp make_actuator).
std::unique_ptr<Actuator> make_actuator(const SemiActiveSpec& s);

}  // namespace ridelab::control
