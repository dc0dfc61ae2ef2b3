// What the simulation cannot resolve, as a user meets it: the issue's 10 kHz sine road refused
// by `ridelab simulate` (exit 2, the file, line and keys named, nothing written), a road near
// the limit run with a warning in the terminal, metrics.json and report.html; and `ridelab
// analyze` taking a record as a window of a longer motion unless --from-rest says otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::write_temp;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string sine_scenario(const std::string& name, double frequency_hz,
                          const std::string& simulation = "") {
  return write_temp(name, "name = \"sine\"\n[simulation]\nduration_s = 0.5\n" + simulation +
                              "\n[road]\nkind = \"sine\"\namplitude_m = 0.01\nfrequency_hz = " +
                              std::to_string(frequency_hz) +
                              "\n[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n");
}

TEST(ResolutionCli, TheIssuesSineRoadIsRefusedAndNothingIsWritten) {
  const std::string file = sine_scenario("ridelab_resolution_10k.toml", 10000);
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_resolution_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Result r = run("simulate " + file + " --no-figures --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_TRUE(has(r.err, file + ":8: road.frequency_hz: ")) << r.err;
  EXPECT_TRUE(has(r.err, "simulation.step_s <=")) << r.err;
  EXPECT_FALSE(fs::exists(dir));
  // the other commands read the scenario through the same reader
  const Result sweep = run("sweep " + file + " --vary road.amplitude_m=0.01,0.02");
  EXPECT_EQ(sweep.code, 2) << sweep.err;
  EXPECT_TRUE(has(sweep.err, "road.frequency_hz")) << sweep.err;
  const Result frontier = run("frontier " + file + " --out " + dir.string());
  EXPECT_EQ(frontier.code, 2) << frontier.err;
  EXPECT_TRUE(has(frontier.err, "road.frequency_hz")) << frontier.err;
  // an override that makes the road unresolvable is named as one
  const Result over = run("sweep " + sine_scenario("ridelab_resolution_10.toml", 10) +
                          " --vary road.frequency_hz=10,20000");
  EXPECT_EQ(over.code, 2) << over.err;
  EXPECT_TRUE(has(over.err, "road.frequency_hz (as overridden)")) << over.err;
  fs::remove_all(dir);
}

TEST(ResolutionCli, ARoadNearTheLimitRunsWithAWarningEverywhere) {
  // 2500 Hz: 4 RK4 steps a period at 1e-4 s, the controllers at 10 kHz
  const std::string file =
      sine_scenario("ridelab_resolution_2500.toml", 2500, "controller_rate_hz = 10000\n");
  const fs::path dir =
      fs::temp_directory_path() / ("ridelab_resolution_warn_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Result r = run("simulate " + file + " --no-figures --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "ridelab: warning: the road's content reaches 2500 Hz")) << r.err;
  EXPECT_TRUE(has(r.out, "warning: the road's content reaches 2500 Hz")) << r.out;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "metrics.json"));
  ASSERT_EQ(j["warnings"].size(), 1u) << j["warnings"].dump();
  EXPECT_TRUE(has(j["warnings"][0].get<std::string>(), "4 steps per period"));
  std::stringstream html;
  html << std::ifstream(dir / "report.html").rdbuf();
  EXPECT_TRUE(has(html.str(), "<strong>Warning:</strong> the road&#39;s content reaches 2500 Hz") ||
              has(html.str(), "<strong>Warning:</strong> the road's content reaches 2500 Hz"));
  // a resolved road has none
  const Result quiet = run("simulate " + sine_scenario("ridelab_resolution_5.toml", 5) +
                           " --no-figures --out " + dir.string() + " --force");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_FALSE(has(quiet.err, "warning")) << quiet.err;
  EXPECT_TRUE(nlohmann::json::parse(std::ifstream(dir / "metrics.json"))["warnings"].empty());
  fs::remove_all(dir);
}

// 120 s at 1 kHz of an 8 Hz sine that starts at its fastest velocity (a = sin: v = -cos / w):
// a 1 Hz oscillator started at rest rings at about A / 8 for Q / pi s (measured: 32 times the
// steady damage of the whole record; settled, 0.13% above it), its steady response is A / 63.
TEST(ResolutionCli, AnalyzeTakesARecordAsAWindowOfAMotionUnlessFromRest) {
  std::string csv = "t_s,a\n";
  char buf[64];
  for (int i = 0; i < 120000; ++i) {
    const double t = i * 1e-3;
    std::snprintf(buf, sizeof buf, "%.3f,%.9g\n", t, std::sin(2 * std::numbers::pi * 8 * t));
    csv += buf;
  }
  const std::string file = write_temp("ridelab_fds_start.csv", csv);
  const Result settled = run("analyze " + file + " --column a --fds --from-hz 1 --to-hz 2");
  const Result rest =
      run("analyze " + file + " --column a --fds --from-hz 1 --to-hz 2 --from-rest");
  ASSERT_EQ(settled.code, 0) << settled.err;
  ASSERT_EQ(rest.code, 0) << rest.err;
  const auto first_damage = [](const std::string& out) {
    std::istringstream in(out);
    std::string header, row;
    std::getline(in, header);
    std::getline(in, row);  // 1 Hz
    const auto c1 = row.find(',');
    return std::stod(row.substr(c1 + 1, row.find(',', c1 + 1) - c1 - 1));
  };
  // the steady state's damage: 8 cycles a second of amplitude |H(8 Hz)| A / g at b = 5
  const double r = 8.0, q = 10, g = 9.80665;
  const double h = 1 / std::sqrt((1 - r * r) * (1 - r * r) + (r / q) * (r / q));
  const double steady = 8 * 120 * std::pow(h / g, 5);
  EXPECT_GT(first_damage(rest.out), 10 * steady) << rest.out;
  EXPECT_LT(first_damage(settled.out), 1.05 * steady) << settled.out;
  EXPECT_GT(first_damage(settled.out), 0.95 * steady) << settled.out;
  const auto js = nlohmann::json::parse(run("analyze " + file + " --column a").out);
  EXPECT_EQ(js["cargo_protection"]["fatigue"]["start"], "settled");
  const auto jr = nlohmann::json::parse(run("analyze " + file + " --column a --from-rest").out);
  EXPECT_EQ(jr["cargo_protection"]["fatigue"]["start"], "rest");
}

}  // namespace
