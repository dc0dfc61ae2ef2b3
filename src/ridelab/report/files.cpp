#include "ridelab/report/files.hpp"

#include "ridelab/report/cargo.hpp"
#include "ridelab/report/cargo_protection.hpp"
#include "ridelab/report/html.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/report/terminal.hpp"
#include "ridelab/report/transmissibility.hpp"

#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/sim/simulate.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace ridelab::report {
namespace fs = std::filesystem;
namespace {

std::string num(double v) {
  return csv_number(v);
}

// printf's %.9g (or %.6f) through std::to_chars: the same text, several times faster
void append_number(std::string& s, double v, bool fixed6 = false) {
  char buf[64];
  const auto r = fixed6 ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6)
                        : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  s.append(buf, r.ptr);
}

// t_s with six decimals, every other column at nine significant digits; the header is the
// columns' names (for the quarter car the same 14 columns as always)
std::string trace_csv(const sim::Trace& t) {
  std::string s;
  for (std::size_t c = 0; c < t.column_count(); ++c)
    s += (c ? "," : "") + t.info(c).name;
  s += '\n';
  s.reserve(t.size() * 15 * t.column_count());
  std::vector<const std::vector<double>*> cols;
  for (std::size_t c = 1; c < t.column_count(); ++c)
    cols.push_back(&t.column(c));
  const auto& time = t.column(0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if ((i & 65535) == 65535) throw_if_interrupted();
    append_number(s, time[i], true);
    for (const auto* c : cols) {
      s += ',';
      append_number(s, (*c)[i]);
    }
    s += '\n';
  }
  return s;
}

// A scaled signal's label: "x1 - x2 [m] = deflection / 20" (the FIS input is 20 x).
std::string scaled(const std::string& physical, const std::string& fis_name, double scale,
                   bool output) {
  if (scale == 1) return physical + " = " + fis_name;
  return physical + " = " +
         (output ? shown_number(scale) + " " + fis_name : fis_name + " / " + shown_number(scale));
}

std::string signal_label(control::Signal s) {
  return control::describe(s).label;
}

}  // namespace

VariableAxes controller_axes(const scenario::ControllerSpec& spec, const fuzzy::Fis& fis) {
  const scenario::FuzzySpec* fuzzy = scenario::fuzzy_part(spec);
  VariableAxes axes;
  if (fuzzy) {
    const auto& m = fuzzy->mapping;
    for (std::size_t i = 0; i < fis.inputs().size() && i < m.inputs.size(); ++i) {
      const double k = i < m.input_scale.size() ? m.input_scale[i] : 1.0;
      axes.push_back({scaled(signal_label(m.inputs[i]), fis.inputs()[i].name, k, false), k});
    }
    if (!fis.outputs().empty() && m.output_scale != 0)
      axes.push_back(
          {scaled("u [N]", fis.outputs()[0].name, m.output_scale, true), 1 / m.output_scale});
  } else if (const auto* g = std::get_if<scenario::FuzzyPidSpec>(&spec.params)) {
    const char* physical[] = {"e [m]", "de/dt [m/s]"};  // e = -(x1 - x2)
    for (std::size_t i = 0; i < 2 && i < fis.inputs().size() && i < g->schedule.input_scale.size();
         ++i)
      axes.push_back({scaled(physical[i], fis.inputs()[i].name, g->schedule.input_scale[i], false),
                      g->schedule.input_scale[i]});
  }
  return axes;
}

std::string csv_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

nlohmann::json metrics_json(const StudyResult& r, const std::vector<ComparisonRow>* paper) {
  nlohmann::json j;
  j["scenario"] = {{"name", r.scenario.name},
                   {"file", r.scenario.path},
                   {"duration_s", r.scenario.sim.duration_s},
                   {"step_s", r.scenario.sim.step_s},
                   {"controller_rate_hz", r.scenario.sim.controller_rate_hz},
                   {"solver", sim::to_string(r.scenario.sim.solver)}};
  j["warnings"] = r.scenario.warnings;
  j["metrics_limits"] = {
      {"bump_stop_m", r.scenario.metrics.bump_stop_m},
      {"fragility_g", r.scenario.metrics.fragility_g},
      {"grms_band_hz", {r.scenario.metrics.grms_low_hz, r.scenario.metrics.grms_high_hz}}};
  const SystemResult* base = r.baseline >= 0 ? &r.systems[r.baseline] : nullptr;
  if (base) j["baseline"] = base->name;
  for (const auto& s : r.systems) {
    auto& js = j["systems"][s.name];
    for (int k = 0; k < 3; ++k) {
      const auto& p = s.peaks[k];
      js[kSignals[k]] = {{"max", p.max}, {"min", p.min}, {"width", p.width}};
    }
    auto& jr = js["ride"];
    for (const auto& [name, value] : metrics::named_values(s.ride))
      jr[name] = value;  // NaN (not settled) is written as null
    jr["fragility_exceeded"] = s.ride.fragility_exceeded;
    jr["chatter"] = s.ride.chatter.chatter;
    jr["chatter_flip_count"] = s.ride.chatter.flip_count;
    for (const auto& c : s.ride.corners) {
      jr[c.prefix + "chatter"] = c.chatter.chatter;
      jr[c.prefix + "chatter_flip_count"] = c.chatter.flip_count;
    }
    if (s.ride.cargo) {
      jr["cargo_fragility_exceeded"] = s.ride.cargo->fragility_exceeded;
      jr["cargo_lift_offs"] = static_cast<long long>(s.ride.cargo->lift_offs);
    }
    jr["comfort"] = s.ride.body.comfort;
    if (!s.ride.body.band_limited) jr["note"] = "sampled too slowly for the 100 Hz band limit";
    if (!s.protection.empty()) {
      auto& jc = js["cargo_protection"];
      for (const auto& c : s.protection) {
        jc[c.signal] = nlohmann::json::parse(cargo_protection_json(c).dump());
        // the trip distance one test minute equals, at the scenario's travel speed
        if (const double v = r.scenario.road_speed_m_per_s; v > 0)
          for (auto& p : jc[c.signal]["profiles"])
            if (p["trip_s_per_test_minute"].is_number())
              p["trip_m_per_test_minute"] = p["trip_s_per_test_minute"].get<double>() * v;
      }
    } else if (!s.protection_note.empty()) {
      js["cargo_protection_note"] = s.protection_note;
    }
    js["samples"] = s.trace.size();
    if (s.diagnostics.unfired_samples) js["no_rule_fired_samples"] = s.diagnostics.unfired_samples;
    if (s.diagnostics.unconverged_samples)
      js["mpc_unconverged_samples"] = s.diagnostics.unconverged_samples;
  }
  for (const Table3Row& row : table3(r))
    j["systems"][row.system][kSignals[row.signal]]["reduction_percent"] = row.reduction_percent;
  if (paper)
    for (const auto& row : *paper)
      j["paper_comparison"].push_back({{"system", row.system},
                                       {"signal", row.signal},
                                       {"stat", row.stat},
                                       {"paper", row.paper},
                                       {"ridelab", row.ridelab},
                                       {"difference_percent", row.difference_percent},
                                       {"note", row.note}});
  return j;
}

std::string write_results(const StudyResult& r, const std::vector<ComparisonRow>* paper,
                          const std::string& folder, bool figures) {
  const fs::path tmp(folder);
  {
    fs::create_directories(tmp / "traces");
    std::string t2 = "system,signal,max,min,width\n", t3 = "system,signal,reduction_percent\n";
    nlohmann::json j = metrics_json(r, paper);
    for (const Table3Row& row : table3(r))
      t3 += row.system + "," + kSignals[row.signal] + "," + num(row.reduction_percent) + "\n";
    for (const auto& s : r.systems) {
      for (int k = 0; k < 3; ++k) {
        const auto& p = s.peaks[k];
        t2 += s.name + "," + kSignals[k] + "," + num(p.max) + "," + num(p.min) + "," +
              num(p.width) + "\n";
      }
      for (const auto& c : s.protection) {
        const fs::path dir = tmp / "cargo_protection";
        fs::create_directories(dir);
        const std::string stem = s.name + "_" + c.signal + "_";
        write_file(dir / (stem + "psd.csv"), psd_csv(c));
        write_file(dir / (stem + "srs.csv"), srs_csv(c));
        write_file(dir / (stem + "fds.csv"), fds_csv(c));
        write_file(dir / (stem + "moving_rms.csv"), moving_rms_csv(c));
      }
      throw_if_interrupted();
      if (r.scenario.write_traces)
        write_file(tmp / "traces" / (s.name + ".csv"), trace_csv(s.trace));
    }
    write_file(tmp / "table2.csv", t2);
    if (r.baseline >= 0) write_file(tmp / "table3.csv", t3);
    if (paper) {
      std::string c = "system,signal,stat,paper,ridelab,difference_percent,note\n";
      for (const auto& row : *paper)
        c += row.system + "," + row.signal + "," + row.stat + "," + num(row.paper) + "," +
             num(row.ridelab) + "," + num(row.difference_percent) + ",\"" + row.note + "\"\n";
      write_file(tmp / "paper_comparison.csv", c);
    }
    // figures and the HTML report
    const fs::path figdir = tmp / "figures";
    std::vector<Figure> figs;
    if (figures) {
      figs = study_figures(r, figdir.string());
      // transmissibility from the road, every controller (sine dwells for the nonlinear ones)
      // a plant too stiff for the sine dwells (a damper of 1e7 N s/m at rk4's step) costs this
      // figure, not the results
      try {
        for (auto& f : transmissibility_figures(r.scenario, figdir.string()))
          figs.push_back(std::move(f));
      } catch (const sim::SimulationError& e) {
        Figure f;
        f.name = "transmissibility";
        f.missing_why = std::string("the sine dwell that measures it diverged: ") + e.what();
        figs.push_back(std::move(f));
      }
    }
    if (figures)
      for (const auto& sys : r.systems) {
        std::vector<const metrics::CargoProtection*> cs;
        for (const auto& c : sys.protection)
          cs.push_back(&c);
        for (auto& f :
             cargo_protection_figures(cs, r.scenario.profiles, figdir, sys.name, sys.name))
          figs.push_back(std::move(f));
      }
    for (std::size_t i = 0; i < r.systems.size(); ++i) {
      const auto& sys = r.systems[i];
      if (!sys.diagnostics.engine || !figures) continue;
      const VariableAxes axes =
          controller_axes(r.scenario.controllers[i], sys.diagnostics.engine->fis());
      for (auto& f :
           membership_figures(sys.diagnostics.engine->fis(), figdir.string(), sys.name + "_", axes))
        figs.push_back(f);
      // 31 points a side: the report's overview (each cell is a path of the inlined SVG);
      // `ridelab fis plot --grid N` draws finer ones
      for (auto& f :
           surface_figures(*sys.diagnostics.engine, figdir.string(), sys.name + "_", 31, axes))
        figs.push_back(f);
    }
    for (const auto& f : figs) {
      j["figures"].push_back({{"name", f.name}, {"drawn", f.drawn}});
      if (!f.drawn) j["figures"].back()["missing_why"] = f.missing_why;
    }
    write_file(tmp / "report.html", report_html(r, paper, figs, figdir.string()));
    write_file(tmp / "metrics.json", j.dump(2) + "\n");
    return missing_figures_line(figs);
  }
}

std::string cargo_heading(const StudyResult& r) {
  const auto& c = r.scenario.metrics;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "What the cargo feels (beyond the paper; bump stop %.3g m, fragility %.3g g, "
                "Grms %.3g-%.3g Hz)",
                c.bump_stop_m, c.fragility_g, c.grms_low_hz, c.grms_high_hz);
  return buf;
}

std::string cargo_text(const StudyResult& r) {
  std::vector<const metrics::RideMetrics*> ms;
  std::vector<std::string> names;
  for (const auto& s : r.systems) {
    ms.push_back(&s.ride);
    names.push_back(s.name);
  }
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  for (auto& row : cargo_rows(ms, settling_not_applicable(r.scenario)))
    rows.emplace_back(std::move(row.label), std::move(row.values));
  return wrap_lines(cargo_heading(r)) + "\n" + column_blocks("", names, rows);
}

std::string table2_unit(const StudyResult& r, std::size_t k) {
  if (!r.plant || r.systems.empty()) return "";
  const auto& info = r.plant->signals();
  const std::size_t i = r.plant->signal_index(r.systems.front().table2_columns[k]);
  return i < info.size() ? info[i].unit : "";
}

std::string summary_text(const StudyResult& r, const std::vector<ComparisonRow>* paper) {
  std::ostringstream o;
  char buf[256];
  std::size_t sys_w = 6;  // "system"
  for (const auto& s : r.systems)
    sys_w = std::max(sys_w, s.name.size());
  const int sw = static_cast<int>(std::min<std::size_t>(sys_w, 40));
  std::string signal[3];
  for (std::size_t k = 0; k < 3; ++k)
    signal[k] = std::string(kSignals[k]) + " [" + table2_unit(r, k) + "]";
  o << "Table 2: max / min / width over " << r.scenario.sim.duration_s
    << " s (in the signal's unit)\n";
  std::snprintf(buf, sizeof buf, "  %-*s  %-20s %12s %12s %12s\n", sw, "system", "signal", "max",
                "min", "width");
  o << buf;
  for (const auto& s : r.systems)
    for (int k = 0; k < 3; ++k) {
      std::snprintf(buf, sizeof buf, "  %-*s  %-20s %12.5g %12.5g %12.5g\n", sw, s.name.c_str(),
                    signal[k].c_str(), s.peaks[k].max, s.peaks[k].min, s.peaks[k].width);
      o << buf;
    }
  if (r.baseline >= 0) {
    o << "\nTable 3: reduction of the peak-to-peak width against " << r.systems[r.baseline].name
      << " [%]\n";
    std::vector<std::pair<std::string, std::vector<std::string>>> rows;
    for (const Table3Row& row : table3(r)) {
      if (row.signal == 0) rows.emplace_back(row.system, std::vector<std::string>{});
      std::snprintf(buf, sizeof buf, "%.2f", row.reduction_percent);
      rows.back().second.emplace_back(buf);
    }
    o << column_blocks("system", {"deflection [%]", "velocity [%]", "acceleration [%]"}, rows);
  }
  o << "\n" << cargo_text(r);
  bool heading = false;
  for (const auto& s : r.systems) {
    if (s.protection.empty()) continue;
    if (!heading)
      o << "\nFor the packaging engineer (PSD against the truck profiles, shocks, fatigue; "
           "docs/cargo.md)\n";
    heading = true;
    for (const auto& c : s.protection)
      o << cargo_protection_text(s.name + " " + c.signal, c);
  }
  for (const auto& s : r.systems)
    if (!s.protection_note.empty()) o << "\nnote: " << s.name << ": " << s.protection_note << "\n";
  if (paper) {
    o << "\nridelab beside the paper (difference in % of the paper's value)\n";
    std::snprintf(buf, sizeof buf, "  %-8s %-13s %-18s %-7s %11s %11s %9s\n", "system", "signal",
                  "stat", "unit", "paper", "ridelab", "diff %");
    o << buf;
    for (const auto& row : *paper) {
      std::snprintf(buf, sizeof buf, "  %-8s %-13s %-18s %-7s %11.5g %11.5g %9.1f%s\n",
                    row.system.c_str(), row.signal.c_str(), row.stat.c_str(),
                    comparison_unit(r, row).c_str(), row.paper, row.ridelab, row.difference_percent,
                    row.note.empty() ? "  matches" : "  *");
      o << buf;
    }
    o << "\nWhy they differ (* above):\n";
    std::vector<std::pair<std::string, std::string>> notes;  // note -> cells, in order
    for (const auto& row : *paper) {
      if (row.note.empty()) continue;
      const std::string cell = row.system + " " + row.signal + " " + row.stat;
      bool found = false;
      for (auto& [note, cells] : notes)
        if (note == row.note) {
          cells += ", " + cell;
          found = true;
        }
      if (!found) notes.emplace_back(row.note, cell);
    }
    for (const auto& [note, cells] : notes)
      o << "  - " << cells << ":\n      " << note << "\n";
  }
  for (const auto& s : r.systems)
    for (const auto& w : chatter_warnings(s.name, s.ride))
      o << "\nwarning: " << w << "\n";
  for (const std::string& w : r.scenario.warnings)  // what the runs do not quite resolve
    o << "\nwarning: " << w << "\n";
  for (const auto& s : r.systems)
    for (const auto& w : stack_limit_warnings(s.name, s.ride))
      o << "\nwarning: " << w << " (docs/actuators.md, limits)\n";
  for (const auto& s : r.systems)
    if (s.diagnostics.unfired_samples)
      o << "\nnote: " << s.name << ": no rule fired on " << s.diagnostics.unfired_samples
        << " samples; the FIS answered the midpoint of its output range there\n";
  for (const auto& s : r.systems)
    if (s.diagnostics.unconverged_samples)
      o << "\nnote: " << s.name << ": its QP stopped at its iteration limit on "
        << s.diagnostics.unconverged_samples
        << " samples; the force there is its last iterate, within the actuator's bounds\n";
  return wrap_lines(o.str());
}

std::string comparison_unit(const StudyResult& r, const ComparisonRow& row) {
  if (row.stat == "reduction_percent") return "%";
  for (std::size_t k = 0; k < 3; ++k)
    if (row.signal == kSignals[k]) return table2_unit(r, k);
  return "";
}

}  // namespace ridelab::report
