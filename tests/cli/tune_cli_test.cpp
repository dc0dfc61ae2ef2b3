// `ridelab tune` as a user runs it: settings refused at once with exit 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab::test {
namespace {

namespace fs = std::filesystem;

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

}  // namespace
}  // namespace ridelab::test
