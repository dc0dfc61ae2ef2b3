#include "ridelab/control/controller.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "ridelab/control/lqr.hpp"
#include "ridelab/field_error.hpp"

namespace ridelab::control {

void PidGains::validate() const {
  for (auto [v, name] : {std::pair{kp, "kp"}, {ki, "ki"}, {kd, "kd"}})
    if (!std::isfinite(v))
      throw FieldError(name, "must be a finite number, got " + shown_number(v));
  if (!std::isfinite(derivative_filter_hz) || derivative_filter_hz < 0)
    throw FieldError("derivative_filter_hz", "must be >= 0 (0 = ideal derivative), got " +
                                                 shown_number(derivative_filter_hz));
  if (!(output_limit_N > 0))
    throw FieldError("output_limit_N",
                     "must be > 0 (inf = no limit), got " + shown_number(output_limit_N));
}

Pid::Pid(PidGains g) : g_(g) {
  g_.validate();
}

void Pid::reset() {
  integral_ = previous_error_ = filtered_derivative_ = 0;
  first_ = true;
}

std::optional<LinearLaw> Passive::linear_law(const model::MechanicalPlant& plant, std::size_t,
                                             double) const {
  return static_law(Eigen::MatrixXd::Zero(0, static_cast<Eigen::Index>(law_input_width(plant))),
                    Eigen::RowVectorXd::Zero(0));
}

std::optional<LinearLaw> Pid::linear_law(const model::MechanicalPlant& plant, std::size_t corner,
                                         double dt) const {
  if (std::isfinite(g_.output_limit_N)) return std::nullopt;
  const model::Corner& c = plant.corners().at(corner);
  // y = [X1 - X2, V1 - V2]; xi = [integral, previous error(, filtered derivative)]
  LinearLaw l;
  l.Y = Eigen::MatrixXd(2, static_cast<Eigen::Index>(law_input_width(plant)));
  l.Y.row(0) = signal_row(plant, c.deflection);
  l.Y.row(1) = signal_row(plant, c.velocity);
  const double kp = g_.kp, ki = g_.ki, kd = g_.kd, h = 0.5 * dt;
  if (g_.derivative_filter_hz > 0) {
    const double a = 1 - std::exp(-2 * 3.141592653589793 * g_.derivative_filter_hz * dt);
    l.A = Eigen::MatrixXd{{1, h, 0}, {0, 0, 0}, {0, 0, 1 - a}};
    l.B = Eigen::MatrixXd{{-h, 0}, {-1, 0}, {0, -a}};
    l.C = Eigen::MatrixXd{{ki, ki * h, kd * (1 - a)}};
    l.D = Eigen::MatrixXd{{-kp - ki * h, -kd * a}};
  } else {
    l.A = Eigen::MatrixXd{{1, h}, {0, 0}};
    l.B = Eigen::MatrixXd{{-h, 0}, {-1, 0}};
    l.C = Eigen::MatrixXd{{ki, ki * h}};
    l.D = Eigen::MatrixXd{{-kp - ki * h, -kd}};
  }
  return l;
}

double Pid::force_N(const Measurement& m, double dt) {
  return scheduled_force_N(m, dt, g_.kp, g_.ki, g_.kd);
}

double Pid::scheduled_force_N(const Measurement& m, double dt, double kp, double ki, double kd) {
  const double e = -m.deflection_m;       // e = 0 - (x1 - x2)
  const double de = -m.velocity_m_per_s;  // de/dt, measured
  double derivative = de;
  if (g_.derivative_filter_hz > 0) {
    const double a = 1 - std::exp(-2 * 3.141592653589793 * g_.derivative_filter_hz * dt);
    filtered_derivative_ = first_ ? de : filtered_derivative_ + a * (de - filtered_derivative_);
    derivative = filtered_derivative_;
  }
  double next_integral = integral_;
  if (!first_) next_integral += 0.5 * (e + previous_error_) * dt;
  double u = kp * e + ki * next_integral + kd * derivative;
  const bool saturated = std::fabs(u) > g_.output_limit_N;
  if (saturated) {
    const double limited = std::clamp(u, -g_.output_limit_N, g_.output_limit_N);
    // conditional integration: keep the old integral if it pushes further into the limit
    if (g_.anti_windup && ((u > 0 && e > 0) || (u < 0 && e < 0))) next_integral = integral_;
    u = limited;
  }
  integral_ = next_integral;
  previous_error_ = e;
  first_ = false;
  return u;
}

namespace {
constexpr SignalDescription kSignals[] = {
    {Signal::deflection, "deflection", "m", "x1 - x2 [m]",
     "the suspension's deflection, body minus wheel (a travel sensor)"},
    {Signal::velocity, "velocity", "m/s", "v1 - v2 [m/s]",
     "the deflection's rate (the travel sensor differentiated, or the damper's velocity)"},
    {Signal::acceleration, "acceleration", "m/s^2", "a1 - a2 [m/s^2]",
     "body minus wheel acceleration (two accelerometers)"},
    {Signal::body_velocity, "body_velocity", "m/s", "v1 [m/s]",
     "the body's absolute velocity as the plant has it (an ideal sensor; a car estimates it: "
     "body_velocity_estimate)"},
    {Signal::body_acceleration, "body_acceleration", "m/s^2", "a1 [m/s^2]",
     "the body's acceleration above the corner (an accelerometer)"},
    {Signal::wheel_velocity, "wheel_velocity", "m/s", "v2 [m/s]",
     "the wheel's absolute velocity as the plant has it (an ideal sensor)"},
    {Signal::wheel_acceleration, "wheel_acceleration", "m/s^2", "a2 [m/s^2]",
     "the wheel's acceleration (an accelerometer on the hub)"},
    {Signal::body_velocity_estimate, "body_velocity_estimate", "m/s", "estimated v1 [m/s]",
     "the body accelerometer integrated and high-passed at velocity_highpass_hz"},
    {Signal::wheel_velocity_estimate, "wheel_velocity_estimate", "m/s", "estimated v2 [m/s]",
     "the wheel accelerometer integrated and high-passed at velocity_highpass_hz"},
};
}  // namespace

std::span<const SignalDescription> fuzzy_signals() noexcept {
  return kSignals;
}

const SignalDescription& describe(Signal s) noexcept {
  return kSignals[static_cast<std::size_t>(s)];
}

std::string to_string(Signal s) {
  return describe(s).name;
}

Signal signal_from_string(const std::string& s) {
  std::string names;
  for (const SignalDescription& d : kSignals) {
    if (d.name == s) return d.signal;
    names += std::string(names.empty() ? "" : ", ") + d.name;
  }
  throw std::invalid_argument("unknown signal '" + s + "'; expected one of " + names);
}

double signal_value(const Measurement& m, Signal s) noexcept {
  switch (s) {
    case Signal::deflection:
      return m.deflection_m;
    case Signal::velocity:
      return m.velocity_m_per_s;
    case Signal::acceleration:
      return m.acceleration_m_per_s2;
    case Signal::body_velocity:
      return m.body_velocity_m_per_s;
    case Signal::body_acceleration:
      return m.body_acceleration_m_per_s2;
    case Signal::wheel_velocity:
      return m.wheel_velocity_m_per_s;
    case Signal::wheel_acceleration:
      return m.wheel_acceleration_m_per_s2;
    case Signal::body_velocity_estimate:
    case Signal::wheel_velocity_estimate:
      break;  // InputReader's
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::size_t FuzzyMapping::input_count() const {
  return inputs.size() + (design ? design->design.states.size() : 0);
}

InputReader::InputReader(const FuzzyMapping& map) : map_(map) {
  for (Signal s : map.inputs) {
    needs_body_ = needs_body_ || s == Signal::body_velocity_estimate;
    needs_wheel_ = needs_wheel_ || s == Signal::wheel_velocity_estimate;
  }
  if (map.design) design_ = std::make_unique<DesignStates>(map.design);
}

InputReader::~InputReader() = default;

void InputReader::reset() {
  body_ = wheel_ = {};
  first_ = true;
  if (design_) design_->reset();
}

void InputReader::read(const Measurement& m, double dt, std::span<double> out) {
  if (needs_body_ || needs_wheel_) {
    if (dt != dt_) {  // the Tustin coefficients of a / (s + w) at this period
      const double wt = 2 * std::numbers::pi * map_.velocity_highpass_hz * dt;
      alpha_ = (2 - wt) / (2 + wt);
      beta_ = dt / (2 + wt);
      dt_ = dt;
    }
    const auto step = [&](Estimate& e, double a) {
      e.v = first_ ? 0.0 : alpha_ * e.v + beta_ * (a + e.a_prev);  // from rest at the first
      e.a_prev = a;
    };
    if (needs_body_) step(body_, m.body_acceleration_m_per_s2);
    if (needs_wheel_) step(wheel_, m.wheel_acceleration_m_per_s2);
    first_ = false;
  }
  const std::size_t k = map_.inputs.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Signal s = map_.inputs[i];
    const double v = s == Signal::body_velocity_estimate    ? body_.v
                     : s == Signal::wheel_velocity_estimate ? wheel_.v
                                                            : signal_value(m, s);
    out[i] = map_.input_scale[i] * v;
  }
  if (design_) {
    const Eigen::VectorXd& states = design_->read(m, dt);
    for (std::size_t j = 0; j < design_->size(); ++j)
      out[k + j] = states[static_cast<Eigen::Index>(j)];
  }
}

void validate_fuzzy_mapping(const fuzzy::Fis& fis, const FuzzyMapping& map) {
  const std::size_t n = fis.inputs().size();
  if (fis.outputs().size() != 1)
    throw FieldError("fis", "the FIS has " + std::to_string(fis.outputs().size()) +
                                " outputs; a force controller needs exactly 1 (the force)");
  if (fis.rules().empty())
    throw FieldError("fis",
                     "the FIS has no rules: it would give the midpoint of its output range at "
                     "every sample");
  const auto count = [](std::size_t k, const char* one, const char* many) {
    return std::to_string(k) + " " + (k == 1 ? one : many);
  };
  if (map.design) {
    const std::size_t states = map.design->design.states.size();
    if (map.inputs.size() + states != n)
      throw FieldError("fis", "the FIS has " + count(n, "input", "inputs") + " but " +
                                  count(map.inputs.size(), "signal (inputs)", "signals (inputs)") +
                                  " and " + count(states, "design state", "design states") +
                                  " (states_from) are mapped");
    if (map.input_scale.size() != map.inputs.size())
      throw FieldError("input_scale",
                       "needs " + count(map.inputs.size(), "value", "values") +
                           " (one per signal in inputs; the design states are not scaled), got " +
                           std::to_string(map.input_scale.size()));
  } else {
    if (map.inputs.size() != n)
      throw FieldError("inputs", "the FIS has " + count(n, "input", "inputs") + " but " +
                                     count(map.inputs.size(), "signal is", "signals are") +
                                     " mapped");
    if (map.input_scale.size() != n)
      throw FieldError("input_scale", "needs " + count(n, "value", "values") +
                                          " (one per FIS input), got " +
                                          std::to_string(map.input_scale.size()));
  }
  for (double s : map.input_scale)
    if (!std::isfinite(s))
      throw FieldError("input_scale", "values must be finite numbers, got " + shown_number(s));
  if (!std::isfinite(map.output_scale))
    throw FieldError("output_scale",
                     "must be a finite number, got " + shown_number(map.output_scale));
  if (!(map.velocity_highpass_hz > 0) || !std::isfinite(map.velocity_highpass_hz))
    throw FieldError("velocity_highpass_hz", "must be a positive number of Hz, got " +
                                                 shown_number(map.velocity_highpass_hz));
}

Fuzzy::Fuzzy(std::shared_ptr<const fuzzy::Engine> engine, FuzzyMapping mapping)
    : engine_(std::move(engine)), map_(std::move(mapping)), ws_(engine_->make_workspace()) {
  validate_fuzzy_mapping(engine_->fis(), map_);
  in_.resize(engine_->fis().inputs().size());
  out_.resize(engine_->fis().outputs().size());
}

double Fuzzy::force_N(const Measurement& m, double dt_s) {
  reader_.read(m, dt_s, in_);
  if (engine_->evaluate(in_, out_, ws_) == fuzzy::Status::no_rule_fired) ++unfired_;
  return map_.output_scale * out_[0];
}

}  // namespace ridelab::control
