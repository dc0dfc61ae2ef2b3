#pragma once
// Tuning a scenario's controller: decision variables (keys of the controller with bounds), an
// objective over the run's metrics, constraints, and an optimiser from optimise.hpp.
//
//   ridelab tune data/tune.toml --controller pid --var kp=0:20000 --var kd=0:5000
//        --objective "iso2631_aw_m_s2 + 0.1*travel_rms_m" --constraint "travel_margin_m>=0"
//        --algorithm pso --generations 20 --population 16 --seed 1 --out out/tune-pid
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/analysis/frontier.hpp"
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

/// The parts of "KEY=LO:HI" (and, with `log_suffix`, "KEY=LO:HI:log"), trimmed, before any
/// check: the one reader of a --var's text (tune's parse_variable, fit's parse_parameter), each
/// command then refusing what it does not take in its own words. The key is the text before the
/// first '=', the bounds are split at the first ':' after it, and ":log" is taken off the end
/// first (when it is longer than that).
struct VariableText {
  bool has_equals = false;  ///< an '=' is there
  bool has_colon = false;   ///< a ':' after it is there (else lo and hi are empty)
  bool log = false;         ///< it ended in ":log" (log_suffix only)
  std::string key, lo, hi;
};
VariableText split_variable(const std::string& text, bool log_suffix);

/// The quarter car's metric names (evaluation/catalog.hpp: Table 2's peaks as [metrics]
/// table2_* reads them, the ride metrics, the diagnostics). An objective or a constraint may use
/// these, every other vehicle's (evaluation::full_catalog), the frontier's, the old names of
/// evaluation::renames() (with a warning) and short aliases: aw, vdv, rms_accel, peak_accel,
/// travel_peak, travel_rms, tyre_rms, force_peak, force_rms.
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

/// A constraint the best point does not meet.
struct Violation {
  std::string constraint;  ///< as given, e.g. "aw<=-1"
  std::string metric;      ///< its metric's full name
  double value = 0;        ///< the metric at the point (NaN: the run failed or gave none)
  double by = 0;           ///< how far beyond the bound (NaN: the run failed)
};

struct TuneResult {
  Optimum optimum;
  std::vector<scenario::Override> best;  ///< the tuned values as scenario overrides
  std::map<std::string, double> best_metrics;
  std::map<std::string, double> start_metrics;  ///< the controller as the scenario gives it
  /// The constraints the best point violates; empty when it is feasible. A result with
  /// violations is not a tuned result: write_tune_results writes no best.toml for it.
  std::vector<Violation> violations;
  std::size_t feasible_points = 0;  ///< points tried that met every constraint and ran
  bool feasible() const noexcept { return violations.empty(); }
};

struct TuneHooks {
  std::function<void(const Progress&)> progress;
  /// Once everything was validated and the starting point ran, before the optimiser's first
  /// run: the command makes its output folder's partial state here.
  std::function<void()> started;
  /// See Hooks in optimise.hpp: the evaluations of an interrupted run to replay (--resume),
  /// and the checkpoint after each generation.
  const std::vector<Evaluation>* replay = nullptr;
  std::function<void(const Checkpoint&)> checkpoint;
  /// The processes of a distributed run (optimise.hpp); TuneSpec::options.processes must be
  /// their number. Every process validates and runs the starting point; only rank 0 should
  /// write.
  const Peers* peers = nullptr;
};

/// What every process of a distributed tune must agree on, and a checkpoint must match: the
/// scenario's and its inputs' text, the controller, variables, objectives, constraints,
/// algorithm, population, seed, islands (of all processes) and migration, one "field=value" per
/// line.
std::string identity_text(const TuneSpec& spec);

/// Validates everything first (the controller exists, each variable is given once and its
/// bounds give a valid scenario, names in objectives and constraints, every objective is finite
/// at the starting point, nsga2 has two objectives or more): ScenarioError or
/// std::invalid_argument. A candidate whose run diverges gets a penalty, as does a violated
/// constraint (1e6 + 1e3 x the violation, on every objective). Interrupted on Ctrl-C/SIGTERM
/// (after hooks.checkpoint was given what was finished).
TuneResult run_tune(const TuneSpec& spec, const TuneHooks& hooks = {});

/// The metrics of one run of a scenario's controller, by name (metric_names()). With a frontier
/// (analysis/frontier.hpp, of the same vehicle and road) also its place against it:
/// aw_frontier_at_travel_m_s2 and aw_excess_percent (ridelab frontier's controllers.csv).
std::map<std::string, double> run_metrics(const scenario::Scenario& s,
                                          const scenario::ControllerSpec& c,
                                          const analysis::Frontier* frontier = nullptr);
/// The metrics that need the scenario's frontier.
inline constexpr const char* kFrontierMetrics[] = {"aw_excess_percent",
                                                   "aw_frontier_at_travel_m_s2"};

/// A tune's state in its output folder DIR, from the first generation on:
///   checkpoint.toml   what was tuned (the fields --resume must match: the scenario's and its
///                     inputs' text, controller, variables, objectives, constraints, algorithm,
///                     population, seed, islands, migration), the generations done, and how many
///                     rows and bytes of the two logs it vouches for;
///   evaluations.csv   every point tried: generation, the variables, objective_K (what the
///                     optimiser saw: the objective plus the constraint penalties) and
///                     violation_K (how far the point is beyond the K-th --constraint, 0 when
///                     it meets it, nan when the run failed), numbers in their shortest exact
///                     form;
///   history.csv       generation,best,mean.
/// The logs are appended to after each generation and checkpoint.toml is then replaced
/// (written beside DIR and renamed into it), so a stop at any moment leaves a consistent state:
/// rows beyond what checkpoint.toml vouches for are dropped when the run is resumed.
class CheckpointFiles {
 public:
  /// The files of a run with no generation done, into `folder` (an OutputFolder's temporary
  /// folder, which the command then commits as DIR).
  static void write_empty(const TuneSpec& spec, const std::string& folder);
  /// DIR's state, to continue writing into it. Throws std::invalid_argument when DIR holds no
  /// tune checkpoint, one from a run with other settings (naming the setting) or a damaged one.
  /// Drops log rows that checkpoint.toml does not vouch for.
  static CheckpointFiles open(const TuneSpec& spec, const std::string& dir);
  /// DIR holds the checkpoint of a run that did not finish (what --resume would continue):
  /// its checkpoint.toml reads and says `finished = false`. False for anything else.
  static bool unfinished_in(const std::string& dir);

  /// Appends the new rows to the logs, then replaces checkpoint.toml. Does nothing while
  /// `state` holds nothing the files do not (a resumed run replaying).
  void save(const Checkpoint& state);

  unsigned generations_done() const noexcept { return done_; }
  /// The rows of evaluations.csv it vouches for.
  std::size_t rows() const noexcept { return rows_; }
  /// The evaluations of the files, to replay.
  const std::vector<Evaluation>& evaluations() const noexcept { return evaluations_; }
  const std::string& dir() const noexcept { return dir_; }

 private:
  CheckpointFiles(const TuneSpec& spec, std::string dir) : spec_(spec), dir_(std::move(dir)) {}
  void write_toml(bool finished) const;
  TuneSpec spec_;
  std::string dir_;
  unsigned done_ = 0;
  std::size_t rows_ = 0, history_rows_ = 0;
  std::uintmax_t evaluations_bytes_ = 0, history_bytes_ = 0;
  std::vector<Evaluation> evaluations_;
};

/// Writes the finished run into DIR (an OutputFolder's temporary folder; the command renames it
/// into place): history.csv, evaluations.csv (sorted by generation, then x: the same run gives
/// the same file) and checkpoint.toml (finished: --resume with more --generations continues
/// it), pareto.csv (nsga2), and
///   - when the best point is feasible: best.toml (the scenario with the tuned values, .fis
///     paths made absolute: `ridelab simulate DIR/best.toml` runs it) and comparison.csv: every
///     controller of the tuned scenario on the paper's step, a 0.1 m bump and an ISO 8608 class
///     C road at 72 km/h;
///   - when it is not: best-infeasible.toml, the same scenario under a name that says it
///     violates the constraints (with a header saying which, and by how much), and no
///     comparison.
void write_tune_results(const TuneSpec& spec, const TuneResult& r, const std::string& dir);

}  // namespace ridelab::tune
