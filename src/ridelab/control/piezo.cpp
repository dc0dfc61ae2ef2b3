#include "ridelab/control/piezo.hpp"

#include <algorithm>
#include <cstdio>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

const std::vector<std::string>& piezo_mountings() {
  static const std::vector<std::string> names = {"parallel", "series_spring"};
  return names;
}

const std::vector<std::string>& piezo_hysteresis_models() {
  static const std::vector<std::string> names = {"none", "bouc_wen"};
  return names;
}

namespace {
// the spring's share r = k / (k + K) of the stack's line (1 without a spring)
double share(const PiezoSpec& s) {
  if (s.mounting != PiezoMounting::series_spring) return 1.0;
  const double K = s.blocked_force_N / (s.amplification * s.amplification * s.free_stroke_m);
  return s.spring_rate_N_per_m / (s.spring_rate_N_per_m + K);
}
}  // namespace

bool PiezoSpec::operator==(const PiezoSpec& o) const {
  // the NaNs (the defaults) equal themselves here
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  const bool same_bias = same(bias_voltage_V, o.bias_voltage_V);
  return same(preload_N, o.preload_N) && same(tensile_limit_N, o.tensile_limit_N) &&
         blocked_force_N == o.blocked_force_N && free_stroke_m == o.free_stroke_m &&
         amplification == o.amplification && capacitance_F == o.capacitance_F &&
         max_voltage_V == o.max_voltage_V && min_voltage_V == o.min_voltage_V && same_bias &&
         max_current_A == o.max_current_A && mounting == o.mounting &&
         spring_rate_N_per_m == o.spring_rate_N_per_m && hysteresis == o.hysteresis &&
         hysteresis_alpha == o.hysteresis_alpha && hysteresis_beta == o.hysteresis_beta &&
         hysteresis_gamma == o.hysteresis_gamma && hysteresis_n == o.hysteresis_n;
}

void PiezoSpec::validate() const {
  const auto positive = [](double v, const char* key, const char* what) {
    if (!std::isfinite(v) || !(v > 0))
      throw FieldError(
          key, std::string("must be a finite number > 0 (") + what + "), got " + shown_number(v));
  };
  positive(blocked_force_N, "blocked_force_N", "the stack's force at zero stroke");
  positive(free_stroke_m, "free_stroke_m", "the stack's stroke at zero force");
  positive(amplification, "amplification", "the lever ratio; 1 = none");
  positive(capacitance_F, "capacitance_F", "the stack's capacitance");
  positive(max_voltage_V, "max_voltage_V",
           "the top of the range of the datasheet's force and stroke");
  positive(max_current_A, "max_current_A", "the amplifier's current limit");
  if (!std::isfinite(min_voltage_V) || !(min_voltage_V < max_voltage_V))
    throw FieldError("min_voltage_V", "must be a finite number below max_voltage_V (" +
                                          shown_number(max_voltage_V) + "), got " +
                                          shown_number(min_voltage_V));
  if (!std::isfinite(max_voltage_V - min_voltage_V))
    throw FieldError("min_voltage_V", "the range [min_voltage_V, max_voltage_V] = [" +
                                          shown_number(min_voltage_V) + ", " +
                                          shown_number(max_voltage_V) + "] overflows");
  if (!std::isnan(bias_voltage_V) &&
      !(bias_voltage_V >= min_voltage_V && bias_voltage_V <= max_voltage_V))
    throw FieldError("bias_voltage_V", "must lie within [min_voltage_V, max_voltage_V] = [" +
                                           shown_number(min_voltage_V) + ", " +
                                           shown_number(max_voltage_V) + "], got " +
                                           shown_number(bias_voltage_V));
  if (mounting == PiezoMounting::series_spring) {
    positive(spring_rate_N_per_m, "spring_rate_N_per_m",
             "the series spring's rate, required with mounting = \"series_spring\"");
    const double r = share(*this);
    if (!(r > 1e-12) || !std::isfinite(r))
      throw FieldError(
          "spring_rate_N_per_m",
          "is so soft against the stack's stiffness at the output (" +
              shown_number(blocked_force_N / (amplification * amplification * free_stroke_m)) +
              " N/m) that the stack gives no force through it, got " +
              shown_number(spring_rate_N_per_m));
  } else if (spring_rate_N_per_m != 0)
    throw FieldError("spring_rate_N_per_m", "applies only to mounting = \"series_spring\"");
  // the output's line: force per volt and stiffness, finite and > 0 (no overflow of the ratios)
  const double g = force_per_volt(), k = stiffness_N_per_m();
  if (!std::isfinite(g) || !(g > 0) || !std::isfinite(k) || !(k > 0) ||
      !std::isfinite(slew_rate_N_per_s()))
    throw FieldError("amplification",
                     "gives an output line out of range: force per volt " + shown_number(g) +
                         " N/V, stiffness " + shown_number(k) + " N/m, slew rate " +
                         shown_number(slew_rate_N_per_s()) +
                         " N/s (blocked_force_N, free_stroke_m, amplification, the voltage range, "
                         "max_current_A and capacitance_F together)");
  if (!std::isnan(preload_N) &&
      !(std::isfinite(preload_N) && preload_N >= 0 && preload_N <= blocked_force_N))
    throw FieldError("preload_N",
                     "must be a finite number in [0, blocked_force_N] = [0, " +
                         shown_number(blocked_force_N) +
                         "] (the compressive load at rest; more than the blocked force overloads "
                         "the stack before it moves), got " +
                         shown_number(preload_N));
  if (!std::isnan(tensile_limit_N) && !(std::isfinite(tensile_limit_N) && tensile_limit_N >= 0))
    throw FieldError("tensile_limit_N",
                     "must be a finite number >= 0 (the tension the stack bears; 0 = none), got " +
                         shown_number(tensile_limit_N));
  const bool bw = hysteresis == PiezoHysteresis::bouc_wen;
  const auto finite = [](double v, const char* key) {
    if (!std::isfinite(v)) throw FieldError(key, "must be a finite number, got " + shown_number(v));
  };
  if (bw) {
    positive(hysteresis_alpha, "hysteresis_alpha", "the Bouc-Wen gain on dV/dt");
    if (hysteresis_alpha > 10)
      throw FieldError("hysteresis_alpha",
                       "must be at most 10 (a hysteresis of that many times "
                       "the voltage; stacks' are about 0.1), got " +
                           shown_number(hysteresis_alpha));
    finite(hysteresis_beta, "hysteresis_beta");
    finite(hysteresis_gamma, "hysteresis_gamma");
    if (!(hysteresis_beta + hysteresis_gamma > 0))
      throw FieldError("hysteresis_gamma",
                       "hysteresis_beta + hysteresis_gamma must be > 0 for a bounded loop, got " +
                           shown_number(hysteresis_beta + hysteresis_gamma));
    if (!std::isfinite(hysteresis_n) || hysteresis_n < 1 || hysteresis_n > 10)
      throw FieldError("hysteresis_n",
                       "must be a number in [1, 10], got " + shown_number(hysteresis_n));
  } else {
    const PiezoSpec d;
    const char* key = hysteresis_alpha != d.hysteresis_alpha   ? "hysteresis_alpha"
                      : hysteresis_beta != d.hysteresis_beta   ? "hysteresis_beta"
                      : hysteresis_gamma != d.hysteresis_gamma ? "hysteresis_gamma"
                      : hysteresis_n != d.hysteresis_n         ? "hysteresis_n"
                                                               : nullptr;
    if (key) throw FieldError(key, "applies only to hysteresis = \"bouc_wen\"");
  }
}

double PiezoSpec::bias_V() const {
  return std::isnan(bias_voltage_V) ? 0.5 * (min_voltage_V + max_voltage_V) : bias_voltage_V;
}

double PiezoSpec::preload() const {
  return std::isnan(preload_N)
             ? blocked_force_N * (bias_V() - min_voltage_V) / (max_voltage_V - min_voltage_V)
             : preload_N;
}

double PiezoSpec::tensile_limit() const {
  return std::isnan(tensile_limit_N) ? 0.1 * blocked_force_N : tensile_limit_N;
}

double PiezoSpec::stroke_below_rest_m() const {
  return -free_stroke_m * (bias_V() - min_voltage_V) / (max_voltage_V - min_voltage_V);
}

double PiezoSpec::stroke_above_rest_m() const {
  return free_stroke_m * (max_voltage_V - bias_V()) / (max_voltage_V - min_voltage_V);
}

double PiezoSpec::stack_stroke_m(double x, double force) const {
  // the series spring is compressed by y - x = F / k (control/piezo.hpp)
  const double y = mounting == PiezoMounting::series_spring ? x + force / spring_rate_N_per_m : x;
  return y / amplification;
}

double PiezoSpec::stack_load_N(double force) const {
  return preload() + amplification * force;
}

bool PiezoSpec::overstroke(double s) const {
  return s < stroke_below_rest_m() || s > stroke_above_rest_m();
}

bool PiezoSpec::overload(double load) const {
  return load < -tensile_limit() || load > blocked_force_N;
}

double PiezoSpec::force_per_volt() const {
  return share(*this) * blocked_force_N / (amplification * (max_voltage_V - min_voltage_V));
}

double PiezoSpec::stiffness_N_per_m() const {
  return share(*this) * blocked_force_N / (amplification * amplification * free_stroke_m);
}

double PiezoSpec::force_N(double voltage_V, double stroke_m) const {
  return force_per_volt() * (voltage_V - bias_V()) - stiffness_N_per_m() * stroke_m;
}

double PiezoSpec::slew_rate_N_per_s() const {
  return force_per_volt() * max_current_A / capacitance_F;
}

double bouc_wen_ramp(double h, double v0, double v1, double alpha, double beta, double gamma,
                     double n) {
  const double dv = v1 - v0;
  if (dv == 0) return h;
  const double s = dv > 0 ? 1.0 : -1.0;
  // dh/dV along a ramp of one direction
  const auto f = [&](double x) {
    const double a = std::fabs(x);
    const double an = n == 1 ? a : std::pow(a, n);
    const double an1 = n == 1 ? 1.0 : std::pow(a, n - 1);
    return alpha - beta * s * x * an1 - gamma * an;
  };
  // the loop's scale: h saturates near (alpha / (beta + gamma))^(1/n); steps of a tenth of the
  // inverse slope there
  const double sat = std::pow(alpha / (beta + gamma), 1.0 / n);
  const double slope =
      n * (std::fabs(beta) + std::fabs(gamma)) * std::pow(std::max(sat, std::fabs(h)), n - 1);
  const double steps = std::max(1.0, std::ceil(std::fabs(dv) * slope * 10.0));
  if (!(steps <= 10000)) {
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "the piezo stack's Bouc-Wen hysteresis is too steep to integrate: a ramp of "
                  "%.6g V would need %.3g RK4 steps (hysteresis_beta %.6g, hysteresis_gamma %.6g, "
                  "hysteresis_n %.6g, the loop's scale %.6g V)",
                  dv, steps, beta, gamma, n, sat);
    throw ActuatorError(buf);
  }
  const double dh = dv / steps;
  for (int k = 0; k < static_cast<int>(steps); ++k) {
    const double k1 = f(h), k2 = f(h + 0.5 * dh * k1), k3 = f(h + 0.5 * dh * k2),
                 k4 = f(h + dh * k3);
    h += dh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return h;
}

void PiezoDrive::reset() {
  v_ = s_.bias_V();
  h_ = i_ = p_ = e_ = net_ = stroke_ = 0;
  load_ = s_.preload();
  limited_ = overstroke_ = overload_ = false;
}

namespace {
// The integral of max(v i, 0) over a ramp from v0 to v1 with constant current i = C (v1 - v0) /
// dt: v i changes sign only where v crosses 0.
double positive_energy(double c, double v0, double v1) {
  const double q = c * (v1 - v0);  // the charge moved; v i dt = q v over the ramp (v linear)
  const double full = q * 0.5 * (v0 + v1);
  if ((v0 >= 0) == (v1 >= 0)) return std::max(full, 0.0);
  // crossing zero at fraction f = v0 / (v0 - v1): each part's mean voltage is half its end
  const double f = v0 / (v0 - v1);
  const double a = q * f * 0.5 * v0, b = q * (1 - f) * 0.5 * v1;
  return std::max(a, 0.0) + std::max(b, 0.0);
}
}  // namespace

double PiezoDrive::step(double demanded, double x, double dt) {
  const double g = s_.force_per_volt(), k = s_.stiffness_N_per_m(), vb = s_.bias_V();
  const double target = vb + (demanded + k * x) / g;
  const double slew = s_.max_current_A / s_.capacitance_F * dt;
  double v = std::clamp(target, v_ - slew, v_ + slew);
  v = std::clamp(v, s_.min_voltage_V, s_.max_voltage_V);
  // the limit acted when the voltage is not the line's (beyond rounding)
  limited_ = std::fabs(v - target) > 1e-9 * std::max(1.0, std::fabs(target));
  if (s_.hysteresis == PiezoHysteresis::bouc_wen)
    h_ = bouc_wen_ramp(h_, v_, v, s_.hysteresis_alpha, s_.hysteresis_beta, s_.hysteresis_gamma,
                       s_.hysteresis_n);
  i_ = s_.capacitance_F * (v - v_) / dt;
  const double q = s_.capacitance_F * (v - v_);
  const double net = q * 0.5 * (v + v_);
  p_ = net / dt;
  net_ += net;
  e_ += positive_energy(s_.capacitance_F, v_, v);
  v_ = v;
  const double force = g * (v - vb - h_) - k * x + 0.0;
  stroke_ = s_.stack_stroke_m(x, force);
  load_ = s_.stack_load_N(force);
  overstroke_ = s_.overstroke(stroke_);
  overload_ = s_.overload(load_);
  return force;
}

std::string PiezoSpec::summary() const {
  return "a piezo stack (blocked force " + shown_number(blocked_force_N) + " N, free stroke " +
         shown_number(free_stroke_m * 1e6) + " um, lever x" + shown_number(amplification) +
         ", its voltage and current limits; docs/actuators.md): the force figures show "
         "the demand against what it delivered";
}

namespace {
const PiezoSpec& validated(const PiezoSpec& s) {
  s.validate();
  return s;
}
}  // namespace

PiezoActuator::PiezoActuator(const PiezoSpec& s) : s_(validated(s)), drive_(s_) {
  reset();
}

void PiezoActuator::reset() {
  demand_ = 0;
  limited_ = false;
  drive_.reset();
}

double PiezoActuator::apply(double demanded, const Motion& m, double dt) {
  demand_ = demanded;
  const double f = drive_.step(demanded, m.deflection_m, dt);
  limited_ = drive_.limited();
  return f;
}

std::vector<model::SignalInfo> PiezoActuator::columns(const std::string& p,
                                                      const std::string& label) const {
  const std::string of = column_label(label);
  std::vector<model::SignalInfo> c = tracking_columns(p, label);
  c.insert(
      c.end(),
      {{p + "voltage_V", "V", "piezo stack voltage" + of},
       {p + "current_A", "A", "piezo stack current" + of},
       {p + "electrical_power_W", "W", "power into the stack, v i" + of},
       {p + "electrical_energy_J", "J",
        "energy the amplifier supplied, integral of max(v i, 0)" + of},
       {p + "stack_stroke_m", "m", "piezo stack's own stroke from rest" + of},
       {p + "stack_load_N", "N", "piezo stack's load, compression positive, preload included" + of},
       {p + "stack_overstroke", "-", "1 where the stack's stroke is beyond its free stroke" + of},
       {p + "stack_overload", "-",
        "1 where the stack's load is beyond [-tensile limit, blocked force]" + of}});
  return c;
}

void PiezoActuator::record(double* out) const {
  out[0] = demand_;
  out[1] = limited_ ? 1.0 : 0.0;
  out[2] = drive_.voltage_V();
  out[3] = drive_.current_A();
  out[4] = drive_.power_W();
  out[5] = drive_.energy_J();
  out[6] = drive_.stack_stroke_m();
  out[7] = drive_.stack_load_N();
  out[8] = drive_.overstroke() ? 1.0 : 0.0;
  out[9] = drive_.overload() ? 1.0 : 0.0;
}

std::string PiezoActuator::divergence_note(double rate_hz) const {
  // only a stiffness that, held over a period, could make a wheel of some 20 kg unstable
  if (s_.stiffness_N_per_m() / (rate_hz * rate_hz) / 20 < 0.5) return "";
  return "; the piezo stack's stiffness at its output, " + shown_number(s_.stiffness_N_per_m()) +
         " N/m, acts as a force held over each controller period (" + shown_number(rate_hz) +
         " Hz): a stiffness this large makes that loop unstable (the stack would lock the "
         "suspension); a larger amplification (the stiffness falls as 1/a^2) or a softer series "
         "spring avoids it (docs/actuators.md)";
}

std::unique_ptr<Actuator> make_actuator(const PiezoSpec& s) {
  return std::make_unique<PiezoActuator>(s);
}

}  // namespace ridelab::control
