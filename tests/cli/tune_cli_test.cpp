// `ridelab tune` as a user runs it: settings refused at once with exit 2, an unsatisfiable
// constraint (exit 3), and a real Ctrl-C and SIGTERM, after which --resume ends where a run
// that was never stopped ends.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::test {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() /
             ("ridelab_tune_cli_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

const std::string kPid =
    "tune data/paper.toml --controller pid --var kp=0:20000 --var kd=0:5000 --objective aw ";

// Each runs under `timeout 60`: a hang shows as exit 124, not as a stuck test.
Result run_bounded(const std::string& args) {
  return run(args, "", "timeout 60");
}

TEST(TuneCli, ThreadCountsOutOfRangeAreRefusedAtOnce) {
  const TempDir dir("threads");
  for (const char* n : {"-1", "100000", "4294967296", "1025"}) {
    const auto r = run_bounded(kPid + "--threads " + n + " --out " + (dir.path / "out").string());
    EXPECT_EQ(r.code, 2) << n << ": " << r.err;
    EXPECT_NE(r.err.find(std::string("--threads: Value ") + n + " not in range 0 to 1024"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "") << n;
    EXPECT_FALSE(fs::exists(dir.path / "out")) << n;
  }
}

TEST(TuneCli, HugeGenerationsAndPopulationsAreRefusedAtOnce) {
  const TempDir dir("caps");
  const std::string out = " --out " + (dir.path / "out").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--generations 4294967296", "--generations: Value 4294967296 not in range 1 to 100000"},
      {"--generations -1", "--generations: Value -1 not in range 1 to 100000"},
      {"--generations 0", "--generations: Value 0 not in range 1 to 100000"},
      {"--population 4294967296", "--population: Value 4294967296 not in range 1 to 10000"},
      {"--population 100000", "--population: Value 100000 not in range 1 to 10000"},
      {"--generations 100000 --population 10000 --threads 2",
       "ridelab: error: --generations 100000 with --population 10000 on 2 islands is up to "
       "2000020000 runs; a tune is limited to 1000000"},
      {"--population 10000 --threads 1024",
       "is up to 215040000 runs; a tune is limited to 1000000"},
      {"--population 3 --algorithm cmaes", "--population must be at least 5 for cmaes"},
      {"--seed -1", "--seed: Value -1 not in range 0 to 4294967295"},
      {"--seed 4294967296", "--seed: Value 4294967296 not in range 0 to 4294967295"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run_bounded(kPid + args + out);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir.path / "out")) << args;
  }
}

TEST(TuneCli, BadVariablesObjectivesAndAlgorithmsAreRefusedBeforeAnyRun) {
  const TempDir dir("bad");
  const std::string out = " --out " + (dir.path / "out").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tune data/paper.toml --controller pid --var kp=0:5 --var kp=10:20 --objective aw",
       "ridelab: error: --var kp is given twice (kp=0:5 and kp=10:20); give each key once\n"},
      {"tune data/paper.toml --controller pid --var kp=0:5 --objective aw/0",
       "ridelab: error: objective 'aw/0' is inf at the starting point (controller 'pid' as "
       "data/paper.toml gives it); an objective must be a finite number there\n"},
      {"tune data/paper.toml --controller pid --var kp=0:5 --objective aw --algorithm nsga2",
       "ridelab: error: nsga2 needs at least two objectives (separated by ';' in --objective, or "
       "--objective repeated); for one objective use ga, pso, cmaes or de\n"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run_bounded(args + out);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(r.err, expected) << args;
    EXPECT_EQ(r.err.find("function:"), std::string::npos);  // nothing of pagmo's
    EXPECT_FALSE(fs::exists(dir.path / "out")) << args;
  }
}

TEST(TuneCli, AnUnsatisfiableConstraintExitsThreeWithoutABestToml) {
  const TempDir dir("infeasible");
  const fs::path out = dir.path / "out";
  const auto r = run_bounded(kPid + "--constraint 'aw<=-1' --generations 3 --population 6 " +
                             "--threads 2 --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("ridelab: no feasible point found in "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("points tried: at the best point, aw<=-1 is violated by "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("found no feasible point for pid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no best.toml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "best.toml"));
  EXPECT_FALSE(fs::exists(out / "comparison.csv"));
  for (const char* f : {"best-infeasible.toml", "history.csv", "evaluations.csv", "checkpoint.toml",
                        ".ridelab-output"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(slurp(out / "best-infeasible.toml").find("# NOT A TUNED RESULT"), std::string::npos);
}

// ---- a real signal to a running tune ----

// Starts `argv` in a process group of its own (as a shell job is), in the source folder, with
// stdout and stderr into files.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& out, const fs::path& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(source_path("").c_str()) != 0) _exit(126);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = open("/dev/null", O_RDONLY);
    dup2(o, 1);
    dup2(e, 2);
    dup2(in, 0);
    std::vector<char*> args;
    for (const auto& a : argv)
      args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

// Waits until `ready()` (or the run ends), lets the run go on for `then`, and sends `sig` to its
// process group; the exit code (or -1 when it was not an exit).
int interrupt_when(pid_t pid, const std::function<bool()>& ready, std::chrono::milliseconds then,
                   int sig) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!ready() && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(then);
  kill(-pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The command the stop message gives ("continue with: ..."), and that the message is one line
// after the progress lines.
std::string resume_command(const std::string& err, const std::string& what) {
  std::istringstream in(err);
  std::string line, last;
  std::size_t messages = 0;
  while (std::getline(in, line)) {
    if (line.rfind("ridelab:", 0) == 0) ++messages;
    if (!line.empty()) last = line;
  }
  EXPECT_EQ(messages, 1u) << what << ": " << err;
  EXPECT_EQ(last.rfind("ridelab: " + what + " after ", 0), 0u) << err;
  const auto at = last.find("; continue with: ");
  if (at == std::string::npos) return "";
  return last.substr(at + 17);
}

// Ctrl-C during a tune, then SIGTERM during its resumption, then a last --resume: the gains,
// the history, every point tried and the comparison are those of a run never stopped.
TEST(TuneCli, InterruptedTwiceAndResumedEndsWhereAnUninterruptedRunEnds) {
  const TempDir dir("signal");
  const fs::path out = dir.path / "out", whole = dir.path / "whole";
  const std::string settings =
      "--algorithm pso --generations 60 --population 16 --seed 3 --threads 2";
  std::vector<std::string> argv = {ridelab_binary()};
  {
    std::istringstream words(kPid + settings + " --out " + out.string());
    for (std::string w; words >> w;)
      argv.push_back(w);
  }
  // Ctrl-C
  const pid_t first = spawn(argv, dir.path / "1.out", dir.path / "1.err");
  // after the first generation and a moment more (the whole run takes several seconds)
  const auto generation_done = [&] {
    return slurp(dir.path / "1.err").find("tune: generation ") != std::string::npos;
  };
  ASSERT_EQ(interrupt_when(first, generation_done, std::chrono::milliseconds(300), SIGINT), 130)
      << slurp(dir.path / "1.err");
  const std::string err1 = slurp(dir.path / "1.err");
  const std::string command = resume_command(err1, "interrupted (Ctrl-C)");
  EXPECT_NE(err1.find("kept " + out.string() +
                      "/ (checkpoint.toml, history.csv, "
                      "evaluations.csv: "),
            std::string::npos)
      << err1;
  EXPECT_NE(command.find(" --threads 2 --out " + out.string() + " --resume"), std::string::npos)
      << command;
  // what was kept: the partial state, not a result
  EXPECT_TRUE(fs::exists(out / ".ridelab-output"));
  EXPECT_NE(slurp(out / "checkpoint.toml").find("finished = false"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "best.toml"));
  const auto kept = slurp(out / "evaluations.csv").size();
  EXPECT_GT(kept, 100u);

  // SIGTERM during the resumed run, started by the command printed, as a shell would
  const pid_t second =
      spawn({"/bin/sh", "-c", "exec " + command}, dir.path / "2.out", dir.path / "2.err");
  // as soon as it has tried new points (after the replay)
  const auto went_on = [&] { return fs::file_size(out / "evaluations.csv") > kept; };
  ASSERT_EQ(interrupt_when(second, went_on, std::chrono::milliseconds(0), SIGTERM), 143)
      << slurp(dir.path / "2.err");
  const std::string err2 = slurp(dir.path / "2.err");
  EXPECT_NE(err2.find("tune: resuming " + out.string() + "/: "), std::string::npos) << err2;
  EXPECT_EQ(resume_command(err2, "terminated (SIGTERM)"), command);
  EXPECT_GT(slurp(out / "evaluations.csv").size(), kept);  // it went on before it stopped
  EXPECT_FALSE(fs::exists(out / "best.toml"));

  // the last --resume finishes the run
  ASSERT_EQ(command.rfind(ridelab_binary() + " tune ", 0), 0u) << command;
  const auto last = run(command.substr(ridelab_binary().size() + 1), "", "timeout 300");
  ASSERT_EQ(last.code, 0) << last.err;
  EXPECT_NE(last.out.find("ridelab: tuned pid in data/paper.toml (pso, 60 generations x 16 x 2 "
                          "islands, seed 3, "),
            std::string::npos)
      << last.out;
  EXPECT_NE(last.out.find(" of them from the checkpoint)"), std::string::npos) << last.out;

  const auto never = run(kPid + settings + " --out " + whole.string(), "", "timeout 300");
  ASSERT_EQ(never.code, 0) << never.err;
  for (const char* f :
       {"best.toml", "history.csv", "evaluations.csv", "comparison.csv", "checkpoint.toml"}) {
    EXPECT_EQ(slurp(out / f), slurp(whole / f)) << f;
    EXPECT_FALSE(slurp(whole / f).empty()) << f;
  }
  EXPECT_NE(slurp(whole / "history.csv").find("\n60,"), std::string::npos);
  // the same gains and metrics printed (after the first line, which counts the replayed runs)
  std::string expected = never.out.substr(never.out.find('\n'));
  expected.replace(expected.find(whole.string()), whole.string().size(), out.string());
  EXPECT_EQ(last.out.substr(last.out.find('\n')), expected);
}

}  // namespace
}  // namespace ridelab::test
