// Scenario files: every bad value is an error naming the file, the line and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "ridelab/fuzzy/fis_io.hpp"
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

std::string scenario_file(const std::string& text, const std::string& name = "s.toml") {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_scen_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string t = text;
  for (const auto& [tag, file] :
       {std::pair{"\"FIS\"", "data/paper.fis"}, {"\"GS\"", "data/gain-schedule.fis"}})
    for (auto p = t.find(tag); p != std::string::npos; p = t.find(tag))
      t.replace(p, std::string(tag).size(), "\"" + test::source_path(file) + "\"");
  const auto path = dir / name;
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
  EXPECT_EQ(s.controllers[1].kind(), ControllerKind::fuzzy);
  EXPECT_EQ(std::get<PidSpec>(s.controllers[2].params).gains.kd, 450);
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
  EXPECT_EQ(std::get<model::QuarterCarParams>(s.vehicle).body_mass_kg, 420);
  EXPECT_EQ(std::get<PidSpec>(s.controllers[2].params).gains.kp, 1500.5);
  EXPECT_EQ(std::get<FuzzySpec>(s.controllers[1].params).eval.points, 1001u);
  ASSERT_NE(s.actuator.get_if<control::IdealActuatorSpec>(), nullptr);
  EXPECT_EQ(s.actuator.get_if<control::IdealActuatorSpec>()->max_force_N,
            5000);  // [actuator] had no keys: created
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

// Each row: the scenario text, the dotted key the error must be about (ScenarioError::field()),
// the line it must point at (the key's, or its table's when the key is absent) and a piece of
// the message. kBase's lines: 1 name, 2 [simulation], 3 duration_s, 4 step_s,
// 5 controller_rate_hz, 6 [vehicle], 7 body_mass_kg, 8 [road], 9 kind, 10 height_m,
// 11 [[controllers]], 12-13 passive, 14 [[controllers]], 15 name, 16 kind, 17 fis.
struct BadCase {
  std::string text;
  std::string field;
  std::size_t line;
  std::string needle;
};

// kBase's road (lines 9-10) replaced by `road` (from line 9 on)
std::string with_road(const std::string& road) {
  return replace(kBase, "kind = \"step\"\nheight_m = -0.1", road);
}
// kBase and a third controller from line 18: [[controllers]] 18, name 19, kind 20, then `keys`
std::string with_controller(const std::string& kind, const std::string& keys) {
  return kBase + "[[controllers]]\nname = \"c\"\nkind = \"" + kind + "\"\n" + keys;
}

std::vector<BadCase> bad_cases() {
  const std::string fuzzy_keys = "fis = \"FIS\"\n";  // line 21
  const std::string gs_keys = "fis = \"GS\"\n";      // line 21
  return {
      // the three of issue 12: each names its own key, not a neighbour's
      {kBase + "[actuator]\ntime_constant_s = -1\n", "actuator.time_constant_s", 19,
       "must be >= 0 (0 = no lag), got -1"},
      {with_controller("pid", "derivative_filter_hz = -3\n"), "controllers[2].derivative_filter_hz",
       21, "must be >= 0 (0 = ideal derivative), got -3"},
      {with_controller("blend", fuzzy_keys + "weight = 7.5\n"), "controllers[2].weight", 22,
       "must be in [0, 1], got 7.5"},
      // [actuator]
      {kBase + "[actuator]\nrate_limit_N_per_s = 0\n", "actuator.rate_limit_N_per_s", 19,
       "must be > 0 (inf = no limit), got 0"},
      {kBase + "[actuator]\ntime_constant_s = 0.01\nmax_force_N = -5\n", "actuator.max_force_N", 20,
       "got -5"},
      {kBase + "[actuator]\nmax_force = 5\n", "actuator.max_force", 19, "unknown key"},
      // pid, blend, fuzzy_pid keys
      {with_controller("pid", "kp = 1\nki = nan\n"), "controllers[2].ki", 22,
       "must be a finite number, got nan"},
      {with_controller("pid", "output_limit_N = 0\n"), "controllers[2].output_limit_N", 21,
       "must be > 0"},
      {with_controller("pid", "anti_windup = 1\n"), "controllers[2].anti_windup", 21,
       "expected true or false"},
      {with_controller("blend", fuzzy_keys + "weight_small = 0.2\nweight_large = 1.5\n"),
       "controllers[2].weight_large", 23, "must be in [0, 1], got 1.5"},
      {with_controller("blend", fuzzy_keys + "schedule_m = 0\n"), "controllers[2].schedule_m", 22,
       "must be > 0, got 0"},
      {with_controller("blend", fuzzy_keys + "kd = inf\n"), "controllers[2].kd", 22,
       "must be a finite number, got inf"},
      {with_controller("blend", fuzzy_keys + "weight = 0.5\nweight_small = 0.2\n"),
       "controllers[2].weight", 22, "give weight, or weight_small and weight_large"},
      {with_controller("fuzzy_pid", gs_keys + "kd_range = -1\n"), "controllers[2].kd_range", 22,
       "must be >= 0, got -1"},
      {with_controller("fuzzy_pid", gs_keys + "input_scale = [1]\n"), "controllers[2].input_scale",
       22, "needs 2 values (e, de/dt), got 1"},
      {with_controller("fuzzy_pid", gs_keys + "output_limit_N = -1\n"),
       "controllers[2].output_limit_N", 22, "must be > 0"},
      {with_controller("fuzzy_pid", fuzzy_keys), "controllers[2].fis", 21,
       "controller 'c': " + test::source_path("data/paper.fis") +
           ": a gain-scheduling FIS needs 2 inputs (e, de/dt) and 3 outputs"},
      // fuzzy keys
      {with_controller("fuzzy", fuzzy_keys + "inputs = [\"deflection\"]\n"),
       "controllers[2].inputs", 22, "the FIS has 3 inputs but 1 signal is mapped"},
      {with_controller("fuzzy", fuzzy_keys + "inputs = [\"deflection\", \"speed\", \"x\"]\n"),
       "controllers[2].inputs", 22, "unknown signal 'speed'"},
      {with_controller("fuzzy", fuzzy_keys + "input_scale = [1, 2]\n"),
       "controllers[2].input_scale", 22, "needs 3 values (one per FIS input), got 2"},
      {with_controller("fuzzy", fuzzy_keys + "output_scale = nan\n"), "controllers[2].output_scale",
       22, "must be a finite number, got nan"},
      {with_controller("fuzzy", fuzzy_keys + "points = 1.5\n"), "controllers[2].points", 22,
       "expected a whole number from 2 to 10000000, got 1.5"},
      {with_controller("fuzzy", fuzzy_keys + "centroid = \"middle\"\n"), "controllers[2].centroid",
       22, "expected sampled or exact, got 'middle'"},
      {with_controller("fuzzy", fuzzy_keys + "mf_warp = {deflection = -1}\n"),
       "controllers[2].mf_warp", 22, "the exponent of 'deflection' must be a positive number"},
      {with_controller("fuzzy", fuzzy_keys + "mf_warp = {height = 2}\n"), "controllers[2].mf_warp",
       22, "no input variable 'height'"},
      {with_controller("fuzzy", "fis = \"/nonexistent/missing.fis\"\n"), "controllers[2].fis", 21,
       "controller 'c': /nonexistent/missing.fis: cannot open the file"},
      {with_controller("fuzzy", ""), "controllers[2].fis", 18, "is required"},
      {with_controller("hinf", ""), "controllers[2].kind", 20, "'hinf' is not a controller kind"},
      {with_controller("lqr", "q_travel = -1\n"), "controllers[2].q_travel", 21,
       "must be a finite number >= 0, got -1"},
      {with_controller("lqr", "r_force = 0\n"), "controllers[2].r_force", 21,
       "must be a finite number > 0, got 0"},
      {with_controller("lqr", "q_accel = 0\nq_travel = 0\n"), "controllers[2].q_accel", 21,
       "all 0: nothing to minimise"},
      {with_controller("lqr", "weighting = \"iso\"\n"), "controllers[2].weighting", 21,
       "expected none or wk"},
      {with_controller("lqr", "measure = \"kalman\"\n"), "controllers[2].measure", 21,
       "expected full_state or estimated"},
      {with_controller("lqr", "deflection_noise_m = 1e-4\n"), "controllers[2].deflection_noise_m",
       21, "applies only with measure = \"estimated\""},
      {with_controller("lqr", "measure = \"estimated\"\nacceleration_noise_m_s2 = -1\n"),
       "controllers[2].acceleration_noise_m_s2", 22, "must be a positive number"},
      {with_controller("pid", "name = \"x\"\n"), "", 21,
       "Error while parsing"},  // a TOML error: no field, the line of the second name
      {replace(kBase, "name = \"fuzzy\"", "name = \"passive\""), "controllers[1].name", 15,
       "duplicate controller name 'passive'"},
      // [vehicle]
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = -500"), "vehicle.body_mass_kg", 7,
       "must be a positive finite number, got -500"},
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = 500\ntyre_rate_N_per_m = 0"),
       "vehicle.tyre_rate_N_per_m", 8, "must be a positive finite number, got 0"},
      {replace(kBase, "body_mass_kg = 500", "damping_N_s_per_m = -1e300"),
       "vehicle.damping_N_s_per_m", 7, "must be a non-negative finite number, got -1e+300"},
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = \"heavy\""), "vehicle.body_mass_kg", 7,
       "expected a number"},
      {replace(kBase, "body_mass_kg = 500", "body_mass_kg = 500\nbody_mass = 3"),
       "vehicle.body_mass", 8, "unknown key; expected one of model, body_mass_kg"},
      // [simulation]
      {replace(kBase, "step_s = 1e-4", "step_s = 0"), "simulation.step_s", 4,
       "expected a positive number, got 0"},
      {replace(kBase, "step_s = 1e-4", "step_s = 3e-4"), "simulation.step_s", 4,
       "(1/controller_rate_hz = 0.001 s) must be a whole multiple of step_s (0.0003 s)"},
      {replace(kBase, "step_s = 1e-4", "step_s = 2e-3"), "simulation.step_s", 4,
       "must not exceed the controller period"},
      {replace(kBase, "step_s = 1e-4", "step_s = 1e-12"), "simulation.step_s", 4,
       "must be at least a millionth of the controller period"},
      {replace(kBase, "controller_rate_hz = 1000", "controller_rate_hz = 3000"),
       "simulation.step_s", 4, "must be a whole multiple of step_s"},
      {replace(kBase, "duration_s = 0.5", "duration_s = [1]"), "simulation.duration_s", 3,
       "expected a number"},
      {replace(kBase, "duration_s = 0.5", "duration_s = 0.5\ndopri5_tolerance = -1"),
       "simulation.dopri5_tolerance", 4, "expected a positive number, got -1"},
      {replace(kBase, "duration_s = 0.5", "duration_s = 0.5\nsolver = \"euler\""),
       "simulation.solver", 4, "'euler' is not a solver"},
      // too short for the metrics (issue 12, item 4)
      {replace(kBase, "duration_s = 0.5", "duration_s = 0.005"), "simulation.duration_s", 3,
       "the run is too short: it needs at least 8 controller samples (duration_s * "
       "controller_rate_hz >= 8), got 0.005 s * 1000 Hz = 5; at this rate duration_s >= 0.008"},
      {replace(replace(kBase, "duration_s = 0.5\n", ""), "controller_rate_hz = 1000",
               "controller_rate_hz = 1"),
       "simulation.duration_s", 2,  // absent (5 s): the table's line
       "got 5 s * 1 Hz = 5; at this rate duration_s >= 8"},
      // [road]: every kind's keys
      {with_road("kind = \"cobbles\""), "road.kind", 9, "'cobbles' is not a road kind"},
      {with_road("kind = \"step\"\nheight_m = nan"), "road.height_m", 10,
       "must be a finite number, got nan"},
      {with_road("kind = \"step\"\nstart_s = -1"), "road.start_s", 10, "must be >= 0, got -1"},
      {with_road("kind = \"ramp\"\nduration_s = 0"), "road.duration_s", 10, "must be > 0, got 0"},
      {with_road("kind = \"bump\"\nheight_m = 0.1\nlength_m = -2"), "road.length_m", 11,
       "must be > 0, got -2"},
      {with_road("kind = \"bump\"\nspeed_m_per_s = 0"), "road.speed_m_per_s", 10,
       "must be > 0, got 0"},
      {with_road("kind = \"pothole\"\nedge_m = 0.4"), "road.edge_m", 10,
       "must be > 0 and at most half of length_m (0.5), got 0.4"},
      {with_road("kind = \"pothole\"\nlength_m = 0.05"), "road.edge_m", 8,  // absent: the table
       "at most half of length_m (0.05), got 0.05"},
      {with_road("kind = \"pothole\"\ndepth_m = -0.05"), "road.depth_m", 10, "must be > 0"},
      {with_road("kind = \"sine\"\nfrequency_hz = 0"), "road.frequency_hz", 10, "must be > 0"},
      {with_road("kind = \"sine\"\nphase_rad = inf"), "road.phase_rad", 10,
       "must be a finite number, got inf"},
      {with_road("kind = \"speed_bump\"\nramp_m = 2\nlength_m = 3"), "road.ramp_m", 10,
       "must be > 0 and at most half of length_m (3), got 2"},
      {with_road("kind = \"csv\"\nfile = \"/nonexistent/road.csv\""), "road.file", 10,
       "cannot open the road profile"},
      {with_road("kind = \"csv\""), "road.file", 8, "is required"},
      {with_road("kind = \"iso8608\"\nclass = \"Q\""), "road.class", 10,
       "'Q' is not an ISO 8608 class"},
      {with_road("kind = \"iso8608\"\nspeed_km_h = 72\nspeed_m_per_s = 20"), "road.speed_m_per_s",
       11, "give speed_km_h or speed_m_per_s, not both"},
      {with_road("kind = \"iso8608\"\nspeed_km_h = -72"), "road.speed_km_h", 10,
       "expected a positive number, got -72"},
      {with_road("kind = \"iso8608\"\nstep_m = 0.3"), "road.step_m", 10,
       "must be > 0 and below 1 / (2 n_max) = 0.176678 m, to resolve the shortest wavelength, "
       "got 0.3"},
      {with_road("kind = \"iso8608\"\nn_max = 0.001"), "road.n_max", 10,
       "must be > n_min = 0.011 cycle/m, got 0.001"},
      {with_road("kind = \"iso8608\"\nn_min = 0"), "road.n_min", 10, "must be > 0 cycle/m"},
      {with_road("kind = \"iso8608\"\nlength_m = 5"), "road.length_m", 10,
       "must be at least 1 / n_min = 90.9091 m"},
      {with_road("kind = \"iso8608\"\nseed = -1"), "road.seed", 10,
       "expected a non-negative whole number"},
      {with_road("kind = \"iso8608\"\nheight_m = 1"), "road.height_m", 10, "unknown key"},
      // [metrics]
      {kBase + "[metrics]\nbump_stop_m = 0\n", "metrics.bump_stop_m", 19, "must be > 0, got 0"},
      {kBase + "[metrics]\nbump_stop_m = 0.1\nfragility_g = -1\n", "metrics.fragility_g", 20,
       "must be > 0, got -1"},
      {kBase + "[metrics]\ngrms_band_hz = [50, 5]\n", "metrics.grms_band_hz", 19,
       "must be [low, high] with 0 <= low < high, got [50, 5]"},
      {kBase + "[metrics]\ngrms_band_hz = [5]\n", "metrics.grms_band_hz", 19,
       "expected [low, high] in Hz, got 1 numbers"},
      {kBase + "[metrics]\nfragile = 1\n", "metrics.fragile", 19, "unknown key"},
      // top level
      {replace(kBase, "name = \"t\"", "name = \"t\"\nspeed = 3"), "speed", 2, "unknown key"},
      {kBase + "x = = 1\n", "", 18, "Error while parsing"},
  };
}

TEST(Scenario, EveryErrorNamesItsKeyAndLine) {
  const auto cases = bad_cases();
  EXPECT_GE(cases.size(), 60u);
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.field + ": " + c.needle);
    const std::string path = scenario_file(c.text);
    try {
      read_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), path) << what;
      EXPECT_EQ(e.line(), c.line) << what;
      EXPECT_FALSE(e.overridden()) << what;
      EXPECT_NE(e.message().find(c.needle), std::string::npos) << what;
      if (c.field.empty()) {
        EXPECT_EQ(e.field(), "") << what;
        EXPECT_EQ(what.rfind(path + ":" + std::to_string(c.line) + ": ", 0), 0u) << what;
      } else {
        EXPECT_EQ(e.field(), c.field) << what;
        EXPECT_EQ(what, path + ":" + std::to_string(c.line) + ": " + c.field + ": " + e.message());
      }
    }
  }
}

TEST(Scenario, AnOverriddenValueIsNamedWithoutALine) {
  const std::string path = test::source_path("data/paper.toml");
  try {
    read_scenario(path, {{"actuator.time_constant_s", "-1"}});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0u);
    EXPECT_EQ(e.field(), "actuator.time_constant_s");
    EXPECT_TRUE(e.overridden());
    EXPECT_EQ(
        std::string(e.what()),
        path + ": actuator.time_constant_s (as overridden): must be >= 0 (0 = no lag), got -1");
  }
}

// A force controller (fuzzy, blend) takes its force from a FIS with one output; a FIS without
// rules would answer a constant: both are errors naming the controller and the .fis.
TEST(Scenario, AFisThatCannotDriveTheControllerIsAnError) {
  const auto dir = std::filesystem::path(scenario_file(kBase)).parent_path();
  const auto without_rules = [&](const char* from, const char* to) {
    fuzzy::FisSpec spec = fuzzy::read_fis_file(test::source_path(from)).spec();
    spec.rules.clear();
    const std::string path = (dir / to).string();
    fuzzy::write_fis_file(fuzzy::Fis(spec), path);
    EXPECT_NO_THROW(fuzzy::read_fis_file(path));  // a valid FIS (MATLAB's evalfis takes it)
    return path;
  };
  const std::string no_rules = without_rules("data/paper.fis", "no-rules.fis");
  const std::string no_schedule = without_rules("data/gain-schedule.fis", "no-schedule.fis");
  const std::string three = test::source_path("data/gain-schedule.fis");
  struct Case {
    std::string kind, fis, extra, needle;
  };
  const Case cases[] = {
      {"fuzzy", three, "inputs = [\"deflection\", \"velocity\"]\n",
       "the FIS has 3 outputs; a force controller needs exactly 1 (the force)"},
      {"blend", three, "inputs = [\"deflection\", \"velocity\"]\n",
       "the FIS has 3 outputs; a force controller needs exactly 1 (the force)"},
      {"fuzzy", no_rules, "",
       "the FIS has no rules: it would give the midpoint of its output range at every sample"},
      {"blend", no_rules, "", "the FIS has no rules"},
      {"fuzzy_pid", no_schedule, "",
       "the FIS has no rules: it would schedule the midpoints of its output ranges"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.kind + " " + c.fis);
    // the controller at lines 18-21: [[controllers]], name, kind, fis
    const std::string path = scenario_file(kBase + "[[controllers]]\nname = \"mine\"\nkind = \"" +
                                           c.kind + "\"\nfis = \"" + c.fis + "\"\n" + c.extra);
    try {
      read_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.field(), "controllers[2].fis") << e.what();
      EXPECT_EQ(e.line(), 21u) << e.what();
      EXPECT_EQ(e.message().rfind("controller 'mine': " + c.fis + ": " + c.needle, 0), 0u)
          << e.what();
    }
  }
}

// A scenario's name becomes out/<name>, a controller's traces/<name>.csv: plain file names only.
TEST(Scenario, NamesArePlainFileNames) {
  for (const char* good : {"t", "paper-1.2_b", "ISO.C.72", "..x", "a..b"}) {
    SCOPED_TRACE(good);
    const std::string text = replace(kBase, "name = \"t\"", std::string("name = \"") + good + "\"");
    EXPECT_EQ(read_scenario(scenario_file(text)).name, good);
    const std::string ctl =
        replace(kBase, "name = \"passive\"", std::string("name = \"") + good + "\"");
    EXPECT_EQ(read_scenario(scenario_file(ctl)).controllers[0].name, good);
  }
  // TOML text of each name, and the escaped excerpt the message quotes
  const std::pair<const char*, const char*> bad[] = {
      {R"("../../../somewhere")", "got '../../../somewhere'"},
      {R"("")", "must not be empty"},
      {R"(".")", "must not be '.' or '..'"},
      {R"("..")", "must not be '.' or '..'"},
      {R"("a/b")", "got 'a/b'"},
      {R"('a\b')", "got 'a\\\\b'"},
      {R"("/tmp/x")", "got '/tmp/x'"},
      {R"("two words")", "got 'two words'"},
      {R"("bell\u0007")", "got 'bell\\x07'"},
      {R"("esc\u001b[31m")", "got 'esc\\x1b[31m'"},
      {R"("caf\u00e9")", "got 'caf\\xc3\\xa9'"},
      {R"("x:y")", "got 'x:y'"},
  };
  for (const auto& [toml_text, needle] : bad) {
    SCOPED_TRACE(toml_text);
    const std::string path =
        scenario_file(replace(kBase, "name = \"t\"", std::string("name = ") + toml_text));
    try {
      read_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.field(), "name") << e.what();
      EXPECT_EQ(e.line(), 1u) << e.what();
      EXPECT_NE(e.message().find(needle), std::string::npos) << e.what();
    }
    try {
      read_scenario(
          scenario_file(replace(kBase, "name = \"fuzzy\"", std::string("name = ") + toml_text)));
      ADD_FAILURE() << "accepted as a controller name";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.field(), "controllers[1].name") << e.what();
      EXPECT_EQ(e.line(), 15u) << e.what();
    }
  }
  // without `name`, the file's name stands in, and must be a plain name too
  const auto unnamed = replace(kBase, "name = \"t\"\n", "");
  EXPECT_EQ(read_scenario(scenario_file(unnamed, "iso-c.toml")).name, "iso-c");
  try {
    read_scenario(scenario_file(unnamed, "two words.toml"));
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "name");
    EXPECT_NE(e.message().find("the file's name 'two words' is not a plain name"),
              std::string::npos)
        << e.what();
  }
}

// Files that are not scenarios: said so, with at most a short escaped excerpt.
TEST(Scenario, DirectoriesAndBinaryFilesAreSaidSo) {
  const auto dir = std::filesystem::path(scenario_file(kBase)).parent_path();
  try {
    read_scenario(dir.string());
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), dir.string());
    EXPECT_EQ(e.message(), "is a directory, not a scenario file");
  }
  std::string binary =
      "\x7f"
      "ELF\x02\x01\x01";
  binary += std::string(4000, '\0') + std::string(2000, '\xff') + "\x1b[2J";
  std::ofstream(dir / "binary.toml", std::ios::binary) << binary;
  try {
    read_scenario((dir / "binary.toml").string());
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(e.message().find("not a text file"), std::string::npos) << what;
    EXPECT_NE(e.message().find("'\\x7fELF"), std::string::npos) << what;
    EXPECT_LT(what.size(), 200u) << what;
    for (const char ch : what)  // nothing but printable ASCII reaches the terminal
      EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << static_cast<int>(static_cast<unsigned char>(ch));
  }
  // a text scenario with a control character on line 3
  std::ofstream(dir / "ctl.toml", std::ios::binary) << "name = \"t\"\n\n# a\x1b[31m comment\n";
  try {
    read_scenario((dir / "ctl.toml").string());
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 3u) << e.what();
    EXPECT_NE(e.message().find("'# a\\x1b"), std::string::npos) << e.what();
  }
  try {
    read_scenario((dir / "missing.toml").string());
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.message(), "cannot open the scenario file");
  }
}

// Values the file gives are quoted escaped, and numbers come as %.6g.
TEST(Scenario, MessagesQuoteValuesEscapedAndNumbersShort) {
  const auto message = [](const std::string& text) {
    try {
      read_scenario(scenario_file(text));
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(replace(kBase, "kind = \"step\"", "kind = \"\\u001b[31mred\""))
                .find("road.kind: '\\x1b[31mred' is not a road kind"),
            std::string::npos);
  const std::string big = message(replace(kBase, "body_mass_kg = 500", "body_mass_kg = -1e300"));
  EXPECT_NE(big.find("got -1e+300"), std::string::npos) << big;
  EXPECT_LT(big.size(), 200u) << big;
  EXPECT_NE(message(replace(kBase, "step_s = 1e-4", "step_s = -0.1")).find("got -0.1"),
            std::string::npos);
}

}  // namespace
}  // namespace ridelab::scenario
