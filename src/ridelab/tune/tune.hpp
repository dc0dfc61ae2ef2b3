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
#include "ridelab/tune/checkpoint.hpp"
#include "ridelab/tune/spec.hpp"

namespace ridelab::tune {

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

/// Validates everything first (the controller exists, each variable is given once and its
/// bounds give a valid scenario, names in objectives and constraints, every objective is finite
/// at the starting point, nsga2 has two objectives or more): ScenarioError or
/// std::invalid_argument. A candidate whose run diverges gets a penalty, as does a violated
/// constraint (1e6 + 1e3 x the violation, on every objective). Interrupted on Ctrl-C/SIGTERM
/// (after hooks.checkpoint was given what was finished).
TuneResult run_tune(const TuneSpec& spec, const TuneHooks& hooks = {});

/// The metrics of one run of a scenario's controller, by name (metric_names()). With a
/// placement (analysis/frontier.hpp, of the same vehicle and road) also its place against the
/// frontier by ridelab frontier's own estimator, the same bits as its controllers.csv:
/// aw_frontier_at_travel_m_s2 and aw_excess_percent, exact for a linear law, else the mean over
/// road samples with the passive control variate (the same samples for every candidate).
std::map<std::string, double> run_metrics(const scenario::Scenario& s,
                                          const scenario::ControllerSpec& c,
                                          const analysis::Placement* placement = nullptr);
/// The placement a tune uses: ridelab frontier's defaults, so that a tuned controller's
/// aw_excess_percent is the number `ridelab frontier` prints for it.
analysis::PlacementOptions tune_placement_options();
/// The metrics that need the scenario's frontier.
inline constexpr const char* kFrontierMetrics[] = {"aw_excess_percent",
                                                   "aw_frontier_at_travel_m_s2"};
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
