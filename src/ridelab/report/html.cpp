#include "ridelab/report/html.hpp"

#include "ridelab/report/svg.hpp"

#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/viewer/page.hpp"

#include "ridelab/field_error.hpp"
#include "ridelab/report/cargo.hpp"
#include "ridelab/report/figures.hpp"
#include "ridelab/report/files.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace ridelab::report {

namespace {

// The figures folder as the page links it (relative to report.html beside it).
std::string figure_dir_name(const std::string& dir) {
  return std::filesystem::path(dir).filename().string();
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string minutes(double s) {
  if (!std::isfinite(s)) return "-";
  return s < 60 ? num(s) + " s" : s < 36000 ? num(s / 60) + " min" : num(s / 3600) + " h";
}

// The packaging analyses: one table per analysed signal, a column per system (the figures are
// among the others: SYSTEM_psd, SYSTEM_srs, SYSTEM_fds, SYSTEM_moving_rms).
void packaging_section(std::ostream& o, const StudyResult& r) {
  std::vector<std::string> signals;
  for (const auto& s : r.systems)
    for (const auto& c : s.protection)
      if (std::find(signals.begin(), signals.end(), c.signal) == signals.end())
        signals.push_back(c.signal);
  if (signals.empty()) return;
  o << "<h2 id=packaging>For the packaging engineer</h2>\n<p>The load floor's and the cargo's "
       "acceleration "
       "as a test lab reads it: PSD in g<sup>2</sup>/Hz against the truck test profiles "
       "(data/profiles), the shock response spectrum (Q = "
    << num(r.scenario.protection.srs_q)
    << "), the fatigue damage spectrum (Basquin b = " << num(r.scenario.protection.fatigue_b)
    << ") and the shaker time at each profile that does the same damage, and how far the record "
       "is from the stationary Gaussian vibration a shaker plays (docs/cargo.md).</p>\n";
  for (const auto& sig : signals) {
    std::vector<const metrics::CargoProtection*> cs;
    std::vector<std::string> names;
    for (const auto& s : r.systems)
      for (const auto& c : s.protection)
        if (c.signal == sig) cs.push_back(&c), names.push_back(s.name);
    o << "<h3>" << esc(sig) << " (" << esc(cs.front()->column) << ")</h3>\n<table><tr><th>"
      << "analysis</th>";
    for (const auto& n : names)
      o << "<th>" << esc(n) << "</th>";
    o << "</tr>\n";
    const auto row = [&](const std::string& label, auto&& value) {
      o << "<tr><td class=l>" << esc(label) << "</td>";
      for (const auto* c : cs)
        o << "<td>" << esc(value(*c)) << "</td>";
      o << "</tr>\n";
    };
    row("Grms [g]", [](const auto& c) { return num(c.grms_g); });
    row("kurtosis (Gaussian: 3)", [](const auto& c) { return num(c.stats_g.kurtosis); });
    row("time beyond 3 RMS [%] (Gaussian: 0.27)",
        [](const auto& c) { return num(100 * c.stats_g.share_above_3rms); });
    row("moving RMS p90 / median", [](const auto& c) {
      return num(c.stats_g.moving_rms_p50 > 0 ? c.stats_g.moving_rms_p90 / c.stats_g.moving_rms_p50
                                              : std::nan(""));
    });
    row("largest shock [g]",
        [](const auto& c) { return num(c.largest_shock.peak_m_s2 / metrics::kStandardGravity); });
    row("its delta V [m/s]", [](const auto& c) { return num(c.largest_shock.delta_v_m_s); });
    if (cs.front()->damage_boundary.given)
      row("beyond the damage boundary (ASTM D3332)",
          [](const auto& c) { return std::string(c.damage_boundary.exceeded ? "YES" : "no"); });
    const std::size_t np = cs.front()->profiles.size();
    for (std::size_t k = 0; k < np; ++k) {
      const std::string name = cs.front()->profiles[k].comparison.profile;
      row(name + ": Grms ratio", [k](const auto& c) {
        return k < c.profiles.size() ? num(c.profiles[k].comparison.grms_ratio) : "";
      });
      row(name + ": shaker time, same damage", [k](const auto& c) {
        return k < c.profiles.size() ? minutes(c.profiles[k].equivalence.test_time_s) : "";
      });
    }
    o << "</table>\n";
    for (std::size_t i = 0; i < cs.size(); ++i)
      for (const auto& n : cs[i]->notes)
        o << "<p>Note (" << esc(names[i]) << "): " << esc(n) << "</p>\n";
  }
  for (const auto& s : r.systems)
    if (!s.protection_note.empty())
      o << "<p>Note (" << esc(s.name) << "): " << esc(s.protection_note) << "</p>\n";
}

const char* kStyle = R"(
body { font-family: system-ui, sans-serif; max-width: 1000px; margin: 2em auto; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #ddd; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th { background: #f3f3f3; } td.l, th.l { text-align: left; }
tr.differs td { background: #fff3e0; } tr.matches td { background: #eef8ee; }
figure { margin: 1.5em 0; } figure svg { width: 100%; height: auto; border: 1px solid #eee; }
figcaption { font-size: 0.9em; color: #555; }
pre { background: #f7f7f7; padding: 1em; overflow-x: auto; font-size: 0.85em; }
.missing { color: #a33; }
nav.toc { background: #fafafa; border: 1px solid #e3e3e3; padding: 0.2em 1.2em 0.6em; }
nav.toc h2 { margin-top: 0.6em; border: none; font-size: 1.1em; }
nav.toc ol.figs { columns: 2; column-gap: 3.5em; font-size: 0.9em; }
ol.why li { margin-bottom: 0.5em; } ol.why .cells { color: #666; font-size: 0.9em; }
.chatter { color: #a33; font-weight: bold; }
p.chatter { background: #fdecea; border-left: 4px solid #a33; padding: 0.4em 0.8em; font-weight: normal; }
)";

}  // namespace

std::string report_html(const StudyResult& r, const std::vector<ComparisonRow>* paper,
                        const std::vector<Figure>& figures, const std::string& figure_dir) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>ridelab: "
    << esc(r.scenario.name) << "</title>\n<style>" << kStyle << kSvgGroupCss
    << "</style></head><body>\n";
  o << "<h1>ridelab: " << esc(r.scenario.name) << "</h1>\n<p>" << esc(r.scenario.description)
    << "</p>\n";
  o << "<p>" << r.scenario.sim.duration_s << " s, " << sim::to_string(r.scenario.sim.solver)
    << " step " << r.scenario.sim.step_s << " s, controllers sampled at "
    << r.scenario.sim.controller_rate_hz << " Hz.</p>\n";
  for (const std::string& w : r.scenario.warnings)  // what the run does not quite resolve
    o << "<p class=chatter><strong>Warning:</strong> " << esc(w) << "</p>\n";
  {  // the table of contents: every section, the figures by name
    o << "<nav class=toc><h2>Contents</h2>\n<ol>\n<li><a href=\"#table2\">Table 2: peaks over "
         "the run</a></li>\n";
    if (r.baseline >= 0)
      o << "<li><a href=\"#table3\">Table 3: reduction of the peak-to-peak width</a></li>\n";
    o << "<li><a href=\"#cargo\">What the cargo feels</a></li>\n";
    bool packaging = false;
    for (const auto& s : r.systems)
      packaging = packaging || !s.protection.empty();
    if (packaging) o << "<li><a href=\"#packaging\">For the packaging engineer</a></li>\n";
    if (paper)
      o << "<li><a href=\"#paper\">ridelab beside the paper</a> (<a href=\"#why\">why they "
           "differ</a>)</li>\n";
    o << "<li><a href=\"#figures\">Figures</a><ol class=figs>\n";
    for (const auto& f : figures)
      o << "<li><a href=\"#" << esc(f.name) << "\">" << esc(f.title.empty() ? f.name : f.title)
        << "</a></li>\n";
    bool viewers = false;
    for (std::size_t i = 0; i < r.systems.size(); ++i)
      viewers = viewers || (r.systems[i].diagnostics.engine && viewer::available());
    o << "</ol></li>\n";
    if (viewers)
      o << "<li><a href=\"#viewers\">The fuzzy controllers' rule and surface viewers</a></li>\n";
    o << "<li><a href=\"#assumptions\">Assumptions and their effects</a></li>\n"
         "<li><a href=\"#scenario\">Scenario file</a></li>\n</ol></nav>\n";
  }

  o << "<h2 id=table2>Table 2: peaks over the run</h2>\n<table><tr><th class=l>system</th><th "
       "class=l>signal "
       "[unit]</th><th>max</th><th>min</th><th>width</th></tr>\n";
  std::string signal[3];
  for (std::size_t k = 0; k < 3; ++k)
    signal[k] = std::string(kSignals[k]) + " [" + table2_unit(r, k) + "]";
  for (const auto& s : r.systems)
    for (int k = 0; k < 3; ++k)
      o << "<tr><td class=l>" << esc(s.name) << "</td><td class=l>" << esc(signal[k]) << "</td><td>"
        << num(s.peaks[k].max) << "</td><td>" << num(s.peaks[k].min) << "</td><td>"
        << num(s.peaks[k].width) << "</td></tr>\n";
  o << "</table>\n";
  if (r.baseline >= 0) {
    const auto& b = r.systems[r.baseline];
    o << "<h2 id=table3>Table 3: reduction of the peak-to-peak width against " << esc(b.name)
      << " [%]</h2>\n<table><tr><th>system</th>";
    for (const char* s : kSignals)
      o << "<th>" << s << " [%]</th>";
    o << "</tr>\n";
    for (const Table3Row& t : table3(r)) {
      if (t.signal == 0) o << "<tr><td class=l>" << esc(t.system) << "</td>";
      o << "<td>" << num(t.reduction_percent) << "</td>";
      if (t.signal == 2) o << "</tr>\n";
    }
    o << "</table>\n";
  }
  {
    std::vector<const metrics::RideMetrics*> ms;
    o << "<h2 id=cargo>" << esc(cargo_heading(r)) << "</h2>\n";
    for (const auto& s : r.systems)
      for (const auto& w : chatter_warnings(s.name, s.ride))
        o << "<p class=chatter>Warning: " << esc(w)
          << ". The force flips up and down on consecutive controller samples; see "
             "docs/metrics.md, chatter.</p>\n";
    for (const auto& s : r.systems)
      for (const auto& w : stack_limit_warnings(s.name, s.ride))
        o << "<p class=chatter>Warning: " << esc(w)
          << ". The model does not stop the stack at its limits; see docs/actuators.md, "
             "limits.</p>\n";
    o << "<table><tr><th>metric</th>";
    for (const auto& s : r.systems) {
      ms.push_back(&s.ride);
      o << "<th>" << esc(s.name);
      if (!chatter_warnings(s.name, s.ride).empty())
        o << "<br><span class=chatter title=\"the force chatters\">chatters</span>";
      if (s.ride.stack_limits_broken())
        o << "<br><span class=chatter title=\"the piezo stack is driven beyond its stroke or "
             "load limits\">stack over its limits</span>";
      o << "</th>";
    }
    o << "</tr>\n";
    for (const auto& row : cargo_rows(ms, settling_not_applicable(r.scenario))) {
      o << "<tr><td class=l>" << esc(row.label) << "</td>";
      for (const auto& v : row.values)
        o << "<td>" << esc(v) << "</td>";
      o << "</tr>\n";
    }
    o << "</table>\n";
  }
  packaging_section(o, r);
  if (paper) {
    // each reason once, below the table; the rows that share it point to it
    std::vector<std::string> reasons;
    std::vector<std::string> cells;  // per reason, the rows it explains
    for (const auto& row : *paper) {
      if (row.note.empty()) continue;
      const std::string cell = row.system + " " + row.signal + " " + row.stat;
      const auto it = std::find(reasons.begin(), reasons.end(), row.note);
      if (it == reasons.end()) {
        reasons.push_back(row.note);
        cells.push_back(cell);
      } else {
        cells[static_cast<std::size_t>(it - reasons.begin())] += ", " + cell;
      }
    }
    o << "<h2 id=paper>ridelab beside the paper</h2>\n<p>Rows in orange differ from the paper by "
         "more than 2 %; the number in the last column is the reason, given once below the "
         "table.</p>\n<table><tr><th class=l>system</th><th class=l>signal</th><th "
         "class=l>stat</th>"
         "<th class=l>unit</th><th>paper</th><th>ridelab</th><th>difference %</th>"
         "<th class=l>why</th></tr>\n";
    for (const auto& row : *paper) {
      const auto it = std::find(reasons.begin(), reasons.end(), row.note);
      const std::size_t n = static_cast<std::size_t>(it - reasons.begin()) + 1;
      o << "<tr class=" << (row.note.empty() ? "matches" : "differs") << "><td class=l>"
        << esc(row.system) << "</td><td class=l>" << esc(row.signal) << "</td><td class=l>"
        << esc(row.stat) << "</td><td class=l>" << esc(comparison_unit(r, row)) << "</td><td>"
        << num(row.paper) << "</td><td>" << num(row.ridelab) << "</td><td>"
        << num(row.difference_percent) << "</td><td class=l>";
      if (row.note.empty())
        o << "matches";
      else
        o << "<a href=\"#why-" << n << "\">[" << n << "]</a>";
      o << "</td></tr>\n";
    }
    o << "</table>\n";
    if (!reasons.empty()) {
      o << "<h3 id=why>Why they differ</h3>\n<ol class=why>\n";
      for (std::size_t i = 0; i < reasons.size(); ++i)
        o << "<li id=\"why-" << i + 1 << "\">" << esc(reasons[i]) << " <span class=cells>("
          << esc(cells[i]) << ")</span></li>\n";
      o << "</ol>\n";
    }
  }

  // MATLAB's Rule and Surface Viewers for each fuzzy controller, in physical units, computed in
  // the page by ridelab's engine (viewer/page.hpp); the engine is in the page once
  std::vector<viewer::View> views;
  if (viewer::available())
    for (std::size_t i = 0; i < r.systems.size() && i < r.scenario.controllers.size(); ++i) {
      const auto& spec = r.scenario.controllers[i];
      if (!r.systems[i].diagnostics.engine) continue;
      try {
        const scenario::PhysicalFis p = scenario::physical_fis(spec);
        viewer::View v;
        v.id = "viewer-" + std::to_string(i);
        v.title = "controller '" + spec.name + "'";
        v.fis_text = fuzzy::write_fis(p.fis);
        v.options = p.eval;
        v.input_units = p.input_units;
        v.output_units = p.output_units;
        v.note = p.what;
        views.push_back(std::move(v));
      } catch (const std::exception&) {
        // a controller whose FIS cannot be given in physical units: its figures above stand
      }
    }
  o << "<h2 id=figures>Figures</h2>\n";
  if (const std::string missing = missing_figures_line(figures); !missing.empty())
    o << "<p class=missing>" << esc(missing) << ".</p>\n";
  // a controller with a viewer: its surfaces are drawn there, turnable, at the sliders' point; the
  // contour maps stay in figures/ (the page would be too heavy with both)
  const auto in_viewer = [&](const Figure& f) {
    for (const auto& v : views) {
      const std::size_t i = std::stoul(v.id.substr(7));
      if (f.name.rfind(r.scenario.controllers[i].name + "_surface_", 0) == 0) return true;
    }
    return false;
  };
  for (const auto& f : figures) {
    o << "<figure id=\"" << esc(f.name) << "\">\n";
    if (f.drawn && in_viewer(f))
      o << "<p>The contour map is in <a href=\"" << esc(figure_dir_name(figure_dir)) << "/"
        << esc(f.name) << ".svg\">" << esc(figure_dir_name(figure_dir)) << "/" << esc(f.name)
        << ".svg</a>; the controller's <a href=\"#viewers\">surface viewer</a> below draws this "
           "surface in 3-D.</p>\n";
    else if (f.drawn)
      o << inline_svg(std::filesystem::path(figure_dir) / (f.name + ".svg")) << "\n";
    else
      o << "<p class=missing>" << esc(f.title.empty() ? f.name : f.title)
        << ": not drawn: " << esc(f.missing_why) << "</p>\n";
    o << "<figcaption>" << esc(f.caption) << "</figcaption></figure>\n";
  }

  if (!views.empty())
    o << "<h2 id=viewers>The fuzzy controllers' rule and surface viewers</h2>\n<p>Move the "
         "sliders: each controller's FIS in physical units (its scaling and warps folded in), "
         "evaluated in this page by ridelab's own engine (compiled to WebAssembly), as `ridelab "
         "fis view` shows it.</p>\n<style>"
      << viewer::style() << "</style>\n"
      << viewer::embed(views);
  o << "<h2 id=assumptions>Assumptions and their effects</h2>\n<ul>\n";
  o << "<li>Road: " << esc(road::kind_name(r.scenario.road))
    << " profile with its true rate, except "
       "the step, which acts through the tyre spring only (dW/dt = 0).</li>\n"
       "<li>Controllers sampled at "
    << r.scenario.sim.controller_rate_hz
    << " Hz with a zero-order "
       "hold; A1-A2 reaches a controller as measured at the previous sample.</li>\n"
       "<li>Actuator: "
    << r.scenario.actuator.summary() << ".</li>\n";
  if (paper)
    o << "<li>Fuzzy memberships: MATLAB's default evenly spaced triangles (the paper's Figure 2 is "
         "not in its text); inputs outside a variable's range are clamped.</li>\n"
         "<li>The exact model's A1-A2 jumps to k2|W|/m2 at t = 0+; the paper's accelerations most "
         "likely come from numerical differentiation.</li>\n"
         "<li>The PID gains as stated (Kp = 1200, Ki = 500, Kd = 450) act on e = -(x1 - x2) and "
         "barely change the passive response.</li>\n";
  o << "</ul>\n<p>Details: docs/reproduction.md.</p>\n";
  o << "<h2 id=scenario>Scenario file</h2>\n<pre>" << esc(read(r.scenario.path)) << "</pre>\n";
  o << "</body></html>\n";
  return o.str();
}

}  // namespace ridelab::report
