// Scenario files: every bad value is an error naming the file, the line and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"

namespace ridelab::scenario {
namespace {

const std::string kBase = R"(name = "t"
[simulation]
duration_s = 0.5
step_s = 1e-4
controller_rate_hz = 1000
[vehicle]
body_mass_kg = 500
[road]
kind = "step"
height_m = -0.1
[[controllers]]
name = "passive"
kind = "passive"
[[controllers]]
name = "fuzzy"
kind = "fuzzy"
fis = "FIS"
)";

std::string scenario_file(const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_scen_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string t = text;
  const auto p = t.find("\"FIS\"");
  if (p != std::string::npos) t.replace(p, 5, "\"" + test::source_path("data/paper.fis") + "\"");
  const auto path = dir / "s.toml";
  std::ofstream(path) << t;
  return path.string();
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  if (p != std::string::npos) s.replace(p, a.size(), b);
  return s;
}

TEST(Scenario, ReadsThePaperScenario) {
  const Scenario s = read_scenario(test::source_path("data/paper.toml"));
  EXPECT_EQ(s.name, "paper");
  ASSERT_EQ(s.controllers.size(), 3u);
  EXPECT_EQ(s.controllers[1].kind, ControllerKind::fuzzy);
  EXPECT_EQ(s.controllers[2].pid.kd, 450);
  EXPECT_EQ(s.sim.controller_rate_hz, 1000);
  EXPECT_EQ(std::get<road::Step>(s.road).height_m, -0.1);
  EXPECT_TRUE(s.actuator.ideal());
  EXPECT_TRUE(s.write_traces);
}

TEST(Scenario, OverridesEditBeforeReading) {
  const std::string path = test::source_path("data/paper.toml");
  const Scenario s = read_scenario(path, {{"vehicle.body_mass_kg", "420"},
                                          {"controllers.pid.kp", "1500.5"},
                                          {"controllers.1.points", "1001"},
                                          {"actuator.max_force_N", "5000"},
                                          {"road.kind", "ramp"},
                                          {"road.duration_s", "0.02"}});
  EXPECT_EQ(s.vehicle.body_mass_kg, 420);
  EXPECT_EQ(s.controllers[2].pid.kp, 1500.5);
  EXPECT_EQ(s.controllers[1].eval.points, 1001u);
  EXPECT_EQ(s.actuator.max_force_N, 5000);  // [actuator] had no keys: created
  ASSERT_TRUE(std::holds_alternative<road::Ramp>(s.road)) << "a bare word is a string";
  EXPECT_EQ(std::get<road::Ramp>(s.road).duration_s, 0.02);
}

TEST(Scenario, BadOverridesNameTheKey) {
  const std::string path = test::source_path("data/paper.toml");
  auto message = [&](const std::string& key, const std::string& value) {
    try {
      read_scenario(path, {{key, value}});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("vehicle.body_mas_kg", "1")
                .rfind(path + ": vehicle.body_mas_kg (as overridden): unknown key", 0),
            0u)
      << message("vehicle.body_mas_kg", "1");
  EXPECT_NE(message("vehicle.body_mass_kg", "-1").find("(as overridden): must be a positive"),
            std::string::npos);
  EXPECT_NE(message("controllers.lqr.kp", "1")
                .find("no controller 'lqr'; the scenario has "
                      "passive, fuzzy, pid"),
            std::string::npos);
  EXPECT_NE(message("vehicle", "3").find("expected a table"), std::string::npos);
  EXPECT_NE(message("vehicle..x", "3").find("empty part"), std::string::npos);
  EXPECT_NE(message("controllers.pid", "3").find("controllers.NAME.KEY"), std::string::npos);
  EXPECT_NE(message("simulation.solver", "euler").find("not a solver"), std::string::npos);
}

TEST(Scenario, IsoRoadAndMetricsLimits) {
  const Scenario s = read_scenario(
      scenario_file(replace(kBase, "kind = \"step\"\nheight_m = -0.1",
                            "kind = \"iso8608\"\nclass = \"B\"\nspeed_km_h = 36\nseed = 4") +
                    "[metrics]\nbump_stop_m = 0.1\nfragility_g = 0.3\ngrms_band_hz = [2, 100]\n"));
  const auto& r = std::get<road::Iso8608Road>(s.road);
  EXPECT_NEAR(r.speed_m_per_s, 10, 1e-12);
  EXPECT_EQ(r.profile->spec().road_class, 'B');
  EXPECT_EQ(r.profile->spec().seed, 4u);
  // the default length: the distance driven (0.5 s) plus 10 m, at least the longest wavelength
  EXPECT_NEAR(r.profile->spec().length_m, 1 / 0.011, 1e-9);
  EXPECT_EQ(s.metrics.bump_stop_m, 0.1);
  EXPECT_EQ(s.metrics.fragility_g, 0.3);
  EXPECT_EQ(s.metrics.grms_low_hz, 2);
  EXPECT_EQ(s.metrics.grms_high_hz, 100);
}

TEST(Scenario, BaseCaseIsValid) {
  EXPECT_NO_THROW(read_scenario(scenario_file(kBase)));
}

TEST(Scenario, BadInputNamesFileLineAndKey) {
  struct Case {
    std::string text;
    std::string needle;
  };
  const Case cases[] = {
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = 500\nbody_mass = 3"),
       ":8: vehicle.body_mass: unknown key; expected one of body_mass_kg"},
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = \"heavy\""),
       ":7: vehicle.body_mass_kg: expected a number"},
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = -500"),
       ":7: vehicle.body_mass_kg: must be a positive number"},
      {replace(kBase, "step_s = 1e-4", "step_s = 0"),
       ":4: simulation.step_s: expected a positive number"},
      {replace(kBase, "step_s = 1e-4", "step_s = 3e-4"), "must be a whole multiple of step_s"},
      {replace(kBase, "fis = \"FIS\"", "fis = \"/nonexistent/missing.fis\""),
       "controllers[1].fis: /nonexistent/missing.fis: cannot open the file"},
      {replace(kBase, "kind = \"step\"", "kind = \"cobbles\""),
       "road.kind: 'cobbles' is not a road kind"},
      {replace(kBase, "height_m = -0.1", "height_m = nan"),
       ":10: road.height_m must be a finite number"},
      {replace(kBase, "kind = \"passive\"", "kind = \"lqr\""), "'lqr' is not a controller kind"},
      {replace(kBase, "duration_s = 0.5", "duration_s = [1]"),
       ":3: simulation.duration_s: expected a number"},
      {replace(kBase, "name = \"t\"", "name = \"t\"\nspeed = 3"), ":2: speed: unknown key"},
      {kBase + "x = = 1\n", "s.toml:18: Error while parsing"},
      {replace(kBase, "fis = \"FIS\"", "fis = \"FIS\"\ninputs = [\"deflection\"]"),
       "the FIS has 3 inputs but 1 signals are mapped"},
      {replace(kBase, "kind = \"step\"\nheight_m = -0.1", "kind = \"iso8608\"\nclass = \"Q\""),
       ":10: road.class: 'Q' is not an ISO 8608 class"},
      {replace(kBase, "kind = \"step\"\nheight_m = -0.1",
               "kind = \"iso8608\"\nspeed_km_h = 72\nspeed_m_per_s = 20"),
       ":11: road.speed_m_per_s: give speed_km_h or speed_m_per_s, not both"},
      {replace(kBase, "kind = \"step\"\nheight_m = -0.1", "kind = \"iso8608\"\nstep_m = 0.3"),
       ":10: road.step_m must be > 0 and below"},
      {replace(kBase, "kind = \"step\"\nheight_m = -0.1", "kind = \"iso8608\"\nseed = -1"),
       ":10: road.seed: expected a non-negative whole number"},
      {replace(kBase, "kind = \"step\"\nheight_m = -0.1", "kind = \"iso8608\"\nheight_m = 1"),
       ":10: road.height_m: unknown key"},
      {replace(kBase, "kind = \"step\"\nheight_m = -0.1",
               "kind = \"speed_bump\"\nramp_m = 2\nlength_m = 3"),
       ":10: road.ramp_m must be > 0 and at most half of road.length_m"},
      {kBase + "[metrics]\nbump_stop_m = 0\n", ":19: metrics.bump_stop_m: must be > 0"},
      {kBase + "[metrics]\ngrms_band_hz = [5]\n",
       ":19: metrics.grms_band_hz: expected [low, high]"},
      {kBase + "[metrics]\ngrms_band_hz = [50, 5]\n", ":19: metrics.grms_band_hz: must be"},
      {kBase + "[metrics]\nfragile = 1\n", ":19: metrics.fragile: unknown key"},
      {replace(kBase, "kind = \"fuzzy\"", "kind = \"blend\"\nweight = 0.5\nweight_small = 0.2"),
       "controllers[1].weight: give weight, or weight_small and weight_large"},
      {replace(kBase, "kind = \"fuzzy\"", "kind = \"blend\"\nweight_large = 1.5"),
       "controllers[1].weight_small: weight_large must be in [0, 1]"},
      {replace(kBase, "kind = \"fuzzy\"", "kind = \"fuzzy_pid\""),
       "controllers[1].fis: a gain-scheduling FIS needs 2 inputs (e, de/dt) and 3 outputs"},
      {replace(kBase, "kind = \"fuzzy\"", "kind = \"fuzzy\"\nmf_warp = {deflection = -1}"),
       "controllers[1].mf_warp: the exponent of 'deflection' must be a positive number"},
      {replace(kBase, "kind = \"fuzzy\"", "kind = \"fuzzy\"\nmf_warp = {height = 2}"),
       "mf_warp: no input variable 'height'"},
  };
  for (const Case& c : cases) {
    try {
      read_scenario(scenario_file(c.text));
      ADD_FAILURE() << "accepted: " << c.needle;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("s.toml"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ridelab::scenario
