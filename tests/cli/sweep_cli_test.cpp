// `ridelab sweep` as a user runs it: bad options, Ctrl-C and SIGTERM in the middle of a sweep
// (the real signals, sent to the process group), and --resume.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <tuple>

#include "support/paths.hpp"
#include "support/run.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::source_path;

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ridelab_sweep_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `command` through /bin/sh, as a user pastes it.
Result shell(const std::string& command) {
  const fs::path err = temp_dir("shell_err");
  FILE* p = popen((command + " 2> " + err.string()).c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0)
    out.append(buf, n);
  const int status = pclose(p);
  const std::string e = file_text(err);
  fs::remove(err);
  return {WEXITSTATUS(status), out, e};
}

// 400 cases of three controllers: long enough to be interrupted in the middle.
std::vector<std::string> long_sweep(const fs::path& out) {
  std::string kp = "controllers.pid.kp=";
  for (int k = 1; k <= 200; ++k)
    kp += (k > 1 ? "," : "") + std::to_string(50 * k);
  return {ridelab::test::ridelab_binary(),
          "sweep",
          source_path("data/paper.toml"),
          "--vary",
          kp,
          "--vary",
          "road.height_m=-0.05,-0.1",
          "--vary",
          "simulation.duration_s=0.5",
          "--threads",
          "2",
          "--out",
          out.string()};
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (std::size_t i = 1; i < args.size(); ++i)
    s += (i > 1 ? " " : "") + args[i];
  return s;
}

// Starts ridelab in a process group of its own, stderr into `err`.
pid_t spawn(const std::vector<std::string>& args, const fs::path& err) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &files, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  return rc == 0 ? pid : -1;
}

// True once the sweep has written rows (its table in the temporary folder beside `out` has
// grown past the header: a few cases are done).
bool rows_written(const fs::path& out) {
  const std::string prefix = "." + out.filename().string() + ".tmp-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out.parent_path(), ec)) {
    if (e.path().filename().string().rfind(prefix, 0) != 0) continue;
    // a row after the header (the header alone is written before any case has run)
    const std::string table = file_text(e.path() / "sweep.csv");
    if (std::count(table.begin(), table.end(), '\n') >= 2) return true;
  }
  return false;
}

// Waits for `pid` to end, at most `limit`; its exit code, or -1 (killed: it hung).
int wait_exit(pid_t pid, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (std::chrono::steady_clock::now() > until) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// Runs the long sweep into `out`, sends `signal` to its process group once some rows are done,
// and returns its exit code and stderr.
Result interrupted_sweep(const fs::path& out, int signal) {
  const fs::path err = temp_dir("err");
  const pid_t pid = spawn(long_sweep(out), err);
  if (pid < 0) return {-2, "", "cannot start ridelab"};
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!rows_written(out) && std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return {-3, "", "the sweep ended before the signal: " + file_text(err)};
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(-pid, signal);
  const int code = wait_exit(pid, std::chrono::seconds(60));
  Result r{code, "", file_text(err)};
  fs::remove(err);
  return r;
}

std::string resume_command(const std::string& err) {
  const std::string tag = "; resume with: ";
  const auto at = err.find(tag);
  if (at == std::string::npos) return "";
  return err.substr(at + tag.size(), err.find('\n', at) - at - tag.size());
}

TEST(SweepCli, DuplicateKeysAreAnError) {
  const fs::path out = temp_dir("dup");
  const Result same =
      run("sweep data/paper.toml --vary vehicle.body_mass_kg=400,500 --vary "
          "vehicle.body_mass_kg=600,700 --out " +
          out.string());
  EXPECT_EQ(same.code, 2);
  EXPECT_NE(same.err.find("ridelab: error: --vary: vehicle.body_mass_kg is varied twice"),
            std::string::npos)
      << same.err;
  const Result alias =
      run("sweep data/paper.toml --vary controllers.pid.kp=1,2 --vary controllers.2.kp=3 --out " +
          out.string());
  EXPECT_EQ(alias.code, 2);
  EXPECT_NE(alias.err.find("controllers.pid.kp and controllers.2.kp are the same key"),
            std::string::npos)
      << alias.err;
  EXPECT_TRUE(same.out.empty() && alias.out.empty());
  EXPECT_FALSE(fs::exists(out));
}

// --samples beyond the sweep's 10^6 cases: the message names --samples and its limit (it named
// --vary), before anything runs.
TEST(SweepCli, TooManySamplesNameSamplesAndTheirLimit) {
  const fs::path out = temp_dir("many_samples");
  for (const char* n : {"2000000", "20000000", "1000001"}) {
    const Result r =
        run("sweep data/paper.toml --sample 'vehicle.body_mass_kg=uniform(400,600)' "
            "--samples " +
            std::string(n) + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << n;
    EXPECT_NE(r.err.find("--samples"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1000000"), std::string::npos) << r.err;  // the limit
    EXPECT_EQ(r.err.find("--vary"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // with a grid: the samples the grid leaves room for
  const Result grid =
      run("sweep data/paper.toml --vary controllers.pid.kp=1,2,3,4 --sample "
          "'vehicle.body_mass_kg=uniform(400,600)' --samples 300000 --out " +
          out.string());
  EXPECT_EQ(grid.code, 2);
  EXPECT_NE(grid.err.find("--samples may be at most 250000 with this grid"), std::string::npos)
      << grid.err;
  EXPECT_TRUE(grid.out.empty());
  EXPECT_FALSE(fs::exists(out));
}

TEST(SweepCli, ThreadCountsAreValidated) {
  const fs::path out = temp_dir("threads");
  const std::string sweep =
      "sweep data/paper.toml --vary controllers.pid.kp=600,1200 --vary simulation.duration_s=0.2 "
      "--out " +
      out.string() + " --threads ";
  for (const char* bad : {"-1", "100000", "4294967296", "two", "1.5"}) {
    const Result r = run(sweep + bad);
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  const Result one = run(sweep + "1");
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.out.find("2 cases x 3 controllers on 1 thread in "), std::string::npos) << one.out;
  const std::string table = file_text(out / "sweep.csv");
  const Result two = run(sweep + "2 --force");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_NE(two.out.find("2 cases x 3 controllers on 2 threads in "), std::string::npos) << two.out;
  EXPECT_EQ(file_text(out / "sweep.csv"), table);  // the rows do not depend on the threads
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 7);
  fs::remove_all(out);
}

TEST(SweepCli, CtrlCKeepsTheFinishedRowsAndResumeFinishesThem) {
  const fs::path whole = temp_dir("whole"), out = temp_dir("ctrlc");
  const Result full = run(joined(long_sweep(whole)));
  ASSERT_EQ(full.code, 0) << full.err;

  const Result cut = interrupted_sweep(out, SIGINT);
  ASSERT_EQ(cut.code, 130) << cut.err;
  // one line: what was kept, where, and the exact command that resumes
  EXPECT_NE(cut.err.find("ridelab: interrupted (Ctrl-C): kept "), std::string::npos) << cut.err;
  EXPECT_NE(
      cut.err.find(" of 400 cases in " + (out / "sweep.partial.csv").string() + "; resume with: "),
      std::string::npos)
      << cut.err;
  EXPECT_EQ(cut.err.find("nothing half-written"), std::string::npos) << cut.err;
  EXPECT_TRUE(fs::exists(out / "sweep.partial.csv"));
  EXPECT_TRUE(fs::exists(out / ".ridelab-output"));
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const std::string partial = file_text(out / "sweep.partial.csv");
  const std::string all = file_text(whole / "sweep.csv");
  const auto rows = std::count(partial.begin(), partial.end(), '\n') - 1;
  EXPECT_GT(rows, 0);
  EXPECT_LT(rows, 1200);
  EXPECT_EQ(rows % 3, 0);                                              // whole cases only
  EXPECT_EQ(all.rfind(partial.substr(0, partial.find('\n')), 0), 0u);  // the same header

  const std::string resume = resume_command(cut.err);
  ASSERT_NE(resume.find("--resume"), std::string::npos) << cut.err;
  const Result rest = shell(resume);
  ASSERT_EQ(rest.code, 0) << resume << "\n" << rest.err;
  EXPECT_NE(rest.out.find("400 cases x 3 controllers, " + std::to_string(rows / 3) +
                          " of them from the interrupted run"),
            std::string::npos)
      << rest.out;
  EXPECT_FALSE(fs::exists(out / "sweep.partial.csv"));
  EXPECT_EQ(file_text(out / "sweep.csv"), all);  // byte for byte (the table has no timings)

  // resuming a finished sweep says so and changes nothing
  const Result again = shell(resume);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("already holds this sweep, finished (400 cases); nothing to resume"),
            std::string::npos)
      << again.out;
  EXPECT_EQ(file_text(out / "sweep.csv"), all);
  fs::remove_all(whole);
  fs::remove_all(out);
}

TEST(SweepCli, SigtermKeepsTheFinishedRowsToo) {
  const fs::path out = temp_dir("term");
  const Result cut = interrupted_sweep(out, SIGTERM);
  ASSERT_EQ(cut.code, 143) << cut.err;
  EXPECT_NE(cut.err.find("ridelab: terminated (SIGTERM): kept "), std::string::npos) << cut.err;
  const std::string meta = file_text(out / "sweep.json");
  EXPECT_NE(meta.find("\"complete\": false"), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"resume\": "), std::string::npos) << meta;
  EXPECT_TRUE(fs::exists(out / "sweep.partial.csv"));
  fs::remove_all(out);
}

TEST(SweepCli, ResumeNeedsThePartialResultOfTheSameSweep) {
  const fs::path out = temp_dir("resume");
  const std::string sweep = "sweep data/paper.toml --vary simulation.duration_s=0.2 --out " +
                            out.string() + " --vary controllers.pid.kp=";
  const Result none = run(sweep + "600,1200 --resume");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("there is no interrupted sweep there to resume"), std::string::npos)
      << none.err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(run(sweep + "600,1200").code, 0);
  const Result other = run(sweep + "600,1300 --resume");
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds another sweep: it varied simulation.duration_s=0.2 "
                           "controllers.pid.kp=600,1200, not"),
            std::string::npos)
      << other.err;
  const Result done = run(sweep + "600,1200 --resume");
  EXPECT_EQ(done.code, 0) << done.err;
  EXPECT_NE(done.out.find("nothing to resume"), std::string::npos) << done.out;
  // a folder that ridelab did not write is not a sweep to resume either
  fs::remove_all(out);
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine\n";
  const Result foreign = run(sweep + "600,1200 --resume");
  EXPECT_EQ(foreign.code, 2);
  EXPECT_NE(foreign.err.find("holds no sweep.json"), std::string::npos) << foreign.err;
  EXPECT_EQ(file_text(out / "notes.txt"), "mine\n");
  fs::remove_all(out);
}

// The lines of a text, each without its "\n".
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    out.push_back(line);
  return out;
}

std::string joined_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines)
    s += l + "\n";
  return s;
}

// Field `k` of a plain CSV line (no quotes) replaced by `value`; k = npos: the line cut to its
// first `keep` fields.
std::string with_field(const std::string& line, std::size_t k, const std::string& value,
                       std::size_t keep = 0) {
  std::vector<std::string> f(1);
  for (const char c : line)
    if (c == ',')
      f.emplace_back();
    else
      f.back().push_back(c);
  if (k != std::string::npos) f[k] = value;
  if (keep) f.resize(keep);
  std::string out;
  for (std::size_t i = 0; i < f.size(); ++i)
    out += (i ? "," : "") + f[i];
  return out;
}

// --resume reads every row of sweep.partial.csv as the run wrote it: a damaged row is refused
// (exit 2, naming the file, the line and the column, the table kept as it is); an end cut short,
// as a run killed while writing leaves it, is run again and said so.
TEST(SweepCli, ResumeRefusesADamagedTableAndRunsACutEndAgain) {
  const fs::path whole = temp_dir("dmg_whole"), out = temp_dir("dmg_cut");
  const Result full = run(joined(long_sweep(whole)));
  ASSERT_EQ(full.code, 0) << full.err;
  const std::string all = file_text(whole / "sweep.csv");
  const Result cut = interrupted_sweep(out, SIGINT);
  ASSERT_EQ(cut.code, 130) << cut.err;
  const std::vector<std::string> rows = lines_of(file_text(out / "sweep.partial.csv"));
  ASSERT_GE(rows.size(), 4u) << "no whole case was kept";
  const std::size_t n_fields = std::count(rows[0].begin(), rows[0].end(), ',') + 1;
  ASSERT_GT(n_fields, 40u);
  // case,controllers.pid.kp,road.height_m,simulation.duration_s,controller,status,<metrics>
  ASSERT_EQ(rows[0].rfind("case,controllers.pid.kp,road.height_m,simulation.duration_s,"
                          "controller,status,",
                          0),
            0u)
      << rows[0];
  const std::string last_metric = rows[0].substr(rows[0].rfind(',') + 1);

  struct Damage {
    std::string what;
    std::vector<std::string> lines;
    std::string expected;  // in the error after "sweep.partial.csv:"
  };
  std::vector<Damage> damages;
  const auto edited = [&](std::size_t line, const std::string& text) {
    std::vector<std::string> l = rows;
    l[line - 1] = text;
    return l;
  };
  damages.push_back({"35 of the fields", edited(2, with_field(rows[1], std::string::npos, "", 35)),
                     "2: 35 fields, expected " + std::to_string(n_fields)});
  damages.push_back({"status XX", edited(3, with_field(rows[2], 5, "XX")),
                     "3: deflection_max_m: expected nothing (the status 'XX' is a failed "
                     "run's), got"});
  damages.push_back({"a number zz0426", edited(2, with_field(rows[1], n_fields - 1, "zz0426")),
                     "2: " + last_metric + ": expected a number (the status is ok), got 'zz0426'"});
  damages.push_back({"another case's value", edited(2, with_field(rows[1], 1, "12345")),
                     "2: controllers.pid.kp: expected '50' (case 0 of this sweep), got "
                     "'12345'"});
  damages.push_back({"a case number out of range", edited(2, with_field(rows[1], 0, "400")),
                     "2: case: expected a case number 0 ... 399, got '400'"});
  damages.push_back({"a case number that is not one", edited(2, with_field(rows[1], 0, "0x0")),
                     "2: case: expected a case number 0 ... 399, got '0x0'"});
  damages.push_back({"a controller's name", edited(4, with_field(rows[3], 4, "skyhook")),
                     "4: controller: expected 'pid' (the scenario's controller 2), got "
                     "'skyhook'"});
  if (rows.size() >= 7) {  // a case's last row lost, the next case after it
    std::vector<std::string> l = rows;
    l.erase(l.begin() + 3);
    damages.push_back({"a row lost", l, "2: case: case 0 has 2 rows, expected 3"});
  }
  for (const Damage& d : damages) {
    const fs::path copy = temp_dir("dmg_copy");
    fs::copy(out, copy, fs::copy_options::recursive);
    const std::string text = joined_lines(d.lines);
    std::ofstream(copy / "sweep.partial.csv", std::ios::binary | std::ios::trunc) << text;
    const Result r = run(joined(long_sweep(copy)) + " --resume");
    EXPECT_EQ(r.code, 2) << d.what << "\n" << r.err;
    EXPECT_NE(r.err.find("ridelab: error: --resume: " + (copy / "sweep.partial.csv").string() +
                         ":" + d.expected),
              std::string::npos)
        << d.what << "\n"
        << r.err;
    EXPECT_EQ(file_text(copy / "sweep.partial.csv"), text) << d.what;  // kept as it was
    EXPECT_FALSE(fs::exists(copy / "sweep.csv")) << d.what;
    fs::remove_all(copy);
  }

  // the end cut short: in the middle of the last line (no line break), or after a case's first
  // rows; that case is run again, and the table comes out as an uninterrupted run's
  const std::string partial = joined_lines(rows);
  const std::string last_case = rows.back().substr(0, rows.back().find(','));
  const std::vector<std::tuple<std::string, std::string, std::size_t>> ends = {
      {"a line", partial.substr(0, partial.size() - 7), rows.size()},
      {"a case", joined_lines(std::vector<std::string>(rows.begin(), rows.end() - 1)),
       rows.size() - 1}};
  for (const auto& [where, text, line] : ends) {
    const fs::path copy = temp_dir("dmg_end");
    fs::copy(out, copy, fs::copy_options::recursive);
    std::ofstream(copy / "sweep.partial.csv", std::ios::binary | std::ios::trunc) << text;
    const Result r = run(joined(long_sweep(copy)) + " --resume");
    ASSERT_EQ(r.code, 0) << where << "\n" << r.err;
    EXPECT_NE(r.err.find("ridelab: note: " + (copy / "sweep.partial.csv").string() + ":" +
                         std::to_string(line) + ": the table ends in the middle of " + where +
                         " (a run killed while writing it?): case " + last_case + " is run again"),
              std::string::npos)
        << where << "\n"
        << r.err;
    EXPECT_EQ(file_text(copy / "sweep.csv"), all) << where;  // byte for byte
    fs::remove_all(copy);
  }
  fs::remove_all(whole);
  fs::remove_all(out);
}

}  // namespace
