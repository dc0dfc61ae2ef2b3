// `ridelab fit` and `ridelab reproduce --fitted` as a user runs them; the shipped fits
// (data/paper-fitted/) run with `simulate`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "support/run.hpp"

namespace ridelab {
namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ridelab_fit_cli_" + name + "_" + std::to_string(::getpid())))
      .string();
}

TEST(FitCli, TheShippedFitsRunWithSimulate) {
  std::size_t n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(test::source_path("data/paper-fitted"))) {
    if (e.path().extension() != ".toml") continue;
    const std::string out = temp(e.path().stem().string());
    const auto r = test::run("simulate " + e.path().string() + " --no-figures --out " + out);
    EXPECT_EQ(r.code, 0) << e.path() << "\n" << r.err;
    EXPECT_NE(r.out.find("Table 2"), std::string::npos) << r.out;
    std::filesystem::remove_all(out);
    ++n;
  }
  EXPECT_GE(n, 4u);
}

TEST(FitCli, ReproduceFittedShowsEachFitBesideThePaperAndTheStatedModel) {
  const std::string out = temp("reproduce");
  const auto r = test::run("reproduce --fitted --no-figures --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  // the stated model first, then the fits, labelled as fits, with both residuals
  const auto stated = r.out.find("ridelab beside the paper");
  const auto fits = r.out.find("They are fits,");
  ASSERT_NE(stated, std::string::npos);
  ASSERT_NE(fits, std::string::npos);
  EXPECT_LT(stated, fits);
  for (const char* f :
       {"pid.toml: fit of pid", "fuzzy.toml: fit of fuzzy",
        "passive-deflection.toml: fit of passive", "passive-acceleration.toml: fit of passive"})
    EXPECT_NE(r.out.find(f), std::string::npos) << f;
  EXPECT_NE(r.out.find("stated %   fitted %"), std::string::npos);
  std::filesystem::remove_all(out);
}

// --write-best replaces a fit it wrote, never a user's file (with or without --force), and says
// so before any run.
TEST(FitCli, WriteBestNeverReplacesAFileItDidNotWrite) {
  const std::string dir = temp("write_best");
  std::filesystem::create_directories(dir);
  const std::string mine = dir + "/mine.toml", fit = dir + "/fit.toml";
  std::ofstream(mine) << "my notes\n";
  const std::string cmd =
      "fit data/paper.toml --system passive --fit velocity.max --seeds 1 --generations 2 "
      "--population 4 --write-best ";
  for (const char* force : {"", " --force"}) {
    const auto r = test::run(cmd + mine + force);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("is not a fit ridelab wrote"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("ridelab fit:"), std::string::npos);  // refused before the work
    std::ifstream in(mine);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "my notes\n");
  }
  ASSERT_EQ(test::run(cmd + fit).code, 0);
  const auto again = test::run(cmd + fit);  // its own fit: replaced
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("wrote " + fit), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A file name that is not a plain name ("my fit.toml") still gives a scenario simulate runs: its
// name is made plain (my_fit), not copied.
TEST(FitCli, WriteBestToAFileNameWithABlankWritesAScenarioThatRuns) {
  const std::string dir = temp("blank_name");
  std::filesystem::create_directories(dir);
  const std::string best = dir + "/my fit.toml", out = dir + "/run";
  const auto r = test::run(
      "fit data/paper.toml --system passive --fit velocity.max --seeds 1 --generations 2 "
      "--population 4 --write-best '" +
      best + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(best);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("my_fit"), std::string::npos) << text;
  EXPECT_EQ(text.find("my fit'"), std::string::npos) << text;
  const auto sim = test::run("simulate '" + best + "' --no-figures --out " + out);
  EXPECT_EQ(sim.code, 0) << sim.err;
  std::filesystem::remove_all(dir);
}

// A line break in --alternative or --var would end the header comment --write-best writes
// them into: refused before any run, and nothing written.
TEST(FitCli, ALineBreakInAnAlternativeOrAVarIsRefused) {
  const std::string dir = temp("newline");
  std::filesystem::create_directories(dir);
  const std::string best = dir + "/best.toml";
  for (const std::string bad :
       {"--alternative 'x\nsimulation.duration_s = 1:measure.acceleration=backward'",
        "--var 'controllers.pid.kp\n=1:5'"}) {
    const auto r = test::run(
        "fit data/paper.toml --system passive --fit velocity.max --seeds 1 --generations 2 "
        "--population 4 --write-best " +
        best + " " + bad);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("holds a control character"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("ridelab fit:"), std::string::npos) << r.out;  // before the work
    EXPECT_FALSE(std::filesystem::exists(best));
  }
  std::filesystem::remove_all(dir);
}

// reproduce --fitted reads every fit before the study runs: a broken one is exit 2 with nothing
// written (it used to write the whole output, then fail). Run on a copy of data/.
TEST(FitCli, ReproduceFittedChecksEveryFitBeforeItRuns) {
  const std::filesystem::path root = temp("broken_fit");
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "data");
  for (const char* f : {"paper.toml", "paper.fis"})
    std::filesystem::copy_file(test::source_path(std::string("data/") + f), root / "data" / f);
  std::filesystem::copy(test::source_path("data/paper-fitted"), root / "data/paper-fitted");
  std::ofstream(root / "data/paper-fitted/pid.toml", std::ios::app) << "\nnonesuch_key = 1\n";
  const std::string out = (root / "out").string();
  const auto r =
      test::run("reproduce --fitted --no-figures --out " + out, "", "cd " + root.string() + " &&");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("pid.toml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nonesuch_key"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(r.out.find("Table 2"), std::string::npos) << r.out;
  // a fit that does not say what it fits: the same
  std::filesystem::copy_file(test::source_path("data/paper-fitted/pid.toml"),
                             root / "data/paper-fitted/pid.toml",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::ifstream in(root / "data/paper-fitted/fuzzy.toml");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto at = text.find("description = ");
    ASSERT_NE(at, std::string::npos);
    text.insert(at + std::string("description = ").size() + 1, "not a ");
    std::ofstream(root / "data/paper-fitted/fuzzy.toml") << text;
  }
  const auto d =
      test::run("reproduce --fitted --no-figures --out " + out, "", "cd " + root.string() + " &&");
  EXPECT_EQ(d.code, 2) << d.out << d.err;
  EXPECT_NE(d.err.find("fuzzy.toml"), std::string::npos) << d.err;
  EXPECT_NE(d.err.find("which system it fits"), std::string::npos) << d.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  std::filesystem::remove_all(root);
}

TEST(FitCli, AFitPrintsEveryCellAndBadInputIsExit2) {
  const auto r = test::run(
      "fit data/paper.toml --system passive --fit acceleration.max --predict acceleration.min "
      "--alternative 'backward:measure.acceleration=backward;measure.record_step_s~0.001:0.05' "
      "--seeds 2 --generations 5 --population 6");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("F acceleration.max"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("P acceleration.min"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("as many free parameters as cells fitted"), std::string::npos) << r.out;
  for (const char* bad :
       {"fit data/paper.toml --system nonesuch --fit deflection.max",
        "fit data/paper.toml --system pid --fit speed.max",
        "fit data/paper.toml --system pid --fit deflection.max --var 'controllers.pid.kp=5:1'",
        "fit data/paper.toml --system pid --fit deflection.max --alternative "
        "'x:measure.acceleration=forward'"}) {
    const auto b = test::run(bad);
    EXPECT_EQ(b.code, 2) << bad << "\n" << b.out << b.err;
    EXPECT_NE(b.err.find("ridelab: error:"), std::string::npos) << bad << "\n" << b.err;
  }
}

}  // namespace
}  // namespace ridelab
