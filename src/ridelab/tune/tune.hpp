#pragma once
// Tuning a scenario's controller: decision variables (keys of the controller with bounds), an
// objective over the run's metrics, constraints, and an optimiser from optimise.hpp.
//
//   ridelab tune data/tune.toml --controller pid --var kp=0:20000 --var kd=0:5000
//        --objective "iso2631_aw_m_s2 + 0.1*travel_rms_m" --constraint "travel_margin_m>=0"
//        --algorithm pso --generations 20 --population 16 --seed 1 --out out/tune-pid
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/scenario/scenario.hpp"
#include "ridelab/tune/optimise.hpp"

namespace ridelab::tune {

/// "KEY=LO:HI": a key of the controller's [[controllers]] table (kp, weight_small,
/// output_scale, mf_warp.deflection, input_scale.0 for the first element of an array, ...).
struct Variable {
  std::string key;
  double lo = 0, hi = 0;
};
Variable parse_variable(const std::string& text);  // throws std::invalid_argument

/// The metric names an objective or a constraint may use (metrics::named_values, plus the
/// paper's peak-to-peak widths deflection_width_m, velocity_width_m_s, acceleration_width_m_s2),
/// and short aliases: aw, vdv, rms_accel, peak_accel, travel_peak, travel_rms, tyre_rms,
/// force_peak, force_rms.
std::vector<std::string> metric_names();

/// An arithmetic expression over metric names: + - * / ( ), numbers; at most
/// kMaxExpressionLength characters.
inline constexpr std::size_t kMaxExpressionLength = 1000;
class Expression {
 public:
  /// Throws std::invalid_argument naming the position and what was expected.
  explicit Expression(const std::string& text);
  double evaluate(const std::map<std::string, double>& metrics) const;
  const std::string& text() const noexcept { return text_; }

 private:
  struct Node {
    char op;  // 'n' number, 'v' variable, '+', '-', '*', '/', 'u' unary minus
    double value = 0;
    std::string name;
    int a = -1, b = -1;
  };
  int parse_sum();
  int parse_product();
  int parse_factor();
  double eval(int i, const std::map<std::string, double>& m) const;
  std::string text_;
  std::size_t pos_ = 0;
  std::vector<Node> nodes_;
  int root_ = -1;
};

/// "NAME>=VALUE" or "NAME<=VALUE".
struct Constraint {
  std::string metric;
  bool at_least = true;
  double bound = 0;
  std::string text;
};
Constraint parse_constraint(const std::string& text);

struct TuneSpec {
  std::string scenario_path;
  std::string controller;
  std::vector<Variable> variables;
  std::vector<Expression> objectives;  ///< one, or several for nsga2
  std::vector<Constraint> constraints;
  Options options;
};

struct TuneResult {
  Optimum optimum;
  std::vector<scenario::Override> best;  ///< the tuned values as scenario overrides
  std::map<std::string, double> best_metrics;
  std::map<std::string, double> start_metrics;  ///< the controller as the scenario gives it
};

/// Validates everything first (the controller exists, each variable is given once and its
/// bounds give a valid scenario, names in objectives and constraints, every objective is finite
/// at the starting point, nsga2 has two objectives or more): ScenarioError or
/// std::invalid_argument.
/// A candidate whose run diverges gets a penalty, as does a violated constraint
/// (1e6 + 1e3 x the violation, on every objective).
TuneResult run_tune(const TuneSpec& spec, const std::function<void(const Progress&)>& progress);

/// The metrics of one run of a scenario's controller, by name (metric_names()).
std::map<std::string, double> run_metrics(const scenario::Scenario& s,
                                          const scenario::ControllerSpec& c);

/// Writes DIR/best.toml (the scenario with the tuned values, .fis paths made absolute: `ridelab
/// simulate DIR/best.toml` runs it), DIR/history.csv, DIR/pareto.csv (nsga2) and
/// DIR/comparison.csv: every controller of the tuned scenario on the paper's step, a 0.1 m bump
/// and an ISO 8608 class C road at 72 km/h. DIR is an OutputFolder's temporary folder (the
/// command renames it into place).
void write_tune_results(const TuneSpec& spec, const TuneResult& r, const std::string& dir);

}  // namespace ridelab::tune
