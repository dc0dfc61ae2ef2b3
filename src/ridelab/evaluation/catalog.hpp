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

/// How a row of the terminal's and the report's table shows its metrics (report/cargo.cpp
/// formats them): `number` "%.4g" (NaN: "not settled"), `number3` "%.3g", `whole` "%.0f",
/// `percent` a share in % ("%.3g"), `optional_percent` the same or "-" for NaN, `optional`
/// "%.4g" or "-" for NaN, `flag` "YES"/"no", `marked_percent` a share in % with " !" when above
/// 0 (a broken limit), `comfort` ISO 2631-1 Annex C's words for an a_w, `settling` a settling
/// time or why the road has none; with several names: `limit` (peak, exceeded flag, margin)
/// "peak > limit" or "peak <= limit", `span` (count, first, last) "first-last" or "-",
/// `with_share` (value, share) "value (share%)", `range` (min, max) "min..max".
enum class Shown {
  number,
  number3,
  whole,
  percent,
  optional_percent,
  optional,
  flag,
  marked_percent,
  comfort,
  settling,
  limit,
  span,
  with_share,
  range
};
/// When a row is in the table: always; when a system's actuator records its demand; when one has
/// a piezo stack's electrical side; when the vehicle pitches; when it carries cargo.
enum class Shows { always, demand, electrical, pitch, cargo };

/// One row of the table of a run's metrics that the terminal and the report show, one column
/// per system: its label (with its unit), the catalog's metrics it shows and how. `per_axle`:
/// on a vehicle with several axles the row is repeated for each ("front travel peak [m]", from
/// the axle's prefixed metrics), after the rows of the whole vehicle.
struct ReportRow {
  const char* label;
  Shown shown;
  std::vector<const char*> names;
  Shows when = Shows::always;
  bool per_axle = false;
};
/// The rows in the order they are shown.
std::span<const ReportRow> report_rows();

/// The metrics a command's terminal summary lists, in order: sweep's summary table (what the
/// cargo's protection is judged by) and tune's table of the start against the tuned point.
enum class Summary { sweep, tune };
std::span<const char* const> summary_metrics(Summary which);

/// `name` with an alias (aliases()) or an old name (renames(), warning as current_name) made the
/// catalog's name; any other name as it is.
std::string resolve_name(const std::string& name);

/// `name`, or the name it was renamed to; the first use of each old name writes one warning to
/// stderr ("ridelab: warning: metric 'OLD' is now 'NEW'").
std::string current_name(const std::string& name);

}  // namespace ridelab::evaluation
