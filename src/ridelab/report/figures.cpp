#include "ridelab/report/figures.hpp"

#include "ridelab/text.hpp"

#include "ridelab/field_error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ridelab/interrupt.hpp"
#include "ridelab/report/envelope.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;

namespace {
using gnuplot::quote;
using gnuplot::terminal_block;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// one value of a .dat file: nine significant digits (the traces' own), so that the drawn peaks
// are the tables' peaks
void put(std::ostream& o, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  o << b;
}

// A variable's axis: the given one, else its name in the FIS's own units.
VariableAxis axis_of(const VariableAxes& axes, std::size_t k, const fuzzy::Variable& v) {
  if (k < axes.size() && axes[k].scale != 0 && std::isfinite(axes[k].scale)) return axes[k];
  return {v.name + " [FIS units]", 1.0};
}

struct TimeSeries {
  std::string label;
  const std::vector<double>* y;
  bool baseline;       // dashed grey
  std::size_t colour;  // the system's index: a system has one colour in every figure
};

// The y range that keeps a start that dwarfs the rest from flattening the plot: the range of
// every series after the start (its first 50 ms from the event on), widened by a tenth, when the
// start goes beyond it by more than half its span; else none (autoscale).
struct Clip {
  bool top = false, bottom = false;
  double lo = 0, hi = 0;
  double extreme = 0, at_s = 0;  // the clipped start's extreme and its time
  bool extreme_on_top = true;
};

Clip start_clip(const std::vector<double>& t, const std::vector<TimeSeries>& series,
                double event_s) {
  Clip c;
  const double until = event_s + 0.05;
  double lo = INFINITY, hi = -INFINITY, slo = INFINITY, shi = -INFINITY;
  double slo_t = 0, shi_t = 0;
  for (const auto& s : series)
    for (std::size_t i = 0; i < t.size() && i < s.y->size(); ++i) {
      const double v = (*s.y)[i];
      if (!std::isfinite(v)) continue;
      if (t[i] >= event_s && t[i] < until) {
        if (v < slo) slo = v, slo_t = t[i];
        if (v > shi) shi = v, shi_t = t[i];
      } else {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  const double span = hi - lo;
  if (!std::isfinite(span) || span <= 0 || !std::isfinite(shi)) return c;
  c.top = shi > hi + 0.5 * span;
  c.bottom = slo < lo - 0.5 * span;
  // both ways: mark the larger, clip both
  c.extreme_on_top = c.top && (!c.bottom || shi - hi >= lo - slo);
  c.extreme = c.extreme_on_top ? shi : slo;
  c.at_s = c.extreme_on_top ? shi_t : slo_t;
  c.lo = c.bottom ? lo - 0.1 * span : std::min(lo, slo) - 0.05 * span;
  c.hi = c.top ? hi + 0.1 * span : std::max(hi, shi) + 0.05 * span;
  return c;
}

void write_rows(std::ostream& dat, const PlotRows& rows) {
  for (std::size_t i = 0; i < rows.t.size(); ++i) {
    put(dat, rows.t[i]);
    for (const auto& y : rows.y) {
      dat << ',';
      put(dat, y[i]);
    }
    dat << '\n';
  }
}

// A time history: the whole run (its envelope when long) and, beside it, the zoom window.
Figure time_history(const fs::path& dir, Figure f, const std::vector<double>& t,
                    const std::vector<TimeSeries>& series, const std::string& ylabel,
                    const std::string& unit, const ZoomWindow& zoom) {
  std::vector<const std::vector<double>*> ys;
  for (const auto& s : series)
    ys.push_back(s.y);
  const PlotRows whole = plot_rows(t, ys, 0, t.size());
  PlotRows zoomed;
  if (zoom.shown()) {
    const auto first =
        static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), zoom.t0 - 1e-9) - t.begin());
    const auto last =
        static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), zoom.t1 + 1e-9) - t.begin());
    zoomed = plot_rows(t, ys, first, last, kZoomColumns);
  }
  {  // closed before gnuplot reads it
    std::ofstream dat(dir / (f.name + ".dat"));
    dat << "# t_s";
    for (const auto& s : series)
      dat << "," << s.label;
    dat << "\n# index 0: the whole run"
        << (whole.envelope ? " (min/max envelope: two rows per pixel column, each series' "
                             "extremes in the order they occurred)"
                           : "")
        << "\n";
    write_rows(dat, whole);
    if (zoom.shown()) {
      dat << "\n\n# index 1: " << zoom.what << ", " << num(zoom.t0) << " to " << num(zoom.t1)
          << " s" << (zoomed.envelope ? " (min/max envelope)" : "") << "\n";
      write_rows(dat, zoomed);
    }
  }
  const Clip clip = start_clip(t, series, zoom.event_s);
  if (clip.top || clip.bottom)
    f.caption += "; the start (" + num(clip.extreme) + " " + unit + " at t = " + num(clip.at_s) +
                 " s) is clipped, its extreme marked, so that it does not flatten the rest";
  if (whole.envelope)
    f.caption += "; the whole run drawn from its min/max envelope (" +
                 std::to_string(kEnvelopeColumns) + " columns of " +
                 std::to_string(t.size() / kEnvelopeColumns) + "+ samples)";
  const auto plot = [&](int index) {
    std::ostringstream p;
    p << "plot ";
    for (std::size_t i = 0; i < series.size(); ++i) {
      const auto& s = series[i];
      p << (i ? ", \\\n     " : "") << "'" << f.name << ".dat' index " << index
        << " using 1:" << i + 2 << " with lines lw " << (whole.envelope && index == 0 ? "1" : "1.5")
        << " "
        << (s.baseline ? "dt 2 lc rgb '#555555'" : "dt 1 lc rgb '" + gnuplot::colour(i) + "'")
        << " title " << quote(s.label);
    }
    p << "\n";
    return p.str();
  };
  // the whole run on the left, the zoom on the right; the legend below both, outside the data
  const double split = zoom.shown() ? 0.64 : 1.0;
  std::ostringstream gp;
  gp << "set datafile separator ','\nset grid\nset multiplot title " << quote(f.title) << "\n"
     << "set key horizontal center at screen 0.5, screen 0.035 samplen 2\n"
     << "set tmargin at screen 0.88\nset bmargin at screen 0.2\n"
     << "set ylabel " << quote(ylabel) << "\n";
  if (clip.top || clip.bottom) {
    gp << "set yrange [" << clip.lo << ":" << clip.hi << "]\n";
    const bool up = clip.extreme_on_top;
    gp << "set label 1 "
       << quote("off scale: " + num(clip.extreme) + " " + unit + " at t = " + num(clip.at_s) + " s")
       << " at graph 0.03, graph " << (up ? "0.93" : "0.07") << " left front\n"
       << "set arrow 1 from graph 0.02, graph " << (up ? "0.84" : "0.16")
       << " to graph 0.02, graph " << (up ? "0.99" : "0.01") << " head filled front\n";
  }
  gp << "set lmargin at screen 0.08\nset rmargin at screen " << split - 0.015 << "\n"
     << "set xlabel 't [s]'\nset xrange [" << t.front() << ":" << t.back() << "]\n"
     << plot(0);
  if (zoom.shown()) {
    gp << "unset label 1\nunset arrow 1\nunset ylabel\nset key off\n"
       << "set lmargin at screen " << split + 0.05 << "\nset rmargin at screen 0.98\n"
       << "set xlabel " << quote("t [s]: " + zoom.what) << "\nset xrange [" << zoom.t0 << ":"
       << zoom.t1 << "]\n"
       << plot(1);
    f.caption += "; right: " + zoom.what;
  }
  gp << "unset multiplot\nunset label\nunset arrow\nset autoscale\nset key default\n";
  return gnuplot::run(dir, f, terminal_block(f.name, gp.str(), 1000, 440));
}

}  // namespace

std::vector<Figure> membership_figures(const fuzzy::Fis& fis, const std::string& dir_s,
                                       const std::string& prefix, const VariableAxes& axes) {
  const fs::path dir(dir_s);
  fs::create_directories(dir);
  std::vector<Figure> figs;
  const auto one = [&](const fuzzy::Variable& v, const std::string& kind, std::size_t index,
                       const VariableAxis& ax) {
    Figure f;
    f.name = prefix + "mf_" + kind + std::to_string(index + 1);
    f.title = "Membership functions of " + v.name;
    const double lo = v.min / ax.scale, hi = v.max / ax.scale;
    f.caption = "Fig. 2: the terms of " + kind + " " + std::to_string(index + 1) + " (" + v.name +
                ") over its range [" + shown_number(v.min) + ", " + shown_number(v.max) + "]" +
                (ax.scale != 1 ? ", drawn in " + ax.label : std::string());
    {  // closed before gnuplot reads it
      std::ofstream dat(dir / (f.name + ".dat"));
      dat << "# " << ax.label;
      for (const auto& t : v.terms)
        dat << "," << t.name;
      dat << "\n";
      const int n = 401;
      for (int i = 0; i < n; ++i) {
        const double x = v.min + (v.max - v.min) * i / (n - 1);
        put(dat, x / ax.scale);
        for (const auto& t : v.terms) {
          dat << ",";
          put(dat, fuzzy::is_sugeno_shape(t.shape) ? 0.0 : fuzzy::membership(t, x));
        }
        dat << "\n";
      }
    }
    // the legend beside the plot (never over a curve), the x axis exactly on the range
    std::ostringstream gp;
    gp << "set title " << quote(f.title) << "\nset xlabel " << quote(ax.label)
       << "\nset ylabel 'degree of membership'\nset grid\nset datafile separator ','\n"
       << "set key outside right top vertical title 'terms'\nset yrange [0:1.1]\nset xrange ["
       << shortest_number(std::min(lo, hi)) << ":" << shortest_number(std::max(lo, hi))
       << "]\nset offsets 0, 0, 0, 0\nplot ";
    for (std::size_t k = 0; k < v.terms.size(); ++k)
      gp << (k ? ", \\\n     " : "") << "'" << f.name << ".dat' using 1:" << k + 2
         << " with lines lw 2 lc rgb '" << gnuplot::colour(k) << "' title "
         << quote(v.terms[k].name);
    gp << "\n";
    figs.push_back(gnuplot::run(dir, f, terminal_block(f.name, gp.str())));
  };
  const std::size_t n_in = fis.inputs().size();
  for (std::size_t i = 0; i < n_in; ++i)
    one(fis.inputs()[i], "input", i, axis_of(axes, i, fis.inputs()[i]));
  if (fis.type() == fuzzy::FisType::mamdani)
    for (std::size_t j = 0; j < fis.outputs().size(); ++j)
      one(fis.outputs()[j], "output", j, axis_of(axes, n_in + j, fis.outputs()[j]));
  return figs;
}

std::vector<Figure> surface_figures(const fuzzy::Engine& engine, const std::string& dir,
                                    const std::string& prefix, int grid, const VariableAxes& axes) {
  SurfaceOptions o;
  o.outputs = {0};
  o.grid = grid;
  o.axes = axes;
  return surface_figures(engine, dir, prefix, o);
}

std::vector<Figure> surface_figures(const fuzzy::Engine& engine, const std::string& dir_s,
                                    const std::string& prefix, const SurfaceOptions& opt) {
  const fs::path dir(dir_s);
  fs::create_directories(dir);
  const auto& fis = engine.fis();
  const auto& in = fis.inputs();
  const int grid = opt.grid;
  std::vector<std::size_t> outputs = opt.outputs;
  if (outputs.empty())
    for (std::size_t j = 0; j < fis.outputs().size(); ++j)
      outputs.push_back(j);
  std::vector<double> middle(in.size());
  for (std::size_t k = 0; k < in.size(); ++k)
    middle[k] = 0.5 * (in[k].min + in[k].max);
  for (const auto& [k, v] : opt.hold)
    middle[k] = v;
  std::vector<Figure> figs;
  fuzzy::Workspace ws = engine.make_workspace();
  std::vector<double> x(in.size()), y(fis.outputs().size());
  for (std::size_t out : outputs) {
    const std::string oname = fis.outputs()[out].name;
    const VariableAxis oax = axis_of(opt.axes, in.size() + out, fis.outputs()[out]);
    for (std::size_t a = 0; a < in.size(); ++a) {
      for (std::size_t b = a + 1; b < in.size(); ++b) {
        const VariableAxis ax = axis_of(opt.axes, a, in[a]), bx = axis_of(opt.axes, b, in[b]);
        Figure f;
        f.name = prefix + "surface_" + std::to_string(a + 1) + "_" + std::to_string(b + 1) +
                 (out > 0 ? "_o" + std::to_string(out + 1) : "");
        f.title = oname + " over " + in[a].name + " and " + in[b].name;
        std::string held;
        for (std::size_t k = 0; k < in.size(); ++k) {
          x[k] = middle[k];
          if (k != a && k != b)
            held += (held.empty() ? "" : ", ") + in[k].name + " = " + shown_number(x[k]);
        }
        f.caption = "Fig. 3: control surface (" +
                    std::string(fuzzy::to_string(engine.options().mode)) +
                    " defuzzification) as a contour map, the colour bar in " + oax.label +
                    (held.empty() ? "" : "; held: " + held);
        {  // closed before gnuplot reads it
          std::ofstream dat(dir / (f.name + ".dat"));
          dat << "# " << ax.label << " " << bx.label << " " << oax.label << "\n";
          for (int i = 0; i < grid; ++i) {
            for (int j = 0; j < grid; ++j) {
              x[a] = in[a].min + (in[a].max - in[a].min) * i / (grid - 1);
              x[b] = in[b].min + (in[b].max - in[b].min) * j / (grid - 1);
              engine.evaluate(x, y, ws);
              put(dat, x[a] / ax.scale);
              dat << " ";
              put(dat, x[b] / bx.scale);
              dat << " ";
              put(dat, y[out] / oax.scale);
              dat << "\n";
            }
            dat << "\n";
          }
        }
        const double alo = in[a].min / ax.scale, ahi = in[a].max / ax.scale;
        const double blo = in[b].min / bx.scale, bhi = in[b].max / bx.scale;
        // a filled map (pm3d) with black contour lines over it: levels read off the colour bar
        std::ostringstream body;
        body << "set title " << quote(f.title) << "\nset xlabel " << quote(ax.label)
             << "\nset ylabel " << quote(bx.label) << "\nset cblabel " << quote(oax.label)
             << "\nset xrange [" << shortest_number(std::min(alo, ahi)) << ":"
             << shortest_number(std::max(alo, ahi)) << "]\nset yrange ["
             << shortest_number(std::min(blo, bhi)) << ":" << shortest_number(std::max(blo, bhi))
             << "]\nset view map\nset palette rgb 33,13,10\nset contour base\n"
             << "set cntrparam levels auto 10\nset cntrlabel onecolor\nset key off\n"
             << "splot '" << f.name << ".dat' using 1:2:3 with pm3d nocontours notitle, \\\n"
             << "      '' using 1:2:3 nosurface with lines lc rgb '#222222' notitle\n"
             << "unset contour\n";
        figs.push_back(gnuplot::run(dir, f, terminal_block(f.name, body.str())));
      }
    }
  }
  return figs;
}

ZoomWindow zoom_window(const scenario::Scenario& s) {
  const double duration = s.sim.duration_s;
  double event = 0;
  std::string what = "the first second";
  std::visit(
      [&](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, road::Step> || std::is_same_v<P, road::Ramp>) {
          event = p.start_s;
          if (event > 0) what = "the step (t = " + num(event) + " s)";
        } else if constexpr (std::is_same_v<P, road::Bump> || std::is_same_v<P, road::Pothole> ||
                             std::is_same_v<P, road::SpeedBump>) {
          event = p.speed_m_per_s > 0 ? p.start_m / p.speed_m_per_s : 0;
          const char* kind = std::is_same_v<P, road::Bump>      ? "the bump"
                             : std::is_same_v<P, road::Pothole> ? "the pothole"
                                                                : "the speed bump";
          what = std::string(kind) + " (from t = " + num(event) + " s)";
        }
      },
      s.road);
  ZoomWindow z;
  z.t0 = std::max(0.0, event - 0.1);
  z.t1 = std::min(duration, z.t0 + 1.0 + (event > 0 ? 0.1 : 0.0));
  z.what = what;
  z.event_s = event;
  if (duration < 1.5 * (z.t1 - z.t0) || z.t1 <= z.t0) z.t0 = z.t1 = 0;  // the zoom is the run
  return z;
}

std::vector<Figure> study_figures(const StudyResult& r, const std::string& dir_s) {
  const fs::path dir(dir_s);
  fs::create_directories(dir);
  std::vector<Figure> figs;
  const SystemResult* base = r.baseline >= 0 ? &r.systems[r.baseline] : nullptr;
  const model::Plant& plant = *r.plant;
  const auto& info = plant.signals();
  const auto& t = r.systems.front().trace.t_s();
  const ZoomWindow zoom = zoom_window(r.scenario);
  const bool one_corner = plant.corners().size() == 1;
  for (std::size_t index = 0; index < r.systems.size(); ++index) {
    const SystemResult& s = r.systems[index];
    if (&s == base) continue;
    for (const model::Corner& c : plant.corners()) {
      struct Sig {
        const char* key;
        std::size_t signal;
      };
      const Sig sigs[] = {
          {"deflection", c.deflection}, {"velocity", c.velocity}, {"acceleration", c.acceleration}};
      // the paper's names for the quarter car: deflection x1 - x2, ...
      const char* paper_labels[] = {"deflection x1 - x2", "velocity v1 - v2",
                                    "acceleration a1 - a2"};
      for (std::size_t k = 0; k < 3; ++k) {
        const Sig& g = sigs[k];
        const model::SignalInfo& si = info[g.signal];
        const std::string label = one_corner ? paper_labels[k] : si.label;
        Figure f;
        f.name = s.name + "_" + c.prefix + g.key;
        f.title = label + " with (-) and without (- -) the " + s.name + " controller";
        f.caption = one_corner ? "As the paper's Figs. 5-7 (fuzzy) and 9-11 (PID): " + label +
                                     " [" + si.unit + "]"
                               : "The " + label + " [" + si.unit + "] at the " + c.actuator +
                                     " axle, against the baseline";
        std::vector<TimeSeries> series = {{s.name, &s.trace[si.name], false, index}};
        if (base) series.push_back({base->name, &base->trace[si.name], true, 0});
        figs.push_back(
            time_history(dir, f, t, series, label + " [" + si.unit + "]", si.unit, zoom));
      }
      Figure f;
      f.name = s.name + "_" + c.prefix + "force";
      f.title = "Actuator force of the " + s.name + " controller" +
                (one_corner ? "" : " at the " + c.actuator + " axle");
      f.caption = one_corner ? "As the paper's Fig. 8: the force u [N] the actuator applies"
                             : "The force u [N] the " + c.actuator + " actuator applies";
      std::vector<TimeSeries> force = {{s.name, &s.trace[info[c.force].name], false, index}};
      if (s.trace.has(c.prefix + "demand_N")) {  // a real actuator: against what was asked
        force.front().label = s.name + " delivered";
        force.push_back({s.name + " demanded", &s.trace[c.prefix + "demand_N"], true, 0});
        f.title += ": demanded (- -) and delivered (-)";
        f.caption += "; dashed, the force the controller demanded of the " +
                     to_string(r.scenario.actuator.kind) + " actuator";
      }
      figs.push_back(time_history(dir, f, t, force, "u [N]", "N", zoom));
    }
  }
  // every system on one figure: the floor, and pitch and cargo where the plant has them
  struct Overlay {
    std::string name, column, title, caption;
  };
  std::vector<Overlay> overlays;
  const model::SignalInfo& floor = info[plant.floor_acceleration()];
  overlays.push_back({one_corner ? "body_acceleration" : "floor_acceleration", floor.name,
                      one_corner ? "Body (load floor) acceleration" : "Load floor acceleration",
                      "Beyond the paper: what the cargo feels, every system (baseline dashed)"});
  if (plant.signal_index("pitch_rad") < info.size())
    overlays.push_back({"pitch", "pitch_rad", "Body pitch", "Pitch [rad], nose up positive"});
  if (plant.cargo().present) {
    overlays.push_back({"cargo_acceleration", info[plant.cargo().acceleration].name,
                        "Cargo acceleration", "The goods' own acceleration, on their packaging"});
    if (!plant.cargo().restrained)
      overlays.push_back({"cargo_gap", info[plant.cargo().gap].name,
                          "Cargo gap above its packaging",
                          "Unrestrained cargo: how high it flies off its packaging [m]"});
  }
  for (const Overlay& o : overlays) {
    Figure f;
    f.name = o.name;
    f.title = o.title;
    f.caption = o.caption;
    const model::SignalInfo& si = info[plant.signal_index(o.column)];
    std::vector<TimeSeries> series;
    for (std::size_t i = 0; i < r.systems.size(); ++i)
      series.push_back(
          {r.systems[i].name, &r.systems[i].trace[o.column], &r.systems[i] == base, i});
    figs.push_back(time_history(dir, f, t, series, si.label + " [" + si.unit + "]", si.unit, zoom));
  }
  return figs;
}

}  // namespace ridelab::report
