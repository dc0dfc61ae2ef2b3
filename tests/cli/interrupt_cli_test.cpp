// Ctrl-C and SIGTERM reach every command: analyze --out, fis codegen --out and fis plot --out,
// interrupted mid-run, exit 130 / 143 with the one line and leave no temporary folder; a
// temporary folder a SIGKILL left behind is removed by the next run into the same folder, and
// nothing else that looks like one.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "support/paths.hpp"
#include "support/run.hpp"
#include "support/spawn.hpp"

namespace {
namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::source_path;
using ridelab::test::Spawned;

class Interrupts : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ridelab_interrupts_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    std::string trace = "t_s,a\n";
    for (int k = 0; k < 4000; ++k)
      trace +=
          std::to_string(0.001 * k) + "," + std::to_string(((k * 7919) % 200 - 100) * 0.01) + "\n";
    write("trace.csv", trace);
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
  // a gnuplot on PATH that says it started, then hangs: the command is mid-run while it waits
  std::string hanging_gnuplot() const {
    write("bin/gnuplot", "#!/bin/sh\ntouch '" + at("gnuplot-started") + "'\nexec sleep 600\n");
    fs::permissions(at("bin/gnuplot"), fs::perms::owner_all);
    return "PATH=" + at("bin") + ":$PATH RIDELAB_CHILD_TIMEOUT_S=600";
  }
  // the temporary folders beside `name` (".NAME.tmp-*")
  std::vector<std::string> temps(const std::string& name) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(root_))
      if (e.path().filename().string().rfind("." + name + ".tmp-", 0) == 0)
        out.push_back(e.path().filename().string());
    return out;
  }
  bool wait_until(const std::function<bool()>& ready, double timeout_s = 120) const {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (ready()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  // Starts `args` (its --out is root/NAME), waits until `midway` holds, sends `sig` and checks
  // the exit code, the one line and that nothing was left.
  void interrupt(const std::string& args, const std::string& name,
                 const std::function<bool()>& midway, int sig, const std::string& env = "") {
    SCOPED_TRACE(args + (sig == SIGINT ? " (SIGINT)" : " (SIGTERM)"));
    Spawned p(args + " --out " + at(name), at("log.txt"), env);
    ASSERT_TRUE(wait_until([&] { return midway() || failed(); }) && midway()) << read("log.txt");
    p.signal_group(sig);
    EXPECT_EQ(p.wait(120), sig == SIGINT ? 130 : 143) << read("log.txt");
    const std::string log = read("log.txt");
    EXPECT_NE(
        log.find(sig == SIGINT ? "ridelab: interrupted (Ctrl-C)" : "ridelab: terminated (SIGTERM)"),
        std::string::npos)
        << log;
    EXPECT_FALSE(fs::exists(at(name))) << log;
    EXPECT_TRUE(temps(name).empty()) << log;
    fs::remove(at("gnuplot-started"));
    fs::remove(at("log.txt"));
  }
  // the command ended on an error (a test to mend): no use waiting for it
  bool failed() const { return read("log.txt").find("error") != std::string::npos; }
  fs::path root_;
};

// codegen of a lookup table over a fine grid with many centroid points: seconds of work after
// the temporary folder is made
const std::string kLongCodegen = "fis codegen " + source_path("data/paper.fis") +
                                 " --name slow --scalar q15 --table 200,200,200 --points 2001";

TEST_F(Interrupts, AnalyzeOutStopsCleanlyOnCtrlCAndSigterm) {
  const std::string env = hanging_gnuplot();
  for (const int sig : {SIGINT, SIGTERM})
    interrupt(
        "analyze " + at("trace.csv") + " --column a", "an",
        [&] { return fs::exists(at("gnuplot-started")); }, sig, env);
}

TEST_F(Interrupts, FisCodegenOutStopsCleanlyOnCtrlCAndSigterm) {
  for (const int sig : {SIGINT, SIGTERM})
    interrupt(
        kLongCodegen, "cg", [&] { return !temps("cg").empty(); }, sig);
}

TEST_F(Interrupts, FisPlotOutStopsCleanlyOnCtrlCAndSigterm) {
  const std::string env = hanging_gnuplot();
  for (const int sig : {SIGINT, SIGTERM})
    interrupt(
        "fis plot " + source_path("data/paper.fis"), "fp",
        [&] { return fs::exists(at("gnuplot-started")); }, sig, env);
}

// true once `pid` catches SIGINT (its handlers are installed: /proc/PID/status, SigCgt)
bool catches_sigint(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("SigCgt:", 0) == 0)
      return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1;
  return false;
}

// `fis eval` waiting on its stdin (a pipe that stays open): Ctrl-C ends it with the one line,
// not only after the next line of input, nor by the default action
TEST_F(Interrupts, FisEvalWaitingOnStdinStopsOnCtrlC) {
  const std::string fifo = at("rows");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const int writer = open(fifo.c_str(), O_RDWR);  // kept open: the reader never sees its end
  ASSERT_GE(writer, 0);
  ASSERT_EQ(::write(writer, "0 0 0\n", 6), 6);
  Spawned p("fis eval " + source_path("data/paper.fis") + " < " + fifo, at("log.txt"));
  ASSERT_TRUE(wait_until([&] { return catches_sigint(p.pid()); }));
  int code = -1;
  // a Ctrl-C just before the read starts is seen by the next one: at most a second one
  for (int attempt = 0; attempt < 2 && code < 0; ++attempt) {
    p.signal_group(SIGINT);
    code = p.wait(10);
  }
  close(writer);
  EXPECT_EQ(code, 130) << read("log.txt");
  EXPECT_NE(read("log.txt").find("ridelab: interrupted (Ctrl-C)"), std::string::npos)
      << read("log.txt");
}

TEST_F(Interrupts, WhatASigkillLeftIsRemovedByTheNextRunAndNothingElse) {
  {
    Spawned p(kLongCodegen + " --out " + at("cg"), at("log.txt"));
    // killed once its temporary folder carries its owner's mark (a kill between the folder's
    // mkdir and that mark, microseconds, leaves an empty folder: docs/index.md)
    const auto marked = [&] {
      const auto t = temps("cg");
      return !t.empty() && fs::exists(at(t.front()) + "/.ridelab-building");
    };
    ASSERT_TRUE(wait_until([&] { return marked() || failed(); }) && marked()) << read("log.txt");
    p.signal_group(SIGKILL);
    EXPECT_EQ(p.wait(60), 1000 + SIGKILL);
  }
  ASSERT_EQ(temps("cg").size(), 1u);  // what a SIGKILL leaves: nothing can remove it then
  const std::string stale = temps("cg").front();
  // look-alikes that are not ridelab's, or whose owner still runs: kept
  write(".cg.tmp-mine/notes.txt", "mine");
  write(".cg.tmp-alive/.ridelab-building", std::to_string(getpid()) + "\n");
  const Result r = ridelab::test::run("fis codegen " + source_path("data/paper.fis") +
                                      " --name quick --out " + at("cg"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(at(stale)));
  EXPECT_EQ(read(".cg.tmp-mine/notes.txt"), "mine");
  EXPECT_TRUE(fs::exists(at(".cg.tmp-alive/.ridelab-building")));
  EXPECT_TRUE(fs::exists(at("cg/quick.c")));
}

}  // namespace
