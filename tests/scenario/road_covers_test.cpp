// A road profile that ends before the run is refused when the scenario is read, at the key
// that sets its end (road::check_covers, wired into the scenario reader).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ridelab/scenario/scenario.hpp"

namespace {
namespace fs = std::filesystem;

fs::path folder() {
  const fs::path d = fs::temp_directory_path() / ("ridelab_covers_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

std::string scenario(const std::string& road, double duration_s) {
  const fs::path p = folder() / "s.toml";
  std::ofstream(p) << "name = \"covers\"\n[simulation]\nduration_s = " << duration_s << "\n[road]\n"
                   << road << "\n[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n";
  return p.string();
}

TEST(RoadCovers, ACsvProfileShorterThanTheRunIsRefusedAtItsFileKey) {
  std::ofstream(folder() / "short.csv") << "t_s,height_m\n0,0\n2,0.01\n";
  const std::string path = scenario("kind = \"csv\"\nfile = \"short.csv\"", 5.0);
  try {
    (void)ridelab::scenario::read_scenario(path);
    ADD_FAILURE() << "accepted";
  } catch (const ridelab::scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), "road.file") << e.what();
    EXPECT_EQ(e.line(), 6u) << e.what();
    EXPECT_NE(e.message().find("ends at t = 2 s"), std::string::npos) << e.what();
  }
  // a run that the profile covers is fine
  EXPECT_NO_THROW((void)ridelab::scenario::read_scenario(
      scenario("kind = \"csv\"\nfile = \"short.csv\"", 2.0)));
  fs::remove_all(folder());
}

// Both ends of a CSV profile: the message names the row of the file at fault.
TEST(RoadCovers, ACsvProfileThatStartsLateIsRefusedNamingItsFirstRow) {
  std::ofstream(folder() / "late.csv") << "# a road\nt_s,height_m\n0.25,0\n9,0.01\n";
  try {
    (void)ridelab::scenario::read_scenario(scenario("kind = \"csv\"\nfile = \"late.csv\"", 5.0));
    ADD_FAILURE() << "accepted";
  } catch (const ridelab::scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), "road.file") << e.what();
    EXPECT_EQ(e.line(), 6u) << e.what();
    EXPECT_NE(e.message().find("late.csv:3: its first row: the profile starts at t = 0.25 s"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(folder() / "short.csv") << "t_s,height_m\n0,0\n2,0.01\n";
  try {
    (void)ridelab::scenario::read_scenario(scenario("kind = \"csv\"\nfile = \"short.csv\"", 5.0));
    ADD_FAILURE() << "accepted";
  } catch (const ridelab::scenario::ScenarioError& e) {
    EXPECT_NE(e.message().find("short.csv:3: its last row: the profile ends at t = 2 s"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(folder());
}

TEST(RoadCovers, AnIsoRoadShorterThanTheDriveIsRefusedAtItsLength) {
  const std::string path =
      scenario("kind = \"iso8608\"\nclass = \"C\"\nspeed_km_h = 72\nlength_m = 50", 5.0);
  try {
    (void)ridelab::scenario::read_scenario(path);
    ADD_FAILURE() << "accepted";
  } catch (const ridelab::scenario::ScenarioError& e) {
    EXPECT_EQ(e.field(), "road.length_m") << e.what();
    EXPECT_EQ(e.line(), 8u) << e.what();
  }
  // the default length covers the drive
  EXPECT_NO_THROW((void)ridelab::scenario::read_scenario(
      scenario("kind = \"iso8608\"\nclass = \"C\"\nspeed_km_h = 72", 5.0)));
  fs::remove_all(folder());
}

}  // namespace
