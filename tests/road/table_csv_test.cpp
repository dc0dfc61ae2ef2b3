// Road profile CSV files (road::read_table_csv) and road::check_covers: every bad file gets one
// message naming the file, the line and what was expected; a profile that ends before the run
// is an error that says where it ends, when the run ends and what to change.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "ridelab/road/iso8608.hpp"
#include "ridelab/road/profile.hpp"
#include "support/run.hpp"

namespace ridelab::road {
namespace {

Table parse(const std::string& text, double speed = 10) {
  std::istringstream in(text);
  return read_table_csv(in, "road.csv", speed);
}

TEST(TableCsv, GoodFilesRead) {
  struct Case {
    const char* what;
    std::string text;
    bool spatial;
    std::vector<double> a, h;
  };
  const std::vector<Case> cases = {
      {"plain", "t_s,height_m\n0,0\n1,0.1\n", false, {0, 1}, {0, 0.1}},
      {"spatial", "x_m,height_m\n0,0\n2.5,-0.02\n", true, {0, 2.5}, {0, -0.02}},
      {"UTF-8 byte-order mark", "\xEF\xBB\xBFt_s,height_m\n0,0\n1,1\n", false, {0, 1}, {0, 1}},
      {"CRLF, blanks, comments",
       "# a road\r\n t_s , height_m \r\n\r\n0, 0\r\n  \r\n# x\r\n1 ,2\r\n",
       false,
       {0, 1},
       {0, 2}},
      {"quoted header", "\"x_m\",\"height_m\"\n0,0\n1,1\n", true, {0, 1}, {0, 1}},
      {"plus sign, exponent, no final newline",
       "t_s,height_m\n+0,1e-3\n2E0,-.5",
       false,
       {0, 2},
       {1e-3, -0.5}},
      {"underflow is zero", "t_s,height_m\n0,1e-400\n1,0\n", false, {0, 1}, {0, 0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const Table t = parse(c.text, 7);
    EXPECT_EQ(t.spatial, c.spatial);
    EXPECT_EQ(t.abscissa, c.a);
    EXPECT_EQ(t.height_m, c.h);
    EXPECT_EQ(t.speed_m_per_s, 7);
  }
}

TEST(TableCsv, EveryBadFileGetsOneMessage) {
  struct Case {
    const char* what;
    std::string text;
    std::string message;  // the whole message
  };
  const std::vector<Case> cases = {
      {"extra field", "t_s,height_m\n0,0\n1,2,3\n",
       "road.csv:3: expected 2 fields (t_s,height_m), got 3: '1,2,3'"},
      {"trailing comma", "x_m,height_m\n0,0\n1,2,\n",
       "road.csv:3: expected 2 fields (x_m,height_m), got 3: '1,2,'"},
      {"missing field", "t_s,height_m\n0,0\n1\n",
       "road.csv:3: expected 2 fields (t_s,height_m), got 1: '1'"},
      {"not a number", "t_s,height_m\n0,0\n1,abc\n",
       "road.csv:3: height_m: 'abc' is not a finite number"},
      {"number and text", "t_s,height_m\n0,0\n1,2m\n",
       "road.csv:3: height_m: '2m' is not a finite number"},
      {"empty field", "t_s,height_m\n,0\n1,2\n", "road.csv:2: t_s: '' is not a finite number"},
      {"NaN", "t_s,height_m\n0,nan\n1,0\n", "road.csv:2: height_m: 'nan' is not a finite number"},
      {"inf", "x_m,height_m\n0,0\ninf,0\n", "road.csv:3: x_m: 'inf' is not a finite number"},
      {"overflow", "t_s,height_m\n0,1e400\n1,0\n",
       "road.csv:2: height_m: '1e400' is not a finite number"},
      {"two signs", "t_s,height_m\n0,+-1\n1,0\n",
       "road.csv:2: height_m: '+-1' is not a finite number"},
      {"not increasing", "t_s,height_m\n0,0\n1,0\n1,0\n",
       "road.csv:4: t_s: 1 after 1 on the row before; the first column must be strictly "
       "increasing"},
      {"height beyond 10 km", "t_s,height_m\n0,0\n1,1e308\n",
       "road.csv:3: height_m: 1e+308 is beyond +-10000 m: not a road height (not in metres?)"},
      {"wrong header", "time,height\n0,0\n1,0\n",
       "road.csv:1: expected the header 't_s,height_m' or 'x_m,height_m', got 'time,height'"},
      {"header with three columns", "t_s,height_m,z\n0,0\n1,0\n",
       "road.csv:1: expected the header 't_s,height_m' or 'x_m,height_m', got 't_s,height_m,z'"},
      {"BOM not at the start", "\n\xEF\xBB\xBFt_s,height_m\n0,0\n1,0\n",
       "road.csv:2: expected the header 't_s,height_m' or 'x_m,height_m', got "
       "'\\xef\\xbb\\xbft_s,height_m'"},
      {"binary",
       std::string("\x7f"
                   "ELF\x02\x01\x01\0\0\0",
                   10),
       "road.csv:1: expected the header 't_s,height_m' or 'x_m,height_m', got "
       "'\\x7fELF\\x02\\x01\\x01\\x00\\x00\\x00'"},
      {"empty", "",
       "road.csv: the file is empty; expected the header 't_s,height_m' or 'x_m,height_m' and at "
       "least two rows"},
      {"only comments", "# nothing\n\n",
       "road.csv: the file is empty; expected the header 't_s,height_m' or 'x_m,height_m' and at "
       "least two rows"},
      {"no rows", "t_s,height_m\n",
       "road.csv: no rows after the header; a road profile needs at least two"},
      {"one row", "t_s,height_m\n0,0\n",
       "road.csv: one row after the header; a road profile needs at least two"},
      {"line too long", "t_s,height_m\n0,0\n" + std::string(70000, '1') + ",0\n",
       "road.csv:3: the line is longer than 65536 bytes: not a road profile (CSV text)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parse(c.text);
      ADD_FAILURE() << "accepted";
    } catch (const TableError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

// Finite heights over rows so close that the slope between them overflows: road::evaluate would
// give NaN there.
TEST(TableCsv, SlopeBeyondADouble) {
  try {
    parse("t_s,height_m\n0,-1\n1e-320,1\n");
    ADD_FAILURE();
  } catch (const TableError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("road.csv:3: t_s: 9.9998", 0), 0u) << m;
    EXPECT_NE(m.find(" is too close to 0 on the row before: the slope is beyond the range of a "
                     "double"),
              std::string::npos)
        << m;
  }
  EXPECT_NO_THROW(parse("t_s,height_m\n0,-1\n1e-300,1\n"));
}

TEST(TableCsv, FilesDirectoriesAndDevices) {
  const std::string good = test::write_temp("ridelab_road_good.csv", "x_m,height_m\n0,0\n5,1\n");
  const Table t = read_table_csv(good, 2);
  EXPECT_TRUE(t.spatial);
  EXPECT_EQ(t.abscissa.back(), 5);
  std::filesystem::remove(good);
  const auto expect_error = [](const std::string& path, const std::string& message) {
    try {
      read_table_csv(path, 1);
      ADD_FAILURE() << path;
    } catch (const TableError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  const std::string dir = std::filesystem::temp_directory_path().string();
  expect_error(dir, dir + ": is a directory, not a road profile (CSV file)");
  expect_error("/dev/zero", "/dev/zero: is not a regular file; expected a road profile (CSV file)");
  expect_error("/nonexistent/road.csv", "/nonexistent/road.csv: cannot open the road profile");
  // the scenario reader catches std::runtime_error
  EXPECT_THROW(read_table_csv("/nonexistent/road.csv", 1), std::runtime_error);
}

std::string covers_error(const Profile& p, double duration_s) {
  try {
    check_covers(p, duration_s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CheckCovers, ATimeTableMustLastTheRun) {
  const Profile p = parse("t_s,height_m\n0,0\n3,0.1\n");
  EXPECT_EQ(covers_error(p, 3), "");
  EXPECT_EQ(covers_error(p, 2), "");
  EXPECT_EQ(covers_error(p, 3 * (1 + 1e-12)), "");  // rounding in the file's last digit
  EXPECT_EQ(covers_error(p, 5),
            "road.file: the profile ends at t = 3 s but the run lasts until t = 5 s, and the last "
            "height would be held: extend the profile to t = 5 s or set simulation.duration_s to "
            "at most 3");
}

TEST(CheckCovers, ASpatialTableMustReachTheDistanceDriven) {
  const Profile p = parse("x_m,height_m\n0,0\n100,0.1\n", 10);
  EXPECT_EQ(covers_error(p, 10), "");
  EXPECT_EQ(covers_error(p, 9.5), "");
  EXPECT_EQ(covers_error(p, 20),
            "road.file: the profile ends at x = 100 m (t = 10 s at 10 m/s) but the run lasts until "
            "t = 20 s (x = 200 m), and the last height would be held: extend the profile to x = "
            "200 m, or set simulation.duration_s to at most 10 or road.speed_m_per_s to at most 5");
  // a profile entirely behind the start: no suggestion to shorten the run
  const Profile behind = parse("x_m,height_m\n-20,0\n-10,0.1\n", 10);
  EXPECT_EQ(covers_error(behind, 1),
            "road.file: the profile ends at x = -10 m (t = -1 s at 10 m/s) but the run lasts until "
            "t = 1 s (x = 10 m), and the last height would be held: extend the profile to x = "
            "10 m");
}

// Both ends alike: a profile that starts after the run does would hold its first height.
TEST(CheckCovers, ATableThatStartsAfterTheRunIsRefusedAsOneThatEndsEarly) {
  EXPECT_EQ(covers_error(parse("t_s,height_m\n0.5,0\n3,0.1\n"), 2),
            "road.file: the profile starts at t = 0.5 s but the run starts at t = 0, and the "
            "first height would be held: start the profile at t = 0 s or before (add a row)");
  EXPECT_EQ(covers_error(parse("x_m,height_m\n5,0\n100,0.1\n", 10), 2),
            "road.file: the profile starts at x = 5 m but the run starts at x = 0 (t = 0), and "
            "the first height would be held: start the profile at x = 0 m or before (add a row)");
  // at or before the start: covered
  EXPECT_EQ(covers_error(parse("t_s,height_m\n0,0\n3,0.1\n"), 2), "");
  EXPECT_EQ(covers_error(parse("x_m,height_m\n-5,0\n100,0.1\n", 10), 2), "");
  EXPECT_EQ(covers_error(parse("t_s,height_m\n1e-12,0\n3,0.1\n"), 2), "");  // a rounded 0
}

TEST(CheckCovers, AnIso8608RoadShorterThanTheDriveIsAnError) {
  Iso8608Spec spec;
  spec.length_m = 150;
  spec.step_m = 0.05;
  const Profile p = Iso8608Road{20.0, std::make_shared<const Iso8608Profile>(spec)};
  EXPECT_EQ(covers_error(p, 7.5), "");
  EXPECT_EQ(covers_error(p, 10),
            "road.length_m: the ISO 8608 profile is 150 m long (its end is reached at t = 7.5 s "
            "at 20 m/s) but the run lasts until t = 10 s (x = 200 m), and the profile would "
            "repeat: set road.length_m to at least 200, or leave it out (the default is the "
            "distance driven plus 10 m), or set simulation.duration_s to at most 7.5");
}

TEST(CheckCovers, OtherRoadsAreDefinedEverywhere) {
  for (const Profile& p : {Profile(Step{}), Profile(Ramp{}), Profile(Bump{}), Profile(Pothole{}),
                           Profile(Sine{}), Profile(SpeedBump{})})
    EXPECT_EQ(covers_error(p, 1e6), "") << kind_name(p);
  EXPECT_EQ(covers_error(Step{}, -1), "simulation.duration_s must be a finite number >= 0");
  EXPECT_EQ(covers_error(Step{}, std::numeric_limits<double>::quiet_NaN()),
            "simulation.duration_s must be a finite number >= 0");
}

}  // namespace
}  // namespace ridelab::road
