#pragma once
// Runs every controller of a scenario through the evaluation (evaluation/evaluation.hpp), with
// the packaging analyses, for simulate and reproduce.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::report {

/// The signals of Table 2: X1-X2 [m], V1-V2 [m/s], A1-A2 [m/s^2].
inline constexpr const auto& kSignals = evaluation::kTable2Signals;

/// One controller's run and its numbers.
using SystemResult = evaluation::Evaluation;

struct StudyResult {
  scenario::Scenario scenario;
  std::vector<SystemResult> systems;
  /// The plant every system ran on (its signals name the traces' columns).
  std::shared_ptr<const model::Plant> plant;
  /// Index of the baseline for reductions: the controller named "passive", else the first
  /// passive one, else none (-1).
  int baseline = -1;
};

/// Called during the study with the controller being run (its index and name) and that run's
/// progress (samples done, samples in all).
using StudyProgress =
    std::function<void(std::size_t, const std::string&, std::size_t, std::size_t)>;

/// Table 3's cells of a system whose peaks are `s` against a baseline whose peaks are `base`:
/// per signal, metrics::reduction_percent of the peak-to-peak widths.
std::array<double, 3> reductions(const std::array<metrics::Peaks, 3>& base,
                                 const std::array<metrics::Peaks, 3>& s);

/// One cell of Table 3: `system`'s reduction of signal `signal`'s (kSignals) peak-to-peak width
/// against the baseline's [%].
struct Table3Row {
  std::string system;
  int signal;
  double reduction_percent;
};
/// Table 3: every system but the baseline, in order, each with its three signals in order;
/// empty without a baseline. metrics.json, table3.csv, the terminal, report.html, the paper's
/// comparison and Python all read it.
std::vector<Table3Row> table3(const StudyResult& r);

/// Throws sim::SimulationError (its message begins with the controller's name and the
/// scenario file), fuzzy::FisError, or Interrupted.
StudyResult run_study(const scenario::Scenario& s, const StudyProgress& progress = {});

}  // namespace ridelab::report
