#include "ridelab/report/frontier.hpp"

#include "ridelab/text.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/gnuplot.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/road/iso8608.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;
namespace {

std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string damping_text(const std::vector<double>& d) {
  std::string s;
  for (std::size_t i = 0; i < d.size(); ++i)
    s += (i ? " / " : "") + fixed(d[i], 0);
  return s + " N s/m";
}

nlohmann::ordered_json passive_json(const analysis::PassivePoint& p) {
  nlohmann::ordered_json j;
  j["damping_scale"] = p.damping_scale;
  j["damping_N_s_per_m"] = p.damping_N_s_per_m;
  j["travel_rms_m"] = p.travel_rms_m;
  j["aw_m_s2"] = p.aw_m_s2;
  j["tyre_load_rms_fraction"] = p.tyre_load_rms_fraction;
  j["accel_rms_m_s2"] = p.accel_rms_m_s2;
  return j;
}

nlohmann::ordered_json point_json(const analysis::FrontierPoint& p) {
  nlohmann::ordered_json j;
  j["travel_rms_m"] = p.travel_rms_m;
  j["aw_m_s2"] = p.aw_m_s2;
  j["tyre_load_rms_fraction"] = p.tyre_load_rms_fraction;
  j["force_rms_N"] = p.force_rms_N;
  j["accel_rms_m_s2"] = p.accel_rms_m_s2;
  return j;
}

std::string corner_columns(const FrontierStudy& st) {
  const std::size_t n = st.frontier.passive.damping_N_s_per_m.size();
  if (n == 1) return "damping_N_s_per_m";
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    s += (i ? "," : "") +
         std::string(i == 0   ? "front"
                     : i == 1 ? "rear"
                              : "corner" + std::to_string(i)) +
         "_damping_N_s_per_m";
  return s;
}

std::vector<std::string> general_notes(const scenario::Scenario& s, const FrontierStudy& st) {
  std::vector<std::string> n;
  n.push_back(
      "tyre load: the RMS tyre SPRING force k_t (z_r - z_w) over the static load, for the "
      "frontier, the passive car and the simulated controllers alike; with tyre damping the "
      "dynamic tyre load holds c_t times the road velocity, white noise of infinite variance "
      "under a white road velocity (controllers.csv also gives the simulated dynamic load)");
  n.push_back(
      "force penalty: every design minimises a_w^2 + q_travel travel^2 + q_tyre "
      "tyre_deflection^2 + r_force u^2 with r_force = " +
      shown_number(st.frontier.r_force) +
      " (m/s^2)^2/N^2; without one the Wk-weighted optimum is degenerate (acceleration moved to "
      "frequencies Wk ignores, with ever larger forces): see force_rms_N and accel_rms_m_s2");
  n.push_back(
      "the frontier is full-state LQR with an ideal actuator and an unlimited white road "
      "velocity, in coordinates relative to the road (no absolute position; one contact) and "
      "continuous time. method \"exact\": a linear controller on an exact ideal actuator, "
      "the sampled loop's exact covariance at the controller rate (zero-order hold, the "
      "controller's own digital filters, each output averaged over the period): the same "
      "whatever the road's seed or length. method \"simulated\": the mean over road samples "
      "with its 95% interval (the scenario's own road sample, band " +
      shown_number(st.n_min) + " - " + shown_number(st.n_max) +
      " cycle/m, is not used: one sample of it is not a measurement)");
  if (!s.actuator.ideal())
    n.push_back("the scenario's actuator is not ideal: the frontier assumes an ideal one");
  if (st.frontier.passive.damping_N_s_per_m.size() > 1)
    n.push_back(
        "several axles: travel and tyre load are the larger axle's; the frontier takes the "
        "contacts as independent white inputs, the simulation meets the front wheel's road at "
        "the rear a wheelbase later");
  n.push_back(
      "ridelab's ISO 8608 roads have waviness 2 (white road velocity); there is no "
      "road.waviness key to set otherwise");
  return n;
}

}  // namespace

FrontierStudy frontier_study(const scenario::Scenario& s, const analysis::FrontierOptions& o,
                             const analysis::ControllerProgress& progress,
                             const analysis::PlacementOptions& placement) {
  analysis::check_frontier_scenario(s);
  FrontierStudy st;
  st.scenario_path = s.path;
  st.scenario_name = s.name;
  st.vehicle = model::kind_name(s.vehicle);
  const auto& iso = std::get<road::Iso8608Road>(s.road);
  st.road_class = iso.profile->spec().road_class;
  st.gd_n0_m3 = road::iso8608_gd_n0(st.road_class);
  st.speed_m_per_s = iso.speed_m_per_s;
  st.n_min = iso.profile->spec().n_min;
  st.n_max = iso.profile->spec().n_max;
  st.frontier = analysis::frontier(s.vehicle, analysis::road_velocity_intensity(s), o);
  st.at_passive_travel =
      analysis::point_at_travel(st.frontier.points, st.frontier.passive.travel_rms_m);
  st.at_optimal_passive_travel =
      analysis::point_at_travel(st.frontier.points, st.frontier.optimal_passive.travel_rms_m);
  analysis::Placement places(s, st.frontier, placement);
  st.settle_s = places.settle_s();
  for (std::size_t i = 0; i < s.controllers.size(); ++i) {
    if (progress) progress(i, s.controllers[i].name);
    st.controllers.push_back(places.place(s.controllers[i]));
  }
  st.notes = st.frontier.notes;
  bool simulated = false;
  for (const auto& c : st.controllers)
    simulated = simulated || c.method == "simulated";
  if (simulated)
    for (const auto& n : places.notes())
      st.notes.push_back(n);
  for (auto& n : general_notes(s, st))
    st.notes.push_back(std::move(n));
  return st;
}

nlohmann::ordered_json frontier_json(const FrontierStudy& st) {
  const analysis::Frontier& f = st.frontier;
  nlohmann::ordered_json j;
  j["scenario"] = st.scenario_path;
  j["name"] = st.scenario_name;
  j["vehicle"] = st.vehicle;
  j["signal"] = f.signal;
  nlohmann::ordered_json road;
  road["kind"] = "iso8608";
  road["class"] = std::string(1, st.road_class);
  road["gd_n0_m3"] = st.gd_n0_m3;
  road["waviness"] = 2;
  road["speed_m_per_s"] = st.speed_m_per_s;
  road["velocity_intensity_m2_s3"] = f.intensity_m2_s3;
  road["intensity_formula"] = "2 pi^2 n0^2 Gd(n0) v, n0 = 0.1 cycle/m (two-sided)";
  j["road"] = road;
  nlohmann::ordered_json design;
  design["cost"] =
      "a_w^2 + q_travel sum travel^2 + q_tyre sum tyre_deflection^2 + r_force "
      "sum u^2 (full-state LQR, Wk filter states, exact Lyapunov covariances)";
  design["q_accel"] = 1;
  design["r_force"] = f.r_force;
  design["tyre_constraint"] = "RMS tyre spring load <= the passive car's";
  design["designs_solved"] = f.designs;
  j["design"] = design;
  j["passive"] = passive_json(f.passive);
  j["optimal_passive"] = passive_json(f.optimal_passive);
  j["frontier_at_passive_travel"] = point_json(st.at_passive_travel);
  j["frontier_at_optimal_passive_travel"] = point_json(st.at_optimal_passive_travel);
  j["small_force_penalty_factor"] = analysis::kSmallPenaltyFactor;
  j["small_force_penalty_at_passive_travel"] = point_json(f.small_penalty_at_passive_travel);
  j["frontier_points"] = f.points.size();
  if (!f.points.empty())
    j["frontier_travel_range_m"] = {f.points.front().travel_rms_m, f.points.back().travel_rms_m};
  j["settle_s"] = st.settle_s;
  nlohmann::ordered_json cs = nlohmann::ordered_json::array();
  for (const auto& c : st.controllers) {
    nlohmann::ordered_json o;
    o["controller"] = c.name;
    o["method"] = c.method;
    o["seeds"] = c.seeds;
    o["sample_duration_s"] = c.sample_duration_s;
    o["travel_rms_m"] = c.rms.travel_rms_m;
    o["travel_ci95_m"] = c.travel.ci95;
    o["aw_m_s2"] = c.rms.aw_m_s2;
    o["aw_ci95_m_s2"] = c.aw.ci95;
    o["tyre_load_rms_fraction"] = c.rms.tyre_load_rms_fraction;
    o["tyre_load_is_spring_force"] = c.rms.tyre_spring;
    o["tyre_load_dynamic_rms_fraction"] = c.rms.tyre_load_dynamic_rms_fraction;
    o["accel_rms_m_s2"] = c.rms.accel_rms_m_s2;
    o["force_rms_N"] = c.rms.force_rms_N;
    o["aw_frontier_at_travel_m_s2"] = c.aw_frontier_at_travel_m_s2;
    o["aw_excess_percent"] = c.aw_excess_percent;
    o["aw_excess_ci95_percent"] = c.excess_percent.ci95;
    o["aw_excess_ci95_without_control_variate_percent"] = c.excess_ci95_plain;
    o["force_frontier_at_travel_N"] = c.force_frontier_at_travel_N;
    if (!c.note.empty()) o["note"] = c.note;
    cs.push_back(o);
  }
  j["controllers"] = cs;
  j["notes"] = st.notes;
  return j;
}

namespace {

// The controllers' numbers beside their markers, each put where it overlaps no number placed
// before it and no marker: candidates around the marker tried in turn, in pixels of the plot
// area (the 1200 x 620 canvas, the plot between its margins; log axes lx0..lx1, ly0..ly1),
// then written as labels at data coordinates.
std::string number_labels(const FrontierStudy& st, double lx0, double lx1, double ly0, double ly1) {
  constexpr double W = 1200 * 0.68 - 80, H = 620 - 95, ch_w = 7.5, ch_h = 12;
  struct Box {
    double x0, y0, x1, y1;
    bool hits(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  };
  std::vector<Box> taken;
  std::vector<std::pair<double, double>> at;  // the markers, in pixels (y up)
  for (const auto& c : st.controllers) {
    const double u = (std::log(c.rms.travel_rms_m * 1e3) - lx0) / (lx1 - lx0) * W;
    const double v = (std::log(c.rms.aw_m_s2) - ly0) / (ly1 - ly0) * H;
    at.emplace_back(u, v);
    if (std::isfinite(u) && std::isfinite(v)) taken.push_back({u - 4, v - 4, u + 4, v + 4});
  }
  std::ostringstream o;
  for (std::size_t i = 0; i < st.controllers.size(); ++i) {
    const auto [u, v] = at[i];
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    const std::string text = std::to_string(i + 1);
    const double w = ch_w * static_cast<double>(text.size()), h = ch_h;
    // right, left, above, below, then the diagonals, then further out
    const double d = 6;
    const std::pair<double, double> offsets[] = {
        {d, -h / 2},     {-d - w, -h / 2},     {-w / 2, d},         {-w / 2, -d - h},
        {d, d},          {-d - w, d},          {d, -d - h},         {-d - w, -d - h},
        {3 * d, -h / 2}, {-3 * d - w, -h / 2}, {-w / 2, 3 * d},     {-w / 2, -3 * d - h},
        {3 * d, 3 * d},  {-3 * d - w, 3 * d},  {3 * d, -3 * d - h}, {-3 * d - w, -3 * d - h},
        {6 * d, -h / 2}, {-6 * d - w, -h / 2}, {-w / 2, 6 * d},     {-w / 2, -6 * d - h}};
    Box chosen{u + offsets[0].first, v + offsets[0].second, u + offsets[0].first + w,
               v + offsets[0].second + h};
    for (const auto& [dx, dy] : offsets) {
      const Box b{u + dx, v + dy, u + dx + w, v + dy + h};
      bool free = true;
      for (const Box& t : taken)
        free = free && !b.hits(t);
      if (free) {
        chosen = b;
        break;
      }
    }
    taken.push_back(chosen);
    // the box's lower left corner in data coordinates (gnuplot puts a left-aligned label's
    // baseline at `at`; the text's centre is about a third of its height above it)
    const double x = std::exp(lx0 + chosen.x0 / W * (lx1 - lx0));
    const double y = std::exp(ly0 + (chosen.y0 + h / 3) / H * (ly1 - ly0));
    o << "set label " << 2000 + i << " '" << text << "' at " << csv_number(x) << ","
      << csv_number(y) << " left font ',9' front\n";
  }
  return o.str();
}

}  // namespace

std::vector<std::string> write_frontier(const FrontierStudy& st, const std::string& folder,
                                        bool figures) {
  const fs::path dir(folder);
  fs::create_directories(dir);
  const analysis::Frontier& f = st.frontier;
  {
    std::string t =
        "travel_rms_m,aw_m_s2,tyre_load_rms_fraction,force_rms_N,accel_rms_m_s2,q_travel,q_tyre\n";
    for (const auto& p : f.points)
      t += csv_number(p.travel_rms_m) + "," + csv_number(p.aw_m_s2) + "," +
           csv_number(p.tyre_load_rms_fraction) + "," + csv_number(p.force_rms_N) + "," +
           csv_number(p.accel_rms_m_s2) + "," + csv_number(p.q_travel) + "," +
           csv_number(p.q_tyre) + "\n";
    write_file(dir / "frontier.csv", t);
  }
  {
    std::string t =
        "controller,travel_rms_m,aw_m_s2,tyre_load_rms_fraction,aw_frontier_at_travel_m_s2,"
        "aw_excess_percent,accel_rms_m_s2,force_rms_N,tyre_load_dynamic_rms_fraction,"
        "force_frontier_at_travel_N,note,method,seeds,travel_ci95_m,aw_ci95_m_s2,"
        "aw_excess_ci95_percent,aw_excess_ci95_without_control_variate_percent\n";
    for (const auto& c : st.controllers)
      t += csv_field(c.name) + "," + csv_number(c.rms.travel_rms_m) + "," +
           csv_number(c.rms.aw_m_s2) + "," + csv_number(c.rms.tyre_load_rms_fraction) + "," +
           csv_number(c.aw_frontier_at_travel_m_s2) + "," + csv_number(c.aw_excess_percent) + "," +
           csv_number(c.rms.accel_rms_m_s2) + "," + csv_number(c.rms.force_rms_N) + "," +
           csv_number(c.rms.tyre_load_dynamic_rms_fraction) + "," +
           csv_number(c.force_frontier_at_travel_N) + "," + csv_field(c.note) + "," + c.method +
           "," + std::to_string(c.seeds) + "," + csv_number(c.travel.ci95) + "," +
           csv_number(c.aw.ci95) + "," + csv_number(c.excess_percent.ci95) + "," +
           csv_number(c.excess_ci95_plain) + "\n";
    write_file(dir / "controllers.csv", t);
  }
  {
    std::string t = "damping_scale," + corner_columns(st) +
                    ",travel_rms_m,aw_m_s2,tyre_load_rms_fraction,accel_rms_m_s2\n";
    for (const auto& p : f.passive_curve) {
      t += csv_number(p.damping_scale);
      for (double d : p.damping_N_s_per_m)
        t += "," + csv_number(d);
      t += "," + csv_number(p.travel_rms_m) + "," + csv_number(p.aw_m_s2) + "," +
           csv_number(p.tyre_load_rms_fraction) + "," + csv_number(p.accel_rms_m_s2) + "\n";
    }
    write_file(dir / "passive_damping.csv", t);
  }
  write_file(dir / "frontier.json", frontier_json(st).dump(2) + "\n");
  std::vector<std::string> missing;
  if (!figures) return missing;
  const fs::path figdir = dir / "figures";
  fs::create_directories(figdir);
  Figure fig;
  fig.name = "frontier";
  fig.title = "Comfort against suspension travel: " + st.scenario_name;
  fig.caption = "a_w of " + f.signal +
                " against RMS travel: the H2 frontier (tyre spring load <= passive), the passive "
                "car over damping scales, and the scenario's controllers by number (exact, or "
                "simulated with 95% intervals in both axes; the legend beside the plot names "
                "them)";
  {
    std::ostringstream dat;
    dat << "# block 0: frontier travel_mm,aw_m_s2\n";
    for (const auto& p : f.points)
      dat << csv_number(p.travel_rms_m * 1e3) << "," << csv_number(p.aw_m_s2) << "\n";
    dat << "\n\n# block 1: passive over damping scales travel_mm,aw_m_s2\n";
    for (const auto& p : f.passive_curve)
      dat << csv_number(p.travel_rms_m * 1e3) << "," << csv_number(p.aw_m_s2) << "\n";
    // the controllers by number (the legend beside the plot names them): block 2 the exact
    // ones, block 5 the simulated ones with their 95% intervals in both axes
    dat << "\n\n# block 2: controllers placed exactly travel_mm,aw_m_s2,number\n";
    std::size_t shown = 0;
    for (std::size_t i = 0; i < st.controllers.size(); ++i) {
      const auto& c = st.controllers[i];
      if (c.method == "exact" && std::isfinite(c.rms.aw_m_s2) && c.rms.travel_rms_m > 0) {
        dat << csv_number(c.rms.travel_rms_m * 1e3) << "," << csv_number(c.rms.aw_m_s2) << ","
            << i + 1 << "\n";
        ++shown;
      }
    }
    if (shown == 0) dat << "nan,nan,\"\"\n";
    dat << "\n\n# block 3: passive (exact) travel_mm,aw_m_s2,label\n"
        << csv_number(f.passive.travel_rms_m * 1e3) << "," << csv_number(f.passive.aw_m_s2)
        << ",\"passive (exact)\"\n"
        << "\n\n# block 4: optimal passive (exact) travel_mm,aw_m_s2,label\n"
        << csv_number(f.optimal_passive.travel_rms_m * 1e3) << ","
        << csv_number(f.optimal_passive.aw_m_s2) << ","
        << gnuplot::quote("optimal passive " + damping_text(f.optimal_passive.damping_N_s_per_m))
        << "\n";
    dat << "\n\n# block 5: controllers simulated travel_mm,aw_m_s2,travel_ci95_mm,aw_ci95,number\n";
    std::size_t simulated = 0;
    for (std::size_t i = 0; i < st.controllers.size(); ++i) {
      const auto& c = st.controllers[i];
      if (c.method != "exact" && std::isfinite(c.rms.aw_m_s2) && c.rms.travel_rms_m > 0) {
        dat << csv_number(c.rms.travel_rms_m * 1e3) << "," << csv_number(c.rms.aw_m_s2) << ","
            << csv_number(c.travel.ci95 * 1e3) << "," << csv_number(c.aw.ci95) << "," << i + 1
            << "\n";
        ++simulated;
      }
    }
    if (simulated == 0) dat << "nan,nan,nan,nan,0\n";
    write_file(figdir / "frontier.dat", dat.str());
  }
  // the axes span every point drawn, with a margin (log scale)
  double x0 = f.passive.travel_rms_m, x1 = x0, y0 = f.passive.aw_m_s2, y1 = y0;
  const auto span = [&](double x, double y) {
    if (!(x > 0) || !(y > 0) || !std::isfinite(x) || !std::isfinite(y)) return;
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (const auto& p : f.points)
    span(p.travel_rms_m, p.aw_m_s2);
  for (const auto& p : f.passive_curve)
    span(p.travel_rms_m, p.aw_m_s2);
  for (const auto& c : st.controllers)
    span(c.rms.travel_rms_m, c.rms.aw_m_s2);
  // the legend table beside the plot: one line per controller, its number, name, method and
  // excess (no label on the plot but the number, so that none collide)
  std::ostringstream legend;
  const double line_h = std::min(0.045, 0.8 / static_cast<double>(st.controllers.size() + 1));
  legend << "set label 1000 'controllers (excess over the frontier)' at screen 0.70,0.93 left "
            "font ',10' noenhanced\n";
  for (std::size_t i = 0; i < st.controllers.size(); ++i) {
    const auto& c = st.controllers[i];
    std::string text = std::to_string(i + 1) + "  " + c.name + ": ";
    if (std::isnan(c.aw_excess_percent))
      text += "off the frontier";
    else
      text += fixed(c.aw_excess_percent, 1) + "%" +
              (c.method == "exact" ? " (exact)" : " +/- " + fixed(c.excess_percent.ci95, 1));
    legend << "set label " << 1001 + i << " " << gnuplot::quote(text) << " at screen 0.70,"
           << csv_number(0.93 - line_h * static_cast<double>(i + 1)) << " left font ',9' "
           << "noenhanced\n";
  }
  legend << "set label 999 "
         << gnuplot::quote("optimal passive: " + damping_text(f.optimal_passive.damping_N_s_per_m))
         << " at screen 0.70,"
         << csv_number(0.93 - line_h * (static_cast<double>(st.controllers.size()) + 1.5))
         << " left font ',9' noenhanced\n";
  legend << number_labels(st, std::log(x0 * 1e3 / 1.25), std::log(x1 * 1e3 * 1.6),
                          std::log(y0 / 1.5), std::log(y1 * 2.5));
  std::ostringstream gp;
  gp << "set title " << gnuplot::quote(fig.title) << " noenhanced\n"
     << "set rmargin at screen 0.68\n"
     << legend.str() << "set xlabel 'RMS suspension travel [mm]'\n"
     << "set ylabel " << gnuplot::quote("a_w [m/s^2] of " + f.signal) << " noenhanced\n"
     << "set logscale xy\nset grid xtics ytics mxtics mytics\nset key top right\n"
     << "set xrange [" << csv_number(x0 * 1e3 / 1.25) << ":" << csv_number(x1 * 1e3 * 1.6)
     << "]\nset yrange [" << csv_number(y0 / 1.5) << ":" << csv_number(y1 * 2.5) << "]\n"
     << "set datafile separator ','\n"
     << "plot 'frontier.dat' index 0 using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'H2 "
        "frontier (tyre load <= passive)', \\\n"
     << "     'frontier.dat' index 1 using 1:2 with lines lw 2 dt 2 lc rgb '#555555' title "
        "'passive, damping scaled', \\\n"
     << "     'frontier.dat' index 3:4 using 1:2 with points pt 6 ps 1.5 lc rgb '#555555' "
        "title 'passive and optimal passive (exact)', \\\n"

     << "     'frontier.dat' index 2 using 1:2 with points pt 5 ps 1.1 lc rgb '#2ca02c' title "
        "'controllers, exact', \\\n"

     << "     'frontier.dat' index 5 using 1:2:3:4 with xyerrorbars pt 7 ps 0.9 lc rgb '#d62728' "
        "title 'controllers, simulated (95%)'\n";
  const Figure drawn =
      gnuplot::run(figdir, fig, gnuplot::terminal_block(fig.name, gp.str(), 1200, 620));
  if (!drawn.drawn) missing.push_back(fig.name + ": " + drawn.missing_why);
  return missing;
}

std::string frontier_text(const FrontierStudy& st) {
  const analysis::Frontier& f = st.frontier;
  std::ostringstream o;
  o << "road: ISO 8608 class " << st.road_class << " (Gd(n0) " << shown_number(st.gd_n0_m3)
    << " m^3) at " << shown_number(st.speed_m_per_s)
    << " m/s: white road velocity, W = " << shown_number(f.intensity_m2_s3) << " m^2/s^3\n"
    << "comfort: a_w of " << f.signal << " (ISO 2631-1 Wk); force penalty r_force "
    << shown_number(f.r_force) << " (m/s^2)^2/N^2\n\n";
  const auto passive_line = [&](const char* label, const analysis::PassivePoint& p) {
    o << label << damping_text(p.damping_N_s_per_m) << " (x" << fixed(p.damping_scale, 3)
      << "): a_w " << fixed(p.aw_m_s2, 3) << " m/s^2, travel " << fixed(p.travel_rms_m * 1e3, 2)
      << " mm, tyre load " << fixed(p.tyre_load_rms_fraction, 4) << ", RMS accel "
      << fixed(p.accel_rms_m_s2, 3) << " m/s^2\n";
  };
  passive_line("passive (exact):         ", f.passive);
  passive_line("optimal passive (exact): ", f.optimal_passive);
  const auto at_line = [&](const char* label, const analysis::FrontierPoint& p) {
    o << label << fixed(p.travel_rms_m * 1e3, 2) << " mm: a_w " << fixed(p.aw_m_s2, 3)
      << " m/s^2, RMS force " << fixed(p.force_rms_N, 0) << " N, RMS accel "
      << fixed(p.accel_rms_m_s2, 3) << " m/s^2, tyre load " << fixed(p.tyre_load_rms_fraction, 4)
      << "\n";
  };
  at_line("frontier at the passive travel ", st.at_passive_travel);
  at_line("frontier at the optimal passive's travel ", st.at_optimal_passive_travel);
  at_line(("the same at the passive travel with r_force / " +
           shown_number(analysis::kSmallPenaltyFactor) + " (the penalty's price) ")
              .c_str(),
          f.small_penalty_at_passive_travel);
  o << "frontier: " << f.points.size() << " Pareto-optimal designs";
  if (!f.points.empty())
    o << ", travel " << fixed(f.points.front().travel_rms_m * 1e3, 2) << " - "
      << fixed(f.points.back().travel_rms_m * 1e3, 2) << " mm";
  o << " (tyre spring load <= " << fixed(f.passive.tyre_load_rms_fraction, 4) << ")\n\n";

  std::size_t w = 10;
  for (const auto& c : st.controllers)
    w = std::max(w, c.name.size());
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-*s %-9s %10s %8s %9s %12s %16s %9s\n", static_cast<int>(w),
                "controller", "method", "travel_mm", "a_w", "tyre_load", "frontier_a_w",
                "excess_% (95%)", "force_N");
  o << "controllers (exact: the sampled loop's covariances; simulated: road samples, mean and "
       "95% interval):\n"
    << buf;
  for (const auto& c : st.controllers) {
    const std::string excess =
        fixed(c.aw_excess_percent, 1) +
        (c.method == "exact" ? std::string("") : " +/- " + fixed(c.excess_percent.ci95, 1));
    std::snprintf(buf, sizeof buf, "%-*s %-9s %10.2f %8.3f %9.4f %12s %16s %9.0f\n",
                  static_cast<int>(w), c.name.c_str(), c.method.c_str(), c.rms.travel_rms_m * 1e3,
                  c.rms.aw_m_s2, c.rms.tyre_load_rms_fraction,
                  fixed(c.aw_frontier_at_travel_m_s2, 3).c_str(), excess.c_str(),
                  c.rms.force_rms_N);
    o << buf;
  }
  for (const auto& c : st.controllers)
    if (!c.note.empty()) o << "  " << c.name << ": " << c.note << "\n";
  if (!st.notes.empty()) o << "\nnotes:\n";
  for (const auto& n : st.notes)
    o << "- " << n << "\n";
  return o.str();
}

}  // namespace ridelab::report
