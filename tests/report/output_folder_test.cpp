// The rule that keeps ridelab from destroying a user's files (report/output_folder.hpp).
#include "ridelab/report/output_folder.hpp"

#include "ridelab/interrupt.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace {
namespace fs = std::filesystem;
using ridelab::report::output_refusal;
using ridelab::report::OutputError;
using ridelab::report::OutputFolder;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ridelab_out_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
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
  // a folder written by ridelab: result files and the marker
  void make_result(const std::string& rel, const std::string& content) {
    OutputFolder f(at(rel), {}, false, "test");
    std::ofstream(fs::path(f.path()) / "table.csv") << content;
    fs::create_directories(fs::path(f.path()) / "traces");
    std::ofstream(fs::path(f.path()) / "traces" / "a.csv") << content;
    f.commit();
  }
  fs::path root_;
};

TEST_F(OutputFolderTest, ANewPathIsWrittenWithItsMarker) {
  make_result("new/deeper", "1\n");
  EXPECT_EQ(read("new/deeper/table.csv"), "1\n");
  const std::string marker = read("new/deeper/.ridelab-output");
  EXPECT_EQ(marker.rfind("# ridelab output folder", 0), 0u) << marker;
  EXPECT_NE(marker.find("\ntable.csv\n"), std::string::npos) << marker;
  EXPECT_NE(marker.find("\ntraces/a.csv\n"), std::string::npos) << marker;
  // nothing else beside it: the temporary folder is gone
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(root_ / "new")) {
    ++n;
    EXPECT_EQ(e.path().filename(), "deeper");
  }
  EXPECT_EQ(n, 1u);
}

TEST_F(OutputFolderTest, ARidelabFolderIsReplaced) {
  make_result("out", "1\n");
  make_result("out", "2\n");
  EXPECT_EQ(read("out/table.csv"), "2\n");
  EXPECT_EQ(output_refusal(at("out"), {}, false), "");
}

// `fis plot data/paper.fis` defaults to out/paper, reproduce's folder: one command's results are
// never replaced by another's without --force (simulate and reproduce write the same study)
TEST_F(OutputFolderTest, AnotherCommandsFolderNeedsForce) {
  {
    OutputFolder f(at("out"), {}, false, "reproduce");
    std::ofstream(fs::path(f.path()) / "table2.csv") << "1\n";
    f.commit();
  }
  const std::string why = output_refusal(at("out"), {}, false, "fis plot");
  EXPECT_NE(why.find("it holds the results of `ridelab reproduce`"), std::string::npos) << why;
  EXPECT_NE(why.find("pass force"), std::string::npos) << why;  // the library's own words
  // the command line's spelling of the settings
  const std::string spelled = output_refusal(at("out"), {}, false, "fis plot",
                                             [](const std::string& s) { return "--" + s; });
  EXPECT_NE(spelled.find("choose another --out, or pass --force"), std::string::npos) << spelled;
  EXPECT_THROW(OutputFolder(at("out"), {}, false, "fis plot"), OutputError);
  EXPECT_EQ(read("out/table2.csv"), "1\n");
  EXPECT_EQ(output_refusal(at("out"), {}, true, "fis plot"), "");
  EXPECT_EQ(output_refusal(at("out"), {}, false, "simulate"), "");
  EXPECT_EQ(output_refusal(at("out"), {}, false, "reproduce"), "");
  EXPECT_EQ(output_refusal(at("out"), {}, false), "");  // no command given: the old rule
}

// "new/." of a folder not made yet is the folder "new", not a "." inside it
TEST_F(OutputFolderTest, ATrailingDotIsTheFolderItself) {
  {
    OutputFolder f(at("new") + "/.", {}, false, "test");
    EXPECT_EQ(fs::path(f.path()).parent_path(), root_);
    std::ofstream(fs::path(f.path()) / "table.csv") << "1\n";
    EXPECT_EQ(f.commit(), "");
  }
  EXPECT_EQ(read("new/table.csv"), "1\n");
  make_result("again/.", "2\n");
  make_result("again/.", "3\n");
  EXPECT_EQ(read("again/table.csv"), "3\n");
}

TEST_F(OutputFolderTest, AnEmptyFolderMayBeUsed) {
  fs::create_directories(at("empty"));
  EXPECT_EQ(output_refusal(at("empty"), {}, false), "");
  make_result("empty", "1\n");
  EXPECT_EQ(read("empty/table.csv"), "1\n");
}

TEST_F(OutputFolderTest, ARegularFileIsNeverReplaced) {
  write("file.txt", "mine");
  for (const bool force : {false, true}) {
    const std::string why = output_refusal(at("file.txt"), {}, force);
    EXPECT_NE(why.find("not a folder"), std::string::npos) << why;
    EXPECT_THROW(OutputFolder(at("file.txt"), {}, force, "test"), OutputError);
  }
  EXPECT_EQ(read("file.txt"), "mine");
}

TEST_F(OutputFolderTest, ASymbolicLinkIsRefused) {
  make_result("real", "1\n");
  fs::create_directory_symlink(at("real"), at("link"));
  for (const bool force : {false, true}) {
    const std::string why = output_refusal(at("link"), {}, force);
    EXPECT_NE(why.find("symbolic link"), std::string::npos) << why;
  }
  EXPECT_EQ(read("real/table.csv"), "1\n");
}

TEST_F(OutputFolderTest, AFolderRidelabDidNotWriteNeedsForce) {
  write("project/notes.txt", "mine");
  std::string why = output_refusal(at("project"), {}, false);
  EXPECT_NE(why.find("did not write"), std::string::npos) << why;
  EXPECT_NE(why.find("pass force"), std::string::npos) << why;
  EXPECT_NE(why.find("notes.txt"), std::string::npos) << why;
  try {
    OutputFolder f(at("project"), {}, false, "test");
    ADD_FAILURE() << "not refused";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(at("project")), std::string::npos) << e.what();
  }
  EXPECT_EQ(read("project/notes.txt"), "mine");
  EXPECT_EQ(output_refusal(at("project"), {}, true), "");
}

TEST_F(OutputFolderTest, ARidelabFolderWithAFileAddedByTheUserIsRefused) {
  make_result("out", "1\n");
  write("out/traces/my-analysis.txt", "mine");
  const std::string why = output_refusal(at("out"), {}, false);
  EXPECT_NE(why.find("traces/my-analysis.txt"), std::string::npos) << why;
  EXPECT_EQ(output_refusal(at("out"), {}, true), "");
}

TEST_F(OutputFolderTest, AForgedOrDamagedMarkerDoesNotCount) {
  write("out/data.csv", "mine");
  write("out/.ridelab-output", "hello\ndata.csv\n");  // not ridelab's marker
  EXPECT_NE(output_refusal(at("out"), {}, false), "");
}

TEST_F(OutputFolderTest, AFolderHoldingAnInputIsNeverReplaced) {
  make_result("out", "1\n");
  write("out/sub/scenario.toml", "x");
  write("elsewhere/paper.fis", "x");
  for (const bool force : {false, true}) {
    const std::string why = output_refusal(at("out"), {at("out/sub/scenario.toml")}, force);
    EXPECT_NE(why.find("holds the input"), std::string::npos) << why;
    // a parent of the input's folder too
    EXPECT_NE(output_refusal(root_.string(), {at("elsewhere/paper.fis")}, force), "");
  }
  // an input elsewhere does not matter
  fs::remove_all(at("out/sub"));
  EXPECT_EQ(output_refusal(at("out"), {at("elsewhere/paper.fis")}, false), "");
}

TEST_F(OutputFolderTest, TheCurrentFolderAndItsParentsAreRefused) {
  const fs::path before = fs::current_path();
  fs::create_directories(at("work/here"));
  fs::current_path(at("work/here"));
  for (const bool force : {false, true}) {
    EXPECT_NE(output_refusal(".", {}, force).find("current folder"), std::string::npos);
    EXPECT_NE(output_refusal("./", {}, force).find("current folder"), std::string::npos);
    EXPECT_NE(output_refusal("..", {}, force).find("current folder"), std::string::npos);
    EXPECT_NE(output_refusal(at("work"), {}, force), "");
  }
  EXPECT_NE(output_refusal("/", {}, true), "");
  fs::current_path(before);
}

TEST_F(OutputFolderTest, AnUnwritablePathFailsBeforeAnyWork) {
  EXPECT_THROW(OutputFolder("/proc/ridelab-x", {}, false, "test"), OutputError);
  write("file.txt", "mine");
  EXPECT_THROW(OutputFolder(at("file.txt/sub"), {}, false, "test"), OutputError);
  EXPECT_EQ(read("file.txt"), "mine");
}

TEST_F(OutputFolderTest, AnUncommittedResultLeavesNothingAndKeepsTheEarlierOne) {
  make_result("out", "1\n");
  {
    OutputFolder f(at("out"), {}, false, "test");
    std::ofstream(fs::path(f.path()) / "table.csv") << "half";
    EXPECT_TRUE(fs::exists(f.path()));
  }  // an exception, an interrupt: no commit
  EXPECT_EQ(read("out/table.csv"), "1\n");
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(root_)) {
    ++n;
    EXPECT_EQ(e.path().filename(), "out");
  }
  EXPECT_EQ(n, 1u);
}

TEST_F(OutputFolderTest, APathChangedDuringTheWorkIsCheckedAgainAtCommit) {
  OutputFolder f(at("out"), {}, false, "test");
  std::ofstream(fs::path(f.path()) / "table.csv") << "result";
  write("out/precious.txt", "mine");  // appeared while ridelab worked
  try {
    f.commit();
    ADD_FAILURE() << "not refused";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(f.path()), std::string::npos) << e.what();
  }
  EXPECT_EQ(read("out/precious.txt"), "mine");
  EXPECT_TRUE(fs::exists(fs::path(f.path()) / "table.csv"));  // the finished result is kept
  fs::remove_all(f.path());
}

TEST_F(OutputFolderTest, ALinkFollowedByDotDotMeansWhereTheLinkLeads) {
  // link/../victim is, for the kernel, the sibling of the link's target
  write("far/deep/victim/thesis.tex", "mine");
  fs::create_directories(at("far/deep/sub"));
  fs::create_directory_symlink(at("far/deep/sub"), at("symsub"));
  make_result("victim", "1\n");  // a ridelab folder at the lexical reading of the path
  const std::string why = output_refusal(at("symsub/../victim"), {}, false);
  EXPECT_NE(why.find("did not write"), std::string::npos) << why;
  // with --force, it is far/deep/victim that is replaced, as the kernel reads the path
  {
    OutputFolder f(at("symsub/../victim"), {}, true, "test");
    std::ofstream(fs::path(f.path()) / "table.csv") << "new";
    f.commit();
  }
  EXPECT_EQ(read("far/deep/victim/table.csv"), "new");
  EXPECT_EQ(read("victim/table.csv"), "1\n");
}

TEST_F(OutputFolderTest, OnlyWhatTheMarkerListsMayBeInARidelabFolder) {
  make_result("out", "1\n");
  // an empty folder of the user's
  fs::create_directories(at("out/my_notes"));
  EXPECT_NE(output_refusal(at("out"), {}, false).find("my_notes"), std::string::npos);
  fs::remove(at("out/my_notes"));
  EXPECT_EQ(output_refusal(at("out"), {}, false), "");
  // a listed file replaced by a link, or by a folder
  write("precious.txt", "mine");
  fs::remove(at("out/table.csv"));
  fs::create_symlink(at("precious.txt"), at("out/table.csv"));
  EXPECT_NE(output_refusal(at("out"), {}, false).find("table.csv"), std::string::npos);
  fs::remove(at("out/table.csv"));
  fs::create_directories(at("out/table.csv"));
  EXPECT_NE(output_refusal(at("out"), {}, false).find("table.csv"), std::string::npos);
  fs::remove(at("out/table.csv"));
  // the marker itself a link to a marker elsewhere
  make_result("other", "1\n");
  write("mine/data.csv", "mine");
  fs::create_symlink(at("other/.ridelab-output"), at("mine/.ridelab-output"));
  EXPECT_NE(output_refusal(at("mine"), {}, false), "");
}

TEST_F(OutputFolderTest, AnInputReachedThroughALinkProtectsTheFolderOfTheLink) {
  write("real/paper.toml", "x");
  fs::create_directories(at("work"));
  fs::create_symlink(at("real/paper.toml"), at("work/paper.toml"));
  for (const bool force : {false, true})
    EXPECT_NE(output_refusal(at("work"), {at("work/paper.toml")}, force).find("holds the input"),
              std::string::npos);
  EXPECT_NE(output_refusal(at("real"), {at("work/paper.toml")}, true), "");
}

TEST_F(OutputFolderTest, AnInterruptedRunThatDoesNotCommitLeavesTheEarlierResult) {
  make_result("out", "1\n");
  ridelab::request_interrupt(SIGINT);
  try {
    OutputFolder f(at("out"), {}, false, "test");
    std::ofstream(fs::path(f.path()) / "table.csv") << "2\n";
    ridelab::throw_if_interrupted();  // what an all-or-nothing command does before commit()
    f.commit();
    ADD_FAILURE() << "committed";
  } catch (const ridelab::Interrupted&) {
  }
  ridelab::clear_interrupt();
  EXPECT_EQ(read("out/table.csv"), "1\n");
  for (const auto& e : fs::directory_iterator(root_))
    EXPECT_EQ(e.path().filename(), "out");
}

TEST_F(OutputFolderTest, WhatAKilledRunLeftBehindIsRemovedByTheNextOne) {
  // a temporary folder whose builder is gone, and one whose builder still runs (this process)
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  write(".out.tmp-1/.ridelab-building", std::to_string(child) + "\n");
  write(".out.tmp-1/traces/big.csv", "half");
  write(".out.tmp-2/.ridelab-building", std::to_string(getpid()) + "\n");
  write(".out.tmp-3/notes.txt", "no owner file: not ridelab's to remove");
  make_result("out", "1\n");
  EXPECT_FALSE(fs::exists(at(".out.tmp-1")));
  EXPECT_TRUE(fs::exists(at(".out.tmp-2")));
  EXPECT_TRUE(fs::exists(at(".out.tmp-3/notes.txt")));
}

TEST_F(OutputFolderTest, ALongFolderNameStillGetsItsTemporarySibling) {
  const std::string name(250, 'n');
  make_result(name, "1\n");
  EXPECT_EQ(read(name + "/table.csv"), "1\n");
}

TEST_F(OutputFolderTest, TwoRunsOnOneFolderBothFinishAndTheLastWins) {
  // both built, then committed one after the other: the second swaps the first's out
  OutputFolder a(at("out"), {}, false, "test"), b(at("out"), {}, false, "test");
  std::ofstream(fs::path(a.path()) / "table.csv") << "a";
  std::ofstream(fs::path(b.path()) / "table.csv") << "b";
  EXPECT_EQ(a.commit(), "");
  EXPECT_EQ(b.commit(), "");
  EXPECT_EQ(read("out/table.csv"), "b");
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(root_)) {
    ++n;
    EXPECT_EQ(e.path().filename(), "out");
  }
  EXPECT_EQ(n, 1u);
}

}  // namespace

namespace {

TEST_F(OutputFolderTest, FilesWrittenAfterTheCommitAreListedSoTheFolderIsStillRidelabs) {
  make_result("out", "1\n");
  write("out/summary.csv", "s");
  write("out/figures/a.svg", "<svg/>");
  write("out/figures/deeper/b.png", "png");
  // unlisted, the next run would refuse the folder as holding files ridelab did not write
  EXPECT_NE(output_refusal(at("out"), {}, false), "");
  ridelab::report::add_to_output(at("out"), {"summary.csv", "figures"});
  const std::string marker = read("out/.ridelab-output");
  for (const char* f :
       {"\ntable.csv\n", "\nsummary.csv\n", "\nfigures/a.svg\n", "\nfigures/deeper/b.png\n"})
    EXPECT_NE(marker.find(f), std::string::npos) << f << marker;
  EXPECT_EQ(output_refusal(at("out"), {}, false), "");
  // listing twice lists once; nothing else is left in the folder
  ridelab::report::add_to_output(at("out"), {"summary.csv"});
  EXPECT_EQ(read("out/.ridelab-output"), marker);
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(root_ / "out"))
    n += e.path().filename().string().rfind(".ridelab-output", 0) == 0;
  EXPECT_EQ(n, 1u);
  make_result("out", "2\n");  // and it is replaced
  EXPECT_FALSE(fs::exists(at("out/summary.csv")));
}

TEST_F(OutputFolderTest, AddingToAFolderRidelabDidNotWriteIsAnError) {
  write("mine/notes.txt", "mine");
  EXPECT_THROW(ridelab::report::add_to_output(at("mine"), {"notes.txt"}), OutputError);
  EXPECT_FALSE(fs::exists(at("mine/.ridelab-output")));
}

TEST_F(OutputFolderTest, AFileInsideTheTargetIsStagedInTheTemporaryFolder) {
  OutputFolder f(at("out"), {}, false, "test");
  EXPECT_EQ(f.staged(at("out/best.toml")), (fs::path(f.path()) / "best.toml").string());
  EXPECT_EQ(f.staged(at("out/sub/../best.toml")), (fs::path(f.path()) / "best.toml").string());
  EXPECT_EQ(f.staged(at("elsewhere/best.toml")), "");
  EXPECT_EQ(f.staged(at("out")), "");
  EXPECT_EQ(f.staged(at("outside.toml")), "");
  write(fs::path(f.staged(at("out/best.toml"))).lexically_relative(root_).string(), "best");
  f.commit();
  EXPECT_EQ(read("out/best.toml"), "best");
  EXPECT_NE(read("out/.ridelab-output").find("\nbest.toml\n"), std::string::npos);
}

}  // namespace
