// The optimiser on problems with closed-form answers, tuning the paper's PID, determinism, and
// the errors of bad objectives and bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ridelab/tune/tune.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::tune {
namespace {

Problem sphere() {
  Problem p;
  p.lo = {-5, -5, -5};
  p.hi = {5, 5, 5};
  p.fitness = [](const std::vector<double>& x) {
    const double c[3] = {1.0, -2.0, 0.5};
    double f = 0;
    for (int i = 0; i < 3; ++i)
      f += (x[i] - c[i]) * (x[i] - c[i]);
    return std::vector<double>{f};
  };
  return p;
}

// Each single-objective algorithm finds the minimum of a shifted sphere, x* = (1, -2, 0.5).
TEST(Optimise, FindsTheKnownOptimum) {
  for (Algorithm a : {Algorithm::ga, Algorithm::pso, Algorithm::cmaes, Algorithm::de}) {
    Options o;
    o.algorithm = a;
    o.generations = 150;
    o.population = 24;
    o.seed = 7;
    o.threads = 2;
    const Optimum r = optimise(sphere(), o);
    const double tol = a == Algorithm::ga ? 0.1 : 1e-3;
    EXPECT_NEAR(r.x[0], 1.0, tol) << to_string(a);
    EXPECT_NEAR(r.x[1], -2.0, tol) << to_string(a);
    EXPECT_NEAR(r.x[2], 0.5, tol) << to_string(a);
    EXPECT_EQ(r.history.size(), 150u);
    EXPECT_LE(r.history.back().best, r.history.front().best);
    EXPECT_EQ(r.islands, 2u);
  }
}

// nsga2 on f1 = x^2, f2 = (x - 2)^2: the Pareto set is [0, 2], the front f2 = (sqrt(f1) - 2)^2.
TEST(Optimise, Nsga2FindsTheParetoFront) {
  Problem p;
  p.lo = {-5};
  p.hi = {5};
  p.objectives = 2;
  p.fitness = [](const std::vector<double>& x) {
    return std::vector<double>{x[0] * x[0], (x[0] - 2) * (x[0] - 2)};
  };
  Options o;
  o.algorithm = Algorithm::nsga2;
  o.generations = 100;
  o.population = 24;
  o.seed = 3;
  o.threads = 2;
  const Optimum r = optimise(p, o);
  ASSERT_GE(r.pareto.size(), 10u);
  double lo = 10, hi = -10;
  for (const auto& [x, f] : r.pareto) {
    EXPECT_GE(x[0], -0.02);
    EXPECT_LE(x[0], 2.02);
    EXPECT_NEAR(f[1], std::pow(std::sqrt(f[0]) - 2, 2), 1e-3);  // on the true front
    lo = std::min(lo, x[0]);
    hi = std::max(hi, x[0]);
  }
  EXPECT_LT(lo, 0.2);  // the front is spread over the whole set
  EXPECT_GT(hi, 1.8);
}

TEST(Optimise, SameSeedSameResult) {
  Options o;
  o.algorithm = Algorithm::pso;
  o.generations = 10;
  o.population = 8;
  o.seed = 11;
  o.threads = 2;
  const Optimum a = optimise(sphere(), o), b = optimise(sphere(), o);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.f, b.f);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i)
    EXPECT_EQ(a.history[i].mean, b.history[i].mean);
  o.seed = 12;
  EXPECT_NE(optimise(sphere(), o).x, a.x);
}

TEST(Optimise, SettingsBeyondTheCapsAndPagmosComplaintsAreClearErrors) {
  auto message = [](const Options& o, const Problem& p) {
    try {
      optimise(p, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Options o;
  o.threads = 2;
  o.generations = kMaxGenerations + 1;
  EXPECT_NE(message(o, sphere()).find("--generations must be 1 ... 100000"), std::string::npos);
  o.generations = 10;
  o.population = kMaxPopulation + 1;
  EXPECT_NE(message(o, sphere()).find("--population must be at most 10000"), std::string::npos);
  o.population = 10000;
  o.generations = 100;
  EXPECT_NE(message(o, sphere()).find("is up to 2020000 runs; a tune is limited to 1000000"),
            std::string::npos)
      << message(o, sphere());
  o.population = 8;
  o.threads = 5000;
  EXPECT_NE(message(o, sphere()).find("--threads must be 0 ... 1024"), std::string::npos);
  o.threads = 2;
  o.algorithm = Algorithm::nsga2;
  EXPECT_NE(message(o, sphere()).find("nsga2 needs at least two objectives"), std::string::npos);
  // what pagmo rejects comes back in ridelab's terms, without pagmo's file and line
  o.algorithm = Algorithm::pso;
  Problem p = sphere();
  p.lo[1] = 6;
  const std::string m = message(o, p);
  EXPECT_EQ(m.rfind("--algorithm pso cannot run with --population 8 on 3 variables and 1 "
                    "objective: ",
                    0),
            0u)
      << m;
  EXPECT_NE(m.find("lower bound"), std::string::npos) << m;
  EXPECT_EQ(m.find("where:"), std::string::npos) << m;
}

TuneSpec paper_pid() {
  TuneSpec t;
  t.scenario_path = test::source_path("data/paper.toml");
  t.controller = "pid";
  t.variables = {parse_variable("kp=0:20000"), parse_variable("ki=0:20000"),
                 parse_variable("kd=0:5000")};
  t.objectives.emplace_back("body_accel_rms_m_s2");
  t.options.algorithm = Algorithm::pso;
  t.options.generations = 8;
  t.options.population = 8;
  t.options.seed = 5;
  t.options.threads = 2;
  return t;
}

TEST(Tune, ThePapersPidImprovesMarkedly) {
  const TuneSpec t = paper_pid();
  const TuneResult r = run_tune(t, {});
  const double before = r.start_metrics.at("body_accel_rms_m_s2");
  const double after = r.best_metrics.at("body_accel_rms_m_s2");
  EXPECT_LT(after, 0.85 * before) << before << " -> " << after;
  EXPECT_NEAR(after, r.optimum.f[0], 1e-12);  // the reported optimum is what a re-run gives
  // the same seed and threads: the same gains
  const TuneResult again = run_tune(t, {});
  EXPECT_EQ(again.optimum.x, r.optimum.x);
  // best.toml runs and gives the tuned numbers
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_tune_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_tune_results(t, r, dir.string());
  const scenario::Scenario best = scenario::read_scenario((dir / "best.toml").string());
  for (const auto& c : best.controllers)
    if (c.name == "pid") {
      EXPECT_EQ(c.pid.kp, r.optimum.x[0]);
      EXPECT_NEAR(run_metrics(best, c).at("body_accel_rms_m_s2"), after, 1e-12);
    }
  EXPECT_TRUE(std::filesystem::exists(dir / "history.csv"));
  std::ifstream cmp(dir / "comparison.csv");
  std::string line;
  std::size_t rows = 0;
  while (std::getline(cmp, line))
    ++rows;
  EXPECT_EQ(rows, 1u + 3 * 3);  // header + 3 roads x 3 controllers
  std::filesystem::remove_all(dir);
}

TEST(Tune, ConstraintsAreHonoured) {
  TuneSpec t = paper_pid();
  t.constraints = {parse_constraint("force_peak_N<=300")};
  const TuneResult r = run_tune(t, {});
  EXPECT_LE(r.best_metrics.at("force_peak_N"), 300.0);
}

TEST(Tune, BadInputIsAClearError) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { Expression("aw +"); }).find("expected a metric, a number or '('"),
            std::string::npos);
  EXPECT_NE(message([] { Expression("2 * comfort_index"); }).find("unknown metric 'comfort_index'"),
            std::string::npos);
  EXPECT_NE(message([] { Expression("(aw"); }).find("expected ')'"), std::string::npos);
  // long expressions: up to 1000 characters
  std::string sum = "aw";
  while (sum.size() + 3 <= kMaxExpressionLength)
    sum += "+aw";
  const double terms = static_cast<double>((sum.size() + 1) / 3);
  EXPECT_EQ(Expression(sum).evaluate({{"iso2631_aw_m_s2", 0.5}}), 0.5 * terms);
  EXPECT_NE(message([&] { Expression(sum + "+aw"); }).find("longer than 1000 characters"),
            std::string::npos);
  EXPECT_NE(message([] { Expression(std::string(100000, '(')); }).find("longer than 1000"),
            std::string::npos);
  EXPECT_NE(message([] { Expression("aw $"); }).find("unexpected '$'"), std::string::npos);
  EXPECT_NEAR(
      Expression("2*aw - (vdv/4) + -1").evaluate({{"iso2631_aw_m_s2", 1.5}, {"vdv_m_s1_75", 8}}),
      0.0, 1e-12);
  EXPECT_NE(message([] { parse_variable("kp"); }).find("expected KEY=LO:HI"), std::string::npos);
  EXPECT_NE(message([] { parse_variable("kp=5:1"); }).find("low bound must be below"),
            std::string::npos);
  EXPECT_NE(message([] { parse_variable("kp=a:1"); }).find("'a' is not a number"),
            std::string::npos);
  EXPECT_NE(message([] { parse_constraint("travel_margin_m>0"); }).find("NAME>=VALUE"),
            std::string::npos);
  TuneSpec t = paper_pid();
  t.variables = {parse_variable("kp=-1e9:1e9"), parse_variable("derivative_filter_hz=-5:5")};
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("at the low bounds"), std::string::npos)
      << message([&] { run_tune(t, {}); });
  t = paper_pid();
  t.controller = "lqr";
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("no controller 'lqr'"), std::string::npos);
  t = paper_pid();
  t.variables = {parse_variable("gain=0:1")};
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("gain (as overridden): unknown key"),
            std::string::npos)
      << message([&] { run_tune(t, {}); });
  t = paper_pid();
  t.objectives.emplace_back("travel_peak_m");
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("several objectives need --algorithm nsga2"),
            std::string::npos);
  t.options.algorithm = Algorithm::nsga2;
  t.options.population = 10;
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("multiple of 4"), std::string::npos);
  // nsga2 on one objective: ridelab's message, not pagmo's
  t = paper_pid();
  t.options.algorithm = Algorithm::nsga2;
  EXPECT_EQ(message([&] { run_tune(t, {}); }),
            "nsga2 needs at least two objectives (separated by ';' in --objective, or "
            "--objective repeated); for one objective use ga, pso, cmaes or de");
  // each key once
  t = paper_pid();
  t.variables = {parse_variable("kp=0:5"), parse_variable("kd=0:1"), parse_variable("kp=10:20")};
  EXPECT_EQ(message([&] { run_tune(t, {}); }),
            "--var kp is given twice (kp=0:5 and kp=10:20); give each key once");
  // an objective that has no value where the search starts
  t = paper_pid();
  t.objectives = {Expression("aw/0")};
  EXPECT_EQ(message([&] { run_tune(t, {}); }),
            "objective 'aw/0' is inf at the starting point (controller 'pid' as " +
                t.scenario_path + " gives it); an objective must be a finite number there");
  t.objectives = {Expression("(aw - aw)/(aw - aw)")};
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("is nan at the starting point"),
            std::string::npos)
      << message([&] { run_tune(t, {}); });
  // a huge input_scale index is a clear error, not std::stoul's
  t = paper_pid();
  t.controller = "fuzzy";
  t.variables = {parse_variable("input_scale.99999999999999999999=0:1")};
  EXPECT_NE(message([&] { run_tune(t, {}); }).find("input_scale has 3 elements"), std::string::npos)
      << message([&] { run_tune(t, {}); });
}

TEST(Tune, CommandLine) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_tune_cli_" + std::to_string(::getpid()));
  const auto r = test::run(
      "tune data/paper.toml --controller pid --var kd=0:5000 --objective aw --algorithm de "
      "--generations 3 --population 6 --seed 2 --threads 2 --out " +
      dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("tune: generation 3/3"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("controllers.pid.kd = "), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "best.toml"));
  const auto sim = test::run("simulate " + (dir / "best.toml").string() + " --no-figures --out " +
                             (dir / "sim").string());
  EXPECT_EQ(sim.code, 0) << sim.err;
  const auto bad = test::run(
      "tune data/paper.toml --controller pid --var kd=0:5000 "
      "--objective 'aw +' --out " +
      (dir / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("ridelab: error: objective 'aw +'"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ridelab::tune
