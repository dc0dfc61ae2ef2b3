#pragma once
// The one path from a scenario and one of its controllers to every number of the run: the
// plant and controllers built (scenario::prepare_run), the run simulated, Table 2's peaks read
// as [metrics] table2_* says, the ride, per-axle, pitch and cargo metrics, the packaging
// analyses when asked, and the controller's diagnostics. simulate/reproduce (report::run_study),
// sweep, tune, fit, the frontier's placement of controllers and the Python module all call
// evaluate() and compute none of these themselves, so a number has the same bits wherever it
// is asked for.
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ridelab/control/controller.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/metrics/cargo_protection.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/model/plant.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/simulate.hpp"

namespace ridelab::evaluation {

/// The signals of Table 2: X1-X2 [m], V1-V2 [m/s], A1-A2 [m/s^2].
inline constexpr const char* kTable2Signals[] = {"deflection", "velocity", "acceleration"};

/// What a caller needs beyond the run's metrics (which are always computed: they are cheap
/// against the run itself).
struct Needs {
  /// The packaging analyses of the floor's and the cargo's acceleration (a PSD, SRS, FDS...).
  bool protection = false;
};

struct Evaluation {
  std::string name;  ///< the controller's name in the scenario
  /// The run's named columns (the plant's signals, the actuator's, the force).
  sim::Trace trace;
  /// The plant it ran on (its signals name the trace's columns).
  std::shared_ptr<const model::Plant> plant;
  /// Table 2's peaks per kTable2Signals, at the first corner, read as [metrics] table2_* says.
  std::array<metrics::Peaks, 3> peaks{};
  std::array<std::string, 3> table2_columns;  ///< the trace's columns of peaks
  metrics::RideMetrics ride;                  ///< comfort, travel, road holding, goods, actuator
  control::Diagnostics diagnostics;           ///< summed over the actuators' controllers
  /// With Needs::protection: the packaging analyses of the load floor's acceleration, then the
  /// cargo's when the plant carries cargo; empty with `protection_note` saying why when the
  /// record is too short for them.
  std::vector<metrics::CargoProtection> protection;
  std::string protection_note;

  /// Every number of the run by its catalog name (evaluation/catalog.hpp), in the catalog's
  /// order for this plant: Table 2's peaks, then metrics::named_values, then the diagnostics.
  std::vector<std::pair<std::string, double>> values() const;
};

/// Called with a run's progress (samples done, samples in all).
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Runs `controller` of `s` and reduces the run to its numbers. `trace`, when given, is the
/// trace to run into (a worker reuses one, so that no run allocates after the first); it is
/// moved into the result and back by the overload below. Throws sim::SimulationError (the
/// message begins with the controller's name and the scenario's file), fuzzy::FisError,
/// std::invalid_argument (a controller that does not fit the plant) or Interrupted.
Evaluation evaluate(const scenario::Scenario& s, const scenario::ControllerSpec& controller,
                    const Needs& needs = {}, const Progress& progress = {});

/// The same into `into`, whose trace's storage is reused (a sweep's or a tune's worker calls it
/// once per run).
void evaluate_into(Evaluation& into, const scenario::Scenario& s,
                   const scenario::ControllerSpec& controller, const Needs& needs = {},
                   const Progress& progress = {});

}  // namespace ridelab::evaluation
