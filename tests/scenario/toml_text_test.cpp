// A scenario written back as TOML (tune's best.toml): numbers as the shortest decimal that reads
// back the same, not libtomlplusplus's 17 digits (scenario/toml_file.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "ridelab/scenario/scenario.hpp"
#include "ridelab/scenario/toml_file.hpp"

namespace {

using ridelab::scenario::detail::shortest_floats;

TEST(TomlText, FloatsAreTheShortestThatReadBackTheSame) {
  EXPECT_EQ(shortest_floats("a = 0.080000000000000002\nb = [ 0.10000000000000001, -2.5 ]\n"),
            "a = 0.08\nb = [ 0.1, -2.5 ]\n");
  EXPECT_EQ(shortest_floats("x = 1e+30\ny = 100.0\nz = 0.0001\n"),
            "x = 1e+30\ny = 100.0\nz = 0.0001\n");
  EXPECT_EQ(shortest_floats("p = { q = 1.2300000000000000, r = 2 }\n"),
            "p = { q = 1.23, r = 2 }\n");
  // not numbers: integers, strings, keys, dates, comments, infinities stay as they are
  const std::string kept =
      "n = 12\ns = \"0.080000000000000002\"\nl = '0.30000000000000004'\n"
      "m = \"\"\"x = 0.30000000000000004\"\"\"\nd = 1979-05-27T07:32:00.999999Z\n"
      "t = 07:32:00.5\n# 0.30000000000000004\ni = inf\nj = -inf\nh = 0xE\n"
      "[controllers.\"0.30000000000000004\"]\nk1_2 = 3\n";
  EXPECT_EQ(shortest_floats(kept), kept);
}

TEST(TomlText, AScenarioWrittenBackKeepsItsNumbersShortAndExact) {
  const std::string text = ridelab::scenario::scenario_text("data/iso-c-72kmh.toml", {});
  EXPECT_NE(text.find("bump_stop_m = 0.08\n"), std::string::npos) << text;
  EXPECT_NE(text.find("step_s = 0.0001\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("0000000000"), std::string::npos) << text;
  // and it reads back as the same scenario
  const auto path = std::filesystem::temp_directory_path() /
                    ("ridelab_toml_text_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  const auto a = ridelab::scenario::read_scenario("data/iso-c-72kmh.toml");
  const auto b = ridelab::scenario::read_scenario(path.string());
  EXPECT_EQ(a.metrics.bump_stop_m, b.metrics.bump_stop_m);
  EXPECT_EQ(a.sim.step_s, b.sim.step_s);
  EXPECT_EQ(a.sim.duration_s, b.sim.duration_s);
  EXPECT_EQ(a.metrics.grms_low_hz, b.metrics.grms_low_hz);
  std::filesystem::remove(path);
}

}  // namespace
