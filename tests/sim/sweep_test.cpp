// Parameter sweeps: expansion, validation before any run, results independent of the threads.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "ridelab/metrics/peaks.hpp"
#include "ridelab/sweep/sweep.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab {
namespace {

TEST(Sweep, ParsesAxes) {
  const auto a = sweep::parse_axis("controllers.pid.kp = 600, 1200 ,2400");
  EXPECT_EQ(a.key, "controllers.pid.kp");
  EXPECT_EQ(a.values, (std::vector<std::string>{"600", "1200", "2400"}));
  const auto b = sweep::parse_axis(R"(controllers.fuzzy.inputs=["a","b"],["c, d"],"x,y")");
  EXPECT_EQ(b.values, (std::vector<std::string>{R"(["a","b"])", R"(["c, d"])", R"("x,y")"}));
  for (const char* bad : {"novalue", "=1,2", "k=", "k=1,,2", "k=1,"})
    EXPECT_THROW(sweep::parse_axis(bad), std::invalid_argument) << bad;
}

TEST(Sweep, ExpandsEveryCombinationLastAxisFastest) {
  const auto cases = sweep::expand(test::source_path("data/paper.toml"),
                                   {sweep::parse_axis("vehicle.body_mass_kg=400,600"),
                                    sweep::parse_axis("controllers.pid.kp=100,200,300")});
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[1].values, (std::vector<std::string>{"400", "200"}));
  EXPECT_EQ(cases[5].scenario.vehicle.body_mass_kg, 600);
  EXPECT_EQ(cases[5].scenario.controllers[2].pid.kp, 300);
  EXPECT_EQ(cases[3].scenario.controllers[2].pid.kp, 100);
}

TEST(Sweep, BadCaseStopsBeforeAnyRun) {
  try {
    sweep::expand(test::source_path("data/paper.toml"),
                  {sweep::parse_axis("vehicle.body_mass_kg=400,0")});
    FAIL() << "no error";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("(sweep case 1: vehicle.body_mass_kg=0)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sweep::expand(test::source_path("data/paper.toml"),
                             {sweep::parse_axis("a.b=1,2,3"), sweep::parse_axis("c.d=1,2")}, 5),
               std::invalid_argument);
}

TEST(Sweep, ResultsDoNotDependOnThreadsAndMatchASingleRun) {
  const std::vector<sweep::Axis> axes = {sweep::parse_axis("controllers.pid.kp=600,2400"),
                                         sweep::parse_axis("road.height_m=-0.05,-0.1,-0.15")};
  auto cases = sweep::expand(test::source_path("data/paper.toml"), axes);
  for (auto& c : cases)
    c.scenario.sim.duration_s = 1.0;
  std::size_t calls = 0;
  const auto one = sweep::run(cases, axes, 1, [&](std::size_t, std::size_t) { ++calls; });
  const auto two = sweep::run(cases, axes, 2);
  EXPECT_GE(calls, 1u);
  ASSERT_EQ(one.rows.size(), 18u);
  ASSERT_EQ(two.rows.size(), 18u);
  for (std::size_t i = 0; i < one.rows.size(); ++i) {
    EXPECT_EQ(one.rows[i].case_index, i / 3);
    EXPECT_EQ(one.rows[i].controller, two.rows[i].controller);
    ASSERT_EQ(one.rows[i].values.size(), two.rows[i].values.size());
    for (std::size_t k = 0; k < one.rows[i].values.size(); ++k) {  // bit for bit (NaN too)
      const double a = one.rows[i].values[k], b = two.rows[i].values[k];
      EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << one.metric_names[k] << ": " << a << " " << b;
    }
  }
  // case 4 = (kp 2400, W -0.1), its PID row, against a run of its own
  const auto& sc = cases[4].scenario;
  auto pid = scenario::make_controller(sc.controllers[2]);
  const auto tr = sim::simulate(sc.vehicle, sc.road, *pid, sc.actuator, sc.sim);
  const auto p = metrics::peaks(tr.deflection_m);
  const auto& row = one.rows[4 * 3 + 2];
  ASSERT_EQ(row.controller, "pid");
  EXPECT_EQ(row.values[0], p.max);
  EXPECT_EQ(row.values[2], p.width);
}

TEST(Sweep, ADivergingCaseIsReportedNotFatal) {
  const std::vector<sweep::Axis> axes = {sweep::parse_axis("controllers.pid.kp=1200,1e12")};
  const auto r = sweep::run(sweep::expand(test::source_path("data/paper.toml"), axes), axes, 2);
  ASSERT_EQ(r.rows.size(), 6u);
  EXPECT_EQ(r.rows[2].status, "ok");
  EXPECT_NE(r.rows[5].status.find("diverged"), std::string::npos) << r.rows[5].status;
  EXPECT_TRUE(r.rows[5].values.empty());
  EXPECT_EQ(r.rows[4].status, "ok");  // the fuzzy controller of that case ran
}

TEST(Sweep, CommandWritesOneCsv) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_sweep_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto r = test::run(
      "sweep data/paper.toml --vary controllers.pid.kp=600,1200 --vary "
      "simulation.duration_s=0.5 --threads 2 --out " +
      dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("sweep: 2/2 cases"), std::string::npos) << r.err;
  std::ifstream in(dir / "sweep.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("case,controllers.pid.kp,simulation.duration_s,controller,status,"
                         "deflection_m_max",
                         0),
            0u)
      << header;
  std::size_t n = 0;
  while (std::getline(in, line))
    ++n;
  EXPECT_EQ(n, 6u);
  const auto bad =
      test::run("sweep data/paper.toml --vary vehicle.mass=1 --out " + (dir / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("vehicle.mass (as overridden): unknown key"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridelab
