#pragma once
// Forensics (`ridelab fit`, docs/reproduction.md "What the paper must have done"): which
// plausible configuration reproduces the paper's unreproducible cells, and whether any does.
// A fit searches a declared family: structural alternatives (each a set of scenario edits and
// ways of reading Table 2 off the run), each with continuous parameters, for the values whose
// cells come closest to the targets (the paper's, or given) in relative terms. It reports every
// cell's residual, those it was fitted to and those it predicts, the free parameters against the
// cells fitted, and whether several seeds agree.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ridelab/metrics/table2_reading.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/spelling.hpp"

namespace ridelab::fit {

/// A cell of Tables 2 and 3: "deflection.max", "velocity.min", "acceleration.width",
/// "deflection.reduction" (Table 3: 100 (1 - width / the passive width)).
struct Cell {
  int signal = 0;    ///< 0 deflection, 1 velocity, 2 acceleration
  std::string stat;  ///< max, min, width, reduction
  std::string name() const;
  friend bool operator==(const Cell&, const Cell&) = default;
};
/// Throws std::invalid_argument naming the text and the valid forms.
Cell parse_cell(const std::string& text);
/// "a,b,c" of cells; "all": the nine of Table 2 (and, with `reductions`, the three of Table 3).
std::vector<Cell> parse_cells(const std::string& text, bool reductions);

/// The cells of one run of the scenario's controller `system`, Table 2 read as the scenario's
/// [metrics] table2_record_step_s and table2_acceleration say (metrics/table2_reading.hpp; the
/// reductions against its controller named "passive", read the same way). Throws
/// sim::SimulationError, std::invalid_argument (no such controller).
std::map<std::string, double> cells_of(const scenario::Scenario& s, const std::string& system);

/// A free parameter: a scenario key (or measure.record_step_s, or
/// controllers.NAME.input_scale.N for one element of that array), between lo and hi, searched on a
/// log scale when `log`.
struct Parameter {
  std::string key;
  double lo = 0, hi = 0;
  bool log = false;
};
/// "KEY=LO:HI" or "KEY=LO:HI:log". Throws std::invalid_argument.
Parameter parse_parameter(const std::string& text, const Spelling& spelling = {});

/// One structural alternative: scenario edits ("road.kind" = "\"ramp\"") as KEY=VALUE pairs
/// (measure.record_step_s and measure.acceleration stand for [metrics] table2_record_step_s and
/// table2_acceleration: how Table 2 is read off the run), and parameters of its own (a ramp's
/// duration_s), free beside the spec's.
struct Alternative {
  std::string name;
  std::vector<std::pair<std::string, std::string>> set;
  std::vector<Parameter> parameters;
};
/// "NAME:KEY=VALUE;KEY~LO:HI[:log];..." (NAME alone: no edits). Throws std::invalid_argument.
Alternative parse_alternative(const std::string& text, const Spelling& spelling = {});

struct FitSpec {
  std::string scenario_path, system;
  std::vector<Cell> fit, predict;
  /// Per cell name, the target; the cells missing are the paper's (report/paper.hpp).
  std::map<std::string, double> targets;
  std::vector<Alternative> alternatives;  ///< empty: one, "as stated"
  std::vector<Parameter> parameters;      ///< free in every alternative
  unsigned seeds = 3, generations = 30, population = 16;
  /// How messages spell the settings ("var", "alternative", "fit", "seeds", "system", "target"):
  /// `ridelab fit` gives its flags.
  Spelling spelling;
};

struct CellResult {
  Cell cell;
  double target = 0, value = 0;
  double residual = 0;  ///< (value - target) / |target|
  bool fitted = false;
};

struct AlternativeResult {
  std::string name;
  std::vector<std::pair<std::string, std::string>> set;
  std::vector<Parameter> parameters;       ///< the spec's, then the alternative's own
  std::vector<double> x;                   ///< the best parameters over the seeds
  std::vector<std::vector<double>> seeds;  ///< each seed's best
  std::vector<double> seed_objective;      ///< each seed's rms fitted residual
  double fit_rms = 0, predict_rms = 0;     ///< rms relative residuals
  double overall_rms = 0;                  ///< over the fitted and predicted cells together
  std::vector<CellResult> cells;
  /// The largest spread of the seeds' best parameters, as a fraction of each one's range
  /// (searched scale); 0 without parameters.
  double spread = 0;
  /// spread < 1 % and the seeds' objectives within 1 % of each other (or 1e-4 of each other)
  bool unique = true;
  /// The parameters the best point has at (within 0.1 % of) a bound: the search space may be too
  /// small, and the fit says less than it seems.
  std::vector<std::string> at_bound;
  std::string failure;  ///< the run failed at the best point (its message), else ""
  std::size_t runs = 0;
};

struct FitResult {
  std::vector<AlternativeResult> alternatives;
  /// The lowest overall_rms: the explanation that accounts for the most cells (on a tie, the
  /// fewest edits and parameters).
  std::size_t best = 0;
  std::size_t fitted_cells = 0;
};

using FitProgress = std::function<void(std::size_t alternative, unsigned seed)>;

/// Validates first (cells, targets, keys at both bounds: std::invalid_argument or ScenarioError),
/// then fits every alternative with every seed (pagmo's pso on one island; the same seeds give
/// the same result). Interrupted on Ctrl-C.
FitResult run_fit(const FitSpec& spec, const FitProgress& progress = {});

/// Every file the fit reads: the scenario's (scenario::input_files) and those of each
/// alternative's edits (a .fis or road file it names instead); an alternative that cannot be read
/// is left out (run_fit then fails on it before anything is written).
std::vector<std::string> input_files(const FitSpec& spec);

/// The scenario edits of an alternative at its best parameters.
std::vector<scenario::Override> overrides_of(const FitSpec& spec, const AlternativeResult& a);

}  // namespace ridelab::fit
