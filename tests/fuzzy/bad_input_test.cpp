// Malformed .fis files: one clear message naming the line and the problem, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "support/paths.hpp"

namespace ridelab::fuzzy {
namespace {

const std::string kGood =
    "[System]\n"                       // 1
    "Name='t'\n"                       // 2
    "Type='mamdani'\n"                 // 3
    "NumInputs=1\n"                    // 4
    "NumOutputs=1\n"                   // 5
    "NumRules=2\n"                     // 6
    "AndMethod='min'\n"                // 7
    "DefuzzMethod='centroid'\n"        // 8
    "\n"                               // 9
    "[Input1]\n"                       // 10
    "Name='x'\n"                       // 11
    "Range=[0 1]\n"                    // 12
    "NumMFs=2\n"                       // 13
    "MF1='lo':'trimf',[0 0 1]\n"       // 14
    "MF2='hi':'trimf',[0 1 1]\n"       // 15
    "\n"                               // 16
    "[Output1]\n"                      // 17
    "Name='y'\n"                       // 18
    "Range=[0 10]\n"                   // 19
    "NumMFs=2\n"                       // 20
    "MF1='lo':'trapmf',[0 0 2 5]\n"    // 21
    "MF2='hi':'trapmf',[5 8 10 10]\n"  // 22
    "\n"                               // 23
    "[Rules]\n"                        // 24
    "1, 1 (1) : 1\n"                   // 25
    "2, 2 (1) : 1\n";                  // 26

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

struct Case {
  const char* what;
  std::string text;
  std::size_t line;
  const char* needle;
};

std::vector<Case> cases() {
  return {
      {"misnumbered section", replace(kGood, "[Output1]", "[Output2]"), 17,
       "[Output2] but no [Output1]"},
      {"bad section name", replace(kGood, "[Output1]", "[Outputs]"), 17,
       "section '[outputs]': expected a number"},
      {"unknown section", replace(kGood, "[Output1]", "[Options]"), 17, "unknown section"},
      {"no system", replace(kGood, "[System]", "% none"), 2, "section header"},
      {"missing output section",
       kGood.substr(0, kGood.find("[Output1]")) + "[Rules]\n1, 1 (1) : 1\n", 5,
       "NumOutputs=1 but the file has 0"},
      {"wrong input count", replace(kGood, "NumInputs=1", "NumInputs=2"), 4,
       "NumInputs=2 but the file has 1"},
      {"wrong NumMFs", replace(kGood, "NumMFs=2\nMF1='lo':'trimf'", "NumMFs=3\nMF1='lo':'trimf'"),
       13, "NumMFs=3 but the section has 2"},
      {"wrong NumRules", replace(kGood, "NumRules=2", "NumRules=3"), 6, "NumRules=3"},
      {"absurd count",
       replace(kGood, "NumMFs=2\nMF1='lo':'trimf'", "NumMFs=1000000000\nMF1='lo':'trimf'"), 13,
       "NumMFs=1000000000 but the section has 2"},
      {"absurd inputs", replace(kGood, "NumInputs=1", "NumInputs=99999999999999"), 4,
       "absurdly large"},
      {"unknown term type", replace(kGood, "'trimf',[0 0 1]", "'rampmf',[0 0 1]"), 14,
       "unknown membership function 'rampmf'"},
      {"unknown method", replace(kGood, "AndMethod='min'", "AndMethod='minimum'"), 7,
       "AndMethod 'minimum' is not valid; expected one of min, prod"},
      {"wrong role", replace(kGood, "AndMethod='min'", "AndMethod='max'"), 7, "not valid"},
      {"bad defuzz", replace(kGood, "'centroid'", "'wtaver'"), 8, "not valid for a mamdani"},
      {"wrong parameter count", replace(kGood, "[0 0 1]", "[0 1]"), 14,
       "expected 3 parameters, got 2"},
      {"NaN parameter", replace(kGood, "[0 0 1]", "[0 NaN 1]"), 14, "finite"},
      {"inf parameter", replace(kGood, "[0 0 1]", "[0 0 inf]"), 14, "finite"},
      {"unordered parameters", replace(kGood, "[0 0 1]", "[1 0 0]"), 14, "a <= b <= c"},
      {"inverted range", replace(kGood, "Range=[0 1]", "Range=[1 0]"), 12, "inverted"},
      {"empty range", replace(kGood, "Range=[0 1]", "Range=[1 1]"), 12, "inverted"},
      {"one-number range", replace(kGood, "Range=[0 1]", "Range=[0]"), 12, "expected 2 numbers"},
      {"rule names missing term", replace(kGood, "2, 2 (1) : 1", "3, 2 (1) : 1"), 26,
       "term 3 does not exist"},
      {"rule names missing output term", replace(kGood, "2, 2 (1) : 1", "2, -7 (1) : 1"), 26,
       "term 7 does not exist"},
      {"rule columns", replace(kGood, "2, 2 (1) : 1", "2 1, 2 (1) : 1"), 26,
       "expected 1 input and 1 output columns, got 2 and 1"},
      {"rule syntax", replace(kGood, "2, 2 (1) : 1", "2 2 1 1"), 26, "expected 'inputs, outputs"},
      {"rule weight", replace(kGood, "2, 2 (1) : 1", "2, 2 (1.5) : 1"), 26, "weight"},
      {"rule connection", replace(kGood, "2, 2 (1) : 1", "2, 2 (1) : 3"), 26, "connection"},
      {"rule not a number", replace(kGood, "2, 2 (1) : 1", "two, 2 (1) : 1"), 26,
       "'two' is not a number"},
      {"unused everywhere", replace(kGood, "2, 2 (1) : 1", "0, 2 (1) : 1"), 26, "uses no input"},
      {"missing key", replace(kGood, "Name='x'\n", ""), 10, "missing Name"},
      {"duplicate key", replace(kGood, "Name='x'\n", "Name='x'\nName='z'\n"), 12, "duplicate"},
      {"unknown key", replace(kGood, "Name='t'", "Nmae='t'"), 2, "unknown key 'Nmae'"},
      {"no equals", replace(kGood, "Name='t'", "Name 't'"), 2, "expected 'Key=Value'"},
      {"unterminated string", replace(kGood, "Name='t'", "Name='t"), 2, "missing closing quote"},
      {"truncated", kGood.substr(0, kGood.find("MF2='hi':'trimf'") + 12), 15,
       "missing closing quote"},
      {"truncated mid-file", kGood.substr(0, kGood.find("[Output1]")), 5,
       "NumOutputs=1 but the file has 0"},
      {"binary garbage",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0",
                   10),
       1, "control character"},
      {"sugeno term in mamdani", replace(kGood, "'trapmf',[0 0 2 5]", "'constant',[3]"), 21,
       "unknown membership function 'constant'"},
      {"empty file", "", 0, "missing [System]"},
  };
}

TEST(BadInput, EveryMalformedFileGetsOneClearMessage) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.what);
    try {
      parse_fis(c.text, "bad.fis");
      ADD_FAILURE() << "accepted: " << c.what;
    } catch (const FisError& e) {
      EXPECT_EQ(e.file(), "bad.fis");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.needle), std::string::npos) << e.what();
    }
  }
}

TEST(BadInput, GoodBaseCaseParses) {
  EXPECT_NO_THROW(parse_fis(kGood, "good.fis"));
}

TEST(BadInput, MissingFile) {
  try {
    read_fis_file("/nonexistent/x.fis");
    ADD_FAILURE();
  } catch (const FisError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.fis");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

// Random mutations of real files: only FisError may come out (ASan builds also check memory).
TEST(BadInput, MutatedFilesNeverCrash) {
  std::mt19937 rng(12345);
  std::vector<std::string> seeds = {kGood};
  for (const char* f : {"data/paper.fis", "tests/golden/fis/octave_sugeno_tip_calculator.fis"}) {
    std::ifstream in(test::source_path(f));
    std::stringstream ss;
    ss << in.rdbuf();
    seeds.push_back(ss.str());
  }
  const std::string alphabet = "0123456789-+.,:;()[]'\"=% \n\r\tNaInfeE";
  std::size_t rejected = 0, accepted = 0;
  for (int i = 0; i < 4000; ++i) {
    std::string s = seeds[rng() % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits && !s.empty(); ++k) {
      const std::size_t pos = rng() % s.size();
      switch (rng() % 4) {
        case 0:
          s[pos] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          s.erase(pos, 1 + rng() % 8);
          break;
        case 2:
          s.insert(pos, 1, alphabet[rng() % alphabet.size()]);
          break;
        default:
          s.resize(pos);
          break;
      }
    }
    try {
      parse_fis(s, "mutant.fis");
      ++accepted;
    } catch (const FisError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 1000u);
  EXPECT_GT(accepted, 10u);
}

// Inputs that libFuzzer found (fuzz/regressions): replayed here in every build, exactly as the
// fuzz target does (parse, write back, evaluate in both modes).
TEST(BadInput, FuzzRegressions) {
  const auto dir = test::source_path("fuzz/regressions");
  std::size_t replayed = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    try {
      const Fis fis = parse_fis(ss.str(), e.path().string());
      EXPECT_EQ(parse_fis(write_fis(fis)), fis);
      for (DefuzzMode mode : {DefuzzMode::sampled, DefuzzMode::exact}) {
        const Engine engine(fis, {mode, 101, InputPolicy::clamp});
        Workspace ws = engine.make_workspace();
        std::vector<double> x(fis.inputs().size()), y(fis.outputs().size());
        for (std::size_t i = 0; i < x.size(); ++i)
          x[i] = 0.5 * (fis.inputs()[i].min + fis.inputs()[i].max);
        engine.evaluate(x, y, ws);
        for (double v : y)
          EXPECT_TRUE(std::isfinite(v)) << e.path();
      }
    } catch (const FisError&) {
    }
    ++replayed;
  }
  EXPECT_GE(replayed, 1u);
}

}  // namespace
}  // namespace ridelab::fuzzy
