// `ridelab frontier`: the H2-optimal comfort-travel trade-off of a scenario, with its passive
// car, the best passive damping and every controller of the scenario on the same axes.
#include <cstdio>
#include <iostream>
#include <memory>

#include "ridelab/analysis/frontier.hpp"
#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/control/h2.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/model/mechanical_plant.hpp"
#include "ridelab/report/frontier.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/report/terminal.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::cli {
namespace {

struct FrontierArgs {
  std::string scenario, out, signal;
  double r_force = 0, precision = 3;
  bool no_figures = false, force = false;
};

int bad(const std::string& msg) {
  std::cerr << "ridelab: error: " << msg << "\n";
  return kExitBadInput;
}

// The plant's signals that can be the comfort signal (an acceleration without a direct road
// term), for the message about one that cannot.
std::string comfort_signals(const model::MechanicalPlant& plant) {
  std::string list;
  for (const auto& info : plant.signals()) {
    if (info.unit != "m/s^2") continue;
    try {
      (void)control::h2::design_model(plant, {info.name, false, 0});
      list += (list.empty() ? "" : ", ") + info.name;
    } catch (const std::invalid_argument&) {
    }
  }
  return list;
}

int run_frontier(const FrontierArgs& a) {
  const scenario::Scenario s = scenario::read_scenario(a.scenario);
  analysis::check_frontier_scenario(s);  // ScenarioError naming road.kind, vehicle.cargo...
  analysis::FrontierOptions o;
  o.signal = a.signal;
  o.r_force = a.r_force;
  try {
    o.validate();
  } catch (const FieldError& e) {
    return bad("--r-force: " + e.message());
  }
  analysis::PlacementOptions placement;
  placement.precision_pp = a.precision;
  try {
    placement.validate();
  } catch (const FieldError& e) {
    return bad("--precision: " + e.message());
  }
  {
    const auto plant = model::make_plant(s.vehicle);
    const auto& mp = dynamic_cast<const model::MechanicalPlant&>(*plant);
    try {
      (void)control::h2::design_model(mp, {a.signal, true, o.road_leak_hz});
    } catch (const std::invalid_argument& e) {
      return bad("--signal: " + std::string(e.what()) +
                 " (the signals it can be: " + comfort_signals(mp) + ")");
    }
  }
  std::string out = a.out.empty() ? "out/" + s.name + "-frontier" : a.out;
  while (out.size() > 1 && out.back() == '/')
    out.pop_back();
  // checked before any work: refused and unwritable paths cost nothing
  report::OutputFolder folder(out, scenario::input_files(s), a.force, "frontier", as_option);
  ProgressLine line;
  bool shown = false;
  const auto progress = [&](std::size_t i, const std::string& name) {
    if (line.elapsed_s() < 1) return;
    shown = true;
    char buf[200];
    std::snprintf(buf, sizeof buf, "frontier: placing controller %zu/%zu (%s), %.1f s", i + 1,
                  s.controllers.size(), name.c_str(), line.elapsed_s());
    line.show(buf, false);
  };
  report::FrontierStudy st;
  try {
    st = report::frontier_study(s, o, progress, placement);
  } catch (const std::invalid_argument& e) {
    return bad(a.scenario + ": " + e.what());
  }
  if (shown)
    line.show("frontier: " + std::to_string(s.controllers.size()) + " controllers placed", true);
  const auto missing = report::write_frontier(st, folder.path(), !a.no_figures);
  throw_if_interrupted();  // all or nothing
  const std::string warning = folder.commit();
  std::cout << "ridelab frontier: " << s.name << " (" << a.scenario << ")\n\n"
            << report::wrap_lines(report::frontier_text(st)) << "\nwrote " << out
            << "/ (frontier.csv, "
            << "controllers.csv, passive_damping.csv, frontier.json"
            << (a.no_figures ? "" : ", figures/frontier.svg") << ")\n";
  for (const auto& m : missing)
    std::cerr << "ridelab: figure not drawn: " << m << "\n";
  if (!warning.empty()) std::cerr << "ridelab: warning: " << warning << "\n";
  return kExitOk;
}

}  // namespace

void add_frontier_commands(CLI::App& app, std::function<int()>& run) {
  auto a = std::make_shared<FrontierArgs>();
  CLI::App* c = app.add_subcommand(
      "frontier",
      "The H2-optimal trade-off between comfort (a_w) and RMS suspension travel, with the RMS "
      "tyre spring load at most the passive car's, for a linear vehicle on an ISO 8608 road "
      "(exact covariances of full-state LQR designs); the passive car, its best damping and "
      "every controller of the scenario on the same axes: exact for linear controllers on an "
      "ideal actuator, else the mean over road samples with its 95% interval "
      "(docs/frontier.md)");
  c->add_option("scenario", a->scenario, "Scenario file (.toml) with an iso8608 road")->required();
  c->add_option("--out", a->out, "Output folder (default: out/<name>-frontier)");
  c->add_option("--signal", a->signal,
                "The comfort signal whose a_w is minimised (default: the plant's floor "
                "acceleration; cargo_accel_m_s2 for the goods)");
  c->add_option("--r-force", a->r_force,
                "The force penalty [(m/s^2)^2/N^2] (default 0: (0.1 / total mass)^2)");
  c->add_option("--precision", a->precision,
                "The 95% half-width asked of each simulated controller's excess, in percentage "
                "points (default 3): road samples are added until it is met (linear controllers "
                "on an ideal actuator are exact)");
  c->add_flag("--no-figures", a->no_figures, "Write the tables only (no gnuplot)");
  add_force_flag(c, a->force);
  c->callback([&run, a] { run = [a] { return run_frontier(*a); }; });
}

}  // namespace ridelab::cli
