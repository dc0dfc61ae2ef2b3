// Tuning against the frontier: aw_excess_percent (ridelab frontier's measure) as an objective.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ridelab/analysis/frontier.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/tune/tune.hpp"
#include "support/paths.hpp"

namespace {
using namespace ridelab;
using namespace ridelab::tune;

TEST(TuneFrontier, RunMetricsPlaceTheControllerAgainstTheFrontier) {
  const scenario::Scenario s = scenario::read_scenario(test::source_path("data/tune.toml"));
  const analysis::Frontier f = analysis::frontier(s.vehicle, analysis::road_velocity_intensity(s));
  const auto& passive = s.controllers.front();
  ASSERT_EQ(passive.name, "passive");
  const auto without = run_metrics(s, passive);
  EXPECT_EQ(without.count("aw_excess_percent"), 0u);
  const analysis::Placement placement(s, f, tune_placement_options());
  const auto m = run_metrics(s, passive, &placement);
  // the passive car is placed exactly: the frontier's own exact passive point, whatever the
  // scenario's road sample (its 20 s run gave +283% when one road sample was the measure)
  ASSERT_TRUE(std::isfinite(m.at("aw_excess_percent")));
  EXPECT_NEAR(
      m.at("aw_excess_percent"),
      100 * (f.passive.aw_m_s2 / analysis::aw_at_travel(f.points, f.passive.travel_rms_m) - 1),
      1e-6);
  EXPECT_NEAR(m.at("aw_frontier_at_travel_m_s2"),
              analysis::aw_at_travel(f.points, f.passive.travel_rms_m), 1e-12);
  // a fuzzy controller is simulated on the placement's road samples: the number ridelab
  // frontier's placement gives it, to the bit (one truth; the passive samples already cached
  // in one placement and not in the other)
  const auto* fuzzy = &s.controllers.back();
  const auto a = run_metrics(s, *fuzzy, &placement);
  EXPECT_TRUE(std::isfinite(a.at("aw_excess_percent"))) << fuzzy->name;
  const auto placed = analysis::Placement(s, f).place(*fuzzy);
  EXPECT_EQ(placed.method, "simulated");
  EXPECT_EQ(a.at("aw_excess_percent"), placed.aw_excess_percent);
}

TEST(TuneFrontier, TheExcessIsAnObjectiveThatImproves) {
  TuneSpec t;
  t.scenario_path = test::source_path("data/tune.toml");
  t.controller = "pid_paper";
  t.variables = {parse_variable("kd=0:8000")};
  t.objectives.emplace_back("aw_excess_percent");
  t.options.algorithm = Algorithm::pso;
  t.options.generations = 2;
  t.options.population = 4;
  t.options.seed = 3;
  t.options.threads = 1;
  const TuneResult r = run_tune(t);
  EXPECT_LT(r.best_metrics.at("aw_excess_percent"), r.start_metrics.at("aw_excess_percent"));
  EXPECT_NEAR(r.best_metrics.at("aw_excess_percent"), r.optimum.f[0], 1e-9);
}

TEST(TuneFrontier, ARoadWithoutAFrontierIsRefusedWithTheReason) {
  TuneSpec t;
  t.scenario_path = test::source_path("data/paper.toml");  // a step road
  t.controller = "pid";
  t.variables = {parse_variable("kd=0:8000")};
  t.objectives.emplace_back("aw_excess_percent");
  t.options.generations = 1;
  t.options.population = 4;
  t.options.threads = 1;
  try {
    (void)run_tune(t);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("road.kind"), std::string::npos) << e.what();
  }
}

}  // namespace
