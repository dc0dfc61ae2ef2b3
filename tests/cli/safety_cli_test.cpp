// What a user's files and a run's results go through: output paths that must not be replaced,
// Ctrl-C and SIGTERM, a gnuplot that hangs or dies, a mistyped command.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "support/paths.hpp"
#include "support/run.hpp"
#include "support/spawn.hpp"

namespace {
namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::source_path;
using ridelab::test::Spawned;

class Safety : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ridelab_safety_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "sandbox");
    fs::copy_file(source_path("data/paper.toml"), root_ / "sandbox/base.toml");
    fs::copy_file(source_path("data/paper.fis"), root_ / "sandbox/paper.fis");
    write("sandbox/unrelated.txt", "keep me");
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string at(const std::string& rel) const { return (root_ / rel).string(); }
  void write(const std::string& rel, const std::string& text) const {
    fs::create_directories(fs::path(at(rel)).parent_path());
    std::ofstream(at(rel)) << text;
  }
  std::string read(const std::string& rel) const {
    std::ifstream in(at(rel));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // every entry under the root, for "nothing changed" checks
  std::string listing() const {
    std::string s;
    for (const auto& e : fs::recursive_directory_iterator(root_))
      s += e.path().lexically_relative(root_).string() + "\n";
    return s;
  }
  // a fake gnuplot on PATH: `body` is its shell script
  std::string fake_gnuplot(const std::string& body) const {
    fs::create_directories(root_ / "bin");
    const std::string p = at("bin/gnuplot");
    std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(p, fs::perms::owner_all);
    return "PATH=" + at("bin") + ":$PATH";
  }
  // waits until `rel` exists (the child reached a known point), at most `timeout_s`
  bool wait_for(const std::string& rel, double timeout_s = 60) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (fs::exists(at(rel))) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  // waits until the file `rel` contains `text`
  bool wait_for_text(const std::string& rel, const std::string& text, double timeout_s = 60) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (read(rel).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  fs::path root_;
};

TEST_F(Safety, OutOntoTheScenariosFolderIsRefusedAndNothingIsTouched) {
  const std::string before = listing();
  const Result r = run("simulate " + at("sandbox/base.toml") + " --out " + at("sandbox"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holds the input"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(at("sandbox")), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("Table 2"), std::string::npos) << "it simulated first";
  EXPECT_EQ(listing(), before);
  EXPECT_EQ(read("sandbox/unrelated.txt"), "keep me");
  // --force does not change that, nor for a parent of the inputs
  EXPECT_EQ(
      run("simulate " + at("sandbox/base.toml") + " --out " + at("sandbox") + " --force").code, 2);
  EXPECT_EQ(
      run("simulate " + at("sandbox/base.toml") + " --out " + root_.string() + " --force").code, 2);
  EXPECT_EQ(listing(), before);
}

TEST_F(Safety, OutOntoARegularFileIsRefusedEvenWithForce) {
  write("report.pdf", "precious");
  for (const char* extra : {"", " --force"}) {
    const Result r = run("simulate " + at("sandbox/base.toml") + " --no-figures --out " +
                         at("report.pdf") + extra);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read("report.pdf"), "precious");
}

TEST_F(Safety, EveryWritingCommandRefusesAFolderItDidNotWrite) {
  write("mine/thesis.tex", "years of work");
  const std::string before = listing();
  const std::string out = " --out " + at("mine");
  const std::string scen = at("sandbox/base.toml");
  for (const std::string& cmd :
       {"simulate " + scen + " --no-figures" + out, "reproduce --no-figures" + out,
        "sweep " + scen + " --vary vehicle.body_mass_kg=300,400" + out,
        "tune " + scen +
            " --controller pid --var kp=0:2000 --objective aw --generations 1 "
            "--population 4 --threads 1" +
            out,
        "fis plot data/paper.fis" + out}) {
    const Result r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("did not write"), std::string::npos) << cmd << "\n" << r.err;
    EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  }
  EXPECT_EQ(listing(), before);
  // --force replaces it
  const Result forced = run("simulate " + scen + " --no-figures --force" + out);
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(at("mine/thesis.tex")));
  EXPECT_TRUE(fs::exists(at("mine/table2.csv")));
}

TEST_F(Safety, ARidelabFolderIsReplacedButNotAFileTheUserPutInIt) {
  const std::string cmd =
      "simulate " + at("sandbox/base.toml") + " --no-figures --out " + at("out");
  ASSERT_EQ(run(cmd).code, 0);
  EXPECT_TRUE(fs::exists(at("out/.ridelab-output")));
  ASSERT_EQ(run(cmd).code, 0) << "a second run replaces ridelab's own folder";
  write("out/traces/notes.txt", "mine");
  const Result r = run(cmd);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("traces/notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(read("out/traces/notes.txt"), "mine");
}

TEST_F(Safety, TheCurrentFolderASymlinkAndTheOutputDirKeyAreCheckedToo) {
  Result r = run("simulate " + at("sandbox/base.toml") + " --out .");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("current folder"), std::string::npos) << r.err;
  ASSERT_EQ(run("simulate " + at("sandbox/base.toml") + " --no-figures --out " + at("real")).code,
            0);
  fs::create_directory_symlink(at("real"), at("link"));
  r = run("simulate " + at("sandbox/base.toml") + " --no-figures --out " + at("link"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  // [output] dir pointing at the scenario's own folder
  std::string text = read("sandbox/base.toml");
  write("sandbox/dir.toml", text + "\n[output]\ndir = \"" + at("sandbox") + "\"\n");
  const std::string before = listing();
  r = run("simulate " + at("sandbox/dir.toml"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(listing(), before);
}

TEST_F(Safety, ASweepProtectsTheFilesItsAxesVary) {
  fs::create_directories(at("fisB"));
  fs::copy_file(at("sandbox/paper.fis"), at("fisB/my.fis"));
  const std::string before = listing();
  const Result r =
      run("sweep " + at("sandbox/base.toml") + " --vary 'controllers.fuzzy.fis=\"paper.fis\",\"" +
          at("fisB/my.fis") + "\"' --out " + at("fisB") + " --force");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("holds the input"), std::string::npos) << r.err;
  EXPECT_EQ(listing(), before);
}

TEST_F(Safety, AnUnwritableOutputFailsBeforeTheWork) {
  const auto t0 = std::chrono::steady_clock::now();
  const Result r =
      run("sweep " + at("sandbox/base.toml") +
          " --vary vehicle.body_mass_kg=300,310,320,330,340,350,360,370 --out /proc/x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/proc/x"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("cases"), std::string::npos) << "it ran the sweep first: " << r.out;
  (void)t0;
}

TEST_F(Safety, CtrlCDuringReproduceLeavesTheEarlierResultAndNoTemporaryFolder) {
  ASSERT_EQ(run("reproduce --no-figures --out " + at("out")).code, 0);
  const std::string earlier = read("out/table2.csv");
  ASSERT_FALSE(earlier.empty());
  // a gnuplot that never finishes: ridelab is certainly waiting on it when the signal comes
  const std::string env = fake_gnuplot("touch " + at("started") + "; sleep 60");
  for (const int sig : {SIGINT, SIGTERM}) {
    fs::remove(at("started"));
    Spawned p("reproduce --out " + at("out"), at("log.txt"), env);
    ASSERT_TRUE(wait_for("started")) << read("log.txt");
    p.signal_group(sig);
    const int code = p.wait(10);
    EXPECT_EQ(code, 128 + sig) << read("log.txt");
    const std::string log = read("log.txt");
    EXPECT_NE(log.find(sig == SIGINT ? "interrupted" : "terminated"), std::string::npos) << log;
    EXPECT_EQ(read("out/table2.csv"), earlier);
    for (const auto& e : fs::directory_iterator(root_))
      EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos)
          << "left behind: " << e.path();
  }
}

TEST_F(Safety, ASecondCtrlCStillLeavesNothingBehind) {
  const std::string env = fake_gnuplot("touch " + at("started") + "; sleep 60");
  Spawned p("reproduce --out " + at("out"), at("log.txt"), env);
  ASSERT_TRUE(wait_for("started")) << read("log.txt");
  p.signal_group(SIGINT);
  p.signal_group(SIGINT);
  EXPECT_EQ(p.wait(10), 130) << read("log.txt");
  const std::string log = read("log.txt");
  EXPECT_EQ(log.rfind("ridelab: interrupted", 0), 0u) << "one line, no blank line first: " << log;
  for (const auto& e : fs::directory_iterator(root_))
    EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos)
        << "left behind: " << e.path();
}

TEST_F(Safety, ManyRunsOnOneFolderAtOnceAllFinish) {
  std::vector<std::unique_ptr<Spawned>> runs;
  for (int i = 0; i < 6; ++i)
    runs.push_back(std::make_unique<Spawned>(
        "simulate " + at("sandbox/base.toml") + " --no-figures --out " + at("out"),
        at("log" + std::to_string(i) + ".txt")));
  for (int i = 0; i < 6; ++i)
    EXPECT_EQ(runs[i]->wait(60), 0) << read("log" + std::to_string(i) + ".txt");
  EXPECT_TRUE(fs::exists(at("out/table2.csv")));
  for (const auto& e : fs::directory_iterator(root_))
    EXPECT_EQ(e.path().filename().string().find(".out."), std::string::npos)
        << "left behind: " << e.path();
}

TEST_F(Safety, CtrlCStopsALongSimulationPromptly) {
  write("sandbox/long.toml", read("sandbox/base.toml") + "");
  std::string text = read("sandbox/base.toml");
  const auto pos = text.find("duration_s");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, text.find('\n', pos) - pos, "duration_s = 3600.0");
  write("sandbox/long.toml", text);
  Spawned p("simulate " + at("sandbox/long.toml") + " --no-figures --out " + at("long"),
            at("log.txt"));
  // running, past the first second: a progress line is out (of whichever controller: under
  // load the first may spend its first second in its metrics, after its loop)
  ASSERT_TRUE(wait_for_text("log.txt", "simulate: controller ")) << read("log.txt");
  const auto t0 = std::chrono::steady_clock::now();
  p.signal_group(SIGINT);
  EXPECT_EQ(p.wait(20), 130) << read("log.txt");
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(stop_s, 5.0) << "did not stop promptly";
  EXPECT_FALSE(fs::exists(at("long")));
}

TEST_F(Safety, AGnuplotThatHangsOrDiesCostsTheFigureNotTheRun) {
  for (const std::string& body : {std::string("sleep 60"), std::string("kill -9 $$")}) {
    const std::string env = fake_gnuplot(body) + " RIDELAB_CHILD_TIMEOUT_S=0.3";
    const auto t0 = std::chrono::steady_clock::now();
    Spawned p("fis plot data/paper.fis --out " + at("plots"), at("log.txt"), env);
    const int code = p.wait(60);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(code, 0) << read("log.txt");
    const std::string log = read("log.txt");
    EXPECT_NE(log.find("figures not drawn: "), std::string::npos) << log;
    EXPECT_NE(log.find(body[0] == 's' ? "did not finish within 0.3 s" : "killed by signal 9"),
              std::string::npos)
        << log;
    EXPECT_LT(s, 30.0) << body;
    if (body[0] == 's') {  // after one timeout the other figures are not tried
      EXPECT_NE(log.find("not tried: gnuplot ran out of time"), std::string::npos) << log;
    }
    EXPECT_TRUE(fs::exists(at("plots/.ridelab-output")));
  }
}

TEST_F(Safety, AMistypedCommandGetsTheNearestOne) {
  Result r = run("simulat data/paper.toml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'simulate'?"), std::string::npos) << r.err;
  r = run("fis evl data/paper.fis");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'eval'?"), std::string::npos) << r.err;
  r = run("zzzzzzzz");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("commands: "), std::string::npos) << r.err;
}

}  // namespace
