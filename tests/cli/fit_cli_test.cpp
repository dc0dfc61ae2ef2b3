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
