#pragma once
// Between controller and plant: what turns the force a controller demands into the force the
// suspension gets, once per controller sample. Four kinds (actuator_kinds()):
//
// - "ideal": a force source. Exact by default; optionally a first-order lag (exact
//   discretisation at the sample rate), a rate limit and a saturation, in that order.
// - "semi_active": a variable damper between body and wheel. It can only dissipate: with
//   v = V1 - V2 the corner's relative (deflection) velocity at the sample, the forces it can
//   give are u = -c v for c in [damping_min, damping_max], i.e. u in [-c_max v, -c_min v]
//   (ordered by the sign of v), and only u = 0 at v = 0. It delivers the demanded force where
//   that is in the set and otherwise the nearest force that is (the demand clipped into it).
//   With time_constant_s > 0 the lag is on the damping coefficient, as a damper's valve (or an
//   MR damper's field) settles: the coefficient that would give the nearest force,
//   c* = clamp(-u_demanded / v, c_min, c_max), is followed by c_k = c_{k-1} + (1 - e^{-dt/tau})
//   (c* - c_{k-1}) and the force is -c_k v, dissipative at every sample; at v = 0 c* keeps its
//   previous value (any c gives 0 there). The coefficient starts at c_min.
// - "piezo": a piezoelectric stack with its force-stroke line, lever, mounting, voltage and
//   current limits and hysteresis (control/piezo.hpp).
// - "mr_damper": a magnetorheological damper, Spencer et al.'s model driven by the
//   clipped-optimal law (control/mr_damper.hpp).
//
// Every kind but an exact "ideal" one records, per actuator, columns beside the plant's signals
// (columns()): the demanded force demand_N and at_limit (1 where a limit stopped it giving the
// demand: the ideal kind's rate limit or saturation, the damper's range, the stack's voltage or
// current, the MR damper's range at this instant), and the kind's own (the stack's voltage,
// current, power and energy, its own stroke and load and whether they broke its limits; the MR
// damper's voltages).
//
// Sign convention as everywhere (model/plant.hpp): +u on the body, -u on the wheel, so u = -c v
// opposes the relative motion like a passive damper of rate c.
//
// Both kinds deliver their force at the sample and the simulator holds it over the period
// (zero-order hold, like the controllers). For the semi-active damper this is an
// approximation: the relative velocity changes within the period, so a held force chosen for
// v at the sample is not exactly -c v(t) inside it, and if v changes sign within the period the
// held force briefly does work on the suspension. The error shrinks with the period (1 kHz by
// default, against body and wheel modes of 1-15 Hz).
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/control/mr_damper.hpp"
#include "ridelab/control/piezo.hpp"
#include "ridelab/model/plant.hpp"

namespace ridelab::control {

/// A device model that cannot go on at this motion (a model too stiff to integrate): the
/// simulator reports it with the time as a run that failed.
class ActuatorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// In the order of actuator_kinds().
enum class ActuatorKind { ideal, semi_active, piezo, mr_damper };
/// "ideal", "semi_active", "piezo", "mr_damper".
const std::vector<std::string>& actuator_kinds();
std::string to_string(ActuatorKind k);

/// Throws FieldError naming damping_min_N_s_per_m or damping_max_N_s_per_m unless
/// 0 <= min <= max < infinity and max > 0: a variable damper's range [N s/m].
void validate_damping_range(double damping_min_N_s_per_m, double damping_max_N_s_per_m);

/// An actuator: a kind and that kind's parameters. The fields of the other kind must keep their
/// defaults (validate() says so), so that nothing set is silently ignored.
struct ActuatorSpec {
  ActuatorKind kind = ActuatorKind::ideal;
  /// Both kinds: the first-order lag [s] (0 = none), of the force ("ideal") or of the damping
  /// coefficient ("semi_active").
  double time_constant_s = 0.0;
  /// "ideal" only: |du/dt| [N/s] and |u| [N] limits (infinity = none).
  double rate_limit_N_per_s = std::numeric_limits<double>::infinity();
  double max_force_N = std::numeric_limits<double>::infinity();
  /// "semi_active" only: the damper's range [N s/m].
  double damping_min_N_s_per_m = 0.0;
  double damping_max_N_s_per_m = 0.0;
  /// "piezo" only.
  PiezoSpec piezo;
  /// "mr_damper" only.
  MrDamperSpec mr_damper;

  /// A semi-active damper of range [c_min, c_max] with an optional lag (not validated here).
  static ActuatorSpec semi_active(double damping_min_N_s_per_m, double damping_max_N_s_per_m,
                                  double time_constant_s = 0.0);

  /// Throws FieldError naming the field: time_constant_s, rate_limit_N_per_s, max_force_N
  /// ("ideal"); damping_min_N_s_per_m, damping_max_N_s_per_m ("semi_active", and either of them
  /// set on an "ideal" one); rate_limit_N_per_s or max_force_N set on a "semi_active" one;
  /// the piezo's and MR damper's keys (PiezoSpec::validate, MrDamperSpec::validate).
  void validate() const;
  /// An ideal force source without lag, rate limit or saturation: the plant gets the demand.
  bool ideal() const noexcept {
    return kind == ActuatorKind::ideal && time_constant_s == 0 && std::isinf(rate_limit_N_per_s) &&
           std::isinf(max_force_N);
  }
};

/// The corner's motion at a controller sample: the deflection X1 - X2 from static equilibrium
/// [m] and its rate V1 - V2 [m/s].
struct Motion {
  double deflection_m = 0, velocity_m_per_s = 0;
};

class Actuator {
 public:
  /// Throws FieldError as ActuatorSpec::validate().
  explicit Actuator(ActuatorSpec s = {});
  /// Back to rest: force 0, a semi-active damper's coefficient c_min.
  void reset();
  /// The force [N] delivered over the next sample for a demanded force, given the corner's
  /// relative velocity V1 - V2 [m/s] at the sample (only a semi-active damper reads it) and the
  /// sample period dt_s.
  double apply(double demanded_N, double relative_velocity_m_per_s, double dt_s);
  /// The same with the deflection too (a piezo stack's stroke, an MR damper's motion).
  double apply(double demanded_N, const Motion& motion, double dt_s);
  /// An ideal actuator's apply() (it needs no velocity); on any other kind, an internal
  /// error that aborts.
  double apply(double demanded_N, double dt_s);
  /// Whether a run records this actuator's columns: every kind but an exact ideal one.
  bool recorded() const noexcept { return !s_.ideal(); }
  /// The columns a run records for it, named with the corner's prefix ("front_"), in the order
  /// record() fills them.
  std::vector<model::SignalInfo> columns(const std::string& prefix, const std::string& label) const;
  /// This sample's values of columns(): the last demand, at_limit, and the kind's own.
  void record(double* out) const;
  /// A limit stopped it giving the last demand.
  bool limited() const noexcept { return limited_; }
  const ActuatorSpec& spec() const noexcept { return s_; }
  /// The semi-active damper's coefficient [N s/m] at the last sample (its lag's state).
  double damping_N_s_per_m() const noexcept { return damping_; }

 private:
  double apply_ideal(double demanded_N, double dt_s);
  double apply_semi_active(double demanded_N, double v_m_per_s, double dt_s);

  ActuatorSpec s_;
  std::optional<PiezoDrive> piezo_;
  std::optional<MrDamper> mr_;
  double force_ = 0, demand_ = 0;
  bool limited_ = false;
  double damping_ = 0, target_damping_ = 0;
};

}  // namespace ridelab::control
