// Parameter sweeps: expansion, validation before any run, results independent of the threads,
// streamed rows, interrupts that keep what was finished, and resuming.
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ridelab/interrupt.hpp"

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
  EXPECT_EQ(std::get<model::QuarterCarParams>(cases[5].scenario.vehicle).body_mass_kg, 600);
  EXPECT_EQ(std::get<scenario::PidSpec>(cases[5].scenario.controllers[2].params).gains.kp, 300);
  EXPECT_EQ(std::get<scenario::PidSpec>(cases[3].scenario.controllers[2].params).gains.kp, 100);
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
  const auto one = sweep::run(cases, axes, 1, [&](const sweep::Progress&) { ++calls; });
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
  const auto tr = sim::simulate(std::get<model::QuarterCarParams>(sc.vehicle), sc.road, *pid,
                                sc.actuator, sc.sim);
  const auto p = metrics::peaks(tr["deflection_m"]);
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
                         "deflection_max_m",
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

TEST(Sweep, DuplicateKeysAreAnError) {
  const std::string paper = test::source_path("data/paper.toml");
  try {
    sweep::Plan(paper, {sweep::parse_axis("vehicle.body_mass_kg=400,500"),
                        sweep::parse_axis("vehicle.body_mass_kg=600,700")});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.body_mass_kg is varied twice"), std::string::npos)
        << e.what();
  }
  // the same controller by name and by position (the paper's PID is controller 2)
  try {
    sweep::Plan(paper, {sweep::parse_axis("controllers.pid.kp=400,500"),
                        sweep::parse_axis("controllers.2.kp=600,700")});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "controllers.pid.kp and controllers.2.kp are the same key (controller 2 is "
                  "'pid')"),
              std::string::npos)
        << e.what();
  }
  // other keys of that controller, or the same key of another one, are fine
  EXPECT_EQ(sweep::Plan(paper, {sweep::parse_axis("controllers.pid.kp=1,2"),
                                sweep::parse_axis("controllers.2.kd=3,4"),
                                sweep::parse_axis("controllers.1.output_scale=5,6,7")})
                .size(),
            12u);
  EXPECT_THROW(sweep::expand(paper, {sweep::parse_axis("road.height_m=-0.1"),
                                     sweep::parse_axis("road.height_m=-0.2")}),
               std::invalid_argument);
}

TEST(Sweep, PlanComputesEachCaseFromItsIndex) {
  const std::vector<sweep::Axis> axes = {sweep::parse_axis("vehicle.body_mass_kg=400,600"),
                                         sweep::parse_axis("controllers.pid.kp=100,200,300")};
  const sweep::Plan plan(test::source_path("data/paper.toml"), axes);
  const auto cases = sweep::expand(test::source_path("data/paper.toml"), axes);
  ASSERT_EQ(plan.size(), cases.size());
  for (std::size_t c = 0; c < plan.size(); ++c)
    EXPECT_EQ(plan.values(c), cases[c].values) << c;
  EXPECT_EQ(plan.label(4), "vehicle.body_mass_kg=600, controllers.pid.kp=200");
  EXPECT_EQ(std::get<scenario::PidSpec>(plan.read(4).controllers[2].params).gains.kp, 200);
  EXPECT_EQ(plan.controller_names(), (std::vector<std::string>{"passive", "fuzzy", "pid"}));
  EXPECT_THROW(sweep::Plan(test::source_path("data/paper.toml"),
                           {sweep::parse_axis("a.b=1,2,3"), sweep::parse_axis("c.d=1,2")}, {}, 5),
               std::invalid_argument);
}

TEST(Sweep, CheckReadsEveryValueOnceAndNamesTheFirstBadCase) {
  const std::string paper = test::source_path("data/paper.toml");
  std::vector<sweep::Progress> seen;
  const auto keep = [&](const sweep::Progress& p) { seen.push_back(p); };
  // 1 + (3 - 1) + (4 - 1) scenarios for 12 combinations
  sweep::check(sweep::Plan(paper, {sweep::parse_axis("vehicle.body_mass_kg=400,500,600"),
                                   sweep::parse_axis("controllers.pid.kp=1,2,3,4")}),
               2, keep);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().stage, sweep::Progress::Stage::checking);
  EXPECT_EQ(seen.back().done, 6u);
  EXPECT_EQ(seen.back().total, 6u);
  // the bad value 0 is the second of axis 0: case 1 x 4 = 4, named with its combination
  try {
    sweep::check(sweep::Plan(paper, {sweep::parse_axis("vehicle.body_mass_kg=400,0,-1"),
                                     sweep::parse_axis("controllers.pid.kp=1,2,3,-4")}),
                 2);
    FAIL() << "no error";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(
        std::string(e.what()).find("(sweep case 4: vehicle.body_mass_kg=0, controllers.pid.kp=1)"),
        std::string::npos)
        << e.what();
  }
}

// A sweep into a folder, as `ridelab sweep` runs it.
sweep::Outcome run_folder(const sweep::Plan& plan, const std::filesystem::path& dir,
                          const sweep::Prior* prior, std::size_t threads,
                          const sweep::ProgressFn& progress = {}) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const sweep::Identity id = sweep::identify(plan, plan.read(0));
  return sweep::run_into(plan, id, dir.string(), prior, threads, "resume me", progress);
}

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path temp_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("ridelab_sweep_" + name + "_" + std::to_string(::getpid()));
}

TEST(Sweep, StreamedRowsMatchTheInMemoryRun) {
  const std::vector<sweep::Axis> axes = {sweep::parse_axis("controllers.pid.kp=600,2400,1e12"),
                                         sweep::parse_axis("road.height_m=-0.05,-0.1"),
                                         sweep::parse_axis("simulation.duration_s=0.3")};
  const sweep::Plan plan(test::source_path("data/paper.toml"), axes);
  const auto mem = sweep::run(sweep::expand(plan.path(), axes), axes, 2);
  std::vector<sweep::Row> streamed;
  std::size_t last = 0;
  bool ordered = true;
  const auto st = sweep::run(plan, 2, {}, [&](std::size_t c, std::vector<sweep::Row>&& rows) {
    ordered = ordered && (streamed.empty() || c == last + 1);
    last = c;
    for (auto& r : rows)
      streamed.push_back(std::move(r));
  });
  EXPECT_TRUE(ordered);
  EXPECT_EQ(st.signal, 0);
  EXPECT_EQ(st.cases_run, 6u);
  EXPECT_EQ(st.failed_runs, 2u);  // kp 1e12 diverges, at both heights
  ASSERT_EQ(streamed.size(), mem.rows.size());
  for (std::size_t i = 0; i < streamed.size(); ++i) {
    EXPECT_EQ(streamed[i].case_index, mem.rows[i].case_index);
    EXPECT_EQ(streamed[i].status, mem.rows[i].status);
    ASSERT_EQ(streamed[i].values.size(), mem.rows[i].values.size());
    for (std::size_t k = 0; k < streamed[i].values.size(); ++k)
      EXPECT_EQ(std::memcmp(&streamed[i].values[k], &mem.rows[i].values[k], sizeof(double)), 0);
  }
  // skipped cases are neither run nor given to the sink
  std::vector<std::size_t> got;
  const std::vector<bool> skip = {true, false, true, true, false, true};
  const auto st2 = sweep::run(plan, 2, skip,
                              [&](std::size_t c, std::vector<sweep::Row>&&) { got.push_back(c); });
  EXPECT_EQ(got, (std::vector<std::size_t>{1, 4}));
  EXPECT_EQ(st2.cases_run, 2u);
}

TEST(Sweep, ACombinationBadOnlyAsAWholeIsReportedInItsRows) {
  // each step fits each rate alone, but 5e-4 s exceeds the period of 2500 Hz
  const sweep::Plan plan(test::source_path("data/paper.toml"),
                         {sweep::parse_axis("simulation.step_s=1e-4,5e-4"),
                          sweep::parse_axis("simulation.controller_rate_hz=1000,2500"),
                          sweep::parse_axis("simulation.duration_s=0.2")});
  EXPECT_NO_THROW(sweep::check(plan, 2));
  std::vector<std::vector<sweep::Row>> cases;
  sweep::run(plan, 2, {},
             [&](std::size_t, std::vector<sweep::Row>&& rows) { cases.push_back(rows); });
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[2][1].status, "ok");
  ASSERT_EQ(cases[3].size(), 3u);
  for (const auto& row : cases[3]) {
    EXPECT_NE(row.status.find("must not exceed the controller period"), std::string::npos)
        << row.status;
    EXPECT_TRUE(row.values.empty());
  }
  EXPECT_EQ(cases[3][2].controller, "pid");
}

TEST(Sweep, AnInterruptKeepsTheFinishedCasesAndAResumeCompletesThem) {
  const sweep::Plan plan(test::source_path("data/paper.toml"),
                         {sweep::parse_axis("controllers.pid.kp=" +
                                            [] {
                                              std::string v;
                                              for (int k = 1; k <= 100; ++k)
                                                v += (k > 1 ? "," : "") + std::to_string(100 * k);
                                              return v;
                                            }()),
                          sweep::parse_axis("road.height_m=-0.05,-0.1"),
                          sweep::parse_axis("simulation.duration_s=0.3")});
  const auto whole = temp_dir("whole"), part = temp_dir("part"), rest = temp_dir("rest");
  const sweep::Outcome full = run_folder(plan, whole, nullptr, 2);
  ASSERT_EQ(full.stats.signal, 0);
  EXPECT_EQ(full.table, "sweep.csv");
  EXPECT_EQ(full.cases_done, 200u);

  // Ctrl-C as soon as a case has finished, from the progress callback (the calling thread)
  clear_interrupt();
  const auto stop_early = [](const sweep::Progress& p) {
    if (p.done > p.before) request_interrupt(SIGINT);
  };
  const sweep::Outcome cut = run_folder(plan, part, nullptr, 2, stop_early);
  clear_interrupt();
  EXPECT_EQ(cut.stats.signal, SIGINT);
  EXPECT_EQ(cut.table, "sweep.partial.csv");
  ASSERT_GE(cut.cases_done, 1u);
  ASSERT_LT(cut.cases_done, 200u) << "the sweep finished before the interrupt; make it longer";
  EXPECT_FALSE(std::filesystem::exists(part / "sweep.csv"));
  EXPECT_NE(file_text(part / "sweep.json").find("\"complete\": false"), std::string::npos);
  // the partial rows are exactly rows of the whole table
  {
    std::istringstream lines(file_text(part / "sweep.partial.csv"));
    const std::string all = file_text(whole / "sweep.csv");
    std::string line;
    std::size_t n = 0;
    while (std::getline(lines, line)) {
      EXPECT_NE(all.find(line + "\n"), std::string::npos) << line;
      ++n;
    }
    EXPECT_EQ(n, 1 + 3 * cut.cases_done);
  }

  const sweep::Identity id = sweep::identify(plan, plan.read(0));
  const sweep::Prior prior = sweep::read_prior(part.string(), id, plan);
  EXPECT_FALSE(prior.complete);
  EXPECT_EQ(prior.cases_done, cut.cases_done);
  std::size_t calls = 0;
  const sweep::Outcome done = run_folder(plan, rest, &prior, 2, [&](const sweep::Progress& p) {
    EXPECT_EQ(p.before, cut.cases_done);
    ++calls;
  });
  EXPECT_GE(calls, 1u);
  EXPECT_EQ(done.stats.signal, 0);
  EXPECT_EQ(done.stats.cases_run, 200u - cut.cases_done);
  EXPECT_EQ(done.table, "sweep.csv");
  EXPECT_EQ(file_text(rest / "sweep.csv"), file_text(whole / "sweep.csv"));  // byte for byte
  const sweep::Prior finished = sweep::read_prior(rest.string(), id, plan);
  EXPECT_TRUE(finished.complete);
  for (const auto& d : {whole, part, rest})
    std::filesystem::remove_all(d);
}

TEST(Sweep, AResumeChecksThatItIsTheSameSweep) {
  const std::vector<sweep::Axis> axes = {
      sweep::parse_axis("controllers.pid.kp=600,700,800,900,1000,1100,1200,1300,1400,1500"),
      sweep::parse_axis("simulation.duration_s=0.2")};
  const sweep::Plan plan(test::source_path("data/paper.toml"), axes);
  const auto dir = temp_dir("same");
  clear_interrupt();
  const auto cut = run_folder(plan, dir, nullptr, 1, [](const sweep::Progress& p) {
    if (p.stage == sweep::Progress::Stage::running) request_interrupt(SIGTERM);
  });
  clear_interrupt();
  EXPECT_EQ(cut.stats.signal, SIGTERM);
  const sweep::Identity id = sweep::identify(plan, plan.read(0));
  EXPECT_NO_THROW(sweep::read_prior(dir.string(), id, plan));
  const auto message = [&](const sweep::Identity& other, const std::string& where) {
    try {
      sweep::read_prior(where, other, plan);
    } catch (const sweep::ResumeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  sweep::Identity other_axes = id;
  other_axes.axes[0].values = {"600", "1300"};
  EXPECT_NE(message(other_axes, dir.string()).find("holds another sweep: it varied "),
            std::string::npos)
      << message(other_axes, dir.string());
  sweep::Identity edited = id;
  edited.inputs_hash = "fnv1a64:0000000000000000";
  EXPECT_NE(message(edited, dir.string()).find("a file it reads has changed"), std::string::npos);
  sweep::Identity moved = id;
  moved.scenario = "/elsewhere/paper.toml";
  EXPECT_NE(message(moved, dir.string()).find("it swept "), std::string::npos);
  EXPECT_NE(message(id, (dir / "nowhere").string()).find("is not a folder"), std::string::npos);
  std::filesystem::remove(dir / "sweep.json");
  EXPECT_NE(message(id, dir.string()).find("holds no sweep.json"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridelab
