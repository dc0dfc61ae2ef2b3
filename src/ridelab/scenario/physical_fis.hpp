#pragma once
// The FIS a scenario's fuzzy controller evaluates, in physical units (fuzzy/scale.hpp): its
// mf_warp applied, its input_scale and output_scale folded in, so that the FIS takes the raw
// signals and gives the force (fuzzy, blend's fuzzy part, fuzzy_c); or takes the deflection and
// its velocity and gives the scheduled gains Kp, Ki, Kd (fuzzy_pid). What `ridelab tune` writes
// as best_NAME.fis and `ridelab fis plot/view --controller` show.
#include <string>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis.hpp"
#include "ridelab/scenario/controller_spec.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::scenario {

struct PhysicalFis {
  fuzzy::Fis fis;
  fuzzy::EvalOptions eval;  ///< how the controller evaluates it (centroid, points, out_of_range)
  std::vector<std::string> input_units, output_units;  ///< "m", "m/s", "m/s^2", "N", ...
  std::vector<std::string> input_signals;              ///< the raw signal of each input
  std::string what;  ///< one line: which controller, and what the inputs and outputs are
};

/// The controller of `s` named `name`; nullptr for a name it does not have. The one lookup of a
/// controller by name.
const ControllerSpec* find_controller(const Scenario& s, std::string_view name);
/// The names of `s`'s controllers in order, separated by ", " ("" for none).
std::string controller_names(const Scenario& s);
/// The controller of `s` named `name`. Throws std::invalid_argument "PATH has no such
/// controller; it has A, B, ..." for a name it does not have.
const ControllerSpec& controller_named(const Scenario& s, const std::string& name);

/// The FIS a fuzzy, blend, fuzzy_c or fuzzy_pid controller evaluates, and how (its mf_warp
/// applied; a fuzzy_pid's schedule as its .fis gives it). Throws std::invalid_argument for
/// another kind (naming it), FisError for a bad .fis.
struct ControllerFis {
  fuzzy::Fis fis;
  fuzzy::EvalOptions eval;
};
ControllerFis controller_fis(const ControllerSpec& c);

/// The physical FIS of a fuzzy, blend, fuzzy_c or fuzzy_pid controller. Throws
/// std::invalid_argument for another kind (naming it) or a fuzzy_pid whose schedule cannot be
/// folded (a zero gain or range), FisError for a bad .fis.
PhysicalFis physical_fis(const ControllerSpec& c);

/// The unit of a fuzzy controller's input signal ("deflection": "m", ...).
std::string signal_unit(control::Signal s);

}  // namespace ridelab::scenario
