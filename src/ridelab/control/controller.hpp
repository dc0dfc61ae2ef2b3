#pragma once
// Controllers of the active suspension. A controller is sampled at a fixed rate by the
// simulator; it sees a Measurement and returns the force u it asks of the actuator
// (Eqs. 1-2: +u on the body, -u on the wheel).
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ridelab/control/actuator_spec.hpp"  // the actuators the controllers drive
#include "ridelab/control/linear_law.hpp"
#include "ridelab/fuzzy/engine.hpp"

namespace ridelab::control {

/// What the controller measures at a sample. Relative quantities are body minus wheel, as in
/// Table 1 (X1-X2, V1-V2, A1-A2); absolute ones are up positive, of the body point above the
/// corner's axle and of its wheel. The accelerations are those measured at this sample with the
/// force held since the previous sample (an accelerometer cannot see the force being decided).
struct Measurement {
  double t_s = 0;
  double deflection_m = 0;           // X1 - X2
  double velocity_m_per_s = 0;       // V1 - V2
  double acceleration_m_per_s2 = 0;  // A1 - A2
  double body_velocity_m_per_s = 0;  // V1
  double body_acceleration_m_per_s2 = 0;
  double wheel_velocity_m_per_s = 0;  // V2
  double wheel_acceleration_m_per_s2 = 0;
  /// For controllers over the whole plant (LQR): every signal as seen at this sample
  /// (Plant::signals() order, the forces held since the previous sample) and the plant's state.
  std::span<const double> signals, state;
};

/// What a run of a controller tells besides its force, read once the run is over (the
/// evaluation's diagnostics, evaluation/evaluation.hpp).
struct Diagnostics {
  /// Samples where no rule of its FIS fired (a fuzzy kind; 0 for the others).
  std::size_t unfired_samples = 0;
  /// The FIS it evaluated, for figures and the viewer; null for the kinds without one, and for
  /// the generated C code (its fixed point or table is not the engine's surface).
  std::shared_ptr<const fuzzy::Engine> engine;
  /// Samples whose QP stopped at its iteration limit (an mpc controller; 0 for the others).
  std::size_t unconverged_samples = 0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Back to the initial state (integrators, filters).
  virtual void reset() = 0;
  /// The force to apply until the next sample; `dt_s` is the sample period.
  virtual double force_N(const Measurement& m, double dt_s) = 0;
  /// What this run told besides the force (a kind with something to say overrides it).
  virtual Diagnostics diagnostics() const { return {}; }
  /// The law at corner `corner` of `plant` sampled every `dt_s`, when it is linear and
  /// time-invariant there (linear_law.hpp); nullopt (the default) when it is not: a FIS, a
  /// limit, a switching law.
  virtual std::optional<LinearLaw> linear_law(const model::MechanicalPlant& plant,
                                              std::size_t corner, double dt_s) const {
    (void)plant, (void)corner, (void)dt_s;
    return std::nullopt;
  }
};

/// u = 0.
class Passive final : public Controller {
 public:
  void reset() override {}
  double force_N(const Measurement&, double) override { return 0.0; }
  std::optional<LinearLaw> linear_law(const model::MechanicalPlant& plant, std::size_t,
                                      double) const override;
};

/// PID on e = 0 - (x1 - x2) (Section 2.3, the CTMS bus-suspension structure):
/// u = Kp e + Ki int(e) + Kd de/dt. With the defaults it is the paper's ideal PID: de/dt is the
/// measured -(v1 - v2), no filter, no limit. The integral uses the trapezoidal rule.
struct PidGains {
  double kp = 1200.0;
  double ki = 500.0;
  double kd = 450.0;
  /// Cut-off of a first-order filter on the derivative term [Hz]; 0 = ideal derivative.
  double derivative_filter_hz = 0.0;
  /// |u| limit [N]; infinity = none.
  double output_limit_N = std::numeric_limits<double>::infinity();
  /// With a limit: stop integrating while the output is saturated in the direction of e.
  bool anti_windup = true;
  /// Throws FieldError (field_error.hpp) naming the field: kp, ki, kd, derivative_filter_hz,
  /// output_limit_N.
  void validate() const;
};

class Pid final : public Controller {
 public:
  explicit Pid(PidGains g);
  void reset() override;
  double force_N(const Measurement& m, double dt_s) override;
  /// The same law with this sample's gains in place of gains().kp, ki, kd (a gain schedule):
  /// the derivative filter, the output limit and the anti-windup of gains() still apply.
  double scheduled_force_N(const Measurement& m, double dt_s, double kp, double ki, double kd);
  const PidGains& gains() const noexcept { return g_; }
  /// Without an output limit (trapezoidal integral, the derivative filter's exact step).
  std::optional<LinearLaw> linear_law(const model::MechanicalPlant& plant, std::size_t corner,
                                      double dt_s) const override;

 private:
  PidGains g_;
  double integral_ = 0, previous_error_ = 0, filtered_derivative_ = 0;
  bool first_ = true;
};

/// Signals a fuzzy controller can take as inputs: what a car measures at its corner (the
/// suspension's deflection and its rate, the body's and the wheel's accelerations, their
/// difference), the absolute velocities as the plant has them (what an ideal sensor would
/// give), and estimates the controller builds from its accelerometers (each integrated and
/// high-passed, as a car gets an absolute velocity).
enum class Signal {
  deflection,
  velocity,
  acceleration,
  body_velocity,
  body_acceleration,
  wheel_velocity,
  wheel_acceleration,
  body_velocity_estimate,
  wheel_velocity_estimate,
};
/// One row of the table every use of a Signal reads: its name (the scenario's `inputs`), unit,
/// a figure's label and what it is.
struct SignalDescription {
  Signal signal;
  const char *name, *unit, *label, *what;
};
/// Every Signal, in declaration order.
std::span<const SignalDescription> fuzzy_signals() noexcept;
const SignalDescription& describe(Signal s) noexcept;
std::string to_string(Signal s);
/// Throws std::invalid_argument listing the valid names.
Signal signal_from_string(const std::string& s);

struct LqrLaw;
class DesignStates;

/// A FIS as a controller: input i is scale[i] * signal[i]; the force is output_scale * output 0.
/// The paper's mapping: deflection, velocity, acceleration with unit scales.
struct FuzzyMapping {
  std::vector<Signal> inputs = {Signal::deflection, Signal::velocity, Signal::acceleration};
  std::vector<double> input_scale = {1.0, 1.0, 1.0};
  double output_scale = 1.0;
  /// The corner of the estimates' high pass [Hz]: v^ = a / (s + 2 pi f), an accelerometer
  /// integrated with its drift (and the road's slowest content) taken out.
  double velocity_highpass_hz = 0.2;
  /// An LQR law whose design states (lqr.hpp's DesignStates: the plant's state and road in the
  /// design's coordinates with the Wk filter's states, or the LQG's estimate) are the FIS's
  /// further inputs, after the signals' and unscaled; null: none (scenario key states_from).
  std::shared_ptr<const LqrLaw> design;
  /// The number of FIS inputs the mapping fills: the signals, then the design states.
  std::size_t input_count() const;
};

/// The value of one measured signal (not an estimate: those are InputReader's) of a measurement.
double signal_value(const Measurement& m, Signal s) noexcept;

/// What a fuzzy controller reads at each sample: the mapped signals, scaled, with the estimates
/// it keeps. The estimates are the trapezoidal (Tustin) discretisation of a / (s + w) at the
/// controller's period, from rest at the first sample after reset().
class InputReader {
 public:
  explicit InputReader(const FuzzyMapping& map);
  ~InputReader();
  InputReader(const InputReader&) = delete;
  InputReader& operator=(const InputReader&) = delete;
  void reset();
  /// Fills out[i] = input_scale[i] * signal i for this sample, then the design states (size
  /// map.input_count()).
  void read(const Measurement& m, double dt_s, std::span<double> out);

 private:
  struct Estimate {
    double a_prev = 0, v = 0;
  };
  FuzzyMapping map_;
  Estimate body_, wheel_;
  bool first_ = true;
  bool needs_body_ = false, needs_wheel_ = false;
  double dt_ = -1, alpha_ = 0, beta_ = 0;
  std::unique_ptr<DesignStates> design_;
};
/// Throws FieldError when a FIS and a mapping don't make a force controller: field "fis" for a
/// FIS without exactly one output or without rules, "inputs", "input_scale" or "output_scale"
/// otherwise. (Fuzzy's and FuzzyC's contract.)
void validate_fuzzy_mapping(const fuzzy::Fis& fis, const FuzzyMapping& map);

class Fuzzy final : public Controller {
 public:
  /// Throws FieldError when the FIS or the mapping doesn't fit: field "fis" for a FIS without
  /// exactly one output or without rules, "inputs", "input_scale" or "output_scale" otherwise.
  Fuzzy(std::shared_ptr<const fuzzy::Engine> engine, FuzzyMapping mapping);
  void reset() override { reader_.reset(); }
  double force_N(const Measurement& m, double dt_s) override;
  /// Samples where no rule fired (the FIS answered the midpoint of its output range).
  std::size_t unfired_samples() const noexcept { return unfired_; }
  const std::shared_ptr<const fuzzy::Engine>& engine() const noexcept { return engine_; }
  Diagnostics diagnostics() const override { return {unfired_, engine_}; }

 private:
  std::shared_ptr<const fuzzy::Engine> engine_;
  FuzzyMapping map_;
  InputReader reader_{map_};
  fuzzy::Workspace ws_;
  std::vector<double> in_, out_;
  std::size_t unfired_ = 0;
};

}  // namespace ridelab::control
