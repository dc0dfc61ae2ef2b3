#include "ridelab/control/actuator.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

const std::vector<std::string>& actuator_kinds() {
  static const std::vector<std::string> names = {"ideal", "semi_active", "piezo", "mr_damper"};
  return names;
}

std::string to_string(ActuatorKind k) {
  return actuator_kinds()[static_cast<std::size_t>(k)];
}

void validate_damping_range(double c_min, double c_max) {
  if (!std::isfinite(c_min) || c_min < 0)
    throw FieldError("damping_min_N_s_per_m",
                     "must be a finite number >= 0, got " + shown_number(c_min));
  if (!std::isfinite(c_max) || !(c_max > 0))
    throw FieldError("damping_max_N_s_per_m",
                     "must be a finite number > 0, got " + shown_number(c_max));
  if (c_min > c_max)
    throw FieldError("damping_min_N_s_per_m", "must not exceed damping_max_N_s_per_m (" +
                                                  shown_number(c_max) + "), got " +
                                                  shown_number(c_min));
}

ActuatorSpec ActuatorSpec::semi_active(double c_min, double c_max, double tau) {
  ActuatorSpec s;
  s.kind = ActuatorKind::semi_active;
  s.damping_min_N_s_per_m = c_min;
  s.damping_max_N_s_per_m = c_max;
  s.time_constant_s = tau;
  return s;
}

void ActuatorSpec::validate() const {
  if (!std::isfinite(time_constant_s) || time_constant_s < 0)
    throw FieldError("time_constant_s",
                     "must be >= 0 (0 = no lag), got " + shown_number(time_constant_s));
  const auto only = [](const char* field, const char* other_kind) {
    throw FieldError(field, std::string("applies only to kind = \"") + other_kind + "\"");
  };
  const ActuatorSpec d;
  // the fields of the kinds this one is not must keep their defaults
  const bool ideal_fields =
      rate_limit_N_per_s != d.rate_limit_N_per_s || max_force_N != d.max_force_N;
  if (kind != ActuatorKind::ideal && ideal_fields)
    only(rate_limit_N_per_s != d.rate_limit_N_per_s ? "rate_limit_N_per_s" : "max_force_N",
         "ideal");
  if (kind != ActuatorKind::semi_active) {
    if (damping_min_N_s_per_m != 0) only("damping_min_N_s_per_m", "semi_active");
    if (damping_max_N_s_per_m != 0) only("damping_max_N_s_per_m", "semi_active");
  }
  if (kind != ActuatorKind::piezo && !(piezo == d.piezo)) only("blocked_force_N", "piezo");
  if (kind != ActuatorKind::mr_damper && !(mr_damper == d.mr_damper))
    only("c0a_N_s_per_m", "mr_damper");
  switch (kind) {
    case ActuatorKind::ideal:
      if (!(rate_limit_N_per_s > 0))
        throw FieldError("rate_limit_N_per_s",
                         "must be > 0 (inf = no limit), got " + shown_number(rate_limit_N_per_s));
      if (!(max_force_N > 0))
        throw FieldError("max_force_N",
                         "must be > 0 (inf = no limit), got " + shown_number(max_force_N));
      return;
    case ActuatorKind::semi_active:
      validate_damping_range(damping_min_N_s_per_m, damping_max_N_s_per_m);
      return;
    case ActuatorKind::piezo:
      if (time_constant_s != 0) only("time_constant_s", "ideal\" or \"semi_active");
      piezo.validate();
      return;
    case ActuatorKind::mr_damper:
      if (time_constant_s != 0) only("time_constant_s", "ideal\" or \"semi_active");
      mr_damper.validate();
      return;
  }
  throw FieldError("kind", "not an actuator kind");
}

Actuator::Actuator(ActuatorSpec s) : s_(s) {
  s_.validate();
  if (s_.kind == ActuatorKind::piezo) piezo_.emplace(s_.piezo);
  if (s_.kind == ActuatorKind::mr_damper) mr_.emplace(s_.mr_damper);
  reset();
}

void Actuator::reset() {
  force_ = demand_ = 0;
  limited_ = false;
  damping_ = target_damping_ = s_.damping_min_N_s_per_m;
  if (piezo_) piezo_->reset();
  if (mr_) mr_->reset();
}

double Actuator::apply(double demanded, double v, double dt) {
  return apply(demanded, Motion{0.0, v}, dt);
}

double Actuator::apply(double demanded, const Motion& m, double dt) {
  demand_ = demanded;
  switch (s_.kind) {
    case ActuatorKind::ideal:
      return apply_ideal(demanded, dt);
    case ActuatorKind::semi_active:
      return apply_semi_active(demanded, m.velocity_m_per_s, dt);
    case ActuatorKind::piezo:
      force_ = piezo_->step(demanded, m.deflection_m, dt);
      limited_ = piezo_->limited();
      return force_;
    case ActuatorKind::mr_damper:
      force_ = mr_->step(demanded, m.deflection_m, m.velocity_m_per_s, dt);
      limited_ = mr_->limited();
      return force_;
  }
  return 0;
}

double Actuator::apply(double demanded, double dt) {
  if (s_.kind != ActuatorKind::ideal) {  // an internal invariant: the others need the motion
    std::fprintf(stderr, "ridelab: Actuator::apply without the motion on a %s one\n",
                 to_string(s_.kind).c_str());
    std::abort();
  }
  demand_ = demanded;
  return apply_ideal(demanded, dt);
}

std::vector<model::SignalInfo> Actuator::columns(const std::string& p,
                                                 const std::string& label) const {
  const std::string of = label.empty() ? "" : " (" + label + ")";
  std::vector<model::SignalInfo> c = {
      {p + "demand_N", "N", "force the controller demanded" + of},
      {p + "at_limit", "-", "1 where a limit kept the actuator from the demand" + of}};
  if (s_.kind == ActuatorKind::piezo)
    c.insert(
        c.end(),
        {{p + "voltage_V", "V", "piezo stack voltage" + of},
         {p + "current_A", "A", "piezo stack current" + of},
         {p + "electrical_power_W", "W", "power into the stack, v i" + of},
         {p + "electrical_energy_J", "J",
          "energy the amplifier supplied, integral of max(v i, 0)" + of},
         {p + "stack_stroke_m", "m", "piezo stack's own stroke from rest" + of},
         {p + "stack_load_N", "N",
          "piezo stack's load, compression positive, preload included" + of},
         {p + "stack_overstroke", "-", "1 where the stack's stroke is beyond its free stroke" + of},
         {p + "stack_overload", "-",
          "1 where the stack's load is beyond [-tensile limit, blocked force]" + of}});
  if (s_.kind == ActuatorKind::mr_damper)
    c.insert(c.end(), {{p + "damper_voltage_V", "V", "MR damper's effective voltage u" + of},
                       {p + "command_voltage_V", "V", "clipped-optimal command v" + of}});
  return c;
}

void Actuator::record(double* out) const {
  out[0] = demand_;
  out[1] = limited_ ? 1.0 : 0.0;
  if (piezo_) {
    out[2] = piezo_->voltage_V();
    out[3] = piezo_->current_A();
    out[4] = piezo_->power_W();
    out[5] = piezo_->energy_J();
    out[6] = piezo_->stack_stroke_m();
    out[7] = piezo_->stack_load_N();
    out[8] = piezo_->overstroke() ? 1.0 : 0.0;
    out[9] = piezo_->overload() ? 1.0 : 0.0;
  }
  if (mr_) {
    out[2] = mr_->voltage_V();
    out[3] = mr_->command_V();
  }
}

double Actuator::apply_ideal(double demanded, double dt) {
  double f = demanded;
  if (s_.time_constant_s > 0) f = force_ + (1 - std::exp(-dt / s_.time_constant_s)) * (f - force_);
  const double wanted = f;
  if (std::isfinite(s_.rate_limit_N_per_s)) {
    const double step = s_.rate_limit_N_per_s * dt;
    f = std::clamp(f, force_ - step, force_ + step);
  }
  f = std::clamp(f, -s_.max_force_N, s_.max_force_N);
  limited_ = f != wanted;
  force_ = f;
  return f;
}

double Actuator::apply_semi_active(double demanded, double v, double dt) {
  const double c_min = s_.damping_min_N_s_per_m, c_max = s_.damping_max_N_s_per_m;
  // the coefficient of the nearest achievable force; -demanded / v may be +-inf for a tiny v
  if (v != 0) target_damping_ = std::clamp(-demanded / v, c_min, c_max);
  double f = 0;
  if (s_.time_constant_s > 0) {
    damping_ += (1 - std::exp(-dt / s_.time_constant_s)) * (target_damping_ - damping_);
    f = -damping_ * v;
  } else {
    damping_ = target_damping_;
    // the demand clipped into [-c_max v, -c_min v] (ordered): exactly the demand when it is in
    if (v != 0) {
      const double a = -c_max * v, b = -c_min * v;
      f = std::clamp(demanded, std::min(a, b), std::max(a, b));
    }
  }
  // the demand outside what any coefficient gives at this velocity
  const double a = -c_max * v, b = -c_min * v;
  limited_ = demanded < std::min(a, b) || demanded > std::max(a, b);
  force_ = f + 0.0;  // no -0
  return force_;
}

}  // namespace ridelab::control
