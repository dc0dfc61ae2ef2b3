// `ridelab tune` on a fuzzy controller writes best_NAME.fis: the tuned FIS with its warps and
// scales folded in, in physical units. Evaluated on the raw signals of the tuned run, it gives the
// controller's force (the controller as the tuned scenario builds it, sample by sample).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/scenario/run.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/tune/tune.hpp"
#include "support/paths.hpp"

namespace ridelab::tune {
namespace {

TEST(TuneFis, BestFisOnTheRawSignalsGivesTheControllersForce) {
  TuneSpec t;
  t.scenario_path = test::source_path("data/paper.toml");
  t.controller = "fuzzy";
  t.variables = {parse_variable("input_scale.0=0.5:2"), parse_variable("input_scale.2=0.2:3"),
                 parse_variable("output_scale=0.5:2"), parse_variable("mf_warp.deflection=0.5:2"),
                 parse_variable("mf_warp.velocity=0.5:2")};
  t.objectives.emplace_back("aw");
  t.options.algorithm = Algorithm::pso;
  t.options.generations = 2;
  t.options.population = 6;
  t.options.seed = 3;
  t.options.threads = 1;
  const TuneResult r = run_tune(t);
  ASSERT_TRUE(r.feasible());
  for (double x : r.optimum.x)
    EXPECT_NE(x, 1.0);  // every scale and warp moved: the folding has something to do
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_tune_fis_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_tune_results(t, r, dir.string());
  const scenario::Scenario best = scenario::read_scenario((dir / "best.toml").string());
  const scenario::ControllerSpec* spec = nullptr;
  for (const auto& c : best.controllers)
    if (c.name == "fuzzy") spec = &c;
  ASSERT_NE(spec, nullptr);
  const auto& fs = std::get<scenario::FuzzySpec>(spec->params);
  const fuzzy::Engine folded(fuzzy::read_fis_file((dir / "best_fuzzy.fis").string()), fs.eval);
  // the raw signals of the tuned run: the trace's deflection, velocity and acceleration
  sim::Trace trace;
  scenario::SystemRun run = scenario::prepare_run(best, *spec);
  run.simulate_into(trace, best);
  const auto d = trace["deflection_m"], v = trace["velocity_m_s"], a = trace["acceleration_m_s2"];
  const auto controller = scenario::make_controller(*spec);
  fuzzy::Workspace ws = folded.make_workspace();
  const auto& out = folded.fis().outputs()[0];
  const double range = out.max - out.min;
  double worst = 0;
  std::size_t nonzero = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    control::Measurement m;
    m.t_s = 1e-3 * static_cast<double>(k);
    m.deflection_m = d[k];
    m.velocity_m_per_s = v[k];
    m.acceleration_m_per_s2 = a[k];
    const double force = controller->force_N(m, 1e-3);
    double in[3] = {d[k], v[k], a[k]}, y[1];
    folded.evaluate(in, y, ws);
    worst = std::max(worst, std::fabs(y[0] - force));
    nonzero += force != 0;
  }
  EXPECT_LE(worst, 1e-9 * range) << "of the output range " << range << " N";
  EXPECT_GT(nonzero, d.size() / 2);
  RecordProperty("worst_N", std::to_string(worst));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridelab::tune
