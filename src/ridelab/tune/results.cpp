// The finished run's files: best.toml, comparison.csv, the sorted logs, pareto.csv.
#include "ridelab/tune/tune.hpp"

#include "ridelab/model/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"

#include "ridelab/tune/detail.hpp"

namespace ridelab::tune {
namespace fs = std::filesystem;
using namespace detail;

void write_tune_results(const TuneSpec& t, const TuneResult& r, const std::string& folder) {
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream f(fs::path(folder) / name, std::ios::binary);
    f << text;
    if (!f.flush()) throw std::runtime_error(folder + "/" + name + ": cannot write");
  };
  // the finished run's state: --resume (with more --generations) continues from it
  std::vector<Evaluation> log = r.optimum.log;
  std::sort(log.begin(), log.end(), [](const Evaluation& a, const Evaluation& b) {
    if (a.generation != b.generation) return a.generation < b.generation;
    if (a.x != b.x) return a.x < b.x;
    return key_of(a.x) < key_of(b.x);  // 0 and -0
  });
  std::string ev = evaluations_header(t);
  for (const auto& e : log)
    ev += evaluation_row(e);
  std::string h = kHistoryHeader;
  for (const auto& row : r.optimum.history)
    h += history_row(row);
  write("evaluations.csv", ev);
  write("history.csv", h);
  write(kCheckpointFile, checkpoint_text(t, true, static_cast<unsigned>(r.optimum.history.size()),
                                         log.size(), ev.size(), h.size()));

  std::string header = "# ridelab tune: " + t.controller + " in " + t.scenario_path + ", " +
                       to_string(t.options.algorithm) + ", " +
                       std::to_string(t.options.generations) + " generations x " +
                       std::to_string(t.options.population) + " x " +
                       std::to_string(r.optimum.islands) + " islands, seed " +
                       std::to_string(t.options.seed) + "\n# objective:";
  for (const auto& o : t.objectives)
    header += " " + o.text() + ";";
  header += r.feasible() ? "\n# tuned:" : "\n# the best point found:";
  for (const auto& o : r.best)
    header += " " + o.key + " = " + o.value + ";";
  if (!r.feasible()) {
    header += "\n# NOT A TUNED RESULT: no feasible point was found; at this point";
    for (const auto& v : r.violations)
      header += " " + v.constraint + " is violated" +
                (std::isnan(v.by) ? std::string(" (no value)")
                                  : " by " + shortest_number(v.by) + " (" + v.metric + " = " +
                                        shortest_number(v.value) + ")") +
                ";";
  }
  // a name and an output folder of its own, so that running it does not overwrite the original
  const std::string tuned_name = scenario::read_scenario(t.scenario_path).name +
                                 (r.feasible() ? "-tuned-" : "-infeasible-") + t.controller;
  auto with_name = r.best;
  with_name.push_back({"name", "\"" + tuned_name + "\""});
  with_name.push_back({"output.dir", "\"out/" + tuned_name + "\""});
  const std::string best_name = r.feasible() ? "best.toml" : "best-infeasible.toml";
  write(best_name, header + "\n" + scenario::scenario_text(t.scenario_path, with_name));
  if (!r.optimum.pareto.empty()) {
    std::string pc;
    for (const auto& v : t.variables)
      pc += v.key + ",";
    for (std::size_t k = 0; k < t.objectives.size(); ++k)
      pc += "objective_" + std::to_string(k + 1) + (k + 1 < t.objectives.size() ? "," : "\n");
    for (const auto& [x, f] : r.optimum.pareto) {
      std::string row;
      for (double v : x)
        row += shortest_number(v) + ",";
      for (std::size_t k = 0; k < f.size(); ++k)
        row += shortest_number(f[k]) + (k + 1 < f.size() ? "," : "\n");
      pc += row;
    }
    write("pareto.csv", pc);
  }
  if (!r.feasible()) return;  // a comparison of a point that breaks the constraints says nothing
  const std::string best_path = (fs::path(folder) / best_name).string();
  const scenario::Scenario best = scenario::read_scenario(best_path);
  // a FIS controller's tuned FIS, its warps and scales folded in, in physical units: what
  // MATLAB's or Octave's evalfis gives the controller's output for the raw signals
  const scenario::ControllerSpec& tuned = tuned_controller(best, t.controller, t.options.spelling);
  switch (tuned.kind()) {
    case scenario::ControllerKind::fuzzy:
    case scenario::ControllerKind::blend:
    case scenario::ControllerKind::fuzzy_c:
    case scenario::ControllerKind::fuzzy_pid:
      try {
        write("best_" + t.controller + ".fis", fuzzy::write_fis(scenario::physical_fis(tuned).fis));
      } catch (const std::invalid_argument&) {
        // a fuzzy_pid whose schedule moves no gain: it has no FIS in the gains' units
      }
      break;
    default:
      break;
  }
  // the tuned scenario's controllers on three roads
  struct RoadCase {
    std::string name;
    road::Profile road;
    double duration_s;
  };
  road::Iso8608Spec iso;
  iso.road_class = 'C';
  iso.seed = 20261213;  // not the tuning road of data/tune.toml (seed 8608): out of sample
  iso.length_m = 20.0 * 20 + 10;
  const std::vector<RoadCase> roads = {
      {"paper_step", road::Step{-0.1, 0}, 5.0},
      {"bump_0.1m", road::Bump{0.1, 2.0, 5.0, 10.0}, 5.0},
      {"iso_c_72kmh", road::Iso8608Road{20.0, std::make_shared<const road::Iso8608Profile>(iso)},
       20.0}};
  std::string c = "road,controller";
  const auto names = evaluation::metric_names(*model::make_plant(best.vehicle));
  for (const auto& n : names)
    c += "," + n;
  c += "\n";
  for (const auto& rc : roads) {
    scenario::Scenario s = best;
    s.road = rc.road;
    s.sim.duration_s = rc.duration_s;
    for (const auto& spec : s.controllers) {
      c += rc.name + "," + spec.name;
      try {
        const auto m = run_metrics(s, spec);
        for (const auto& n : names)
          c += "," + shortest_number(m.at(n));
      } catch (const sim::SimulationError&) {
        for (std::size_t k = 0; k < names.size(); ++k)
          c += ",";
      }
      c += "\n";
    }
  }
  write("comparison.csv", c);
}

}  // namespace ridelab::tune
