// The optimiser on problems with closed-form answers, tuning the paper's PID, determinism,
// stopping and resuming exactly, infeasible constraints, and the errors of bad input.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "ridelab/interrupt.hpp"
#include "ridelab/report/output_folder.hpp"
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

Problem two_objectives() {
  Problem p;
  p.lo = {-5};
  p.hi = {5};
  p.objectives = 2;
  p.fitness = [](const std::vector<double>& x) {
    return std::vector<double>{x[0] * x[0], (x[0] - 2) * (x[0] - 2)};
  };
  return p;
}

void expect_same_history(const std::vector<HistoryRow>& a, const std::vector<HistoryRow>& b,
                         const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].generation, b[i].generation) << what;
    EXPECT_EQ(a[i].best, b[i].best) << what << " generation " << i + 1;
    EXPECT_EQ(a[i].mean, b[i].mean) << what << " generation " << i + 1;
  }
}

// The distinct points of a log, in a stable order.
std::vector<std::pair<std::vector<double>, std::vector<double>>> points(
    const std::vector<Evaluation>& log) {
  std::vector<std::pair<std::vector<double>, std::vector<double>>> v;
  for (const auto& e : log)
    v.emplace_back(e.x, e.f);
  std::sort(v.begin(), v.end());
  return v;
}

// Every algorithm, stopped after generation 5 (the interrupt requested from the progress
// callback, as Ctrl-C would be) and resumed from the checkpoint it left, ends where a run that
// was never stopped ends: the same best x and f, bit for bit, the same history, the same points.
TEST(Optimise, ResumedAfterAnInterruptEndsWhereAnUninterruptedRunEnds) {
  for (Algorithm a :
       {Algorithm::ga, Algorithm::pso, Algorithm::cmaes, Algorithm::de, Algorithm::nsga2}) {
    const std::string name = to_string(a);
    const Problem p = a == Algorithm::nsga2 ? two_objectives() : sphere();
    Options o;
    o.algorithm = a;
    o.generations = 12;
    o.population = 8;
    o.seed = 21;
    o.threads = 2;
    const Optimum full = optimise(p, o);

    Checkpoint saved;
    unsigned saves = 0;
    Hooks h;
    h.checkpoint = [&](const Checkpoint& c) {
      saved = c;
      ++saves;
    };
    h.progress = [](const Progress& g) {
      if (g.generation == 5) request_interrupt(SIGINT);
    };
    bool stopped = false;
    try {
      optimise(p, o, h);
    } catch (const Interrupted& e) {
      stopped = true;
      EXPECT_EQ(e.exit_code(), 130);
    }
    clear_interrupt();
    ASSERT_TRUE(stopped) << name;
    EXPECT_EQ(saves, 5u) << name;  // one per generation; nothing after the interrupt
    EXPECT_EQ(saved.generations_done, 5u) << name;
    expect_same_history(saved.history,
                        std::vector<HistoryRow>(full.history.begin(), full.history.begin() + 5),
                        name);
    // the points of the first populations and generations 1-5, as the full run tried them
    EXPECT_EQ(saved.evaluations.size(), static_cast<std::size_t>(std::count_if(
                                            full.log.begin(), full.log.end(),
                                            [](const Evaluation& e) { return e.generation <= 5; })))
        << name;

    Hooks again;
    again.replay = &saved.evaluations;
    const Optimum resumed = optimise(p, o, again);
    EXPECT_EQ(resumed.x, full.x) << name;
    EXPECT_EQ(resumed.f, full.f) << name;
    expect_same_history(resumed.history, full.history, name);
    EXPECT_EQ(resumed.pareto, full.pareto) << name;
    EXPECT_EQ(points(resumed.log), points(full.log)) << name;
    EXPECT_GE(resumed.replayed, saved.evaluations.size()) << name;
    EXPECT_EQ(resumed.evaluations + saved.evaluations.size(), resumed.log.size()) << name;
  }
}

// The interrupt arrives during a generation (as a signal does, between two evaluations): what
// was evaluated is kept, the unfinished generation is not counted, and the resumed run is exact.
TEST(Optimise, InterruptedDuringAGenerationKeepsItsEvaluations) {
  Problem p = sphere();
  auto calls = std::make_shared<std::atomic<int>>(0);
  const auto f = p.fitness;
  p.fitness = [f, calls](const std::vector<double>& x) {
    if (++*calls == 60) request_interrupt(SIGTERM);
    return f(x);
  };
  Options o;
  o.algorithm = Algorithm::de;
  o.generations = 10;
  o.population = 8;
  o.seed = 4;
  o.threads = 2;
  const Optimum full = optimise(sphere(), o);
  Checkpoint saved;
  Hooks h;
  h.checkpoint = [&](const Checkpoint& c) { saved = c; };
  EXPECT_THROW(optimise(p, o, h), Interrupted);
  EXPECT_EQ(interrupt_signal(), SIGTERM);
  clear_interrupt();
  // 16 first individuals, 16 per generation: the 60th call was in generation 3. The call that
  // asked for the interrupt is not logged; the other thread may still finish calls of
  // generation 3 before the request lands (calls 61-64), and those are kept.
  EXPECT_EQ(saved.generations_done, 2u);
  EXPECT_GE(saved.evaluations.size(), 48u);
  EXPECT_LT(saved.evaluations.size(), static_cast<std::size_t>(calls->load()));
  EXPECT_LT(saved.evaluations.size(), 64u);
  Hooks again;
  again.replay = &saved.evaluations;
  const Optimum resumed = optimise(sphere(), o, again);
  EXPECT_EQ(resumed.x, full.x);
  expect_same_history(resumed.history, full.history, "de");
  EXPECT_EQ(points(resumed.log), points(full.log));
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
  // the library names the setting, not a flag (the command line spells it as its option)
  EXPECT_EQ(message(o, sphere()).rfind("generations must be 1 ... 100000", 0), 0u);
  o.spelling = [](const std::string& name) { return "--" + name; };
  EXPECT_EQ(message(o, sphere()).rfind("--generations must be 1 ... 100000", 0), 0u);
  o.spelling = {};
  o.generations = 10;
  o.population = kMaxPopulation + 1;
  EXPECT_NE(message(o, sphere()).find("population must be at most 10000"), std::string::npos);
  o.population = 10000;
  o.generations = 100;
  EXPECT_NE(message(o, sphere()).find("is up to 2020000 runs; a tune is limited to 1000000"),
            std::string::npos)
      << message(o, sphere());
  o.population = 8;
  o.threads = 5000;
  EXPECT_NE(message(o, sphere()).find("threads must be 0 ... 1024"), std::string::npos);
  o.threads = 2;
  o.algorithm = Algorithm::nsga2;
  EXPECT_NE(message(o, sphere()).find("nsga2 needs at least two objectives"), std::string::npos);
  // what pagmo rejects comes back in ridelab's terms, without pagmo's file and line
  o.algorithm = Algorithm::pso;
  Problem p = sphere();
  p.lo[1] = 6;
  const std::string m = message(o, p);
  EXPECT_EQ(m.rfind("algorithm pso cannot run with population 8 on 3 variables and 1 "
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
  // the messages as the command line spells its settings
  t.options.spelling = ridelab::as_option;
  return t;
}

TEST(Tune, ThePapersPidImprovesMarkedly) {
  const TuneSpec t = paper_pid();
  const TuneResult r = run_tune(t);
  const double before = r.start_metrics.at("body_accel_rms_m_s2");
  const double after = r.best_metrics.at("body_accel_rms_m_s2");
  EXPECT_LT(after, 0.85 * before) << before << " -> " << after;
  EXPECT_NEAR(after, r.optimum.f[0], 1e-12);  // the reported optimum is what a re-run gives
  // the same seed and threads: the same gains
  const TuneResult again = run_tune(t);
  EXPECT_EQ(again.optimum.x, r.optimum.x);
  // best.toml runs and gives the tuned numbers
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_tune_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_tune_results(t, r, dir.string());
  const scenario::Scenario best = scenario::read_scenario((dir / "best.toml").string());
  for (const auto& c : best.controllers)
    if (c.name == "pid") {
      EXPECT_EQ(std::get<scenario::PidSpec>(c.params).gains.kp, r.optimum.x[0]);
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
  const TuneResult r = run_tune(t);
  EXPECT_LE(r.best_metrics.at("force_peak_N"), 300.0);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() /
             ("ridelab_tune_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

// A run's folder as the command makes it: the empty state, committed as a ridelab output folder.
void new_state(const TuneSpec& t, const std::string& dir) {
  report::OutputFolder f(dir, {}, false, "tune");
  CheckpointFiles::write_empty(t, f.path());
  f.commit();
}

// Tuning the paper's PID through the checkpoint files, as the command does: stopped after
// generation 3, resumed from the folder, it gives the uninterrupted run's gains bit for bit,
// its history and the same files.
TEST(Tune, ResumedFromItsCheckpointFilesGivesTheUninterruptedResult) {
  TuneSpec t = paper_pid();
  t.options.generations = 6;
  const TuneResult full = run_tune(t);
  const TempDir dir("resume");
  const std::string state = (dir.path / "state").string();
  new_state(t, state);
  std::optional<CheckpointFiles> files = CheckpointFiles::open(t, state);
  EXPECT_EQ(files->generations_done(), 0u);
  EXPECT_TRUE(files->evaluations().empty());
  TuneHooks h;
  h.checkpoint = [&](const Checkpoint& c) { files->save(c); };
  h.progress = [](const Progress& p) {
    if (p.generation == 3) request_interrupt(SIGINT);
  };
  EXPECT_THROW(run_tune(t, h), Interrupted);
  clear_interrupt();
  // a save cut short after the logs were appended to: the rows beyond the checkpoint go
  std::ofstream(std::filesystem::path(state) / "evaluations.csv", std::ios::app) << "4,123,45\n";
  files = CheckpointFiles::open(t, state);
  EXPECT_EQ(files->generations_done(), 3u);
  EXPECT_EQ(files->evaluations().size(), files->rows());
  EXPECT_GE(files->evaluations().size(), 30u);  // 4 x 16 tried, a few of them twice
  EXPECT_EQ(slurp(std::filesystem::path(state) / "evaluations.csv").find("4,123,45"),
            std::string::npos);
  const std::size_t kept = files->evaluations().size();
  TuneHooks again;
  again.replay = &files->evaluations();
  again.checkpoint = [&](const Checkpoint& c) { files->save(c); };
  const TuneResult resumed = run_tune(t, again);
  EXPECT_EQ(resumed.optimum.x, full.optimum.x);
  EXPECT_EQ(resumed.optimum.f, full.optimum.f);
  expect_same_history(resumed.optimum.history, full.optimum.history, "pid");
  ASSERT_EQ(resumed.best_metrics.size(), full.best_metrics.size());
  for (const auto& [name, value] : full.best_metrics)  // NaN (no such actuator) equals NaN here
    if (std::isnan(value))
      EXPECT_TRUE(std::isnan(resumed.best_metrics.at(name))) << name;
    else
      EXPECT_EQ(resumed.best_metrics.at(name), value) << name;
  EXPECT_EQ(resumed.optimum.evaluations + kept, full.optimum.log.size());
  EXPECT_EQ(files->generations_done(), 6u);
  // the finished folders are the same, byte for byte
  std::filesystem::create_directories(dir.path / "full");
  std::filesystem::create_directories(dir.path / "resumed");
  write_tune_results(t, full, (dir.path / "full").string());
  write_tune_results(t, resumed, (dir.path / "resumed").string());
  for (const char* f :
       {"best.toml", "history.csv", "evaluations.csv", "checkpoint.toml", "comparison.csv"}) {
    EXPECT_EQ(slurp(dir.path / "full" / f), slurp(dir.path / "resumed" / f)) << f;
    EXPECT_FALSE(slurp(dir.path / "full" / f).empty()) << f;
  }
  // and the state the run left in its folder is the finished run's
  EXPECT_EQ(slurp(std::filesystem::path(state) / "history.csv"),
            slurp(dir.path / "full" / "history.csv"));
}

// A checkpoint is resumed only by the run that made it: every setting that steers the search
// is compared, and the message names the one that differs.
TEST(Tune, ResumeRefusesTheCheckpointOfAnotherRun) {
  const TempDir dir("refuse");
  // a scenario of its own, to change its text and its .fis
  std::filesystem::copy_file(test::source_path("data/paper.toml"), dir.path / "s.toml");
  std::filesystem::copy_file(test::source_path("data/paper.fis"), dir.path / "paper.fis");
  TuneSpec t = paper_pid();
  t.scenario_path = (dir.path / "s.toml").string();
  t.constraints = {parse_constraint("force_peak_N<=3000")};
  const std::string state = (dir.path / "state").string();
  new_state(t, state);
  EXPECT_NO_THROW(CheckpointFiles::open(t, state));
  auto message = [&](const TuneSpec& other) {
    try {
      CheckpointFiles::open(other, state);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  struct Case {
    std::function<void(TuneSpec&)> change;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](TuneSpec& s) { s.options.population = 12; },
       "its --population is '8', this command's is '12'"},
      {[](TuneSpec& s) { s.options.seed = 6; }, "its --seed is '5', this command's is '6'"},
      {[](TuneSpec& s) { s.options.threads = 1; },
       "its number of islands (--threads, times the ranks) is '2', this command's is '1'"},
      {[](TuneSpec& s) { s.options.algorithm = Algorithm::de; }, "its --algorithm is 'pso'"},
      {[](TuneSpec& s) { s.objectives = {Expression("aw")}; },
       "its --objective is 'body_accel_rms_m_s2', this command's is 'aw'"},
      {[](TuneSpec& s) { s.constraints.clear(); }, "its --constraint set is 'force_peak_N<=3000'"},
      {[](TuneSpec& s) { s.variables[2] = parse_variable("kd=0:5001"); },
       "its --var set is 'kp=0:20000, ki=0:20000, kd=0:5000', this command's is 'kp=0:20000, "
       "ki=0:20000, kd=0:5001'"},
      {[](TuneSpec& s) { s.controller = "fuzzy"; }, "its --controller is 'pid'"},
  };
  for (const auto& c : cases) {
    TuneSpec other = t;
    c.change(other);
    const std::string m = message(other);
    EXPECT_NE(m.find("the checkpoint is from another run: " + c.expected), std::string::npos) << m;
    EXPECT_NE(m.find("or run without --resume to start again"), std::string::npos) << m;
  }
  // the generations may differ: a run can be extended
  TuneSpec longer = t;
  longer.options.generations = 40;
  EXPECT_EQ(message(longer), "no error");
  // the scenario's text, and a file it reads
  std::ofstream(dir.path / "paper.fis", std::ios::app) << "\n";
  EXPECT_NE(message(t).find("a file the scenario reads (.fis, road) changed"), std::string::npos)
      << message(t);
  std::ofstream(dir.path / "s.toml", std::ios::app) << "# edited\n";
  EXPECT_NE(message(t).find("the text of " + t.scenario_path + " changed"), std::string::npos)
      << message(t);
  // a file the run did not write: the result could not replace the folder at the end
  std::ofstream(std::filesystem::path(state) / "notes.txt") << "mine\n";
  EXPECT_NE(message(t).find("also holds 'notes.txt', which ridelab did not write; move it away "
                            "to resume"),
            std::string::npos)
      << message(t);
  std::filesystem::remove(std::filesystem::path(state) / "notes.txt");
  // nothing to resume
  std::filesystem::remove(std::filesystem::path(state) / "checkpoint.toml");
  EXPECT_NE(message(t).find("holds no checkpoint of ridelab tune"), std::string::npos)
      << message(t);
  std::filesystem::remove_all(state);
  EXPECT_NE(message(t).find("does not exist; nothing to resume"), std::string::npos) << message(t);
}

// An unsatisfiable constraint: the run says so, names the constraint and the violation at its
// best point, and writes no best.toml (best-infeasible.toml instead) and no comparison.
TEST(Tune, AnUnsatisfiableConstraintGivesNoTunedResult) {
  TuneSpec t = paper_pid();
  t.options.generations = 3;
  t.constraints = {parse_constraint("aw<=-1"), parse_constraint("force_peak_N<=1e9")};
  const TuneResult r = run_tune(t);
  EXPECT_FALSE(r.feasible());
  EXPECT_EQ(r.feasible_points, 0u);
  ASSERT_EQ(r.violations.size(), 1u);
  EXPECT_EQ(r.violations[0].constraint, "aw<=-1");
  EXPECT_EQ(r.violations[0].metric, "iso2631_aw_m_s2");
  EXPECT_EQ(r.violations[0].value, r.best_metrics.at("iso2631_aw_m_s2"));
  EXPECT_EQ(r.violations[0].by, r.violations[0].value + 1);
  const TempDir dir("infeasible");
  write_tune_results(t, r, dir.path.string());
  EXPECT_FALSE(std::filesystem::exists(dir.path / "best.toml"));
  EXPECT_FALSE(std::filesystem::exists(dir.path / "comparison.csv"));
  const std::string best = slurp(dir.path / "best-infeasible.toml");
  EXPECT_NE(best.find("# NOT A TUNED RESULT: no feasible point was found; at this point aw<=-1 "
                      "is violated by "),
            std::string::npos)
      << best;
  EXPECT_NE(best.find("-infeasible-pid"), std::string::npos);
  // every point tried, with its violations: the first constraint never met, the second always
  std::istringstream ev(slurp(dir.path / "evaluations.csv"));
  std::string line;
  std::getline(ev, line);
  EXPECT_EQ(line, "generation,kp,ki,kd,objective_1,run_ok,violation_1,violation_2");
  std::size_t rows = 0;
  while (std::getline(ev, line)) {
    ++rows;
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string f; std::getline(row, f, ',');)
      fields.push_back(f);
    ASSERT_EQ(fields.size(), 8u) << line;
    EXPECT_EQ(fields[5], "1") << line;             // the run went through
    EXPECT_GT(std::stod(fields[6]), 1.0) << line;  // aw <= -1: missed by more than 1
    EXPECT_EQ(fields[7], "0") << line;             // force_peak_N <= 1e9: met
    EXPECT_GT(std::stod(fields[4]), 1e6) << line;  // the penalty the optimiser saw
  }
  EXPECT_EQ(rows, r.optimum.log.size());
  EXPECT_GT(rows, 40u);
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
  EXPECT_NE(message([&] { run_tune(t); }).find("at the low bounds"), std::string::npos)
      << message([&] { run_tune(t); });
  t = paper_pid();
  t.controller = "lqr";
  EXPECT_NE(message([&] { run_tune(t); }).find("no controller 'lqr'"), std::string::npos);
  t = paper_pid();
  t.variables = {parse_variable("gain=0:1")};
  EXPECT_NE(message([&] { run_tune(t); }).find("gain (as overridden): unknown key"),
            std::string::npos)
      << message([&] { run_tune(t); });
  t = paper_pid();
  t.objectives.emplace_back("travel_peak_m");
  EXPECT_NE(message([&] { run_tune(t); }).find("several objectives need --algorithm nsga2"),
            std::string::npos);
  t.options.algorithm = Algorithm::nsga2;
  t.options.population = 10;
  EXPECT_NE(message([&] { run_tune(t); }).find("multiple of 4"), std::string::npos);
  // nsga2 on one objective: ridelab's message, not pagmo's
  t = paper_pid();
  t.options.algorithm = Algorithm::nsga2;
  EXPECT_EQ(message([&] { run_tune(t); }),
            "nsga2 needs at least two objectives (separated by ';' in --objective, or "
            "--objective repeated); for one objective use ga, pso, cmaes or de");
  // each key once
  t = paper_pid();
  t.variables = {parse_variable("kp=0:5"), parse_variable("kd=0:1"), parse_variable("kp=10:20")};
  EXPECT_EQ(message([&] { run_tune(t); }),
            "--var kp is given twice (kp=0:5 and kp=10:20); give each key once");
  // an objective that has no value where the search starts
  t = paper_pid();
  t.objectives = {Expression("aw/0")};
  EXPECT_EQ(message([&] { run_tune(t); }),
            "objective 'aw/0' is inf at the starting point (controller 'pid' as " +
                t.scenario_path + " gives it); an objective must be a finite number there");
  t.objectives = {Expression("(aw - aw)/(aw - aw)")};
  EXPECT_NE(message([&] { run_tune(t); }).find("is nan at the starting point"), std::string::npos)
      << message([&] { run_tune(t); });
  // a huge input_scale index is a clear error, not std::stoul's
  t = paper_pid();
  t.controller = "fuzzy";
  t.variables = {parse_variable("input_scale.99999999999999999999=0:1")};
  EXPECT_NE(message([&] { run_tune(t); }).find("input_scale has 3 elements"), std::string::npos)
      << message([&] { run_tune(t); });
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
