#include "ridelab/control/mr_damper.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

const std::vector<MrKey>& mr_damper_keys() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Spencer et al. (1997)'s phenomenological model: c0 = c0a + c0b u, c1 = c1a + c1b u,
  // alpha = alpha_a + alpha_b u at the filtered voltage u
  static const std::vector<MrKey> keys = {
      {"c0a_N_s_per_m", &MrDamperSpec::c0a, "Viscous damping c0 at 0 V.", nullptr, 0, inf, false,
       "c0a + c1a > 0"},
      {"c0b_N_s_per_m_V", &MrDamperSpec::c0b, "Growth of c0 per volt.", nullptr, 0},
      {"k0_N_per_m", &MrDamperSpec::k0, "Stiffness k0 (the accumulator).", nullptr, 0},
      {"c1a_N_s_per_m", &MrDamperSpec::c1a, "Damping c1 at 0 V (the low-velocity roll-off).",
       nullptr, 0, inf, false, "c0a + c1a > 0"},
      {"c1b_N_s_per_m_V", &MrDamperSpec::c1b, "Growth of c1 per volt.", nullptr, 0},
      {"k1_N_per_m", &MrDamperSpec::k1, "Stiffness k1 in series with the Bouc-Wen element.",
       nullptr, 0},
      {"alpha_a_N_per_m", &MrDamperSpec::alpha_a, "Bouc-Wen gain alpha at 0 V.", nullptr, 0},
      {"alpha_b_N_per_m_V", &MrDamperSpec::alpha_b, "Growth of alpha per volt.", nullptr, 0},
      {"gamma_per_m2", &MrDamperSpec::gamma, "Bouc-Wen gamma (in 1/m^n for another n).", nullptr,
       -inf, inf, false, "beta + gamma > 0"},
      {"beta_per_m2", &MrDamperSpec::beta, "Bouc-Wen beta (in 1/m^n for another n).", nullptr, -inf,
       inf, false, "beta + gamma > 0"},
      {"A", &MrDamperSpec::A, "Bouc-Wen A.", "", 0, inf, true},
      {"n", &MrDamperSpec::n,
       "Bouc-Wen exponent (another than 2 needs its own gamma_per_m2 and beta_per_m2).", "", 1, 10},
      {"eta_per_s", &MrDamperSpec::eta, "Rate of the first-order filter on the voltage.", nullptr,
       0, 1e5, true},
      {"max_voltage_V", &MrDamperSpec::max_voltage_V, "Top of the command's range [0, max].",
       nullptr, 0, inf, true},
      {"force_scale", &MrDamperSpec::force_scale,
       "Scale on the damper's force (a larger or smaller damper of the same law).", "", 0, inf,
       true},
  };
  return keys;
}

void MrDamperSpec::validate() const {
  for (const MrKey& k : mr_damper_keys())
    if (!std::isfinite(this->*k.field))
      throw FieldError(k.key, "must be a finite number, got " + shown_number(this->*k.field));
  for (const char* key : {"c0a_N_s_per_m", "c0b_N_s_per_m_V", "k0_N_per_m", "c1a_N_s_per_m",
                          "c1b_N_s_per_m_V", "k1_N_per_m", "alpha_a_N_per_m", "alpha_b_N_per_m_V"})
    for (const MrKey& k : mr_damper_keys())
      if (std::string(k.key) == key && this->*k.field < 0)
        throw FieldError(key, "must be >= 0, got " + shown_number(this->*k.field));
  if (!(c0a + c1a > 0))
    throw FieldError("c1a_N_s_per_m", "c0a + c1a must be > 0 (the model divides by c0 + c1)");
  if (!(beta + gamma > 0))
    throw FieldError("gamma_per_m2", "beta + gamma must be > 0 for a bounded loop, got " +
                                         shown_number(beta + gamma));
  const auto positive = [](double v, const char* key) {
    if (!(v > 0)) throw FieldError(key, "must be > 0, got " + shown_number(v));
  };
  positive(A, "A");
  positive(eta, "eta_per_s");
  if (eta > 1e5)
    throw FieldError("eta_per_s",
                     "must be at most 1e5 (a voltage time constant of 10 us; "
                     "Spencer et al.'s is 190), got " +
                         shown_number(eta));
  positive(max_voltage_V, "max_voltage_V");
  positive(force_scale, "force_scale");
  if (n < 1 || n > 10) throw FieldError("n", "must be a number in [1, 10], got " + shown_number(n));
}

namespace {
// the stiffest the integration goes: RK4 steps of 1 us, 10^6 per simulated second (about 0.1 s
// of CPU); the published damper needs about 1e5 at 1 m/s
constexpr double kMaxStiffness_per_s = 5e5;
}  // namespace

void MrDamper::reset() {
  started_ = limited_ = false;
  x_ = v_ = y_ = z_ = u_ = cmd_ = 0;
}

double MrDamper::body_force(double u, double x, double v, double y, double z) const {
  const double alpha = s_.alpha_a + s_.alpha_b * u, c0 = s_.c0a + s_.c0b * u,
               c1 = s_.c1a + s_.c1b * u;
  const double ydot = (alpha * z + c0 * v + s_.k0 * (x - y)) / (c0 + c1);
  return -s_.force_scale * (c1 * ydot + s_.k1 * x) + 0.0;
}

double MrDamper::force_at_voltage_N(double u) const {
  return body_force(u, x_, v_, y_, z_);
}

void MrDamper::advance(double x1, double v1, double dt) {
  const double x0 = x_, v0 = v_;
  // the motion over the period: the cubic through (x, x') at both ends
  const auto motion = [&](double tau, double& x, double& v) {
    const double s = tau / dt, s2 = s * s, s3 = s2 * s;
    x = (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * dt * v0 + (-2 * s3 + 3 * s2) * x1 +
        (s3 - s2) * dt * v1;
    v = ((6 * s2 - 6 * s) * x0 + (3 * s2 - 4 * s + 1) * dt * v0 + (-6 * s2 + 6 * s) * x1 +
         (3 * s2 - 2 * s) * dt * v1) /
        dt;
  };
  const double n = s_.n;
  const auto deriv = [&](double tau, const double st[3], double d[3]) {
    double x, v;
    motion(tau, x, v);
    const double y = st[0], z = st[1], u = st[2];
    const double alpha = s_.alpha_a + s_.alpha_b * u, c0 = s_.c0a + s_.c0b * u,
                 c1 = s_.c1a + s_.c1b * u;
    const double ydot = (alpha * z + c0 * v + s_.k0 * (x - y)) / (c0 + c1);
    const double w = v - ydot, az = std::fabs(z);
    const double zn = n == 2 ? az * az : std::pow(az, n), zn1 = n == 2 ? az : std::pow(az, n - 1);
    d[0] = ydot;
    d[1] = -s_.gamma * std::fabs(w) * z * zn1 - s_.beta * w * zn + s_.A * w;
    d[2] = -s_.eta * (u - cmd_);
  };
  // steps: the Bouc-Wen element's stiffness n (beta + gamma) |z|^(n-1) |w| + A alpha / (c0 +
  // c1), with |z| at most its saturation (A / (beta + gamma))^(1/n) and |w| at most the fastest
  // motion plus alpha z / (c0 + c1); h times it at most 0.5
  const double zsat = std::pow(s_.A / (s_.beta + s_.gamma), 1.0 / n);
  const double u_max = std::max({u_, cmd_, s_.max_voltage_V});
  const double alpha = s_.alpha_a + s_.alpha_b * u_max, cc = s_.c0a + s_.c1a;
  const double w = std::max(std::fabs(v0), std::fabs(v1)) * 1.5 + alpha * zsat / cc;
  const double stiff =
      n * (s_.beta + s_.gamma) * std::pow(std::max(zsat, std::fabs(z_)), n - 1) * w +
      s_.A * alpha / cc + s_.eta + s_.k0 / cc;
  if (!(stiff <= kMaxStiffness_per_s)) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "the MR damper's model is too stiff to integrate at this motion (|x'| up to "
                  "%.6g m/s): it would need RK4 steps of %.3g s; its Bouc-Wen element (beta + "
                  "gamma = %.6g, A = %.6g, n = %.6g) or eta_per_s = %.6g is far beyond a "
                  "damper's (control/mr_damper.hpp)",
                  std::max(std::fabs(v0), std::fabs(v1)), 0.5 / stiff, s_.beta + s_.gamma, s_.A,
                  s_.n, s_.eta);
    throw ActuatorError(buf);
  }
  const int steps = static_cast<int>(std::max(1.0, std::ceil(dt * stiff / 0.5)));
  const double h = dt / steps;
  double st[3] = {y_, z_, u_}, k1[3], k2[3], k3[3], k4[3], tmp[3];
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    deriv(t, st, k1);
    for (int j = 0; j < 3; ++j)
      tmp[j] = st[j] + 0.5 * h * k1[j];
    deriv(t + 0.5 * h, tmp, k2);
    for (int j = 0; j < 3; ++j)
      tmp[j] = st[j] + 0.5 * h * k2[j];
    deriv(t + 0.5 * h, tmp, k3);
    for (int j = 0; j < 3; ++j)
      tmp[j] = st[j] + h * k3[j];
    deriv(t + h, tmp, k4);
    for (int j = 0; j < 3; ++j)
      st[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  y_ = st[0];
  z_ = st[1];
  u_ = std::max(0.0, st[2]);
  x_ = x1;
  v_ = v1;
}

double MrDamper::step_at(double command, double x, double v, double dt) {
  if (started_) {
    advance(x, v, dt);
  } else {
    x_ = x;
    v_ = v;
    started_ = true;
  }
  cmd_ = command;
  return body_force(u_, x_, v_, y_, z_);
}

double MrDamper::step(double demanded, double x, double v, double dt) {
  const double f = step_at(cmd_, x, v, dt);
  // what the field could give now: between the forces at no field and at full voltage
  const double f0 = force_at_voltage_N(0), f1 = force_at_voltage_N(s_.max_voltage_V);
  limited_ = demanded < std::min(f0, f1) || demanded > std::max(f0, f1);
  cmd_ = (demanded - f) * f > 0 ? s_.max_voltage_V : 0.0;
  return f;
}

std::string MrDamperSpec::summary() const {
  return "an MR damper (Spencer et al. 1997, force scale " + shown_number(force_scale) +
         ", clipped-optimal command; docs/actuators.md): the force figures show the "
         "demand against what it delivered";
}

namespace {
const MrDamperSpec& validated(const MrDamperSpec& s) {
  s.validate();
  return s;
}
}  // namespace

MrDamperActuator::MrDamperActuator(const MrDamperSpec& s) : mr_(validated(s)) {
  reset();
}

void MrDamperActuator::reset() {
  demand_ = 0;
  limited_ = false;
  mr_.reset();
}

double MrDamperActuator::apply(double demanded, const Motion& m, double dt) {
  demand_ = demanded;
  const double f = mr_.step(demanded, m.deflection_m, m.velocity_m_per_s, dt);
  limited_ = mr_.limited();
  return f;
}

std::vector<model::SignalInfo> MrDamperActuator::columns(const std::string& p,
                                                         const std::string& label) const {
  const std::string of = column_label(label);
  std::vector<model::SignalInfo> c = tracking_columns(p, label);
  c.insert(c.end(), {{p + "damper_voltage_V", "V", "MR damper's effective voltage u" + of},
                     {p + "command_voltage_V", "V", "clipped-optimal command v" + of}});
  return c;
}

void MrDamperActuator::record(double* out) const {
  out[0] = demand_;
  out[1] = limited_ ? 1.0 : 0.0;
  out[2] = mr_.voltage_V();
  out[3] = mr_.command_V();
}

std::unique_ptr<Actuator> make_actuator(const MrDamperSpec& s) {
  return std::make_unique<MrDamperActuator>(s);
}

}  // namespace ridelab::control
