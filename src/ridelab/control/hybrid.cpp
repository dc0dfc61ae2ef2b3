#include "ridelab/control/hybrid.hpp"

#include <algorithm>
#include <stdexcept>

#include "ridelab/field_error.hpp"

namespace ridelab::control {

void BlendWeights::validate() const {
  if (!(small >= 0 && small <= 1))
    throw FieldError("weight_small", "must be in [0, 1], got " + shown_number(small));
  if (!(large >= 0 && large <= 1))
    throw FieldError("weight_large", "must be in [0, 1], got " + shown_number(large));
  if (!(schedule_m > 0) || !std::isfinite(schedule_m))
    throw FieldError("schedule_m", "must be > 0, got " + shown_number(schedule_m));
}

Blend::Blend(std::unique_ptr<Fuzzy> fuzzy, std::unique_ptr<Pid> pid, BlendWeights w)
    : fuzzy_(std::move(fuzzy)), pid_(std::move(pid)), w_(w) {
  w_.validate();
}

void Blend::reset() {
  fuzzy_->reset();
  pid_->reset();
}

double Blend::force_N(const Measurement& m, double dt) {
  const double uf = fuzzy_->force_N(m, dt);
  const double up = pid_->force_N(m, dt);
  const double w =
      w_.small + (w_.large - w_.small) * std::min(std::fabs(m.deflection_m) / w_.schedule_m, 1.0);
  return w * uf + (1 - w) * up;
}

void GainSchedule::validate() const {
  for (auto [r, name] :
       {std::pair{kp_range, "kp_range"}, {ki_range, "ki_range"}, {kd_range, "kd_range"}})
    if (!std::isfinite(r) || r < 0) throw FieldError(name, "must be >= 0, got " + shown_number(r));
  if (input_scale.size() != 2)
    throw FieldError("input_scale",
                     "needs 2 values (e, de/dt), got " + std::to_string(input_scale.size()));
  for (double v : input_scale)
    if (!std::isfinite(v))
      throw FieldError("input_scale", "values must be finite numbers, got " + shown_number(v));
}

FuzzyPid::FuzzyPid(std::shared_ptr<const fuzzy::Engine> schedule, PidGains base, GainSchedule s)
    : engine_(std::move(schedule)), pid_(base), s_(std::move(s)), ws_(engine_->make_workspace()) {
  s_.validate();
  const fuzzy::Fis& fis = engine_->fis();
  if (fis.inputs().size() != 2 || fis.outputs().size() != 3)
    throw FieldError("fis",
                     "a gain-scheduling FIS needs 2 inputs (e, de/dt) and 3 outputs (Kp, Ki, Kd); "
                     "this one has " +
                         std::to_string(fis.inputs().size()) + " and " +
                         std::to_string(fis.outputs().size()));
  if (fis.rules().empty())
    throw FieldError("fis",
                     "the FIS has no rules: it would schedule the midpoints of its output ranges "
                     "at every sample");
}

void FuzzyPid::reset() {
  pid_.reset();
}

double FuzzyPid::force_N(const Measurement& m, double dt) {
  in_[0] = s_.input_scale[0] * -m.deflection_m;      // e
  in_[1] = s_.input_scale[1] * -m.velocity_m_per_s;  // de/dt
  engine_->evaluate(in_, out_, ws_);
  const PidGains& g = pid_.gains();
  return pid_.scheduled_force_N(m, dt, g.kp * (1 + s_.kp_range * out_[0]),
                                g.ki * (1 + s_.ki_range * out_[1]),
                                g.kd * (1 + s_.kd_range * out_[2]));
}

}  // namespace ridelab::control
