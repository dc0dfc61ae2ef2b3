// Bad input as a user gives it, to every command: exit 2 and a message naming the option, file or
// key, never "internal error" (exit 1), a crash or a silently wrong number. The unsigned options
// and the full stdout are checked for every command the help lists, so that a new command or
// option is covered without a new line here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::source_path;

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ridelab_bad_input_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A copy of data/NAME in `dir` with some lines' text replaced (and its .fis found from there).
std::string edited_scenario(const fs::path& dir, const std::string& name,
                            const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = file_text(source_path("data/" + name));
  const std::string fis = "fis = \"paper.fis\"";
  for (std::size_t at = text.find(fis); at != std::string::npos; at = text.find(fis, at + 1))
    text.replace(at, fis.size(), "fis = \"" + source_path("data/paper.fis") + "\"");
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in data/" << name;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// The commands (as paths: "fis eval") the help lists, the subcommands of a group included.
std::vector<std::string> commands() {
  const auto listed = [](const std::string& help) {
    std::vector<std::string> out;
    std::istringstream in(help);
    bool in_list = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("Subcommands:", 0) == 0) {
        in_list = true;
        continue;
      }
      std::smatch m;
      if (in_list && std::regex_search(line, m, std::regex("^  ([a-z0-9-]+)( |$)")))
        out.push_back(m[1]);
      else if (in_list && !line.empty() && line[0] != ' ')
        in_list = false;
    }
    return out;
  };
  std::vector<std::string> all;
  for (const std::string& c : listed(run("--help").out)) {
    const std::vector<std::string> sub = listed(run(c + " --help").out);
    if (sub.empty()) all.push_back(c);
    for (const std::string& s : sub)
      all.push_back(c + " " + s);
  }
  return all;
}

// The options of a command whose value is an integer of `type` (UINT, INT), as its help lists
// them.
std::vector<std::string> integer_options(const std::string& command, const std::string& type) {
  std::vector<std::string> out;
  std::istringstream in(run(command + " --help").out);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m,
                          std::regex("^ *(-[a-zA-Z0-9], *)?(--[a-z0-9-]+) " + type + "\\b")))
      out.push_back(m[2]);
  }
  return out;
}

TEST(BadInputCli, TheHelpListsEveryCommand) {
  const std::vector<std::string> c = commands();
  for (const char* expected : {"fis eval", "fis show", "sweep", "analyze", "response", "modes",
                               "scenario keys", "simulate", "tune", "fit", "frontier"})
    EXPECT_NE(std::find(c.begin(), c.end(), expected), c.end()) << expected;
}

// CLI11 reads an unsigned option with strtoull: "-5" would be 2^64 - 5, "2^64" would saturate.
TEST(BadInputCli, EveryUnsignedOptionOfEveryCommandRefusesWhatIsNotAWholeNumber) {
  std::size_t checked = 0;
  std::set<std::string> seen;
  for (const std::string& command : commands())
    for (const std::string& option : integer_options(command, "UINT")) {
      seen.insert(option);
      for (const char* bad : {"-5", "18446744073709551616", "1e3", "0x10", "+7", "5,"}) {
        // a placeholder positional: the option is refused before any file is read
        const Result r = run(command + " placeholder " + option + " " + bad);
        EXPECT_EQ(r.code, 2) << command << " " << option << " " << bad << "\n" << r.err;
        EXPECT_NE(r.err.find(option), std::string::npos) << command << " " << bad << "\n" << r.err;
        EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
        ++checked;
      }
      const Result neg = run(command + " placeholder " + option + " -5");
      EXPECT_NE(neg.err.find("expected a whole number 0 ... 18446744073709551615"),
                std::string::npos)
          << command << " " << option << "\n"
          << neg.err;
    }
  // the options among them: the list is not empty by accident
  for (const char* o : {"--seed", "--samples", "--segment", "--points", "--batch"})
    EXPECT_EQ(seen.count(o), 1u) << o << " is not listed as UINT by any command's help";
  EXPECT_GE(checked, 6u * 8);
}

// The signed ones (--threads, tune's counts, fis plot --grid) are read in decimal too: strtoll
// would read "010" as 8 and "0x10" as 16.
TEST(BadInputCli, EverySignedIntegerOptionTakesDecimalDigitsOnly) {
  std::set<std::string> seen;
  for (const std::string& command : commands())
    for (const std::string& option : integer_options(command, "INT")) {
      seen.insert(option);
      for (const char* bad : {"0x10", "1e3", "+7", "5,", "9223372036854775808"}) {
        const Result r = run(command + " placeholder " + option + " " + bad);
        EXPECT_EQ(r.code, 2) << command << " " << option << " " << bad << "\n" << r.err;
        EXPECT_NE(r.err.find(option + ": expected a whole number in decimal digits"),
                  std::string::npos)
            << command << " " << option << " " << bad << "\n"
            << r.err;
      }
    }
  for (const char* o : {"--threads", "--generations", "--grid"})
    EXPECT_EQ(seen.count(o), 1u) << o << " is not listed as INT by any command's help";
}

TEST(BadInputCli, AnUnsignedOptionIsReadInDecimalNotOctal) {
  // "--samples 010" is ten samples (CLI11 alone reads 8)
  const fs::path out = temp_dir("octal");
  const Result r =
      run("sweep data/paper.toml --vary simulation.duration_s=0.1 --sample "
          "'controllers.pid.kp=uniform(500,1500)' --samples 010 --no-figures --force --out " +
          (out / "s").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(1 grid point x 10 samples)"), std::string::npos) << r.out;
  fs::remove_all(out);
}

TEST(BadInputCli, ResponsePointsAreBounded) {
  const std::string cmd = "response data/paper.toml --output body_accel_m_s2 --points ";
  for (const char* n : {"18446744073709551615", "100001", "1"}) {
    const Result r = run(cmd + n);
    EXPECT_EQ(r.code, 2) << n << "\n" << r.err;
    EXPECT_NE(r.err.find("--points: expected 2 ... 100000 frequencies, got " + std::string(n)),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("max_size"), std::string::npos) << r.err;
  }
  const Result neg = run(cmd + "-3");
  EXPECT_EQ(neg.code, 2) << neg.err;
  EXPECT_NE(neg.err.find("--points"), std::string::npos) << neg.err;
  const Result ok = run(cmd + "3");
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(std::count(ok.out.begin(), ok.out.end(), '\n'), 4) << ok.out;
}

TEST(BadInputCli, TheFrontierOfACarThatNeverSettlesNamesTheCause) {
  const fs::path dir = temp_dir("frontier");
  const std::vector<std::vector<std::pair<std::string, std::string>>> cars = {
      {{"spring_rate_N_per_m = 70500", "spring_rate_N_per_m = 0"}},
      {{"damping_N_s_per_m = 370", "damping_N_s_per_m = 0"},
       {"tyre_damping_N_s_per_m = 8620", "tyre_damping_N_s_per_m = 0"}}};
  for (const auto& edits : cars) {
    const std::string path = edited_scenario(dir, "iso-c-72kmh.toml", edits);
    const Result r = run("frontier " + path + " --no-figures --out " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << edits.front().second << "\n" << r.err;
    EXPECT_NE(r.err.find(path + ": vehicle: the passive car is not asymptotically stable"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("lyapunov"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  fs::remove_all(dir);
}

TEST(BadInputCli, AnalyzeRefusesAProfileAboveTheRecordsNyquistFrequency) {
  const fs::path dir = temp_dir("nyquist");
  std::ofstream trace(dir / "log.csv");
  trace << "t_s,body_accel_m_s2\n";
  for (int i = 0; i < 2000; ++i)  // 100 Hz: Nyquist 50 Hz
    trace << i * 0.01 << "," << std::sin(2 * 3.141592653589793 * 3 * i * 0.01) << "\n";
  trace.close();
  std::ofstream(dir / "high.toml") << "name = \"high\"\ntitle = \"t\"\nsource = \"s\"\n"
                                   << "stated_grms_g = 0\ntest_duration_s = 0\n"
                                   << "frequency_hz = [60, 80]\npsd_g2_per_hz = [0.01, 0.01]\n";
  const std::string profile = (dir / "high.toml").string();
  for (const char* extra : {"", " --psd"}) {
    const Result r = run("analyze " + (dir / "log.csv").string() + " --profile " + profile + extra);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--profile " + profile +
                         ": high starts at 60 Hz, at or beyond the "
                         "Nyquist frequency of"),
              std::string::npos)
        << r.err;
  }
  // the same record against the shipped profiles is fine
  const Result ok = run("analyze " + (dir / "log.csv").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  fs::remove_all(dir);
}

TEST(BadInputCli, ARunWhoseTraceWouldNotFitInMemoryIsRefusedWhenRead) {
  const fs::path dir = temp_dir("memory");
  const std::string path =
      edited_scenario(dir, "paper.toml", {{"duration_s = ", "duration_s = 5e5 # "}});
  for (const std::string& command :
       {"simulate " + path + " --out " + (dir / "out").string(), "modes " + path}) {
    const Result r = run(command);
    EXPECT_EQ(r.code, 2) << command << "\n" << r.err;
    EXPECT_NE(r.err.find(path + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("simulation.duration_s: 500000 s recorded every controller period"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("GiB a run's trace may take"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("controller_rate_hz"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}

TEST(BadInputCli, EveryShippedScenarioFitsTheTraceMemoryCap) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(source_path("data"))) {
    const std::string p = e.path().string();
    if (e.path().extension() != ".toml" || p.find("/profiles/") != std::string::npos) continue;
    const Result r = run("modes " + p);
    EXPECT_EQ(r.err.find("a run's trace may take"), std::string::npos) << p << "\n" << r.err;
    ++n;
  }
  EXPECT_GE(n, 10u);
}

TEST(BadInputCli, FitChecksTheFolderOfWriteBestBeforeTheWork) {
  const Result r =
      run("fit data/paper.toml --system passive --fit velocity.max --seeds 1 --generations 2 "
          "--population 4 --write-best "
          "/nonexistent-ridelab/x.toml");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--write-best /nonexistent-ridelab/x.toml: there is no folder "
                       "/nonexistent-ridelab"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");  // nothing of a fit was run
}

// Output that cannot be written (a full disk) is an error, not exit 0 with the output lost.
TEST(BadInputCli, AFullStdoutIsAnErrorForEveryCommand) {
  const fs::path dir = temp_dir("full");
  std::ofstream trace(dir / "log.csv");
  trace << "t_s,body_accel_m_s2\n";
  for (int i = 0; i < 4000; ++i)
    trace << i * 0.005 << "," << std::sin(2 * 3.141592653589793 * 3 * i * 0.005) << "\n";
  trace.close();
  const std::string log = (dir / "log.csv").string();
  std::vector<std::pair<std::string, std::string>> work = {
      {"fis eval data/paper.fis", "0 0 0\n0.01 0.1 1\n"},
      {"fis show data/paper.fis", ""},
      {"modes data/paper.toml", ""},
      {"scenario keys", ""},
      {"simulate data/paper.toml --no-figures --out " + (dir / "sim").string(), ""},
      {"analyze " + log, ""},
      {"analyze " + log + " --psd", ""},
      {"response data/paper.toml --output body_accel_m_s2 --points 5", ""},
      {"--version", ""},
      {"--help", ""}};
  for (const std::string& c : commands())  // every command's own output: its help
    work.push_back({c + " --help", ""});
  for (const auto& [args, input] : work) {
    const Result r = run(args + " >/dev/full", input);
    EXPECT_NE(r.code, 0) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("ridelab: error: cannot write the output to stdout"), std::string::npos)
        << args << "\n"
        << r.err;
    EXPECT_EQ(r.err.find("cannot write the output"), r.err.rfind("cannot write the output"))
        << args << "\n"
        << r.err;                                          // said once
    const Result fine = run(args + " >/dev/null", input);  // the same command, written
    EXPECT_EQ(fine.code, 0) << args << "\n" << fine.err;
  }
  fs::remove_all(dir);
}

}  // namespace
