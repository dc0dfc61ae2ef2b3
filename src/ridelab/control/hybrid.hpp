#pragma once
// Hybrid fuzzy-PID controllers, the paper's proposed next step (Section 4).
#include <memory>
#include <vector>

#include "ridelab/control/controller.hpp"

namespace ridelab::control {

/// The weight of the fuzzy force in a blend, fixed (small == large) or scheduled on the
/// suspension travel: w = small + (large - small) min(|x1 - x2| / schedule_m, 1). The paper
/// finds its fuzzy controller settles faster and its PID smoother at first: a large weight at
/// large travel and a small one near rest combines the two.
struct BlendWeights {
  double small = 0.5;
  double large = 0.5;
  double schedule_m = 0.05;
  /// Throws FieldError naming the scenario key: weight_small, weight_large, schedule_m.
  void validate() const;
};

/// u = w u_fuzzy + (1 - w) u_pid. Limits belong to the parts: the PID's output_limit_N bounds
/// u_pid (the actuator's max_force_N bounds the total).
class Blend final : public Controller {
 public:
  Blend(std::unique_ptr<Fuzzy> fuzzy, std::unique_ptr<Pid> pid, BlendWeights w);
  void reset() override;
  double force_N(const Measurement& m, double dt_s) override;
  const Fuzzy& fuzzy() const noexcept { return *fuzzy_; }
  Diagnostics diagnostics() const override { return fuzzy_->diagnostics(); }

 private:
  std::unique_ptr<Fuzzy> fuzzy_;
  std::unique_ptr<Pid> pid_;
  BlendWeights w_;
};

/// How a gain-scheduling FIS adjusts the PID: its inputs are e and de/dt times input_scale;
/// its three outputs d_p, d_i, d_d (range about [-1, 1]) give
/// Kp = kp (1 + kp_range d_p), Ki = ki (1 + ki_range d_i), Kd = kd (1 + kd_range d_d).
struct GainSchedule {
  double kp_range = 0.5, ki_range = 0.5, kd_range = 0.5;
  std::vector<double> input_scale = {20.0, 1.0};  // e [m], de/dt [m/s]
  /// Throws FieldError naming the field: kp_range, ki_range, kd_range, input_scale.
  void validate() const;
};

/// A PID whose gains a FIS schedules at every sample (adaptive fuzzy-PID, after Zhao, Tomizuka
/// and Isaka 1993): e = -(x1 - x2), de/dt = -(v1 - v2), trapezoidal integral; the base gains'
/// derivative filter, output limit and anti-windup apply as in Pid.
class FuzzyPid final : public Controller {
 public:
  /// Throws FieldError: the base gains' or the schedule's field, or "fis" unless the FIS has
  /// 2 inputs, 3 outputs and at least one rule.
  FuzzyPid(std::shared_ptr<const fuzzy::Engine> schedule, PidGains base, GainSchedule s);
  void reset() override;
  double force_N(const Measurement& m, double dt_s) override;
  const std::shared_ptr<const fuzzy::Engine>& engine() const noexcept { return engine_; }
  Diagnostics diagnostics() const override { return {0, engine_}; }

 private:
  std::shared_ptr<const fuzzy::Engine> engine_;
  Pid pid_;  // the base gains, their filter, limit and anti-windup; the integral
  GainSchedule s_;
  fuzzy::Workspace ws_;
  double in_[2] = {0, 0}, out_[3] = {0, 0, 0};
};

}  // namespace ridelab::control
