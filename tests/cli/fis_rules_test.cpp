// `ridelab fis eval --rules`: MATLAB's rule viewer as a table (text, csv, json), against the
// engine's own rule strengths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

using ridelab::test::run;
using ridelab::test::source_path;

std::vector<double> engine_strengths(const std::string& fis, std::vector<double> in) {
  const ridelab::fuzzy::Engine engine(ridelab::fuzzy::read_fis_file(source_path(fis)));
  auto ws = engine.make_workspace();
  std::vector<double> out(engine.fis().outputs().size());
  engine.evaluate(in, out, ws);
  const auto w = ws.rule_strengths();
  return {w.begin(), w.end()};
}

TEST(FisRules, TextTableMarksTheFiredRules) {
  const auto r = run("fis eval data/paper.fis --rules", "0.05 0.3 0.02\n");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("row 1 (line 1): deflection = 0.05, velocity = 0.3, acceleration = 0.02"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("-> force = -859.459"), std::string::npos) << r.out;
  const auto w = engine_strengths("data/paper.fis", {0.05, 0.3, 0.02});
  std::size_t fired = 0;
  for (double v : w)
    fired += v > 0;
  EXPECT_GT(fired, 1u);
  EXPECT_NE(r.out.find(std::to_string(fired) + " of 50 rules fired (*)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("if deflection is NM and velocity is NM"), std::string::npos) << r.out;
  // the lines fit a terminal but for the rule's own words
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("  if ");
    EXPECT_LE(at == std::string::npos ? line.size() : at, 100u) << line;
  }
}

TEST(FisRules, CsvAndJsonCarryTheEnginesStrengths) {
  const auto w = engine_strengths("data/paper.fis", {0.05, 0.3, 0.02});
  const auto csv =
      run("fis eval data/paper.fis --rules --format csv", "# a comment\n0.05 0.3 0.02\n");
  ASSERT_EQ(csv.code, 0) << csv.err;
  std::istringstream in(csv.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "row,line,rule,strength,height:force");
  std::size_t n = 0;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string row, src, rule, strength, height;
    std::getline(f, row, ',');
    std::getline(f, src, ',');
    std::getline(f, rule, ',');
    std::getline(f, strength, ',');
    std::getline(f, height, ',');
    EXPECT_EQ(row, "1");
    EXPECT_EQ(src, "2");  // the input's line
    EXPECT_EQ(std::stod(strength), w[n]) << line;
    EXPECT_EQ(std::stod(height), std::min(w[n], 1.0)) << line;  // min implication, normal sets
    ++n;
  }
  EXPECT_EQ(n, 50u);
  const auto js = run("fis eval data/paper.fis --rules --format json", "0.05 0.3 0.02\n0 0 0\n");
  ASSERT_EQ(js.code, 0) << js.err;
  const auto j = nlohmann::json::parse(js.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_DOUBLE_EQ(j[0]["outputs"]["force"].get<double>(), -859.45945945945869);
  EXPECT_EQ(j[0]["inputs"]["velocity"].get<double>(), 0.3);
  ASSERT_EQ(j[0]["rules"].size(), 50u);
  for (std::size_t r = 0; r < 50; ++r)
    EXPECT_EQ(j[0]["rules"][r]["strength"].get<double>(), w[r]);
  EXPECT_EQ(j[1]["rules"][12]["text"],
            "if deflection is ZE and velocity is ZE and acceleration is ZE then force is ZE");
}

TEST(FisRules, SugenoHasNoHeightsAndFormatNeedsRules) {
  const auto s = run(
      "fis eval tests/golden/fis/octave_linear_tip_calculator.fis --rules --format csv", "5 5\n");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(s.out.substr(0, s.out.find('\n')), "row,line,rule,strength");
  const auto bad = run("fis eval data/paper.fis --format csv", "0 0 0\n");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--format csv is the form of the --rules table: add --rules"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.out, "");
}

}  // namespace

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Without --out, each FIS gets its own folder out/<its name> (made a plain name): two plots no
// longer replace each other's out/fis. Run in a folder of its own.
TEST(FisPlot, TheDefaultFolderIsNamedAfterTheFis) {
  const fs::path root =
      fs::temp_directory_path() / ("ridelab_fis_plot_default_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  {
    std::ifstream in(ridelab::test::source_path("data/paper.fis"));
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("Name='paper'"), 12, "Name='my fis/1'");
    std::ofstream(root / "odd.fis") << text;
  }
  const std::string here = "cd " + root.string() + " &&";
  const auto a =
      run("fis plot " + ridelab::test::source_path("data/paper.fis") + " --grid 5", "", here);
  const auto b = run(
      "fis plot " + ridelab::test::source_path("data/gain-schedule.fis") + " --grid 5", "", here);
  const auto c = run("fis plot odd.fis --grid 5", "", here);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(fs::exists(root / "out/paper/surface_1_2.dat"));
  EXPECT_TRUE(fs::exists(root / "out/gain-schedule/surface_1_2_o3.dat"));
  EXPECT_TRUE(fs::exists(root / "out/my_fis_1/surface_1_2.dat"));
  EXPECT_NE(a.out.find("out/paper/surface_1_2.png\n"), std::string::npos) << a.out;
  EXPECT_FALSE(fs::exists(root / "out/fis"));
  fs::remove_all(root);
}

// fis view FILE --controller NAME --scenario S: the FILE would be ignored, so it is refused.
TEST(FisView, AFileWithControllerAndScenarioIsRefused) {
  for (const std::string extra : {" --controller fuzzy --scenario data/paper.toml",
                                  " --controller fuzzy", " --scenario data/paper.toml"}) {
    const auto r = run("fis view data/gain-schedule.fis" + extra + " --out /nonexistent/x");
    EXPECT_EQ(r.code, 2) << extra << "\n" << r.err;
    EXPECT_NE(r.err.find("ridelab: error: give a .fis FILE or --controller NAME --scenario S, "
                         "not both"),
              std::string::npos)
        << r.err;
  }
}

TEST(FisPlot, AFileWithControllerAndScenarioIsRefused) {
  const auto r =
      run("fis plot data/gain-schedule.fis --controller fuzzy --scenario data/paper.toml"
          " --out /nonexistent/x");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("ridelab: error: give a .fis FILE or --controller NAME --scenario S, "
                       "not both"),
            std::string::npos)
      << r.err;
}

TEST(FisPlot, EveryOutputHeldInputsAndTheFilesItWrote) {
  const fs::path root =
      fs::temp_directory_path() / ("ridelab_fis_plot_" + std::to_string(getpid()));
  fs::remove_all(root);
  // a FIS with three outputs: a surface per output, each listed with its PNG
  const auto g =
      run("fis plot data/gain-schedule.fis --out " + (root / "g").string() + " --grid 11");
  ASSERT_EQ(g.code, 0) << g.err;
  for (const char* name : {"surface_1_2", "surface_1_2_o2", "surface_1_2_o3"}) {
    EXPECT_NE(g.out.find((root / "g" / (std::string(name) + ".png")).string() + "\n"),
              std::string::npos)
        << g.out;
    EXPECT_TRUE(fs::exists(root / "g" / (std::string(name) + ".dat")));
  }
  EXPECT_EQ(g.out.find(".ridelab"), std::string::npos) << g.out;
  // one output only, and an input held away from the middle: another surface
  const auto a = run("fis plot data/paper.fis --out " + (root / "a").string() + " --grid 11");
  const auto b = run("fis plot data/paper.fis --out " + (root / "b").string() +
                     " --grid 11 --output force --hold acceleration=0.05");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_NE(slurp(root / "a" / "surface_1_2.dat"), slurp(root / "b" / "surface_1_2.dat"));
  EXPECT_EQ(slurp(root / "a" / "surface_1_3.dat"), slurp(root / "b" / "surface_1_3.dat"));
  EXPECT_NE(slurp(root / "b" / "surface_1_2.gp").find("force over deflection and velocity"),
            std::string::npos);
  // bad names and values: exit 2, nothing written
  for (const std::string bad : {"--output torque", "--hold speed=1", "--hold acceleration=0.5",
                                "--hold acceleration", "--grid 1"}) {
    const auto r = run("fis plot data/paper.fis --out " + (root / "x").string() + " " + bad);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
    EXPECT_FALSE(fs::exists(root / "x")) << bad;
  }
  fs::remove_all(root);
}

}  // namespace
