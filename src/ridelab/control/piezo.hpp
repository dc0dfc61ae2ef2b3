#pragma once
// A piezoelectric stack actuator (docs/actuators.md), as the paper's abstract names it, with the
// limits a real stack has.
//
// The datasheet line. A stack given its blocked force Fb and free stroke d0 over its voltage
// range [min_voltage_V, max_voltage_V] (Vmin, Vmax; a datasheet states both for its full range)
// pushes with F_stack(V, s) = Fb (V - Vmin) / (Vmax - Vmin) - (Fb / d0) s at voltage V and
// stroke s: the blocked force at zero stroke, no force at the free stroke, falling linearly
// between. A lever of ratio a (`amplification`) multiplies the stroke and divides the force, so
// that on the output F = Fb / (a (Vmax - Vmin)) V - Fb / (a^2 d0) x + const = G V - K x + const.
//
// Mounting between body and wheel, beside the vehicle's spring and damper:
// - "parallel": the output moves with the suspension, x = X1 - X2 (from static equilibrium).
// - "series_spring": through a spring of rate k (massless, quasi-static): the chain's force is
//   F = r (G V - K x) with r = k / (k + K), the stack's stiffness softened by the spring.
// The stack rests at the bias voltage Vb (default the middle of [min_voltage_V, Vmax]) with no
// force, preloaded so that it can push and pull: F = r (G (V - Vb - h) - K x).
//
// The drive, once per controller sample: the voltage that would give the demanded force from
// the line, V* = Vb + (u + rK x) / (rG), limited in rate by the amplifier's current through the
// capacitance (|dV/dt| <= I / C, so |dF/dt| <= rG I / C at a fixed stroke) and then to
// [min_voltage_V, Vmax]. The voltage ramps linearly between samples (a constant current), and
// the force at the sample is held over the next period as every actuator's.
//
// Hysteresis ("bouc_wen"), on the voltage (h in volts): dh/dt = alpha dV/dt - beta |dV/dt| h
// |h|^(n-1) - gamma dV/dt |h|^n, integrated along each ramp (in V, RK4). The drive does not
// compensate it: the delivered force is off by rG h, and the tracking error shows it.
//
// The electrical side: a capacitor C (the coupling charge of the strain is left out). Over a
// sample the current is i = C dV/dt, the power into the stack v i (negative while it gives
// charge back), and the energy an amplifier without recovery supplies is the integral of
// max(v i, 0) (exact over each linear ramp). The net integral of v i is 1/2 C (V^2 - Vb^2).
//
// The mechanical limits, checked at every sample (not enforced: the model goes on, and the
// metrics actuator_overstroke_share and actuator_overload_share say how long it was broken).
// With F the output force and y the stack's side of the output (x parallel; x + F / k through
// the series spring, whose compression is y - x), the stack itself moves s = y / a from rest and
// carries the load L = P + a F (compression positive), P the preload its mounting holds it under
// at rest (`preload_N`).
// - Stroke: the stack's free stroke spans d0 over the voltage range, so about the rest it reaches
//   [-d0 (Vb - Vmin) / (Vmax - Vmin), d0 (Vmax - Vb) / (Vmax - Vmin)] (+-15 um for a 30 um stack
//   biased in the middle). Beyond that the suspension, not the stack, sets its length.
// - Load: within [-T, Fb], T the tensile limit (`tensile_limit_N`), Fb the blocked force, the top
//   of the datasheet's line: beyond it the suspension pushes the stack harder than its field can.
//   With the default preload, the blocked force at the bias (Fb (Vb - Vmin) / (Vmax - Vmin)),
//   every voltage at zero stroke loads the stack within [0, Fb].
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/control/actuator.hpp"

namespace ridelab::control {

enum class PiezoMounting { parallel, series_spring };
/// "parallel", "series_spring".
const std::vector<std::string>& piezo_mountings();
enum class PiezoHysteresis { none, bouc_wen };
/// "none", "bouc_wen".
const std::vector<std::string>& piezo_hysteresis_models();

struct PiezoSpec {
  double blocked_force_N = 0, free_stroke_m = 0;  ///< the datasheet's, over [min, max] voltage
  double amplification = 1;                       ///< lever ratio: stroke x a, force / a
  double capacitance_F = 0;
  double max_voltage_V = 0, min_voltage_V = 0;
  /// The rest voltage (no force at zero stroke); NaN = the middle of [min, max].
  double bias_voltage_V = std::numeric_limits<double>::quiet_NaN();
  double max_current_A = 0;
  PiezoMounting mounting = PiezoMounting::parallel;
  double spring_rate_N_per_m = 0;  ///< series_spring only
  PiezoHysteresis hysteresis = PiezoHysteresis::none;
  /// Bouc-Wen on the voltage (bouc_wen only): alpha [-], beta and gamma [V^-n], n [-].
  double hysteresis_alpha = 0, hysteresis_beta = 0, hysteresis_gamma = 0, hysteresis_n = 1;
  /// The compressive preload at rest [N]; NaN = the blocked force at the bias voltage.
  double preload_N = std::numeric_limits<double>::quiet_NaN();
  /// The tension the stack bears [N]; NaN = 10 % of the blocked force (datasheets' figure).
  double tensile_limit_N = std::numeric_limits<double>::quiet_NaN();

  bool operator==(const PiezoSpec& o) const;
  /// Throws FieldError naming the scenario key: every count > 0 and finite, min < max, the bias
  /// within [min, max], a spring rate with series_spring only, the Bouc-Wen parameters with
  /// bouc_wen only (alpha > 0, n >= 1, beta + gamma > 0: the loop is bounded), the preload in
  /// [0, blocked_force_N] and the tensile limit >= 0 (both finite unless NaN, the default).
  void validate() const;
  double bias_V() const;
  double preload() const;        ///< preload_N or its default [N]
  double tensile_limit() const;  ///< tensile_limit_N or its default [N]
  /// The free stroke's span about the rest [m]: how far the stack's voltage range moves it
  /// back (a negative number) and forth, unloaded.
  double stroke_below_rest_m() const;
  double stroke_above_rest_m() const;
  /// The stack's own stroke from rest [m] at output stroke x carrying output force F.
  double stack_stroke_m(double stroke_m, double force_N) const;
  /// The stack's load [N], compression positive, preload included, at output force F.
  double stack_load_N(double force_N) const;
  bool overstroke(double stack_stroke_m) const;  ///< beyond the free stroke's span
  bool overload(double stack_load_N) const;      ///< outside [-tensile limit, blocked force]
  /// The output's force per volt [N/V] and stiffness [N/m], the spring's share included: rG, rK.
  double force_per_volt() const;
  double stiffness_N_per_m() const;
  /// The output force [N] at voltage V and output stroke x from rest, without hysteresis.
  double force_N(double voltage_V, double stroke_m) const;
  /// |dF/dt| at the current limit and a fixed stroke [N/s]: rG I / C.
  double slew_rate_N_per_s() const;
  /// One line on it for the report's assumptions.
  std::string summary() const;
};

/// One stack's drive and state. reset() is the rest: the bias voltage, no hysteresis.
class PiezoDrive {
 public:
  explicit PiezoDrive(const PiezoSpec& s) : s_(s) { reset(); }
  void reset();
  /// The force over the next sample for a demand, at output stroke x (the suspension's
  /// deflection), after a sample of dt_s (the first call after reset() only sets the voltage
  /// within the rate limit from the bias).
  double step(double demanded_N, double stroke_m, double dt_s);
  double voltage_V() const noexcept { return v_; }
  double current_A() const noexcept { return i_; }
  double power_W() const noexcept { return p_; }         ///< mean v i over the last sample
  double energy_J() const noexcept { return e_; }        ///< integral of max(v i, 0) so far
  double net_energy_J() const noexcept { return net_; }  ///< integral of v i so far
  double hysteresis_V() const noexcept { return h_; }
  bool limited() const noexcept { return limited_; }  ///< the voltage or current limit acted
  /// The stack's own stroke [m] and load [N] at the last sample (PiezoSpec::stack_stroke_m,
  /// stack_load_N), and whether they broke its limits.
  double stack_stroke_m() const noexcept { return stroke_; }
  double stack_load_N() const noexcept { return load_; }
  bool overstroke() const noexcept { return overstroke_; }
  bool overload() const noexcept { return overload_; }

 private:
  PiezoSpec s_;
  double v_ = 0, h_ = 0, i_ = 0, p_ = 0, e_ = 0, net_ = 0;
  double stroke_ = 0, load_ = 0;
  bool limited_ = false, overstroke_ = false, overload_ = false;
};

/// The "piezo" actuator (actuator.hpp): one PiezoDrive. It records demand_N, at_limit (the
/// voltage or current limit acted), then the stack's voltage, current, power, energy, its own
/// stroke and load and whether they broke its limits.
class PiezoActuator final : public Actuator {
 public:
  /// Throws FieldError as PiezoSpec::validate().
  explicit PiezoActuator(const PiezoSpec& s);
  void reset() override;
  /// The drive's step at the motion's deflection (the output's stroke).
  double apply(double demanded_N, const Motion& motion, double dt_s) override;
  std::vector<model::SignalInfo> columns(const std::string& prefix,
                                         const std::string& label) const override;
  void record(double* out) const override;
  bool limited() const noexcept override { return limited_; }
  /// The stack's stiffness at its output held over a controller period (a force that follows
  /// the stroke of the sample before): said when it is large enough to make a wheel of some
  /// 20 kg unstable.
  std::string divergence_note(double controller_rate_hz) const override;
  const PiezoDrive& drive() const noexcept { return drive_; }

 private:
  PiezoSpec s_;
  PiezoDrive drive_;
  double demand_ = 0;
  bool limited_ = false;
};

/// The factory's entry for the kind (actuator_spec.hpp make_actuator).
std::unique_ptr<Actuator> make_actuator(const PiezoSpec& s);

/// The Bouc-Wen state after the voltage ramps from v0 to v1 (RK4 in V, steps of at most a
/// fraction of the loop's scale): the integration PiezoDrive uses.
double bouc_wen_ramp(double h, double v0, double v1, double alpha, double beta, double gamma,
                     double n);

}  // namespace ridelab::control
