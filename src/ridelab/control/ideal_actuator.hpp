#pragma once
// The "ideal" actuator (actuator.hpp): a force source. Exact by default (the plant gets the
// demand, and nothing is recorded); optionally a first-order lag (exact discretisation at the
// sample rate), a rate limit and a saturation, in that order.
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/control/actuator.hpp"

namespace ridelab::control {

struct IdealActuatorSpec {
  /// The first-order lag of the force [s] (0 = none).
  double time_constant_s = 0.0;
  /// |du/dt| [N/s] and |u| [N] limits (infinity = none).
  double rate_limit_N_per_s = std::numeric_limits<double>::infinity();
  double max_force_N = std::numeric_limits<double>::infinity();

  /// Throws FieldError naming time_constant_s, rate_limit_N_per_s or max_force_N.
  void validate() const;
  /// Without lag, rate limit or saturation: the plant gets the demand.
  bool exact() const noexcept {
    return time_constant_s == 0 && std::isinf(rate_limit_N_per_s) && std::isinf(max_force_N);
  }
  /// One line on it for the report's assumptions.
  std::string summary() const;
};

class IdealActuator final : public Actuator {
 public:
  /// Throws FieldError as IdealActuatorSpec::validate().
  explicit IdealActuator(const IdealActuatorSpec& s);
  void reset() override;
  /// The demand through the lag, the rate limit and the saturation (the motion is not read).
  double apply(double demanded_N, const Motion& motion, double dt_s) override;
  /// None when exact(); else demand_N and at_limit (the rate limit or the saturation acted).
  std::vector<model::SignalInfo> columns(const std::string& prefix,
                                         const std::string& label) const override;
  void record(double* out) const override;
  bool limited() const noexcept override { return limited_; }
  bool transparent() const noexcept override { return exact_; }

 private:
  IdealActuatorSpec s_;
  bool exact_;
  double force_ = 0, demand_ = 0;
  bool limited_ = false;
};

/// The factory's entry for the kind (actuator_spec.hpp make_actuator).
std::unique_ptr<Actuator> make_actuator(const IdealActuatorSpec& s);

}  // namespace ridelab::control
