// `ridelab road iso8608`, `ridelab analyze` and the ISO-road scenarios as a user runs them.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::write_temp;

TEST(RoadCli, Iso8608PrintsAProfile) {
  const Result r = run("road iso8608 --class D --length-m 200 --step-m 0.1 --seed 7");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x_m,height_m");
  std::size_t rows = 0;
  double sum2 = 0, last_x = -1;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    const double x = std::stod(line.substr(0, comma)), h = std::stod(line.substr(comma + 1));
    EXPECT_GT(x, last_x);
    last_x = x;
    sum2 += h * h;
    ++rows;
  }
  EXPECT_EQ(rows, 2001u);
  EXPECT_NEAR(last_x, 200, 1e-9);
  EXPECT_GT(std::sqrt(sum2 / static_cast<double>(rows)), 1e-3);  // class D: centimetres
  EXPECT_EQ(run("road iso8608 --class D --length-m 200 --step-m 0.1 --seed 7").out, r.out);
  EXPECT_NE(run("road iso8608 --class D --length-m 200 --step-m 0.1 --seed 8").out, r.out);
  for (const char* bad :
       {"--class Q", "--class CC", "--step-m 0.5", "--length-m -3", "--length-m 20", "--n-min 3"}) {
    const Result e = run(std::string("road iso8608 ") + bad);
    EXPECT_EQ(e.code, 2) << bad;
    EXPECT_TRUE(e.out.empty()) << bad;
    EXPECT_NE(e.err.find("ridelab: error: --"), std::string::npos) << bad << ": " << e.err;
  }
}

TEST(RoadCli, AnalyzeATrace) {
  std::string csv = "t_s,accel\n";
  for (int i = 0; i <= 20000; ++i) {
    const double t = i * 1e-3;
    csv += std::to_string(t) + "," + std::to_string(1.5 * std::sin(2 * M_PI * 4 * t)) + "\n";
  }
  const std::string file = write_temp("ridelab_log.csv", csv);
  const Result r = run("analyze " + file + " --column accel");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"iso2631_aw_m_s2", "vdv_m_s1_75", "rms_m_s2", "peak_m_s2", "crest_factor", "comfort"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["rms_m_s2"].get<double>(), 1.5 / std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(j["iso2631_aw_m_s2"].get<double>(), 0.967 * 1.5 / std::sqrt(2.0), 0.02);
  EXPECT_EQ(j["comfort"], "uncomfortable");  // a_w = 1.03
  EXPECT_EQ(j["sample_rate_hz"].get<double>(), 1000.0);
}

TEST(RoadCli, AnalyzeTheSimulatorsOwnTrace) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_an_" + std::to_string(::getpid()));
  ASSERT_EQ(run("reproduce --no-figures --out " + dir.string()).code, 0);
  const Result r = run("analyze " + (dir / "traces" / "passive.csv").string() +
                       " --velocity-column body_velocity_m_s");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream mj(dir / "metrics.json");
  const auto metrics = nlohmann::json::parse(mj);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["column"], "body_accel_m_s2");
  // the trace CSV keeps 9 digits: the same a_w as the run's own metrics to 1e-6, from each
  // period's mean acceleration, the recorded velocity's change
  EXPECT_NEAR(j["iso2631_aw_m_s2"].get<double>(),
              metrics["systems"]["passive"]["ride"]["iso2631_aw_m_s2"].get<double>(), 1e-6);
  EXPECT_EQ(j["velocity_column"], "body_velocity_m_s");
  EXPECT_FALSE(j.contains("velocity_note"));
  // never guessed: without the option, the samples, and a note that the trace has a velocity
  const Result plain = run("analyze " + (dir / "traces" / "passive.csv").string());
  ASSERT_EQ(plain.code, 0) << plain.err;
  const auto jp = nlohmann::json::parse(plain.out);
  EXPECT_TRUE(jp["velocity_column"].is_null());
  EXPECT_NE(jp.value("velocity_note", "").find("--velocity-column body_velocity_m_s"),
            std::string::npos)
      << plain.out;
  const std::string trace = (dir / "traces" / "fuzzy.csv").string();
  const Result means = run("analyze " + trace + " --velocity-column body_velocity_m_s");
  const Result samples = run("analyze " + trace + " --velocity-column none");
  ASSERT_EQ(means.code, 0) << means.err;
  ASSERT_EQ(samples.code, 0) << samples.err;
  const auto jm = nlohmann::json::parse(means.out), js = nlohmann::json::parse(samples.out);
  EXPECT_TRUE(js["velocity_column"].is_null());
  EXPECT_NEAR(jm["iso2631_aw_m_s2"].get<double>(),
              metrics["systems"]["fuzzy"]["ride"]["iso2631_aw_m_s2"].get<double>(), 1e-6);
  EXPECT_NE(jm["iso2631_aw_m_s2"].get<double>(), js["iso2631_aw_m_s2"].get<double>());
  EXPECT_EQ(jm["peak_m_s2"], js["peak_m_s2"]);  // the peak is the samples' either way
  const Result missing = run("analyze " + trace + " --velocity-column nope_m_s");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("no column 'nope_m_s'"), std::string::npos) << missing.err;
  std::filesystem::remove_all(dir);
}

TEST(RoadCli, AnalyzeBadInput) {
  const std::string ok = write_temp("ridelab_an_ok.csv", "t_s,a\n0,1\n0.1,2\n");
  struct Case {
    std::string args, message;
  };
  const std::string uneven =
      write_temp("ridelab_an_uneven.csv",
                 "t_s,a\n0,0\n0.001,0\n0.002,0\n0.004,0\n0.005,0\n0.006,0\n0.007,0\n0.008,0\n");
  const std::string text = write_temp("ridelab_an_text.csv", "t_s,a\n0,0\n0.001,x\n");
  std::string jump_csv = "t_s,x_accel_m_s2,x_velocity_m_s\n";
  for (int k = 0; k < 10; ++k)  // the velocity jumps by 5000 m/s between lines 6 and 7
    jump_csv += std::to_string(k * 0.001) + ",0," + (k >= 5 ? "5000" : "0") + "\n";
  const std::string jump = write_temp("ridelab_an_jump.csv", jump_csv);
  for (const Case& c : std::vector<Case>{
           {"analyze /nonexistent.csv", "/nonexistent.csv: cannot open the file"},
           {"analyze " + ok + " --column b", ":1: no column 'b'; the header has 't_s', 'a'"},
           {"analyze " + ok + " --column a", "2 rows; at least 8 are needed"},
           {"analyze " + uneven + " --column a", "t_s must increase in equal steps"},
           {"analyze " + text + " --column a", ":3: a: 'x' is not a finite number"},
           {"analyze " + ok + " --column a --velocity-column a",
            "--velocity-column: a is the acceleration (--column) itself"},
           {"analyze " + ok + " --column a --velocity-column t_s",
            "--velocity-column: t_s is the time"},
           {"analyze " + jump + " --column x_accel_m_s2 --velocity-column x_velocity_m_s",
            ":7: x_velocity_m_s: its change from line 6, a mean acceleration: 5e+06 m/s^2 is "
            "beyond the physical bound"}}) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
}

// A seed is a whole number 0 ... 2^64 - 1; anything else is refused, not wrapped or rounded.
TEST(RoadCli, Iso8608Seeds) {
  const std::string base = "road iso8608 --length-m 100 --step-m 0.1 --seed ";
  const Result zero = run(base + "0"), max = run(base + "18446744073709551615");
  ASSERT_EQ(zero.code, 0) << zero.err;
  ASSERT_EQ(max.code, 0) << max.err;
  EXPECT_NE(zero.out, max.out);
  EXPECT_EQ(run(base + "007").out, run(base + "7").out);
  for (const char* bad : {"-1", "1e23", "18446744073709551616", "99999999999999999999999", "1.5",
                          "+5", "0x10", "' 1'", "''", "seven"}) {
    const Result e = run(base + bad);
    EXPECT_EQ(e.code, 2) << bad;
    EXPECT_TRUE(e.out.empty()) << bad;
    EXPECT_NE(e.err.find("ridelab: error: --seed: "), std::string::npos) << bad << ": " << e.err;
    EXPECT_NE(e.err.find("is not a seed; expected a whole number 0 ... 18446744073709551615"),
              std::string::npos)
        << bad << ": " << e.err;
  }
}

// Beyond the grid limit: refused at once, with the size, the memory and what to change.
TEST(RoadCli, Iso8608RefusesAHugeGrid) {
  const auto start = std::chrono::steady_clock::now();
  const Result r = run("road iso8608 --length-m 1e6 --step-m 0.02");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err,
            "ridelab: error: --length-m / --step-m = 1e+06 m / 0.02 m needs a grid of 67108864 "
            "points (rounded up to a power of two), about 4.3 GB of memory to generate; the limit "
            "is 16777216 points (about 1.1 GB): make --step-m at least 0.0597 m or --length-m at "
            "most 335000 m\n");
}

// --out: the same rows as stdout, written atomically; nothing else is left in the folder.
TEST(RoadCli, Iso8608IntoAFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_iso_out_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string args = "road iso8608 --class B --length-m 300 --step-m 0.05 --seed 9";
  const Result to_stdout = run(args);
  ASSERT_EQ(to_stdout.code, 0) << to_stdout.err;
  const Result to_file = run(args + " --out " + (dir / "road.csv").string());
  ASSERT_EQ(to_file.code, 0) << to_file.err;
  EXPECT_TRUE(to_file.out.empty());
  EXPECT_TRUE(to_file.err.empty()) << to_file.err;  // small: no progress
  std::ifstream in(dir / "road.csv", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), to_stdout.out);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  // an existing file is the user's: refused, untouched; --force replaces it
  { std::ofstream(dir / "mine.csv") << "precious"; }
  const Result over = run(args + " --out " + (dir / "mine.csv").string());
  EXPECT_EQ(over.code, 2);
  EXPECT_NE(over.err.find("exists; ridelab does not replace"), std::string::npos) << over.err;
  {
    std::ifstream mine(dir / "mine.csv");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(mine), {}), "precious");
  }
  const Result forced = run(args + " --out " + (dir / "mine.csv").string() + " --force");
  EXPECT_EQ(forced.code, 0) << forced.err;
  {
    std::ifstream mine(dir / "mine.csv", std::ios::binary);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(mine), {}), to_stdout.out);
  }
  std::filesystem::remove(dir / "mine.csv");
  const Result into_dir = run(args + " --out " + dir.string());
  EXPECT_EQ(into_dir.code, 2);
  EXPECT_NE(into_dir.err.find("--out: " + dir.string() + ": is a directory"), std::string::npos)
      << into_dir.err;
  const Result nowhere = run(args + " --out /nonexistent/road.csv");
  EXPECT_EQ(nowhere.code, 2);
  EXPECT_NE(nowhere.err.find("--out: /nonexistent/road.csv: cannot write"), std::string::npos)
      << nowhere.err;
  std::filesystem::remove_all(dir);
}

// Ctrl-C during a long generation: exit 130, a note on stderr, and neither the file nor its
// temporary left behind.
TEST(RoadCli, Iso8608StopsCleanlyOnCtrlC) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_iso_int_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "road.csv").string(), err = (dir / "err.txt").string();
  const std::string bin = ridelab::test::ridelab_binary();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    ::execl(bin.c_str(), bin.c_str(), "road", "iso8608", "--length-m", "335000", "--step-m", "0.02",
            "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // wait for the generation to start (its first progress line), then press Ctrl-C
  std::string text;
  for (int i = 0; i < 200 && text.find("generating") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream e(err);
    std::stringstream ss;
    ss << e.rdbuf();
    text = ss.str();
  }
  EXPECT_NE(text.find("road iso8608: generating 16777216 grid points (about 1.1 GB of memory)"),
            std::string::npos)
      << text;
  ::kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::ifstream e(err);
  std::stringstream ss;
  ss << e.rdbuf();
  EXPECT_NE(ss.str().find("ridelab: interrupted (Ctrl-C): stopped after "), std::string::npos)
      << ss.str();
  EXPECT_NE(ss.str().find(out + " was not written"), std::string::npos) << ss.str();
  std::filesystem::remove(err);
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // no road.csv, no .road.csv.part-PID
  std::filesystem::remove_all(dir);
}

// What analyze refuses, each with its file and line; what it accepts.
TEST(RoadCli, AnalyzeReadsCarefully) {
  std::string rows;
  for (int i = 0; i < 2000; ++i)
    rows +=
        std::to_string(i * 1e-3) + "," + std::to_string(std::sin(2 * M_PI * 4 * i * 1e-3)) + "\n";
  const Result bom = run(
      "analyze " + write_temp("ridelab_an_bom.csv", "\xEF\xBB\xBFt_s,a\n" + rows) + " --column a");
  ASSERT_EQ(bom.code, 0) << bom.err;
  EXPECT_NEAR(nlohmann::json::parse(bom.out)["rms_m_s2"].get<double>(), 1 / std::sqrt(2.0), 1e-3);
  const auto with_row = [&](int at, const std::string& row) {
    std::string text = "t_s,a\n";
    std::istringstream in(rows);
    std::string line;
    for (int i = 0; std::getline(in, line); ++i)
      text += (i == at ? row : line) + "\n";
    return text;
  };
  struct Case {
    std::string name, text, message;
  };
  const std::vector<Case> cases = {
      {"huge", with_row(500, "0.500000,1e308"),
       ":502: a: 1e+308 m/s^2 is beyond the physical bound of 1e+06 m/s^2"},
      {"nan", with_row(7, "0.007000,nan"), ":9: a: 'nan' is not a finite number"},
      {"inf", with_row(7, "0.007000,-inf"), ":9: a: '-inf' is not a finite number"},
      {"extra", with_row(3, "0.003000,1,2"),
       ":5: expected 2 fields as in the header (line 1), got 3: '0.003000,1,2'"},
      {"missing", with_row(3, "0.003000"),
       ":5: expected 2 fields as in the header (line 1), got 1: '0.003000'"},
      {"binary", with_row(3, std::string("0.003,\x01\x02\x7f\xff", 10)),
       ":5: a: '\\x01\\x02\\x7f\\xff' is not a finite number"},
      {"uneven", with_row(100, "0.1005,0"),
       ":102: t_s must increase in equal steps (within 1%); from line 101"},
      {"slow", "t_s,a\n0,0\n1,0\n2,0\n3,0\n4,0\n5,0\n6,0\n7,0\n",
       ": t_s: the samples are 1 s apart (1 Hz); the Wk weighting needs a sample rate above 25 "
       "Hz and at most 1e+06 Hz"},
  };
  for (const Case& c : cases) {
    const std::string file = write_temp("ridelab_an_" + c.name + ".csv", c.text);
    const Result r = run("analyze " + file + " --column a");
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_TRUE(r.out.empty()) << c.name;
    EXPECT_NE(r.err.find("ridelab: error: " + file + c.message), std::string::npos)
        << c.name << ": " << r.err;
    std::filesystem::remove(file);
  }
  const std::string dir = std::filesystem::temp_directory_path().string();
  const Result d = run("analyze " + dir);
  EXPECT_EQ(d.code, 2);
  EXPECT_EQ(d.err, "ridelab: error: " + dir + ": is a directory, not a CSV file\n");
  // a binary file: its bytes are shown escaped, never raw
  // (fixed bytes: the start of an ELF file, then bytes of every kind, no quote, no comma)
  std::string elf(
      "\x7f"
      "ELF\x02\x01\x01\x00\x00\x00\x00\x00\x00\x00\x00\x00\x03\x00>\x00",
      20);
  for (int c = 1; c < 256; ++c)
    if (c != '"' && c != ',' && c != '\n' && c != '\r') elf += static_cast<char>(c);
  const std::string bin = ridelab::test::write_temp("ridelab_binary.bin", elf + "\n");
  const Result b = run("analyze " + bin);
  std::filesystem::remove(bin);
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("no column 't_s'; the header has '\\x7fELF"), std::string::npos) << b.err;
  for (char c : b.err)
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << static_cast<int>(c);
}

TEST(RoadCli, IsoAndBumpScenariosRun) {
  for (const char* name : {"iso-c-72kmh", "bump-0.1m"}) {
    const auto s = ridelab::scenario::read_scenario(
        ridelab::test::source_path(std::string("data/") + name + ".toml"));
    EXPECT_EQ(s.controllers.size(), 3u) << name;
  }
  const auto iso =
      ridelab::scenario::read_scenario(ridelab::test::source_path("data/iso-c-72kmh.toml"));
  EXPECT_EQ(iso.sim.duration_s, 60);
  ASSERT_TRUE(std::holds_alternative<ridelab::road::Iso8608Road>(iso.road));
  EXPECT_NEAR(std::get<ridelab::road::Iso8608Road>(iso.road).speed_m_per_s, 20, 1e-12);
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab_bump_" + std::to_string(::getpid()));
  const Result r = run("simulate data/bump-0.1m.toml --no-figures --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("What the cargo feels"), std::string::npos);
  EXPECT_NE(r.out.find("ISO 2631 a_w (Wk) [m/s^2]"), std::string::npos);
  EXPECT_NE(r.out.find("Table 2"), std::string::npos);  // the paper's metrics beside
  std::ifstream mj(dir / "metrics.json");
  const auto j = nlohmann::json::parse(mj);
  for (const char* sys : {"passive", "fuzzy", "pid"}) {
    const auto& ride = j["systems"][sys]["ride"];
    for (const char* key :
         {"iso2631_aw_m_s2", "vdv_m_s1_75", "travel_margin_m", "tyre_load_rms_fraction",
          "settle_body_5pct_s", "grms_g", "time_liftoff_s", "energy_J", "comfort"})
      EXPECT_TRUE(ride.contains(key)) << sys << " " << key;
  }
  EXPECT_EQ(j["metrics_limits"]["fragility_g"], 0.5);
  std::filesystem::remove_all(dir);
}

}  // namespace
