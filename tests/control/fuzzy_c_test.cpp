// kind = "fuzzy_c": the generated C code as the controller, held to the engine-driven fuzzy
// controller on the paper's run (data/paper-codegen.toml): bit for bit in double, within a stated
// tolerance in Q15; and its bad keys, each a ScenarioError at the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>

#include "ridelab/control/fuzzy_c.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab {
namespace {

namespace fs = std::filesystem;

const report::SystemResult& system(const report::StudyResult& r, const std::string& name) {
  for (const auto& s : r.systems)
    if (s.name == name) return s;
  ADD_FAILURE() << "no system " << name;
  return r.systems.front();
}

// One run of data/paper-codegen.toml for the whole file (5 s of four controllers).
const report::StudyResult& paper_codegen_run() {
  static const report::StudyResult r =
      report::run_study(scenario::read_scenario(test::source_path("data/paper-codegen.toml")));
  return r;
}

TEST(FuzzyC, ThePaperCodegenScenarioHasTheThreeFuzzyControllers) {
  const scenario::Scenario s =
      scenario::read_scenario(test::source_path("data/paper-codegen.toml"));
  ASSERT_EQ(s.controllers.size(), 4u);
  EXPECT_EQ(s.controllers[1].kind(), scenario::ControllerKind::fuzzy);
  EXPECT_EQ(s.controllers[2].kind(), scenario::ControllerKind::fuzzy_c);
  EXPECT_EQ(scenario::kind_name(s.controllers[2].kind()), "fuzzy_c");
  const auto& q15 = std::get<scenario::FuzzyCSpec>(s.controllers[2].params);
  EXPECT_EQ(q15.scalar, codegen::Scalar::q15);
  EXPECT_TRUE(q15.table.empty());
  EXPECT_EQ(std::get<scenario::FuzzyCSpec>(s.controllers[3].params).scalar,
            codegen::Scalar::double_);
  // the .fis is an input of the run (output-folder protection) and tune sees its input_scale
  EXPECT_EQ(scenario::fis_path(s.controllers[2]), test::source_path("data/paper.fis"));
  const auto* scale = scenario::input_scale(s.controllers[2]);
  ASSERT_NE(scale, nullptr);
  EXPECT_EQ(*scale, (std::vector<double>{1, 1, 1}));
  const auto files = scenario::input_files(s);
  EXPECT_NE(std::find(files.begin(), files.end(), test::source_path("data/paper.fis")),
            files.end());
}

// 1. The generated double code is bit-identical to the engine in sampled mode, so the whole
// closed loop is: every force, every signal.
TEST(FuzzyC, DoubleSampledGivesTheEnginesForcesBitForBit) {
  const auto& r = paper_codegen_run();
  const auto& engine = system(r, "fuzzy");
  const auto& code = system(r, "c-double");
  const auto& u_engine = engine.trace["force_N"];
  const auto& u_code = code.trace["force_N"];
  ASSERT_EQ(u_engine.size(), u_code.size());
  ASSERT_GT(u_engine.size(), 1000u);
  std::size_t nonzero = 0;
  for (std::size_t k = 0; k < u_engine.size(); ++k) {
    ASSERT_EQ(u_code[k], u_engine[k]) << "sample " << k;  // == on doubles: every bit
    if (u_code[k] != 0) ++nonzero;
  }
  EXPECT_GT(nonzero, u_engine.size() / 2) << "a run that tests nothing";
  ASSERT_EQ(engine.trace.column_count(), code.trace.column_count());
  for (std::size_t c = 0; c < engine.trace.column_count(); ++c)
    EXPECT_TRUE(engine.trace.column(c) == code.trace.column(c)) << engine.trace.info(c).name;
  EXPECT_EQ(code.diagnostics.unfired_samples, engine.diagnostics.unfired_samples);
}

// 2. Q15: the inputs quantised to 16-bit codes of their ranges (deflection and velocity [-1, 1]:
// 3.05e-5 per code; acceleration [-0.1, 0.1]: 3.05e-6), the degrees and the centroid's sums in
// integers, the force a code of [-5000, 5000] N (0.153 N per code; 0 N has no code: code 0 is
// +0.076 N, which is why A1-A2's maximum, 75 m/s^2 at t = 0+ for every controller, moves at all).
// The test prints every number below; the tolerances are set from them.
//
// Table 2, Q15 minus engine, relative to the engine's cell (measured 2026-12, clang 14, x86-64;
// every peak is before 0.35 s, ahead of the chattering below):
//   deflection   max +0.00017 %  min -0.00043 %     velocity max +0.00018 %  min -0.00084 %
//   acceleration max +0.00071 %  min +0.00189 %
// Tolerance: 0.005 % a cell, 2.6x the worst measured. For scale, what small changes of the same
// controller do to these cells (engine runs): output_scale 1.0001 moves deflection min by
// 0.0067 %, the velocity input_scale 1.001 by 0.055 %, points = 100 instead of 101 by 0.25 %; Q31
// and float stay within 0.00002 %. A 0.1 % error in the deflection or acceleration scale moves
// no cell by more than 0.003 % (the loop hardly depends on them) and would pass: hence the open
// loop check as well.
constexpr double kTable2Tolerance = 5e-5;  // relative, per Table 2 cell

// Open loop, both controllers on the engine run's measurements (the same inputs): Q15 minus
// engine is the quantisation of the inputs and of the inference together. Measured: at most
// 0.311 N (2 codes, at t = 1.513 s), no sample identical. Tolerance 1 N: 3.2x that, about the
// generator's own stated bound for the inference alone (8.65e-5 of the range, 0.87 N) plus the
// inputs' rounding. Engine against engine with a scale off by 0.1 % differs by 8.1 N (velocity
// input_scale), 3.0 N (output_scale), 0.35 N (acceleration), 0.23 N (deflection).
constexpr double kOpenLoopTolerance_N = 1.0;

TEST(FuzzyC, Q15Table2IsTheEnginesWithinTheStatedTolerance) {
  const auto& r = paper_codegen_run();
  const auto& engine = system(r, "fuzzy");
  const auto& q15 = system(r, "c-q15");
  const auto& passive = system(r, "passive");
  const char* stat[] = {"max", "min"};
  double worst = 0;
  for (int k = 0; k < 3; ++k)
    for (int m = 0; m < 2; ++m) {
      const double e = m == 0 ? engine.peaks[k].max : engine.peaks[k].min;
      const double q = m == 0 ? q15.peaks[k].max : q15.peaks[k].min;
      const double p = m == 0 ? passive.peaks[k].max : passive.peaks[k].min;
      const double rel = (q - e) / std::fabs(e);
      worst = std::max(worst, std::fabs(rel));
      const std::string cell = std::string(report::kSignals[k]) + "_" + stat[m];
      std::cout << "[ q15 - engine ] Table 2 " << cell << ": engine " << e << ", q15 " << q
                << ", difference " << q - e << " (" << 100 * rel << " %)\n";
      RecordProperty("q15_minus_engine_" + cell, std::to_string(q - e));
      EXPECT_LE(std::fabs(rel), kTable2Tolerance) << cell << ": engine " << e << ", q15 " << q;
      // the cell is the fuzzy controller's, not passive's (but for A1-A2's maximum, 75 m/s^2 for
      // every controller: the tyre spring alone at t = 0+)
      if (!(k == 2 && m == 0))
        EXPECT_GT(std::fabs(q - p), 0.03 * std::fabs(p))
            << cell << ": q15 " << q << " vs passive " << p;
    }
  std::cout << "[ q15 - engine ] Table 2: worst cell " << 100 * worst << " %\n";

  // closed loop the forces part where the engine's force chatters (0.5 ... 1.3 s: A1-A2 is fed
  // back through a range of +-0.1 m/s^2, and one code decides a flip): no bound on the sample,
  // only that the Q15 controller pushes, is not the engine bit for bit, and gives output codes
  const auto& u_engine = engine.trace["force_N"];
  const auto& u_q15 = q15.trace["force_N"];
  ASSERT_EQ(u_engine.size(), u_q15.size());
  double closed_max = 0, peak = 0;
  std::size_t differ = 0, off_grid = 0;
  const double code_N = 10000.0 / 65535.0;  // one Q15 code of [-5000, 5000]
  for (std::size_t k = 0; k < u_q15.size(); ++k) {
    closed_max = std::max(closed_max, std::fabs(u_q15[k] - u_engine[k]));
    peak = std::max(peak, std::fabs(u_q15[k]));
    if (u_q15[k] != u_engine[k]) ++differ;
    const double c = (u_q15[k] + 5000) / code_N;  // -5000 + (code + 32768) * 10000 / 65535
    if (std::fabs(c - std::round(c)) > 1e-6) ++off_grid;
  }
  std::cout << "[ q15 - engine ] closed loop: largest force difference " << closed_max << " N, "
            << differ << " of " << u_q15.size() << " samples differ\n";
  RecordProperty("q15_minus_engine_closed_loop_force_max_N", std::to_string(closed_max));
  EXPECT_GT(peak, 1000.0) << "the controller must push";
  EXPECT_GT(differ, u_q15.size() / 2) << "Q15 should not be the engine bit for bit";
  EXPECT_EQ(off_grid, 0u) << "a force that is not a Q15 output code";
  EXPECT_EQ(q15.diagnostics.unfired_samples, 0u);

  // open loop: both controllers on the engine run's measurements
  const scenario::Scenario& s = r.scenario;
  auto c_q15 = scenario::make_controller(s.controllers[2]);
  auto c_engine = scenario::make_controller(s.controllers[1]);
  const auto& tr = engine.trace;
  double open_max = 0, open_at = 0;
  std::size_t identical = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    control::Measurement m;
    m.t_s = tr.t_s()[k];
    m.deflection_m = tr["deflection_m"][k];
    m.velocity_m_per_s = tr["velocity_m_s"][k];
    m.acceleration_m_per_s2 = tr["acceleration_m_s2"][k];
    const double q = c_q15->force_N(m, 1e-3), e = c_engine->force_N(m, 1e-3);
    if (std::fabs(q - e) > open_max) {
      open_max = std::fabs(q - e);
      open_at = m.t_s;
    }
    if (q == e) ++identical;
  }
  std::cout << "[ q15 - engine ] open loop: largest force difference " << open_max
            << " N (at t = " << open_at << " s), " << identical << " of " << tr.size()
            << " identical\n";
  RecordProperty("q15_minus_engine_open_loop_force_max_N", std::to_string(open_max));
  EXPECT_LE(open_max, kOpenLoopTolerance_N);
  EXPECT_GT(open_max, 0.0);
}

// The controller alone: the mapping applied as Fuzzy applies it (other signals, scales, a
// negative output scale), NaN or infinite in is NaN out at every scalar.
TEST(FuzzyC, MapsTheSignalsAsFuzzyDoes) {
  const fuzzy::Fis fis = fuzzy::read_fis_file(test::source_path("data/paper.fis"));
  codegen::CodegenOptions opt;
  opt.scalar = codegen::Scalar::double_;
  control::FuzzyMapping map;
  map.inputs = {control::Signal::velocity, control::Signal::deflection,
                control::Signal::body_acceleration};
  map.input_scale = {2.0, 0.5, 0.01};
  map.output_scale = -1.5;
  control::FuzzyC c(fis, opt, map, "paper.fis");
  control::Fuzzy f(std::make_shared<const fuzzy::Engine>(fis, fuzzy::EvalOptions{}), map);
  control::Measurement m;
  for (int i = 0; i < 50; ++i) {
    m.deflection_m = 0.02 * (i - 25) / 25.0;
    m.velocity_m_per_s = 0.3 * std::sin(i);
    m.body_acceleration_m_per_s2 = 4 * std::cos(i);
    m.acceleration_m_per_s2 = 1e6;  // not mapped: must not matter
    EXPECT_EQ(c.force_N(m, 1e-3), f.force_N(m, 1e-3)) << i;
  }
  EXPECT_EQ(c.unfired_samples(), 0u);
  for (auto scalar : {codegen::Scalar::double_, codegen::Scalar::q15}) {
    opt.scalar = scalar;
    control::FuzzyC n(fis, opt, map, "paper.fis");
    m.deflection_m = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(n.force_N(m, 1e-3))) << codegen::to_string(scalar);
    m.deflection_m = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(std::isnan(n.force_N(m, 1e-3))) << codegen::to_string(scalar);
  }
}

// The lookup-table variant runs, and its forces are a table's (not the inference's).
TEST(FuzzyC, TableVariantRuns) {
  const scenario::Scenario s = scenario::read_scenario(
      test::source_path("data/paper-codegen.toml"),
      {{"controllers.c-double.table", "[33, 33, 9]"}, {"simulation.duration_s", "0.5"}});
  const auto& spec = std::get<scenario::FuzzyCSpec>(s.controllers[3].params);
  EXPECT_EQ(spec.table, (std::vector<std::size_t>{33, 33, 9}));
  const report::StudyResult r = report::run_study(s);
  const auto& u_engine = system(r, "fuzzy").trace["force_N"];
  const auto& u_table = system(r, "c-double").trace["force_N"];
  double max_diff = 0;
  std::size_t differ = 0;
  for (std::size_t k = 0; k < u_table.size(); ++k) {
    max_diff = std::max(max_diff, std::fabs(u_table[k] - u_engine[k]));
    if (u_table[k] != u_engine[k]) ++differ;
  }
  EXPECT_GT(differ, 0u);
  EXPECT_LT(max_diff, 1000.0);  // a coarse grid, but the same controller
}

// ---- 3. bad input -------------------------------------------------------------------------

std::string with_fuzzy_c(const std::string& keys) {
  return "name = \"t\"\n"        // 1
         "[simulation]\n"        // 2
         "duration_s = 0.05\n"   // 3
         "[[controllers]]\n"     // 4
         "name = \"c\"\n"        // 5
         "kind = \"fuzzy_c\"\n"  // 6
         "fis = \"" +
         test::source_path("data/paper.fis") + "\"\n" + keys;  // 7, 8...
}

std::string scenario_file(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_fuzzy_c_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

struct BadCase {
  std::string keys, key, message;
  int line;
};

TEST(FuzzyC, BadKeysAreScenarioErrorsAtTheKey) {
  const BadCase cases[] = {
      {"scalar = \"q16\"\n", "controllers[0].scalar",
       "expected double, float, q15 or q31, got 'q16'", 8},
      {"scalar = 15\n", "controllers[0].scalar", "expected a string", 8},
      {"table = [9, 9]\n", "controllers[0].table", "needs one grid size per FIS input (3), got 2",
       8},
      {"table = [9, 9, 9, 9]\n", "controllers[0].table",
       "needs one grid size per FIS input (3), got 4", 8},
      {"table = [1, 5, 5]\n", "controllers[0].table",
       "expected whole numbers from 2 to 10000000 (grid points per FIS input), got 1", 8},
      {"table = [5, 5.5, 5]\n", "controllers[0].table", "got 5.5", 8},
      {"table = []\n", "controllers[0].table", "got none", 8},
      {"table = [1000, 1000, 1000]\n", "controllers[0].table", "codegen: table grid too large", 8},
      {"centroid = \"exact\"\nscalar = \"q15\"\n", "controllers[0].centroid",
       "codegen: centroid exact needs floating point (scalar q15 is integer-only)", 8},
      {"centroid = \"exact\"\n", "controllers[0].centroid", "needs floating point", 8},  // q15
      {"points = 100000\n", "controllers[0].points", "scalar q15 takes at most 65536 points", 8},
      {"out_of_range = \"as-is\"\n", "controllers[0].out_of_range", "clamps every input", 8},
      {"input_scale = [1, 1]\n", "controllers[0].input_scale", "needs 3 values", 8},
      {"mf_warp = {height = 2}\n", "controllers[0].mf_warp", "no input variable 'height'", 8},
      {"scalar = \"q31\"\nkp = 1\n", "controllers[0].kp", "unknown key", 9},
  };
  int n = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.keys);
    const std::string path =
        scenario_file("bad" + std::to_string(n++) + ".toml", with_fuzzy_c(c.keys));
    try {
      (void)scenario::read_scenario(path);
      ADD_FAILURE() << "accepted";
    } catch (const scenario::ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ":" + std::to_string(c.line) + ": " + c.key + ": ", 0), 0u)
          << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
    }
  }
  // the good ones of the same kind are read
  for (const char* keys : {"scalar = \"q31\"\n", "scalar = \"float\"\ntable = [5, 5, 3]\n",
                           "scalar = \"double\"\ncentroid = \"exact\"\n", ""}) {
    SCOPED_TRACE(keys);
    EXPECT_NO_THROW(scenario::read_scenario(scenario_file("good.toml", with_fuzzy_c(keys))));
  }
}

TEST(FuzzyC, BadKeysExitWith2FromTheCli) {
  const std::pair<std::string, std::string> cases[] = {
      {"scalar = \"q16\"\n", "controllers[0].scalar: expected double, float, q15 or q31"},
      {"table = [9, 9]\n", "controllers[0].table: controller 'c': needs one grid size"},
      {"table = [1, 5, 5]\n", "controllers[0].table: expected whole numbers"},
      {"centroid = \"exact\"\nscalar = \"q15\"\n",
       "controllers[0].centroid: controller 'c': " + test::source_path("data/paper.fis") +
           ": codegen: centroid exact needs floating point (scalar q15 is integer-only); use "
           "scalar double or float, or centroid sampled"},
  };
  const fs::path out =
      fs::temp_directory_path() / ("ridelab_fuzzy_c_out_" + std::to_string(::getpid()));
  int n = 0;
  for (const auto& [keys, message] : cases) {
    SCOPED_TRACE(keys);
    const std::string path =
        scenario_file("cli" + std::to_string(n++) + ".toml", with_fuzzy_c(keys));
    const auto r = test::run("simulate " + path + " --out " + out.string() + " --no-figures");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

// 4. tune reaches a fuzzy_c controller's scaling (input_scale.K through scenario::input_scale,
// output_scale and mf_warp as keys of its table).
TEST(FuzzyC, TuneReachesItsScaling) {
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_fuzzy_c_tune_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto r = test::run(
      "tune data/paper-codegen.toml --controller c-q15 --var input_scale.1=0.5:2 "
      "--var output_scale=0.5:2 --var mf_warp.deflection=0.8:1.5 --objective aw --algorithm de "
      "--generations 2 --population 6 --seed 2 --threads 2 --out " +
      dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("controllers.c-q15.input_scale = ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("controllers.c-q15.output_scale = "), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir / "best.toml"));
  const scenario::Scenario best = scenario::read_scenario((dir / "best.toml").string());
  const auto& tuned = std::get<scenario::FuzzyCSpec>(best.controllers[2].params);
  EXPECT_EQ(tuned.scalar, codegen::Scalar::q15);
  EXPECT_EQ(tuned.fuzzy.mf_warp.size(), 1u);
  const auto bad = test::run(
      "tune data/paper-codegen.toml --controller c-q15 --var input_scale.3=0:1 --objective aw "
      "--algorithm de --generations 1 --population 6 --out " +
      (dir / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("input_scale has 3 elements"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

// The paper-codegen scenario at the command line: Table 2 for each controller.
TEST(FuzzyC, SimulatePrintsTable2ForEachController) {
  const fs::path out =
      fs::temp_directory_path() / ("ridelab_fuzzy_c_sim_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto r =
      test::run("simulate data/paper-codegen.toml --out " + out.string() + " --no-figures");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"passive", "fuzzy", "c-q15", "c-double"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name << "\n" << r.out;
    EXPECT_TRUE(fs::exists(out / "traces" / (std::string(name) + ".csv"))) << name;
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace ridelab
