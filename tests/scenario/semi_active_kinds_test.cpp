// The baselines in scenario files: [[controllers]] kinds "skyhook" and "add", [actuator] kinds
// "ideal" and "semi_active", each reading only its own keys; every bad value names the file,
// the line and the dotted key; data/baselines*.toml read back; the CLI runs them and exits 2 on
// a bad one.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::scenario {
namespace {

// Line numbers are part of the cases below: keep them.
const std::string kBase = R"(name = "t"
[simulation]
duration_s = 0.5
step_s = 1e-4
controller_rate_hz = 1000
[road]
kind = "bump"
height_m = 0.05
speed_m_per_s = 10
[[controllers]]
name = "passive"
kind = "passive"
)";

std::string scenario_file(const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_semi_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "s.toml";
  std::ofstream(path) << text;
  return path.string();
}

// kBase and a controller from line 13: [[controllers]] 13, name 14, kind 15, then `keys` from 16
std::string with_controller(const std::string& kind, const std::string& keys) {
  return kBase + "[[controllers]]\nname = \"c\"\nkind = \"" + kind + "\"\n" + keys;
}
// kBase and [actuator] at line 13, its keys from 14
std::string with_actuator(const std::string& keys) {
  return kBase + "[actuator]\n" + keys;
}

TEST(SemiActiveKinds, ControllersAndActuatorsReadBack) {
  const Scenario s = read_scenario(scenario_file(
      with_controller("skyhook",
                      "sky_damping_N_s_per_m = 2500\nground_damping_N_s_per_m = "
                      "400\npassive_damping_N_s_per_m = 120.5\n") +
      "[[controllers]]\nname = \"a\"\nkind = \"add\"\ndamping_min_N_s_per_m = 300\n"
      "damping_max_N_s_per_m = 4000\n"
      "[[controllers]]\nname = \"sky\"\nkind = \"skyhook\"\nsky_damping_N_s_per_m = 800\n"
      "[actuator]\nkind = \"semi_active\"\ndamping_min_N_s_per_m = 250\n"
      "damping_max_N_s_per_m = 3500\ntime_constant_s = 0.015\n"));
  ASSERT_EQ(s.controllers.size(), 4u);
  ASSERT_EQ(s.controllers[1].kind(), ControllerKind::skyhook);
  const auto& g = std::get<SkyhookSpec>(s.controllers[1].params).gains;
  EXPECT_EQ(g.sky_damping_N_s_per_m, 2500);
  EXPECT_EQ(g.ground_damping_N_s_per_m, 400);
  EXPECT_EQ(g.passive_damping_N_s_per_m, 120.5);
  ASSERT_EQ(s.controllers[2].kind(), ControllerKind::add);
  const auto& a = std::get<AddSpec>(s.controllers[2].params).gains;
  EXPECT_EQ(a.damping_min_N_s_per_m, 300);
  EXPECT_EQ(a.damping_max_N_s_per_m, 4000);
  const auto& sky = std::get<SkyhookSpec>(s.controllers[3].params).gains;
  EXPECT_EQ(sky.ground_damping_N_s_per_m, 0);  // by default
  EXPECT_EQ(sky.passive_damping_N_s_per_m, 0);
  EXPECT_EQ(kind_name(ControllerKind::skyhook), "skyhook");
  EXPECT_EQ(kind_name(ControllerKind::add), "add");
  EXPECT_EQ(fis_path(s.controllers[1]), "");
  EXPECT_EQ(input_scale(s.controllers[2]), nullptr);
  const auto* sa = s.actuator.get_if<control::SemiActiveSpec>();
  ASSERT_NE(sa, nullptr);
  EXPECT_EQ(sa->damping_min_N_s_per_m, 250);
  EXPECT_EQ(sa->damping_max_N_s_per_m, 3500);
  EXPECT_EQ(sa->time_constant_s, 0.015);
  EXPECT_FALSE(s.actuator.ideal());
  for (const auto& c : s.controllers)
    EXPECT_NE(make_controller(c), nullptr) << c.name;

  // [actuator] kind = "ideal" reads today's keys; without [actuator], or without kind, ideal
  const Scenario i = read_scenario(scenario_file(
      with_actuator("kind = \"ideal\"\nmax_force_N = 5000\ntime_constant_s = 0.005\n")));
  const auto* ia = i.actuator.get_if<control::IdealActuatorSpec>();
  ASSERT_NE(ia, nullptr);
  EXPECT_EQ(ia->max_force_N, 5000);
  EXPECT_EQ(ia->time_constant_s, 0.005);
  EXPECT_TRUE(read_scenario(scenario_file(kBase)).actuator.ideal());
  EXPECT_EQ(read_scenario(scenario_file(with_actuator("rate_limit_N_per_s = 1e5\n")))
                .actuator.get_if<control::IdealActuatorSpec>()
                ->rate_limit_N_per_s,
            1e5);
}

struct BadCase {
  std::string text, field;
  std::size_t line;
  std::string needle;
};

TEST(SemiActiveKinds, EveryErrorNamesItsKeyAndLine) {
  const std::string range = "damping_min_N_s_per_m = 300\ndamping_max_N_s_per_m = 4000\n";
  const std::string semi = "kind = \"semi_active\"\n";  // line 14
  const BadCase cases[] = {
      // skyhook
      {with_controller("skyhook", ""), "controllers[1].sky_damping_N_s_per_m", 13,
       "is required (0 for groundhook alone)"},
      {with_controller("skyhook", "sky_damping_N_s_per_m = -1\n"),
       "controllers[1].sky_damping_N_s_per_m", 16, "must be a finite number >= 0, got -1"},
      {with_controller("skyhook", "sky_damping_N_s_per_m = 0\nground_damping_N_s_per_m = nan\n"),
       "controllers[1].ground_damping_N_s_per_m", 17, "got nan"},
      {with_controller("skyhook", "sky_damping_N_s_per_m = 0\npassive_damping_N_s_per_m = inf\n"),
       "controllers[1].passive_damping_N_s_per_m", 17, "got inf"},
      {with_controller("skyhook", "sky_damping_N_s_per_m = \"1000\"\n"),
       "controllers[1].sky_damping_N_s_per_m", 16, "expected a number"},
      {with_controller("skyhook", "sky_damping_N_s_per_m = 1000\nkd = 450\n"), "controllers[1].kd",
       17,
       "unknown key; expected one of name, kind, sky_damping_N_s_per_m, ground_damping_N_s_per_m, "
       "passive_damping_N_s_per_m"},
      // add
      {with_controller("add", "damping_max_N_s_per_m = 4000\n"),
       "controllers[1].damping_min_N_s_per_m", 13, "is required"},
      {with_controller("add", "damping_min_N_s_per_m = 300\n"),
       "controllers[1].damping_max_N_s_per_m", 13, "is required"},
      {with_controller("add", "damping_min_N_s_per_m = 5000\ndamping_max_N_s_per_m = 4000\n"),
       "controllers[1].damping_min_N_s_per_m", 16,
       "must not exceed damping_max_N_s_per_m (4000), got 5000"},
      {with_controller("add", "damping_min_N_s_per_m = -300\ndamping_max_N_s_per_m = 4000\n"),
       "controllers[1].damping_min_N_s_per_m", 16, "got -300"},
      {with_controller("add", "damping_min_N_s_per_m = 300\ndamping_max_N_s_per_m = inf\n"),
       "controllers[1].damping_max_N_s_per_m", 17, "got inf"},
      {with_controller("add", range + "sky_damping_N_s_per_m = 1\n"),
       "controllers[1].sky_damping_N_s_per_m", 18, "unknown key"},
      {with_controller("magic", ""), "controllers[1].kind", 15,
       // (more kinds may follow add)
       "'magic' is not a controller kind; expected passive, pid, fuzzy, blend, fuzzy_pid, "
       "skyhook"},
      // [actuator]
      {with_actuator("kind = \"damper\"\n"), "actuator.kind", 14,
       "'damper' is not an actuator kind; expected ideal, semi_active, piezo or mr_damper"},
      {with_actuator("kind = 1\n"), "actuator.kind", 14, "expected a string"},
      {with_actuator(semi), "actuator.damping_min_N_s_per_m", 13, "is required"},
      {with_actuator(semi + "damping_min_N_s_per_m = 300\n"), "actuator.damping_max_N_s_per_m", 13,
       "is required"},
      {with_actuator(semi + "damping_min_N_s_per_m = 5000\ndamping_max_N_s_per_m = 4000\n"),
       "actuator.damping_min_N_s_per_m", 15,
       "must not exceed damping_max_N_s_per_m (4000), got 5000"},
      {with_actuator(semi + "damping_min_N_s_per_m = -1\ndamping_max_N_s_per_m = 4000\n"),
       "actuator.damping_min_N_s_per_m", 15, "must be a finite number >= 0, got -1"},
      {with_actuator(semi + "damping_min_N_s_per_m = 300\ndamping_max_N_s_per_m = nan\n"),
       "actuator.damping_max_N_s_per_m", 16, "got nan"},
      {with_actuator(semi + "damping_min_N_s_per_m = 0\ndamping_max_N_s_per_m = 0\n"),
       "actuator.damping_max_N_s_per_m", 16, "must be a finite number > 0, got 0"},
      {with_actuator(semi + range + "time_constant_s = -0.01\n"), "actuator.time_constant_s", 17,
       "must be >= 0 (0 = no lag), got -0.01"},
      // keys of the other kind are unknown keys
      {with_actuator(semi + range + "max_force_N = 5000\n"), "actuator.max_force_N", 17,
       "unknown key; expected one of kind, damping_min_N_s_per_m, damping_max_N_s_per_m, "
       "time_constant_s"},
      {with_actuator(semi + range + "rate_limit_N_per_s = 1e5\n"), "actuator.rate_limit_N_per_s",
       17, "unknown key"},
      {with_actuator("kind = \"ideal\"\ndamping_max_N_s_per_m = 4000\n"),
       "actuator.damping_max_N_s_per_m", 15,
       "unknown key; expected one of kind, time_constant_s, rate_limit_N_per_s, max_force_N"},
      {with_actuator("damping_min_N_s_per_m = 300\n"), "actuator.damping_min_N_s_per_m", 14,
       "unknown key"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.field + ": " + c.needle);
    const std::string path = scenario_file(c.text);
    try {
      read_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.field(), c.field) << what;
      EXPECT_EQ(e.line(), c.line) << what;
      EXPECT_NE(e.message().find(c.needle), std::string::npos) << what;
      EXPECT_EQ(what, path + ":" + std::to_string(c.line) + ": " + c.field + ": " + e.message());
    }
  }
}

// The estimator's keys of an lqr without measure = "estimated": not "unknown", but said to apply
// only with it, at their line.
TEST(SemiActiveKinds, AnEstimatorKeyWithoutMeasureEstimatedSaysWhereItApplies) {
  for (const std::string measure : {"", "measure = \"full_state\"\n"})
    for (const std::string key : {"deflection_noise_m = 1e-4", "acceleration_noise_m_s2 = 0.05",
                                  "measure_wheel_acceleration = true"}) {
      try {
        read_scenario(scenario_file(with_controller("lqr", measure + key + "\n")));
        ADD_FAILURE() << key << " accepted";
      } catch (const ScenarioError& e) {
        EXPECT_EQ(e.field(), "controllers[1]." + key.substr(0, key.find(' '))) << e.what();
        EXPECT_EQ(e.line(), measure.empty() ? 16u : 17u) << e.what();
        EXPECT_EQ(e.message().find("unknown key"), std::string::npos) << e.what();
        EXPECT_NE(e.message().find("applies only with measure = \"estimated\""), std::string::npos)
            << e.what();
      }
    }
  // with it, they are read
  EXPECT_NO_THROW(read_scenario(scenario_file(
      with_controller("lqr", "measure = \"estimated\"\ndeflection_noise_m = 1e-4\n"))));
}

TEST(SemiActiveKinds, OverridesReachTheNewKeys) {
  const std::string path = test::source_path("data/baselines-semi-active.toml");
  const Scenario s =
      read_scenario(path, {{"actuator.damping_max_N_s_per_m", "5000"},
                           {"actuator.time_constant_s", "0.01"},
                           {"controllers.skyhook-2500.sky_damping_N_s_per_m", "1800"}});
  const auto* sa = s.actuator.get_if<control::SemiActiveSpec>();
  ASSERT_NE(sa, nullptr);
  EXPECT_EQ(sa->damping_max_N_s_per_m, 5000);
  EXPECT_EQ(sa->time_constant_s, 0.01);
  bool found = false;
  for (const auto& c : s.controllers)
    if (c.name == "skyhook-2500") {
      found = true;
      EXPECT_EQ(std::get<SkyhookSpec>(c.params).gains.sky_damping_N_s_per_m, 1800);
    }
  EXPECT_TRUE(found);
  try {
    read_scenario(path, {{"actuator.damping_min_N_s_per_m", "6000"}});
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "actuator.damping_min_N_s_per_m");
    EXPECT_TRUE(e.overridden());
  }
  // switching the kind back to ideal leaves the damper's keys unknown
  try {
    read_scenario(path, {{"actuator.kind", "ideal"}});
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field().rfind("actuator.damping_m", 0), 0u) << e.what();  // either, in TOML order
    EXPECT_NE(e.message().find("unknown key"), std::string::npos);
  }
}

TEST(SemiActiveKinds, TheBaselineFilesReadBack) {
  const Scenario ideal = read_scenario(test::source_path("data/baselines.toml"));
  EXPECT_TRUE(ideal.actuator.ideal());
  std::vector<std::string> names;
  for (const auto& c : ideal.controllers)
    names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"passive", "fuzzy", "pid", "skyhook-1000",
                                             "skyhook-3000", "skyhook-8000", "lqr-wk", "lqg-wk"}));
  EXPECT_TRUE(std::get<LqrSpec>(ideal.controllers[7].params).design.estimated);
  EXPECT_EQ(std::get<SkyhookSpec>(ideal.controllers[5].params).gains.sky_damping_N_s_per_m, 8000);
  // the paper's car and the class C road of iso-c-72kmh.toml
  const Scenario iso = read_scenario(test::source_path("data/iso-c-72kmh.toml"));
  const auto& car = std::get<model::QuarterCarParams>(ideal.vehicle);
  const auto& iso_car = std::get<model::QuarterCarParams>(iso.vehicle);
  EXPECT_EQ(car.body_mass_kg, iso_car.body_mass_kg);
  EXPECT_EQ(car.damping_N_s_per_m, iso_car.damping_N_s_per_m);
  EXPECT_EQ(car.tyre_damping_N_s_per_m, iso_car.tyre_damping_N_s_per_m);
  EXPECT_EQ(ideal.road_speed_m_per_s, iso.road_speed_m_per_s);
  for (double t : {0.5, 7.0, 31.3})
    EXPECT_EQ(road::evaluate(ideal.road, t).height_m, road::evaluate(iso.road, t).height_m);

  const Scenario semi = read_scenario(test::source_path("data/baselines-semi-active.toml"));
  const auto* semi_a = semi.actuator.get_if<control::SemiActiveSpec>();
  ASSERT_NE(semi_a, nullptr);
  EXPECT_EQ(semi_a->damping_min_N_s_per_m, 300);
  EXPECT_EQ(semi_a->damping_max_N_s_per_m, 4000);
  EXPECT_EQ(semi_a->time_constant_s, 0);
  EXPECT_EQ(semi.road_speed_m_per_s, iso.road_speed_m_per_s);
}

TEST(SemiActiveKinds, TheCliRunsASemiActiveScenarioAndRefusesABadOne) {
  const std::string text =
      with_controller("skyhook", "sky_damping_N_s_per_m = 2500\n") +
      "[[controllers]]\nname = \"a\"\nkind = \"add\"\ndamping_min_N_s_per_m = 300\n"
      "damping_max_N_s_per_m = 4000\n[actuator]\nkind = \"semi_active\"\n"
      "damping_min_N_s_per_m = 300\ndamping_max_N_s_per_m = 4000\n";
  const std::string path = test::write_temp("semi_active_cli.toml", text);
  const auto out =
      std::filesystem::temp_directory_path() / ("ridelab_semi_cli_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const auto r = test::run("simulate " + path + " --out " + out.string() + " --no-figures");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j;
  std::ifstream(out / "metrics.json") >> j;
  const std::string dump = j.dump();
  for (const char* name : {"\"passive\"", "\"c\"", "\"a\""})
    EXPECT_NE(dump.find(name), std::string::npos) << name;
  std::filesystem::remove_all(out);

  const std::string bad = test::write_temp(
      "semi_active_bad.toml", with_actuator("kind = \"semi_active\"\ndamping_min_N_s_per_m = 5000\n"
                                            "damping_max_N_s_per_m = 4000\n"));
  const auto b = test::run("simulate " + bad + " --no-figures");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find(bad + ":15: actuator.damping_min_N_s_per_m: must not exceed"),
            std::string::npos)
      << b.err;
}

}  // namespace
}  // namespace ridelab::scenario
