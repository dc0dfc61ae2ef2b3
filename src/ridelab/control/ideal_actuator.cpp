#include "ridelab/control/ideal_actuator.hpp"

#include <algorithm>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

void IdealActuatorSpec::validate() const {
  if (!std::isfinite(time_constant_s) || time_constant_s < 0)
    throw FieldError("time_constant_s",
                     "must be >= 0 (0 = no lag), got " + shown_number(time_constant_s));
  if (!(rate_limit_N_per_s > 0))
    throw FieldError("rate_limit_N_per_s",
                     "must be > 0 (inf = no limit), got " + shown_number(rate_limit_N_per_s));
  if (!(max_force_N > 0))
    throw FieldError("max_force_N",
                     "must be > 0 (inf = no limit), got " + shown_number(max_force_N));
}

std::string IdealActuatorSpec::summary() const {
  return exact() ? "an ideal force source" : "lag / rate limit / saturation as in the scenario";
}

IdealActuator::IdealActuator(const IdealActuatorSpec& s) : s_(s), exact_(s.exact()) {
  s_.validate();
  reset();
}

void IdealActuator::reset() {
  force_ = demand_ = 0;
  limited_ = false;
}

double IdealActuator::apply(double demanded, const Motion&, double dt) {
  demand_ = demanded;
  if (exact_) return demanded;  // what the steps below give without lag and limits, bit for bit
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

std::vector<model::SignalInfo> IdealActuator::columns(const std::string& prefix,
                                                      const std::string& label) const {
  if (exact_) return {};
  return tracking_columns(prefix, label);
}

void IdealActuator::record(double* out) const {
  out[0] = demand_;
  out[1] = limited_ ? 1.0 : 0.0;
}

std::unique_ptr<Actuator> make_actuator(const IdealActuatorSpec& s) {
  return std::make_unique<IdealActuator>(s);
}

}  // namespace ridelab::control
