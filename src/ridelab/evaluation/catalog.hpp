#pragma once
// The one catalog of a run's metrics: each number's name, unit, type and meaning, in the order
// every output lists them. Evaluation::values() gives the numbers in this order; metrics.json,
// sweep's columns, tune's objective names, `ridelab metrics list` and docs/metrics.md's table
// all come from here. Names carry their unit as a suffix (_m, _m_s, _m_s2, _N, _s, _g, ...).
#include <span>
#include <string>
#include <vector>

#include "ridelab/model/plant.hpp"

namespace ridelab::evaluation {

struct Metric {
  std::string name;
  std::string unit;         ///< "m/s^2", "N", "1" for a ratio, "count", "0/1" for a flag
  std::string type;         ///< "real", "count" or "flag"
  std::string group;        ///< "table2", "comfort", "travel", "road holding", "goods", ...
  std::string needs;        ///< what a plant must have for it: "", "two axles", "pitch", "cargo"
  std::string description;  ///< one line
};

/// Table 2's nine peaks as the catalog names them: per signal (deflection, velocity,
/// acceleration) its max, min and width, the unit last ("deflection_max_m", ...).
std::span<const char* const> table2_metric_names();

/// The metrics of a run on `plant` (its axles, pitch and cargo), in Evaluation::values() order.
std::vector<Metric> catalog(const model::Plant& plant);
/// Their names.
std::vector<std::string> metric_names(const model::Plant& plant);
/// Every metric some vehicle has: the quarter car's, then a half car's with cargo (its axles,
/// pitch and cargo), each once.
std::vector<Metric> full_catalog();

/// A public name that changed: the old one is still understood (with a warning, once).
struct Rename {
  const char* old_name;
  const char* name;
};
std::span<const Rename> renames();

/// Short names an expression may use for a few metrics (tune's objectives and constraints):
/// "aw" is iso2631_aw_m_s2, "vdv" vdv_m_s1_75, ... They are names, not renames: no warning.
struct Alias {
  const char* alias;
  const char* name;
};
std::span<const Alias> aliases();

/// `name` with an alias (aliases()) or an old name (renames(), warning as current_name) made the
/// catalog's name; any other name as it is.
std::string resolve_name(const std::string& name);

/// `name`, or the name it was renamed to; the first use of each old name writes one warning to
/// stderr ("ridelab: warning: metric 'OLD' is now 'NEW'").
std::string current_name(const std::string& name);

}  // namespace ridelab::evaluation
