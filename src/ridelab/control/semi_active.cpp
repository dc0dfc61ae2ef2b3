#include "ridelab/control/semi_active.hpp"

#include <algorithm>
#include <cmath>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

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

void SemiActiveSpec::validate() const {
  if (!std::isfinite(time_constant_s) || time_constant_s < 0)
    throw FieldError("time_constant_s",
                     "must be >= 0 (0 = no lag), got " + shown_number(time_constant_s));
  validate_damping_range(damping_min_N_s_per_m, damping_max_N_s_per_m);
}

std::string SemiActiveSpec::summary() const {
  return "a semi-active damper of " + shown_number(damping_min_N_s_per_m) + " to " +
         shown_number(damping_max_N_s_per_m) + " N s/m";
}

SemiActiveDamper::SemiActiveDamper(const SemiActiveSpec& s) : s_(s) {
  s_.validate();
  reset();
}

void SemiActiveDamper::reset() {
  force_ = demand_ = 0;
  limited_ = false;
  damping_ = target_damping_ = s_.damping_min_N_s_per_m;
}

double SemiActiveDamper::apply(double demanded, const Motion& m, double dt) {
  demand_ = demanded;
  const double v = m.velocity_m_per_s;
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

std::vector<model::SignalInfo> SemiActiveDamper::columns(const std::string& prefix,
                                                         const std::string& label) const {
  return tracking_columns(prefix, label);
}

void SemiActiveDamper::record(double* out) const {
  out[0] = demand_;
  out[1] = limited_ ? 1.0 : 0.0;
}

std::unique_ptr<Actuator> make_actuator(const SemiActiveSpec& s) {
  return std::make_unique<SemiActiveDamper>(s);
}

}  // namespace ridelab::control
