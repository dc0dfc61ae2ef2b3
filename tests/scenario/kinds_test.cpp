// The scenario's kinds (issue 13): [vehicle] model quarter_car, quarter_car_cargo and half_car
// with their tables, the road's travel speed, and controllers reading only their own keys. Every
// bad input names the file, the line and the dotted key.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "../../fuzz/reader_checks.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sweep/sweep.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::scenario {
namespace {

// Line numbers are part of the cases below: keep them.
const std::string kHalfCar = R"(name = "h"
[simulation]
duration_s = 0.5
step_s = 1e-4
controller_rate_hz = 1000
[vehicle]
model = "half_car"
body_mass_kg = 1500
pitch_inertia_kg_m2 = 2500
[vehicle.front]
axle_to_cg_m = 1.2
wheel_mass_kg = 40
spring_rate_N_per_m = 30000
damping_N_s_per_m = 2500
tyre_rate_N_per_m = 200000
tyre_damping_N_s_per_m = 0
[vehicle.rear]
axle_to_cg_m = 1.6
wheel_mass_kg = 45
spring_rate_N_per_m = 35000
damping_N_s_per_m = 2800
tyre_rate_N_per_m = 210000
tyre_damping_N_s_per_m = 10
[vehicle.cargo]
mass_kg = 300
stiffness_N_per_m = 150000
damping_N_s_per_m = 900
restrained = false
position_m = -1.0
[road]
kind = "bump"
height_m = 0.1
speed_m_per_s = 10
[[controllers]]
name = "passive"
kind = "passive"
)";

const std::string kCargoQuarterCar = R"(name = "q"
[simulation]
duration_s = 0.5
step_s = 1e-4
controller_rate_hz = 1000
[vehicle]
model = "quarter_car_cargo"
body_mass_kg = 450
[vehicle.cargo]
mass_kg = 80
stiffness_N_per_m = 200000
damping_N_s_per_m = 1200
[road]
kind = "step"
[[controllers]]
name = "passive"
kind = "passive"
)";

std::string scenario_file(const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_kinds_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "s.toml";
  std::ofstream(path) << text;
  return path.string();
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  if (p != std::string::npos) s.replace(p, a.size(), b);
  return s;
}

TEST(ScenarioKinds, HalfCarReadsBackEveryValue) {
  const Scenario s = read_scenario(scenario_file(kHalfCar));
  ASSERT_TRUE(std::holds_alternative<model::HalfCarParams>(s.vehicle));
  EXPECT_EQ(model::kind_name(s.vehicle), "half_car");
  const auto& v = std::get<model::HalfCarParams>(s.vehicle);
  EXPECT_EQ(v.body_mass_kg, 1500);
  EXPECT_EQ(v.pitch_inertia_kg_m2, 2500);
  const std::pair<const model::AxleParams*, std::vector<double>> axles[] = {
      {&v.front, {1.2, 40, 30000, 2500, 200000, 0}}, {&v.rear, {1.6, 45, 35000, 2800, 210000, 10}}};
  for (const auto& [a, want] : axles) {
    EXPECT_EQ(a->axle_to_cg_m, want[0]);
    EXPECT_EQ(a->wheel_mass_kg, want[1]);
    EXPECT_EQ(a->spring_rate_N_per_m, want[2]);
    EXPECT_EQ(a->damping_N_s_per_m, want[3]);
    EXPECT_EQ(a->tyre_rate_N_per_m, want[4]);
    EXPECT_EQ(a->tyre_damping_N_s_per_m, want[5]);
  }
  ASSERT_TRUE(v.cargo.has_value());
  EXPECT_EQ(v.cargo->mass_kg, 300);
  EXPECT_EQ(v.cargo->stiffness_N_per_m, 150000);
  EXPECT_EQ(v.cargo->damping_N_s_per_m, 900);
  EXPECT_FALSE(v.cargo->restrained);
  EXPECT_EQ(v.cargo->position_m, -1.0);
  EXPECT_EQ(s.road_speed_m_per_s, 10);  // the bump's own speed
  // without [vehicle.cargo]: no cargo
  const std::string no_cargo = replace(kHalfCar,
                                       "[vehicle.cargo]\nmass_kg = 300\nstiffness_N_per_m = "
                                       "150000\ndamping_N_s_per_m = 900\nrestrained = "
                                       "false\nposition_m = -1.0\n",
                                       "");
  EXPECT_FALSE(
      std::get<model::HalfCarParams>(read_scenario(scenario_file(no_cargo)).vehicle).cargo);
}

TEST(ScenarioKinds, CargoQuarterCarReadsBackEveryValue) {
  const Scenario s = read_scenario(scenario_file(kCargoQuarterCar));
  ASSERT_TRUE(std::holds_alternative<model::QuarterCarCargoParams>(s.vehicle));
  const auto& v = std::get<model::QuarterCarCargoParams>(s.vehicle);
  EXPECT_EQ(v.car.body_mass_kg, 450);
  EXPECT_EQ(v.car.wheel_mass_kg, 200);  // the paper's, by default
  EXPECT_EQ(v.car.tyre_damping_N_s_per_m, 8620);
  EXPECT_EQ(v.cargo.mass_kg, 80);
  EXPECT_EQ(v.cargo.stiffness_N_per_m, 200000);
  EXPECT_EQ(v.cargo.damping_N_s_per_m, 1200);
  EXPECT_TRUE(v.cargo.restrained);     // by default
  EXPECT_EQ(s.road_speed_m_per_s, 0);  // a step has no speed, and none was given
}

TEST(ScenarioKinds, ThePaperScenarioReadsToTheSameQuarterCar) {
  const Scenario s = read_scenario(test::source_path("data/paper.toml"));
  ASSERT_TRUE(std::holds_alternative<model::QuarterCarParams>(s.vehicle));
  const auto& v = std::get<model::QuarterCarParams>(s.vehicle);
  EXPECT_EQ(v.body_mass_kg, 500);
  EXPECT_EQ(v.wheel_mass_kg, 200);
  EXPECT_EQ(v.spring_rate_N_per_m, 70500);
  EXPECT_EQ(v.tyre_rate_N_per_m, 150000);
  EXPECT_EQ(v.damping_N_s_per_m, 370);
  EXPECT_EQ(v.tyre_damping_N_s_per_m, 8620);
  EXPECT_EQ(s.road_speed_m_per_s, 0);
  ASSERT_EQ(s.controllers.size(), 3u);
  EXPECT_EQ(s.controllers[0].kind(), ControllerKind::passive);
  EXPECT_EQ(s.controllers[1].kind(), ControllerKind::fuzzy);
  EXPECT_EQ(s.controllers[2].kind(), ControllerKind::pid);
  const auto& pid = std::get<PidSpec>(s.controllers[2].params).gains;
  EXPECT_EQ(pid.kp, 1200);
  EXPECT_EQ(pid.ki, 500);
  EXPECT_EQ(pid.kd, 450);
  const auto& fz = std::get<FuzzySpec>(s.controllers[1].params);
  EXPECT_EQ(fz.fis_path, test::source_path("data/paper.fis"));
  EXPECT_EQ(fz.eval.points, 101u);
  EXPECT_EQ(input_files(s), (std::vector<std::string>{test::source_path("data/paper.toml"),
                                                      test::source_path("data/paper.fis")}));
}

TEST(ScenarioKinds, RoadSpeedOfEachKind) {
  const std::string bump = "kind = \"bump\"\nheight_m = 0.1\nspeed_m_per_s = 10";
  const std::pair<std::string, double> rows[] = {
      {"kind = \"bump\"\nspeed_m_per_s = 12.5", 12.5},
      {"kind = \"bump\"", 10},  // the kind's default
      {"kind = \"pothole\"\nspeed_m_per_s = 7", 7},
      {"kind = \"speed_bump\"", 5},
      {"kind = \"iso8608\"\nspeed_km_h = 36", 10},
      {"kind = \"iso8608\"\nspeed_m_per_s = 22", 22},
      {"kind = \"step\"\nspeed_m_per_s = 20", 20},  // a road in time: the travel speed
      {"kind = \"ramp\"\nspeed_m_per_s = 3", 3},
      {"kind = \"sine\"\nspeed_m_per_s = 8", 8},
  };
  for (const auto& [text, speed] : rows) {
    SCOPED_TRACE(text);
    const Scenario s = read_scenario(scenario_file(replace(kHalfCar, bump, text)));
    EXPECT_DOUBLE_EQ(s.road_speed_m_per_s, speed);
  }
  // the quarter car needs no speed on a road in time
  EXPECT_EQ(
      read_scenario(scenario_file(replace(kCargoQuarterCar, "kind = \"step\"", "kind = \"sine\"")))
          .road_speed_m_per_s,
      0);
}

TEST(ScenarioKinds, RoadSpeedOfACsvProfile) {
  const auto dir = std::filesystem::path(scenario_file(kHalfCar)).parent_path();
  std::ofstream(dir / "t.csv") << "t_s,height_m\n0,0\n1,0.1\n";
  std::ofstream(dir / "x.csv") << "x_m,height_m\n0,0\n100,0.1\n";
  const std::string bump = "kind = \"bump\"\nheight_m = 0.1\nspeed_m_per_s = 10";
  EXPECT_EQ(
      read_scenario(scenario_file(replace(kHalfCar, bump, "kind = \"csv\"\nfile = \"x.csv\"")))
          .road_speed_m_per_s,
      10);  // a profile in x: its default speed
  EXPECT_EQ(
      read_scenario(scenario_file(replace(kHalfCar, bump,
                                          "kind = \"csv\"\nfile = \"t.csv\"\nspeed_m_per_s = 15")))
          .road_speed_m_per_s,
      15);
  EXPECT_EQ(read_scenario(scenario_file(replace(kCargoQuarterCar, "kind = \"step\"",
                                                "kind = \"csv\"\nfile = \"t.csv\"")))
                .road_speed_m_per_s,
            0);
  try {
    read_scenario(scenario_file(replace(kHalfCar, bump, "kind = \"csv\"\nfile = \"t.csv\"")));
    ADD_FAILURE() << "a half car on a profile in time without a speed";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "road.speed_m_per_s") << e.what();
    EXPECT_EQ(e.line(), 30u) << e.what();
  }
}

struct BadCase {
  std::string text;
  std::string field;
  std::size_t line;
  std::string needle;
};

std::vector<BadCase> bad_cases() {
  const std::string h = kHalfCar, q = kCargoQuarterCar;
  const std::string bump = "kind = \"bump\"\nheight_m = 0.1\nspeed_m_per_s = 10";
  const std::string rear =
      "[vehicle.rear]\naxle_to_cg_m = 1.6\nwheel_mass_kg = 45\nspring_rate_N_per_m = "
      "35000\ndamping_N_s_per_m = 2800\ntyre_rate_N_per_m = 210000\ntyre_damping_N_s_per_m = 10\n";
  const std::string q_cargo =
      "[vehicle.cargo]\nmass_kg = 80\nstiffness_N_per_m = 200000\ndamping_N_s_per_m = 1200\n";
  return {
      // an unknown model lists the models
      {replace(h, "model = \"half_car\"", "model = \"truck\""), "vehicle.model", 7,
       "'truck' is not a vehicle model; expected quarter_car, quarter_car_cargo or half_car"},
      {replace(h, "model = \"half_car\"", "model = 3"), "vehicle.model", 7, "expected a string"},
      // a step too long for the stiffest motion (stiff packaging under a light cargo)
      {replace(q, "stiffness_N_per_m = 200000", "stiffness_N_per_m = 1e12"), "simulation.step_s", 4,
       "is too long for this vehicle's fastest motion"},
      // the exact discretisation needs a linear plant: unrestrained cargo is not one
      {replace(h, "controller_rate_hz = 1000\n", "controller_rate_hz = 1000\nsolver = \"exact\"\n"),
       "simulation.solver", 6, "\"exact\" needs a linear plant"},
      // half car: negative, zero and missing parameters, each at its own key
      {replace(h, "wheel_mass_kg = 40", "wheel_mass_kg = -3"), "vehicle.front.wheel_mass_kg", 12,
       "must be a positive finite number, got -3"},
      {replace(h, "axle_to_cg_m = 1.6", "axle_to_cg_m = 0"), "vehicle.rear.axle_to_cg_m", 18,
       "must be a positive finite number, got 0"},
      {replace(h, "damping_N_s_per_m = 2500", "damping_N_s_per_m = -1"),
       "vehicle.front.damping_N_s_per_m", 14, "must be a non-negative finite number, got -1"},
      {replace(h, "tyre_rate_N_per_m = 210000", "tyre_rate_N_per_m = nan"),
       "vehicle.rear.tyre_rate_N_per_m", 22, "must be a positive finite number, got nan"},
      {replace(h, "pitch_inertia_kg_m2 = 2500", "pitch_inertia_kg_m2 = 0"),
       "vehicle.pitch_inertia_kg_m2", 9, "must be a positive finite number, got 0"},
      {replace(h, "body_mass_kg = 1500\n", ""), "vehicle.body_mass_kg", 6, "is required"},
      {replace(h, "damping_N_s_per_m = 2800\n", ""), "vehicle.rear.damping_N_s_per_m", 17,
       "is required"},
      {replace(h, "spring_rate_N_per_m = 30000", "spring_rate_N_per_m = \"soft\""),
       "vehicle.front.spring_rate_N_per_m", 13, "expected a number"},
      {replace(h, rear, ""), "vehicle.rear", 6,
       "is required for model = \"half_car\": a table [vehicle.rear] with axle_to_cg_m"},
      {replace(h, "tyre_damping_N_s_per_m = 0", "tyre_damping_N_s_per_m = 0\ncamber_rad = 0"),
       "vehicle.front.camber_rad", 17, "unknown key; expected one of axle_to_cg_m, wheel_mass_kg"},
      {replace(h, "pitch_inertia_kg_m2 = 2500", "pitch_inertia_kg_m2 = 2500\nwheel_mass_kg = 40"),
       "vehicle.wheel_mass_kg", 10, "unknown key; expected one of model, body_mass_kg"},
      // half car cargo: beyond the body, missing, bad
      {replace(h, "position_m = -1.0", "position_m = -2.5"), "vehicle.cargo.position_m", 29,
       "-2.5 m is beyond the body: it must lie between the rear axle (-1.6 m) and the front axle "
       "(1.2 m)"},
      {replace(h, "position_m = -1.0", "position_m = 1.3"), "vehicle.cargo.position_m", 29,
       "is beyond the body"},
      {replace(h, "position_m = -1.0\n", ""), "vehicle.cargo.position_m", 24,
       "is required: where the cargo sits"},
      {replace(h, "mass_kg = 300", "mass_kg = -1"), "vehicle.cargo.mass_kg", 25,
       "must be a positive finite number, got -1"},
      {replace(h, "restrained = false", "restrained = \"no\""), "vehicle.cargo.restrained", 28,
       "expected true or false"},
      {replace(h, "restrained = false", "secured = false"), "vehicle.cargo.secured", 28,
       "unknown key; expected one of mass_kg, stiffness_N_per_m, damping_N_s_per_m, restrained, "
       "position_m"},
      // half car road: a road in time needs the travel speed
      {replace(h, bump, "kind = \"step\""), "road.speed_m_per_s", 30,
       "is required for model = \"half_car\" on a road in time (kind = \"step\"): the rear wheel "
       "meets the road wheelbase / speed (2.8 m / speed) after the front one"},
      {replace(h, bump, "kind = \"sine\""), "road.speed_m_per_s", 30, "wheelbase / speed"},
      {replace(h, bump, "kind = \"step\"\nspeed_m_per_s = 0"), "road.speed_m_per_s", 32,
       "must be > 0, got 0"},
      {replace(h, bump, "kind = \"ramp\"\nspeed_m_per_s = -4"), "road.speed_m_per_s", 32,
       "must be > 0, got -4"},
      {replace(h, bump, "kind = \"step\"\nspeed_km_h = 40"), "road.speed_km_h", 32,
       "unknown key; expected one of kind, height_m, start_s, speed_m_per_s"},
      // cargo on a model that cannot carry one
      {replace(q, "model = \"quarter_car_cargo\"", "model = \"quarter_car\""), "vehicle.cargo", 9,
       "model = \"quarter_car\" cannot carry cargo; the models that can: quarter_car_cargo and "
       "half_car"},
      {replace(q, "model = \"quarter_car_cargo\"\n", ""), "vehicle.cargo", 8,
       "model = \"quarter_car\" cannot carry cargo"},  // the default model
      // the cargo quarter car
      {replace(q, q_cargo, ""), "vehicle.cargo", 6,
       "is required for model = \"quarter_car_cargo\": a table [vehicle.cargo] with mass_kg"},
      {replace(q, "stiffness_N_per_m = 200000\n", ""), "vehicle.cargo.stiffness_N_per_m", 9,
       "is required"},
      {replace(q, "damping_N_s_per_m = 1200", "damping_N_s_per_m = -5"),
       "vehicle.cargo.damping_N_s_per_m", 12, "must be a non-negative finite number, got -5"},
      {replace(q, "mass_kg = 80", "mass_kg = 0"), "vehicle.cargo.mass_kg", 10,
       "must be a positive finite number, got 0"},
      {replace(q, "body_mass_kg = 450", "body_mass_kg = -3"), "vehicle.body_mass_kg", 8,
       "must be a positive finite number, got -3"},
      {replace(q, "damping_N_s_per_m = 1200", "damping_N_s_per_m = 1200\nposition_m = 0.5"),
       "vehicle.cargo.position_m", 13, "only a half car's cargo has a position"},
      {replace(q, "[road]", "[vehicle.front]\naxle_to_cg_m = 1\n[road]"), "vehicle.front", 13,
       "unknown key; expected one of model, body_mass_kg"},
      {replace(q, "[vehicle.cargo]\n", "cargo = 3\n[x]\n"), "vehicle.cargo", 9,
       "expected a table [vehicle.cargo]"},
      // controllers read their own keys only
      {q + "[[controllers]]\nname = \"pid\"\nkind = \"pid\"\nfis = \"paper.fis\"\n",
       "controllers[1].fis", 21, "unknown key; expected one of name, kind, kp, ki, kd"},
      {q + "[[controllers]]\nname = \"p2\"\nkind = \"passive\"\nkp = 1\n", "controllers[1].kp", 21,
       "unknown key; expected one of name, kind"},
      {q + "[[controllers]]\nname = \"x\"\nkind = \"sky_hook\"\n", "controllers[1].kind", 20,
       "'sky_hook' is not a controller kind; expected passive, pid, fuzzy, blend, fuzzy_pid, "
       "skyhook"},
  };
}

TEST(ScenarioKinds, EveryBadInputNamesItsKeyAndLine) {
  const auto cases = bad_cases();
  EXPECT_GE(cases.size(), 37u);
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
      EXPECT_EQ(e.field(), c.field) << what;
      EXPECT_FALSE(e.overridden()) << what;
      EXPECT_NE(e.message().find(c.needle), std::string::npos) << what;
      EXPECT_EQ(what, path + ":" + std::to_string(c.line) + ": " + c.field + ": " + e.message());
    }
  }
}

TEST(ScenarioKinds, OverridesReachNestedTables) {
  const std::string path = scenario_file(kHalfCar);
  const Scenario s = read_scenario(path, {{"vehicle.front.damping_N_s_per_m", "3100"},
                                          {"vehicle.rear.wheel_mass_kg", "50.5"},
                                          {"vehicle.cargo.mass_kg", "500"},
                                          {"vehicle.cargo.restrained", "true"},
                                          {"vehicle.cargo.position_m", "0.25"}});
  const auto& v = std::get<model::HalfCarParams>(s.vehicle);
  EXPECT_EQ(v.front.damping_N_s_per_m, 3100);
  EXPECT_EQ(v.rear.damping_N_s_per_m, 2800);  // untouched
  EXPECT_EQ(v.rear.wheel_mass_kg, 50.5);
  EXPECT_EQ(v.cargo->mass_kg, 500);
  EXPECT_TRUE(v.cargo->restrained);
  EXPECT_EQ(v.cargo->position_m, 0.25);

  // a bad overridden value: named, without a line
  const auto error = [](const std::string& file, const std::vector<Override>& o) {
    try {
      read_scenario(file, o);
    } catch (const ScenarioError& e) {
      return e;
    }
    return ScenarioError("no error");
  };
  const ScenarioError bad = error(path, {{"vehicle.rear.wheel_mass_kg", "-1"}});
  EXPECT_EQ(bad.field(), "vehicle.rear.wheel_mass_kg") << bad.what();
  EXPECT_EQ(bad.line(), 0u) << bad.what();
  EXPECT_TRUE(bad.overridden()) << bad.what();
  EXPECT_EQ(std::string(bad.what()),
            path +
                ": vehicle.rear.wheel_mass_kg (as overridden): must be a positive finite "
                "number, got -1");
  const ScenarioError beyond = error(path, {{"vehicle.cargo.position_m", "9"}});
  EXPECT_EQ(beyond.field(), "vehicle.cargo.position_m") << beyond.what();
  EXPECT_TRUE(beyond.overridden()) << beyond.what();

  // overrides that make the paper's car a cargo quarter car, or try cargo on the quarter car
  const std::string paper = test::source_path("data/paper.toml");
  const Scenario laden = read_scenario(paper, {{"vehicle.model", "quarter_car_cargo"},
                                               {"vehicle.cargo.mass_kg", "50"},
                                               {"vehicle.cargo.stiffness_N_per_m", "1e5"},
                                               {"vehicle.cargo.damping_N_s_per_m", "300"}});
  const auto& lc = std::get<model::QuarterCarCargoParams>(laden.vehicle);
  EXPECT_EQ(lc.car.body_mass_kg, 500);
  EXPECT_EQ(lc.cargo.mass_kg, 50);
  EXPECT_EQ(lc.cargo.stiffness_N_per_m, 1e5);
  const ScenarioError no_cargo = error(paper, {{"vehicle.cargo.mass_kg", "50"}});
  EXPECT_EQ(no_cargo.field(), "vehicle.cargo") << no_cargo.what();
  EXPECT_TRUE(no_cargo.overridden()) << no_cargo.what();
  EXPECT_NE(no_cargo.message().find("cannot carry cargo"), std::string::npos) << no_cargo.what();
}

TEST(ScenarioKinds, SweepAxesOverNestedKeys) {
  const std::string path = scenario_file(kHalfCar);
  const sweep::Plan plan(path, {sweep::parse_axis("vehicle.front.damping_N_s_per_m=2000,3000"),
                                sweep::parse_axis("vehicle.cargo.mass_kg=100,200,400")});
  ASSERT_EQ(plan.size(), 6u);
  for (std::size_t c = 0; c < plan.size(); ++c) {
    SCOPED_TRACE(plan.label(c));
    const auto v = std::get<model::HalfCarParams>(plan.read(c).vehicle);
    EXPECT_EQ(std::to_string(static_cast<int>(v.front.damping_N_s_per_m)), plan.values(c)[0]);
    EXPECT_EQ(std::to_string(static_cast<int>(v.cargo->mass_kg)), plan.values(c)[1]);
  }
}

TEST(ScenarioKinds, KindNamesComeFromTheirTables) {
  EXPECT_EQ(controller_kinds(),
            (std::vector<std::string>{"passive", "pid", "fuzzy", "blend", "fuzzy_pid", "skyhook",
                                      "add", "lqr", "fuzzy_c", "mpc"}));
  for (std::size_t i = 0; i < controller_kinds().size(); ++i)
    EXPECT_EQ(kind_name(static_cast<ControllerKind>(i)), controller_kinds()[i]);
  EXPECT_EQ(road::profile_kinds().size(), std::variant_size_v<road::Profile>);
  EXPECT_EQ(road::kind_name(road::Table{}), "csv");
  EXPECT_EQ(road::kind_name(road::Iso8608Road{}), "iso8608");
  // the message for an unknown road kind lists the same names
  try {
    read_scenario(scenario_file(replace(kCargoQuarterCar, "kind = \"step\"", "kind = \"gravel\"")));
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.message(),
              "'gravel' is not a road kind; expected step, ramp, bump, pothole, sine, csv, "
              "speed_bump or iso8608");
  }
}

// The fuzzer's seeds with the new tables are scenarios that read (a seed the reader refused
// would seed nothing but the error path), with the vehicle and road speed they say.
TEST(ScenarioKinds, FuzzSeedsWithTheNewTablesRead) {
  const fuzz::ScenarioFolder folder(test::source_path(""));
  const std::pair<const char*, std::size_t> seeds[] = {
      {"half-car-cargo.toml", 2}, {"half-car-time-road.toml", 2}, {"quarter-car-cargo.toml", 1}};
  for (const auto& [file, kind] : seeds) {
    SCOPED_TRACE(file);
    std::ifstream in(test::source_path(std::string("fuzz/seeds/scenario/") + file));
    std::stringstream text;
    text << in.rdbuf();
    std::ofstream(folder.scenario_path()) << text.str();
    const Scenario s = read_scenario(folder.scenario_path());
    EXPECT_EQ(s.vehicle.index(), kind);
    EXPECT_GT(s.road_speed_m_per_s, 0);
    EXPECT_EQ(fuzz::check_scenario(text.str(), folder), "");
  }
}

// At the command line a bad vehicle is one line naming the key, exit 2, and nothing written.
TEST(ScenarioKinds, TheCommandLineExitsTwoNamingTheKey) {
  const std::pair<std::string, std::string> rows[] = {
      {replace(kHalfCar, "wheel_mass_kg = 40", "wheel_mass_kg = -3"),
       ":12: vehicle.front.wheel_mass_kg: must be a positive finite number, got -3"},
      {replace(kHalfCar, "position_m = -1.0", "position_m = 4"),
       ":29: vehicle.cargo.position_m: 4 m is beyond the body"},
      {replace(kCargoQuarterCar, "model = \"quarter_car_cargo\"", "model = \"quarter_car\""),
       ":9: vehicle.cargo: model = \"quarter_car\" cannot carry cargo"},
      {replace(kCargoQuarterCar, "model = \"quarter_car_cargo\"", "model = \"bus\""),
       ":7: vehicle.model: 'bus' is not a vehicle model; expected quarter_car, quarter_car_cargo "
       "or half_car"},
  };
  const auto out = std::filesystem::path(scenario_file("")).parent_path() / "cli-out";
  for (const auto& [text, needle] : rows) {
    SCOPED_TRACE(needle);
    std::filesystem::remove_all(out);
    const std::string path = scenario_file(text);
    const test::Result r = test::run("simulate " + path + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(path + needle), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace ridelab::scenario
