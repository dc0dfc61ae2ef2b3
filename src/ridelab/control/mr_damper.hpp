#pragma once
// A magnetorheological damper (docs/actuators.md): the phenomenological model of Spencer, Dyke,
// Sain and Carlson, "Phenomenological model for magnetorheological dampers", J. Eng. Mech.
// 123(3), 230-238 (1997), driven by the clipped-optimal law of Dyke, Spencer, Sain and Carlson,
// "Modeling and control of magnetorheological dampers for seismic response reduction", Smart
// Mater. Struct. 5, 565-575 (1996).
//
// With x the damper's stroke (the suspension's deflection X1 - X2 from static equilibrium) and
// u the effective voltage:
//   F     = c1 y' + k1 x                              (the force the damper resists with)
//   y'    = (alpha z + c0 x' + k0 (x - y)) / (c0 + c1)
//   z'    = -gamma |x' - y'| z |z|^(n-1) - beta (x' - y') |z|^n + A (x' - y')
//   alpha = alpha_a + alpha_b u,  c1 = c1a + c1b u,  c0 = c0a + c0b u
//   u'    = -eta (u - v)                             (first-order dynamics of the command v)
// The published k1 (x - x0) is k1 x here: the accumulator's preload k1 x0 is part of the static
// equilibrium. `force_scale` multiplies every force term (c0, c1, k0, k1, alpha), which scales
// F exactly and leaves the loop's shape: a larger damper of the same fluid and design. The
// defaults are Spencer et al.'s identified parameters in SI units.
//
// On the body the force is -F (+u on the body, -u on the wheel, as every actuator).
//
// Clipped-optimal tracking (Dyke et al.): at each controller sample the command is
// v = max_voltage_V when (u_demanded - u) u > 0 (the demand is larger than the force, in the
// force's direction) and 0 otherwise. The damper can only follow the demand by its field.
//
// Sampling: the damper's states are integrated between two controller samples along the
// suspension's motion, a cubic through the deflection and velocity at both samples (RK4 with
// steps sized to the Bouc-Wen element's stiffness), with the command held. The force at the
// sample is held over the next period as every actuator's.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/control/actuator.hpp"

namespace ridelab::control {

struct MrDamperSpec {
  // Spencer et al. (1997), Table 1, in SI units (N, m, s, V)
  double c0a = 2100, c0b = 350;             ///< N s/m, N s/(m V)
  double k0 = 4690;                         ///< N/m
  double c1a = 28300, c1b = 295;            ///< N s/m, N s/(m V)
  double k1 = 500;                          ///< N/m
  double alpha_a = 14000, alpha_b = 69500;  ///< N/m, N/(m V)
  double gamma = 3.63e6, beta = 3.63e6;     ///< 1/m^2 (with n = 2)
  double A = 301;                           ///< -
  double n = 2;                             ///< -
  double eta = 190;                         ///< 1/s
  double max_voltage_V = 2.25;              ///< the command's range is [0, max]
  double force_scale = 1;

  bool operator==(const MrDamperSpec&) const = default;
  /// Throws FieldError naming the scenario key (`c0a_N_s_per_m`, ...): every parameter finite,
  /// the coefficients >= 0 (c0a + c1a, A, eta, max_voltage_V and force_scale > 0), n >= 1,
  /// beta + gamma > 0.
  void validate() const;
  /// One line on it for the report's assumptions.
  std::string summary() const;
};

/// The scenario key of each MrDamperSpec field, in the struct's order, with what the scenario
/// key listing (`ridelab scenario keys`) says of it: a line, the unit ("" none; nullptr: from
/// the key's suffix) and the range validate() enforces (`note` for what bounds cannot say).
struct MrKey {
  const char* key;
  double MrDamperSpec::*field;
  const char* what = "";
  const char* unit = nullptr;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  const char* note = nullptr;
};
const std::vector<MrKey>& mr_damper_keys();

/// One damper's states and its clipped-optimal command. reset() is rest: no stroke, no field.
class MrDamper {
 public:
  explicit MrDamper(const MrDamperSpec& s) : s_(s) { reset(); }
  void reset();
  /// Advances the damper from the previous sample to this one (deflection x, velocity v after
  /// dt_s; the first call after reset() only takes the motion) and returns the force on the body
  /// -F [N]; then sets the command for the next period from the demand.
  double step(double demanded_N, double x_m, double v_m_per_s, double dt_s);
  /// The same without a command update, at a fixed voltage (the tests' loops): the command
  /// stays at `command_V`.
  double step_at(double command_V, double x_m, double v_m_per_s, double dt_s);
  double voltage_V() const noexcept { return u_; }    ///< the effective voltage u
  double command_V() const noexcept { return cmd_; }  ///< v, for the next period
  /// The forces on the body -F at this sample's states with the field at 0 and at full voltage:
  /// what the damper could give right now.
  double force_at_voltage_N(double u_V) const;
  bool limited() const noexcept { return limited_; }  ///< the demand was outside that range

 private:
  void advance(double x1, double v1, double dt);
  double body_force(double u, double x, double v, double y, double z) const;

  MrDamperSpec s_;
  bool started_ = false;
  double x_ = 0, v_ = 0, y_ = 0, z_ = 0, u_ = 0, cmd_ = 0;
  bool limited_ = false;
};

/// The "mr_damper" actuator (actuator.hpp): one MrDamper. It records demand_N, at_limit (the
/// demand outside the damper's range at this instant), then the effective and the command
/// voltage. A model too stiff to integrate throws ActuatorError from apply().
class MrDamperActuator final : public Actuator {
 public:
  /// Throws FieldError as MrDamperSpec::validate().
  explicit MrDamperActuator(const MrDamperSpec& s);
  void reset() override;
  /// The damper's step along the motion (deflection and velocity).
  double apply(double demanded_N, const Motion& motion, double dt_s) override;
  std::vector<model::SignalInfo> columns(const std::string& prefix,
                                         const std::string& label) const override;
  void record(double* out) const override;
  bool limited() const noexcept override { return limited_; }
  const MrDamper& damper() const noexcept { return mr_; }

 private:
  MrDamper mr_;
  double demand_ = 0;
  bool limited_ = false;
};

/// The factory's entry for the kind (actuator_spec.hpp make_actuator).
std::unique_ptr<Actuator> make_actuator(const MrDamperSpec& s);

}  // namespace ridelab::control
