// The road's content against what the step and the controller rate resolve (sim/resolution.hpp),
// each kind's highest frequency (road/content.hpp), the refusal at the road's key when a
// scenario is read, and every shipped scenario still accepted without a warning.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/road/content.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/resolution.hpp"
#include "support/paths.hpp"

namespace ridelab {
namespace {
namespace fs = std::filesystem;
using Verdict = sim::RoadResolution::Verdict;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RoadContent, EachKindsHighestFrequency) {
  EXPECT_EQ(road::content(road::Step{}).highest_hz, 0);
  EXPECT_DOUBLE_EQ(road::content(road::Ramp{-0.1, 0, 0.02}).highest_hz, 25);
  EXPECT_DOUBLE_EQ(road::content(road::Bump{0.1, 0.5, 1, 20}).highest_hz, 40);
  EXPECT_DOUBLE_EQ(road::content(road::Pothole{0.05, 0.5, 0.05, 1, 10}).highest_hz, 100);
  EXPECT_DOUBLE_EQ(road::content(road::SpeedBump{0.08, 3, 1, 1, 5}).highest_hz, 2.5);
  EXPECT_DOUBLE_EQ(road::content(road::Sine{0.01, 37, 0}).highest_hz, 37);
  road::Iso8608Spec spec;
  spec.length_m = 100;
  const road::Iso8608Road iso{30, std::make_shared<const road::Iso8608Profile>(spec)};
  EXPECT_DOUBLE_EQ(road::content(iso).highest_hz, 2.83 * 30);
  EXPECT_EQ(road::content(iso).key, "speed_m_per_s");
  // a table: the Nyquist frequency of its median spacing (one close pair does not count)
  road::Table t;
  t.abscissa = {0, 0.01, 0.02, 0.020001, 0.03, 0.04};
  t.height_m = {0, 0, 0.01, 0.01, 0, 0};
  EXPECT_NEAR(road::content(t).highest_hz, 50, 1e-9);
  t.spatial = true;  // x_m rows 0.01 m apart at 10 m/s: 1 ms
  t.speed_m_per_s = 10;
  EXPECT_NEAR(road::content(t).highest_hz, 500, 1e-9);
}

TEST(RoadResolution, TheIssuesSineIsRefusedWithWhatToChange) {
  // 10 kHz at step_s = 1e-4: one RK4 step per period (it reported a 6.5 m deflection)
  sim::SimConfig cfg;  // rk4, 1e-4 s, 1 kHz
  const auto r = sim::road_resolution(road::Sine{0.01, 10000, 0}, cfg);
  EXPECT_EQ(r.verdict, Verdict::unresolved);
  EXPECT_EQ(r.road_key, "frequency_hz");
  EXPECT_DOUBLE_EQ(r.steps_per_period, 1);
  EXPECT_TRUE(has(r.message, "10000 Hz")) << r.message;
  EXPECT_TRUE(has(r.message, "simulation.step_s <= 1.66667e-05")) << r.message;
  EXPECT_TRUE(has(r.message, "road.frequency_hz <= 1666.67")) << r.message;
}

TEST(RoadResolution, TheIssuesIsoRoadIsRefusedAtItsSpeed) {
  // 36000 km/h: n_max 2.83 cycle/m at 10 km/s is 28.3 kHz (it reported a_w 18.7)
  road::Iso8608Spec spec;
  spec.length_m = 100;
  const road::Iso8608Road iso{10000, std::make_shared<const road::Iso8608Profile>(spec)};
  const auto r = sim::road_resolution(iso, sim::SimConfig{});
  EXPECT_EQ(r.verdict, Verdict::unresolved);
  EXPECT_EQ(r.road_key, "speed_m_per_s");
  EXPECT_TRUE(has(r.message, "road.speed_m_per_s <=")) << r.message;
  EXPECT_TRUE(has(r.message, "road.n_max <=")) << r.message;
  // at 72 km/h it is 57 Hz: 177 steps a period, far below the controllers' 500 Hz
  const road::Iso8608Road slow{20, iso.profile};
  const auto ok = sim::road_resolution(slow, sim::SimConfig{});
  EXPECT_EQ(ok.verdict, Verdict::resolved);
  EXPECT_TRUE(ok.warnings.empty());
}

TEST(RoadResolution, TheThresholdsInStepsPerPeriod) {
  sim::SimConfig cfg;
  cfg.controller_rate_hz = 10000;  // its Nyquist out of the way
  cfg.step_s = 1e-4;
  const auto at = [&](double steps) {
    return sim::road_resolution(road::Sine{0.01, 1 / (steps * cfg.step_s), 0}, cfg).verdict;
  };
  EXPECT_EQ(at(2.9), Verdict::unresolved);
  EXPECT_EQ(at(3.1), Verdict::marginal);
  EXPECT_EQ(at(5.9), Verdict::marginal);
  EXPECT_EQ(at(6.1), Verdict::resolved);
  const auto w = sim::road_resolution(road::Sine{0.01, 1 / (4 * cfg.step_s), 0}, cfg);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_TRUE(has(w.warnings[0], "4 steps per period")) << w.warnings[0];
}

TEST(RoadResolution, TheExactSolverIsCheckedAtTheControllerPeriodAndDopri5NotAtTheStep) {
  sim::SimConfig cfg;
  cfg.solver = sim::Solver::exact;  // a cubic per 1 ms period: 300 Hz is 3.3 a period
  auto r = sim::road_resolution(road::Sine{0.01, 300, 0}, cfg);
  EXPECT_EQ(r.verdict, Verdict::marginal);
  EXPECT_TRUE(has(r.warnings.at(0), "simulation.controller_rate_hz >= 1800")) << r.warnings[0];
  r = sim::road_resolution(road::Sine{0.01, 400, 0}, cfg);
  EXPECT_EQ(r.verdict, Verdict::unresolved);
  cfg.solver = sim::Solver::dopri5;  // its own steps: only the sampling is checked
  r = sim::road_resolution(road::Sine{0.01, 400, 0}, cfg);
  EXPECT_EQ(r.verdict, Verdict::resolved);
  r = sim::road_resolution(road::Sine{0.01, 600, 0}, cfg);
  EXPECT_EQ(r.verdict, Verdict::marginal);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_TRUE(has(r.warnings[0], "aliased")) << r.warnings[0];
}

TEST(RoadResolution, ContentAboveHalfTheControllerRateIsAWarning) {
  // a 0.05 m bump at 30 m/s is 600 Hz: 16.7 RK4 steps a period, but above 500 Hz
  const auto r = sim::road_resolution(road::Bump{0.01, 0.05, 1, 30}, sim::SimConfig{});
  EXPECT_EQ(r.verdict, Verdict::marginal);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_TRUE(has(r.warnings[0], "simulation.controller_rate_hz >= 1200")) << r.warnings[0];
  EXPECT_TRUE(has(r.warnings[0], "road.length_m >= 0.06")) << r.warnings[0];
}

TEST(RoadResolution, ATableIsRefusedOnlyWhenItsRowsFallBetweenTheStages) {
  sim::SimConfig cfg;
  cfg.controller_rate_hz = 100;
  cfg.step_s = 1e-3;
  road::Table t;
  const auto rows = [&](double dt) {
    t.abscissa.clear();
    t.height_m.clear();
    for (int i = 0; i < 100; ++i) {
      t.abscissa.push_back(i * dt);
      t.height_m.push_back(0.001 * (i % 2));
    }
    return sim::road_resolution(t, cfg).verdict;
  };
  EXPECT_EQ(rows(1.5e-2), Verdict::resolved);  // 15 steps per row, below 50 Hz
  EXPECT_EQ(rows(2e-3), Verdict::marginal);    // 250 Hz, above half the 100 Hz rate
  cfg.controller_rate_hz = 1000;
  EXPECT_EQ(rows(1.2e-3), Verdict::resolved);    // 2.4 steps per row, below 500 Hz
  EXPECT_EQ(rows(0.7e-3), Verdict::marginal);    // closer than a step
  EXPECT_EQ(rows(0.4e-3), Verdict::unresolved);  // closer than half a step: rows skipped
}

TEST(RoadResolution, AStepHasNothingToResolve) {
  const auto r = sim::road_resolution(road::Step{}, sim::SimConfig{});
  EXPECT_EQ(r.verdict, Verdict::resolved);
  EXPECT_EQ(r.highest_hz, 0);
}

// --- through the scenario reader, for every command -----------------------------------------

fs::path folder() {
  const fs::path d = fs::temp_directory_path() / ("ridelab_resolution_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string scenario(const std::string& road, const std::string& simulation = "") {
  const fs::path p = folder() / "s.toml";
  std::ofstream(p) << "name = \"resolution\"\n[simulation]\nduration_s = 1\n"
                   << simulation << "\n[road]\n"
                   << road << "\n[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n";
  return p.string();
}

TEST(RoadResolution, AScenarioIsRefusedAtTheRoadsKeyAndItsLine) {
  const std::string path = scenario("kind = \"sine\"\nfrequency_hz = 10000");
  try {
    (void)scenario::read_scenario(path);
    ADD_FAILURE() << "accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), "road.frequency_hz") << e.what();
    EXPECT_EQ(e.line(), 7u) << e.what();
    EXPECT_TRUE(has(e.message(), "simulation.step_s")) << e.what();
  }
  // the same road with a step that resolves it is read, with a warning for the controllers
  const auto s = scenario::read_scenario(
      scenario("kind = \"sine\"\nfrequency_hz = 10000", "step_s = 1e-6\ncontroller_rate_hz = 1e4"));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(has(s.warnings[0], "aliased")) << s.warnings[0];
  // an override is named as one; an ISO road given in km/h is refused at speed_km_h
  try {
    (void)scenario::read_scenario(scenario("kind = \"iso8608\"\nspeed_km_h = 72"),
                                  {{"road.speed_km_h", "36000"}});
    ADD_FAILURE() << "accepted";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), "road.speed_km_h") << e.what();
    EXPECT_TRUE(e.overridden()) << e.what();
  }
  fs::remove_all(folder());
}

// Every scenario shipped (data/, data/vehicles, data/paper-fitted, examples/) is read without a
// refusal and without a warning: the check found nothing there to complain about.
TEST(RoadResolution, EveryShippedScenarioIsResolved) {
  std::size_t read = 0;
  for (const char* dir : {"data", "examples"}) {
    for (const auto& e : fs::recursive_directory_iterator(test::source_path(dir))) {
      if (e.path().extension() != ".toml" || has(e.path().string(), "/profiles/")) continue;
      std::ifstream in(e.path());
      const std::string text((std::istreambuf_iterator<char>(in)), {});
      if (!has(text, "[[controllers]]")) continue;  // not a scenario (a tune or fit spec)
      SCOPED_TRACE(e.path().string());
      scenario::Scenario s;
      ASSERT_NO_THROW(s = scenario::read_scenario(e.path().string()));
      EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
      ++read;
    }
  }
  EXPECT_GE(read, 40u);
}

}  // namespace
}  // namespace ridelab
