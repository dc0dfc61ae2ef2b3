// `ridelab fis codegen` in-process: the model ridelab compiles from the kernel against the
// engine, the files' contract, and the refusals. (tests/codegen/check_codegen.py compiles the
// written files with gcc and clang, and on ARM.)
#include "ridelab/codegen/codegen.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

using namespace ridelab;
using codegen::CodegenOptions;
using codegen::CompiledModel;
using codegen::Scalar;
using ridelab::test::run;
using ridelab::test::source_path;

fuzzy::Fis paper() {
  return fuzzy::read_fis_file(source_path("data/paper.fis"));
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const fuzzy::FisError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Codegen, CIdentifiers) {
  EXPECT_EQ(codegen::c_identifier("paper"), "paper");
  EXPECT_EQ(codegen::c_identifier("Heart-Disease Risk"), "Heart_Disease_Risk");
  EXPECT_EQ(codegen::c_identifier("3d"), "fis_3d");
  EXPECT_EQ(codegen::c_identifier(""), "fis");
  EXPECT_EQ(codegen::c_identifier("---"), "fis");
  EXPECT_EQ(codegen::c_identifier("int"), "fis_int");
  EXPECT_EQ(codegen::c_identifier("rl_model"), "fis_rl_model");
  EXPECT_TRUE(codegen::is_c_identifier("paper_q15"));
  for (const char* bad : {"", "int", "a b", "9x", "rl_x", "RL_X", "é"})
    EXPECT_FALSE(codegen::is_c_identifier(bad)) << bad;
  EXPECT_FALSE(codegen::is_c_identifier(std::string(64, 'a')));
}

// The double kernel in sampled mode computes what the engine computes, operation for operation:
// the same bits, on random inputs, the knots and outside the ranges (clamped).
TEST(Codegen, DoubleSampledIsTheEngineBitForBit) {
  const fuzzy::Fis fis = paper();
  const fuzzy::Engine engine(fis);
  auto ws = engine.make_workspace();
  const CompiledModel cm(fis, CodegenOptions{}, "paper.fis");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    const double in[3] = {u(rng), u(rng), u(rng) / 10};
    double want[1], got[1];
    const auto st = engine.evaluate(in, want, ws);
    EXPECT_EQ(cm.evaluate(in, got), static_cast<int>(st));
    ASSERT_EQ(want[0], got[0]) << in[0] << " " << in[1] << " " << in[2];
    ++checked;
  }
  for (double a : {-1.0, -0.5, 0.0, 0.5, 1.0})
    for (double b : {-1.0, -0.5, 0.0, 0.5, 1.0})
      for (double c : {-0.1, 0.0, 0.1}) {
        const double in[3] = {a, b, c};
        double want[1], got[1];
        engine.evaluate(in, want, ws);
        cm.evaluate(in, got);
        EXPECT_EQ(want[0], got[0]);
      }
  const double nan_in[3] = {std::nan(""), 0, 0};
  double out[1];
  EXPECT_EQ(cm.evaluate(nan_in, out), 2);
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_EQ(checked, 20000);
}

TEST(Codegen, ExactCentroidAgreesWithTheEngine) {
  const fuzzy::Fis fis = paper();
  fuzzy::EvalOptions eo;
  eo.mode = fuzzy::DefuzzMode::exact;
  const fuzzy::Engine engine(fis, eo);
  auto ws = engine.make_workspace();
  CodegenOptions opt;
  opt.centroid = fuzzy::DefuzzMode::exact;
  const CompiledModel cm(fis, opt, "paper.fis");
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    const double in[3] = {u(rng), u(rng), u(rng) / 10};
    double want[1], got[1];
    engine.evaluate(in, want, ws);
    cm.evaluate(in, got);
    worst = std::max(worst, std::fabs(want[0] - got[0]) / 10000);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(worst, 0);  // a different algorithm: not the same bits (else this test is vacuous)
}

// Fixed point: the range's ends and beyond give codes in range, near the engine's answer.
TEST(Codegen, FixedPointAtTheRangeEnds) {
  const fuzzy::Fis fis = paper();
  const fuzzy::Engine engine(fis);
  auto ws = engine.make_workspace();
  for (Scalar s : {Scalar::q15, Scalar::q31}) {
    CodegenOptions opt;
    opt.scalar = s;
    const CompiledModel cm(fis, opt, "paper.fis");
    for (double a : {-5.0, -1.0, 1.0, 5.0})
      for (double b : {-1.0, 0.0, 1.0})
        for (double c : {-0.1, 0.1}) {
          const double in[3] = {a, b, c};
          double want[1], got[1];
          engine.evaluate(in, want, ws);  // clamps as the codes do
          cm.evaluate(in, got);
          EXPECT_LE(std::fabs(got[0] - want[0]), 10000 * (s == Scalar::q15 ? 1e-4 : 1e-8))
              << codegen::to_string(s) << " " << a << " " << b << " " << c;
        }
  }
}

TEST(Codegen, TheFilesKeepTheirContract) {
  for (Scalar s : {Scalar::double_, Scalar::float_, Scalar::q15, Scalar::q31}) {
    CodegenOptions opt;
    opt.scalar = s;
    const auto g = codegen::generate(paper(), opt, "data/paper.fis");
    EXPECT_EQ(g.prefix, "paper");
    // only these headers, and math.h only where a membership function needs it (not here)
    const std::regex include(R"(#include\s*[<"]([^>"]+)[>"])");
    for (const std::string* text : {&g.header, &g.source})
      for (std::sregex_iterator it(text->begin(), text->end(), include), end; it != end; ++it) {
        const std::string h = (*it)[1];
        EXPECT_TRUE(h == "stdint.h" || h == "stddef.h" || h == "paper.h") << h;
      }
    EXPECT_EQ(g.source.find("RL_NS("), std::string::npos);
    EXPECT_EQ(g.source.find("RL_OPS("), std::string::npos);
    EXPECT_EQ(g.source.find("malloc"), std::string::npos);
    // no global mutable state: every object at file scope is const
    const std::regex global(R"(^static (?!const)[a-z_ ]+ rl_\w+\s*(\[|=|;))",
                            std::regex::multiline);
    EXPECT_FALSE(std::regex_search(g.source, global));
    EXPECT_NE(g.header.find("#define PAPER_ERROR_BOUND "), std::string::npos);
    // the issue's spelling, PREFIX_evaluate(const double in[PREFIX_NUM_INPUTS], ...), works too
    EXPECT_NE(g.header.find("#define paper_NUM_INPUTS PAPER_NUM_INPUTS\n"), std::string::npos);
    EXPECT_NE(g.header.find("#define paper_NUM_OUTPUTS PAPER_NUM_OUTPUTS\n"), std::string::npos);
    EXPECT_NE(g.header.find("Worst path: "), std::string::npos);
    EXPECT_NE(g.header.find("ridelab "), std::string::npos);
    EXPECT_NE(g.header.find("Options: name paper scalar " + std::string(to_string(s))),
              std::string::npos);
    EXPECT_GT(g.accuracy.worst_ops, 100u);
    EXPECT_GT(g.table_bytes, 1000u);
    EXPECT_EQ(g.accuracy.random_inputs, 10000u);
    EXPECT_GE(g.accuracy.knot_inputs, 75u);  // 5 x 5 x 3 knots (fixed point: the codes around)
    if (s == Scalar::double_) EXPECT_EQ(g.accuracy.outputs[0].identical, g.accuracy.checked());
  }
}

TEST(Codegen, MathHeaderOnlyWhereAMembershipFunctionNeedsIt) {
  // the paper's FIS with Gaussian input terms: floating point needs exp(), fixed point does not
  auto spec = paper().spec();
  for (auto& t : spec.inputs[0].terms)
    t = fuzzy::Term{t.name, fuzzy::Shape::gaussmf, {0.2, t.params[1]}};
  const fuzzy::Fis fis(spec);
  const auto g = codegen::generate(fis, CodegenOptions{}, "gauss.fis");
  EXPECT_NE(g.source.find("#include <math.h>"), std::string::npos);
  EXPECT_EQ(g.accuracy.outputs[0].identical, g.accuracy.checked());  // the same exp()
  CodegenOptions q;
  q.scalar = Scalar::q15;
  const auto gq = codegen::generate(fis, q, "gauss.fis");
  EXPECT_EQ(gq.source.find("#include <math.h>"), std::string::npos);
  EXPECT_EQ(gq.source.find("exp("), std::string::npos);
  EXPECT_LT(gq.accuracy.outputs[0].max_rel, 1e-3);  // the curves of 257 points
  EXPECT_NE(gq.source.find("rl_tab_curve["), std::string::npos);
}

TEST(Codegen, RefusalsNameWhatIsNotSupported) {
  const fuzzy::Fis fis = paper();
  CodegenOptions exact_q15;
  exact_q15.scalar = Scalar::q15;
  exact_q15.centroid = fuzzy::DefuzzMode::exact;
  EXPECT_NE(message_of([&] { CompiledModel(fis, exact_q15, "p.fis"); })
                .find("p.fis: codegen: centroid exact needs floating point (scalar q15 is "
                      "integer-only); use scalar double or float, or centroid sampled"),
            std::string::npos);
  CodegenOptions name;
  name.name = "int";
  EXPECT_NE(message_of([&] {
              codegen::generate(fis, name, "p.fis");
            }).find("codegen: name 'int' is not a valid C identifier"),
            std::string::npos);
  CodegenOptions count;
  count.table = {9, 9};
  EXPECT_NE(message_of([&] {
              codegen::generate(fis, count, "p.fis");
            }).find("codegen: table needs one grid size per input (3), got 2"),
            std::string::npos);
  CodegenOptions big;
  big.table = {1000, 1000, 1000};
  const std::string m = message_of([&] { codegen::generate(fis, big, "p.fis"); });
  EXPECT_NE(m.find("codegen: table grid too large: 8000000000 bytes estimated"), std::string::npos)
      << m;
  // the command line's spelling names its flags instead
  big.spelling = ridelab::as_option;
  const std::string flagged = message_of([&] { codegen::generate(fis, big, "p.fis"); });
  EXPECT_NE(flagged.find("codegen: --table grid too large"), std::string::npos) << flagged;
  EXPECT_NE(m.find("over the cap of 16777216 bytes"), std::string::npos) << m;
  // an OR that leaves [0, 1] has no fixed-point form
  auto spec = fis.spec();
  spec.or_method = fuzzy::Op::sum;
  CodegenOptions q31;
  q31.scalar = Scalar::q31;
  EXPECT_NE(message_of([&] { CompiledModel(fuzzy::Fis(spec), q31, "p.fis"); })
                .find("scalar q31 does not support OrMethod 'sum' (unbounded: fixed point keeps "
                      "degrees in [0, 1]); use scalar float or double"),
            std::string::npos);
  // a hedge with no closed form in fixed point (mu^1.5, mu^2.5) is evaluated as a curve
  spec = fis.spec();
  for (auto& rule : spec.rules) {
    rule.antecedents[0].hedge_code = 15;
    rule.antecedents[1].hedge_code = 25;
  }
  const fuzzy::Fis hedged(spec);
  for (Scalar s : {Scalar::q15, Scalar::q31}) {
    CodegenOptions o;
    o.scalar = s;
    const auto g = codegen::generate(hedged, o, "p.fis");
    EXPECT_NE(g.source.find("rl_tab_hedge_curve["), std::string::npos);
    EXPECT_LT(g.accuracy.outputs[0].max_rel, s == Scalar::q15 ? 1e-3 : 1e-5);
    EXPECT_GT(g.accuracy.outputs[0].max_rel, 0);
  }
  EXPECT_THROW(codegen::scalar_from_string("q16"), fuzzy::FisError);
}

TEST(Codegen, LookupTableWithinTheErrorItStates) {
  const fuzzy::Fis fis = paper();
  const fuzzy::Engine engine(fis);
  auto ws = engine.make_workspace();
  for (Scalar s : {Scalar::double_, Scalar::q15}) {
    CodegenOptions opt;
    opt.scalar = s;
    opt.table = {9, 9, 5};
    const auto g = codegen::generate(fis, opt, "paper.fis");
    EXPECT_EQ(g.table_bytes, 9u * 9u * 5u * (s == Scalar::q15 ? 2u : 8u) + 3u * 4u +
                                 (s == Scalar::q15 ? 0u : 2u * 3u * 8u));
    const double bound = g.accuracy.outputs[0].bound_rel;
    EXPECT_GT(g.accuracy.outputs[0].max_rel, 1e-3);  // a coarse grid: a real error
    const CompiledModel cm(fis, opt, "paper.fis");
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 5000; ++k) {
      double in[3] = {u(rng), u(rng), u(rng) / 10};
      if (s == Scalar::q15)  // the engine at the input the code sees
        for (std::size_t i = 0; i < 3; ++i)
          in[i] = cm.input_value(i, cm.input_code(i, in[i]));
      double want[1], got[1];
      engine.evaluate(in, want, ws);
      cm.evaluate(in, got);
      ASSERT_LE(std::fabs(want[0] - got[0]) / 10000, bound);
    }
    // at a grid point the double table is the engine's value
    if (s == Scalar::double_) {
      const double in[3] = {0.25, -0.5, 0.05};
      double want[1], got[1];
      engine.evaluate(in, want, ws);
      cm.evaluate(in, got);
      EXPECT_NEAR(got[0], want[0], 1e-9);
    }
  }
}

// ---- the command ---------------------------------------------------------------------------

std::string temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("ridelab_codegen_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

TEST(CodegenCli, WritesTheFilesAndSaysWhatItMeasured) {
  const std::string out = temp_dir("paper");
  const auto r = run("fis codegen data/paper.fis --out " + out + " --scalar q15");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, out + "/paper.h\n" + out + "/paper.c\n");
  EXPECT_NE(r.err.find("codegen: output 'force': max error against the engine"), std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/paper.c"));
  EXPECT_TRUE(std::filesystem::exists(out + "/.ridelab-output"));
  // again into its own folder: replaced; with another name beside it
  const auto again = run("fis codegen data/paper.fis --out " + out + " --name ecu --scalar float");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/ecu.h"));
  EXPECT_FALSE(std::filesystem::exists(out + "/paper.h"));
  std::filesystem::remove_all(out);
}

TEST(CodegenCli, BadInputIsExitTwoWithTheReason) {
  const std::string user = temp_dir("user");
  std::filesystem::create_directories(user);
  std::ofstream(user + "/notes.txt") << "mine\n";
  const auto folder = run("fis codegen data/paper.fis --out " + user);
  EXPECT_EQ(folder.code, 2);
  EXPECT_NE(folder.err.find("--force"), std::string::npos) << folder.err;
  EXPECT_TRUE(std::filesystem::exists(user + "/notes.txt"));
  std::filesystem::remove_all(user);

  const std::string out = temp_dir("bad");
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"--name 'a b'", "--name 'a b' is not a valid C identifier"},
      {"--name int", "--name 'int' is not a valid C identifier"},
      {"--table 9,,9", "--table: '' is not a grid size"},
      {"--table 9,9,1", "--table: '1' is not a grid size"},
      {"--table 9,9", "--table needs one grid size per input (3), got 2"},
      {"--table 2000,2000,2000", "--table grid too large"},
      {"--scalar q15 --centroid exact", "--centroid exact needs floating point"},
      {"--scalar q16", "--scalar"},
  };
  for (const auto& c : cases) {
    const auto r = run("fis codegen data/paper.fis --out " + out + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  const auto missing = run("fis codegen no-such.fis --out " + out);
  EXPECT_EQ(missing.code, 2);
}

}  // namespace
