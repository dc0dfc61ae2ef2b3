#include "ridelab/report/cargo.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/metrics/iso2631.hpp"

namespace ridelab::report {
namespace {

std::string fmt(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "not settled";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string percent_of(double share) {
  return fmt(100 * share, "%.3g");
}

std::string flip_span(const metrics::ChatterMetrics& c) {
  if (c.flip_count == 0) return "-";
  return fmt(c.first_s, "%.3f") + "-" + fmt(c.last_s, "%.3f");
}

std::string warning(const std::string& system, const std::string& axle,
                    const metrics::ChatterMetrics& c) {
  std::string s = system + ": the " + (axle.empty() ? "" : axle + " ") +
                  "force chatters (flips on " + percent_of(c.flip_share) + "% of samples";
  if (c.flip_count > 0) s += ", " + flip_span(c) + " s";
  return s + "; zig-zags on " + percent_of(c.zigzag_share) + "% of the samples where it acts; " +
         percent_of(c.hf_share) + "% of its RMS above 50 Hz)";
}

}  // namespace

std::vector<std::string> chatter_warnings(const std::string& system,
                                          const metrics::RideMetrics& m) {
  std::vector<std::string> lines;
  if (m.corners.empty()) {
    if (m.chatter.chatter) lines.push_back(warning(system, "", m.chatter));
    return lines;
  }
  for (const auto& c : m.corners) {
    if (!c.chatter.chatter) continue;
    std::string axle = c.prefix;
    if (!axle.empty() && axle.back() == '_') axle.pop_back();
    lines.push_back(warning(system, axle, c.chatter));
  }
  return lines;
}

std::vector<std::string> stack_limit_warnings(const std::string& system,
                                              const metrics::RideMetrics& m) {
  if (!m.stack_limits_broken()) return {};
  return {system + ": the piezo stack is driven beyond its limits: its stroke beyond its free " +
          "stroke on " + percent_of(m.overstroke_share) + "% of the samples (up to " +
          fmt(m.stack_stroke_peak_m, "%.3g") + " m from rest), its load beyond [-tensile " +
          "limit, blocked force] on " + percent_of(m.overload_share) + "% (" +
          fmt(m.stack_load_min_N, "%.3g") + " to " + fmt(m.stack_load_max_N, "%.3g") +
          " N); a real stack would not survive this run, and its forces are not a real stack's"};
}

std::string settling_not_applicable(const scenario::Scenario& s) {
  if (std::holds_alternative<road::Iso8608Road>(s.road)) return "n/a (random road)";
  if (std::holds_alternative<road::Sine>(s.road)) return "n/a (periodic road)";
  return "";
}

namespace {

// One system's metrics by name (metrics::named_values): the numbers every output gives.
using Values = std::map<std::string, double>;

// A row's cell for one system; "-" when its vehicle lacks one of the row's metrics.
std::string cell(const evaluation::ReportRow& row, const std::string& prefix, const Values& v,
                 const std::string& no_settling) {
  double x[3] = {0, 0, 0};
  for (std::size_t i = 0; i < row.names.size() && i < 3; ++i) {
    const auto it = v.find(prefix + row.names[i]);
    if (it == v.end()) return "-";
    x[i] = it->second;
  }
  using enum evaluation::Shown;
  switch (row.shown) {
    case number:
      return fmt(x[0]);
    case number3:
      return fmt(x[0], "%.3g");
    case whole:
      return fmt(x[0], "%.0f");
    case percent:
      return percent_of(x[0]);
    case optional_percent:
      return std::isnan(x[0]) ? std::string("-") : percent_of(x[0]);
    case optional:
      return std::isnan(x[0]) ? std::string("-") : fmt(x[0]);
    case flag:
      return x[0] != 0 ? "YES" : "no";
    case marked_percent:
      return std::isnan(x[0]) ? std::string("-") : percent_of(x[0]) + (x[0] > 0 ? " !" : "");
    case comfort:
      return metrics::comfort_label(x[0]);
    case settling:
      return no_settling.empty() ? fmt(x[0]) : no_settling;
    case limit:  // the limit is the peak plus its margin
      return fmt(x[0], "%.3g") + (x[1] != 0 ? " > " : " <= ") + fmt(x[0] + x[2], "%.3g");
    case span:
      return x[0] == 0 ? std::string("-") : fmt(x[1], "%.3f") + "-" + fmt(x[2], "%.3f");
    case with_share:
      return fmt(x[0]) + " (" + percent_of(x[1]) + "%)";
    case range:
      return std::isnan(x[0]) ? std::string("-") : fmt(x[0], "%.3g") + ".." + fmt(x[1], "%.3g");
  }
  return "-";
}

}  // namespace

std::vector<CargoRow> cargo_rows(const std::vector<const metrics::RideMetrics*>& systems,
                                 const std::string& settling) {
  std::vector<Values> values;
  bool demand = false, electrical = false;
  for (const auto* m : systems) {
    values.emplace_back();
    for (const auto& [name, v] : metrics::named_values(*m))
      values.back().emplace(name, v);
    demand = demand || m->has_demand;
    electrical = electrical || !std::isnan(m->voltage_peak_V);
  }
  const metrics::RideMetrics* first = systems.empty() ? nullptr : systems.front();
  const auto shown = [&](evaluation::Shows when) {
    switch (when) {
      case evaluation::Shows::always:
        return true;
      case evaluation::Shows::demand:
        return demand;
      case evaluation::Shows::electrical:
        return electrical;
      case evaluation::Shows::pitch:
        return first && first->has_pitch;
      case evaluation::Shows::cargo:
        return first && first->cargo.has_value();
    }
    return false;
  };
  std::vector<CargoRow> rows;
  const auto add = [&](const evaluation::ReportRow& row, const std::string& axle,
                       const std::string& prefix) {
    CargoRow r{axle.empty() ? std::string(row.label) : axle + " " + row.label, {}};
    for (const auto& v : values)
      r.values.push_back(cell(row, prefix, v, settling));
    rows.push_back(std::move(r));
  };
  const auto rows_of = [&](evaluation::Shows when) {
    for (const auto& row : evaluation::report_rows())
      if (row.when == when && shown(when)) add(row, "", "");
  };
  rows_of(evaluation::Shows::always);
  if (!first) return rows;
  // per axle (the half car): each axle's travel, road holding and actuator
  for (const auto& c : first->corners) {
    std::string axle = c.prefix;
    if (!axle.empty() && axle.back() == '_') axle.pop_back();
    for (const auto& row : evaluation::report_rows())
      if (row.per_axle) add(row, axle, c.prefix);
  }
  for (const auto when : {evaluation::Shows::demand, evaluation::Shows::electrical,
                          evaluation::Shows::pitch, evaluation::Shows::cargo})
    rows_of(when);
  return rows;
}

}  // namespace ridelab::report
