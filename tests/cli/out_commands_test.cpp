// Every command that takes --out, as the CLI itself lists them (`ridelab --list-out-commands`),
// run into a folder that holds one of its inputs, with and without --force (refused, nothing
// touched), and run twice into the same new folder (the second run replaces the first: a
// command must list in the folder's marker every file it writes). A command the list names and
// the table below has no case for fails the test: a new command cannot be forgotten.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {
namespace fs = std::filesystem;
using ridelab::test::Result;
using ridelab::test::source_path;

// ridelab run from the folder `cwd` (reproduce reads data/paper.toml from where it runs), with
// `env` in front ("PATH=...").
Result run_in(const fs::path& cwd, const std::string& args, const std::string& env = "") {
  const std::string err =
      (fs::temp_directory_path() / ("ridelab_out_commands_err_" + std::to_string(getpid())))
          .string();
  const std::string cmd = "cd '" + cwd.string() + "' && " + env + (env.empty() ? "" : " ") +
                          ridelab::test::ridelab_binary() + " " + args + " < /dev/null 2> '" + err +
                          "'";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;)
    out.append(buf, n);
  const int status = pclose(p);
  std::stringstream e;
  e << std::ifstream(err).rdbuf();
  fs::remove(err);
  return {WEXITSTATUS(status), out, e.str()};
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// One command and what it reads. Each input ("slot") is a file in a folder of its own under the
// sandbox: s/scenario.toml (step road from c/road.csv, the fuzzy controller's f/paper.fis),
// i/iso.toml (an ISO 8608 road, also f/paper.fis, and an lqr controller), t/trace.csv, p/truck.toml
// (a shaker profile), and data/ (paper.toml and paper.fis, which reproduce finds in the folder it
// runs from, and the fits of data/paper-fitted/ that reproduce --fitted prints).
struct Case {
  std::string command;             // as --list-out-commands names it
  std::string args;                // {s} {i} {f} {t} {p}: the inputs' paths; then --out DIR
  std::vector<std::string> slots;  // the folders of the inputs it reads
  bool file = false;               // --out names a file, not a folder
};

const std::vector<Case>& cases();

const Case& case_of(const std::string& command) {
  for (const Case& c : cases())
    if (c.command == command) return c;
  throw std::invalid_argument("no case " + command);
}

const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"fis plot", "fis plot {f} --grid 5", {"f"}},
      {"fis codegen", "fis codegen {f} --name paper_fis", {"f"}},
      {"fis view", "fis view --scenario {s} --controller fuzzy", {"s", "f", "c"}},
      {"reproduce", "reproduce --no-figures --fitted", {"data", "data/paper-fitted"}},
      {"simulate", "simulate {s} --no-figures", {"s", "f", "c"}},
      {"sweep",
       "sweep {s} --vary vehicle.body_mass_kg=400,500 --sample "
       "'vehicle.wheel_mass_kg=uniform(150,250)' --sample 'controllers.fuzzy.fis=choice({f},{g})' "
       "--samples 3 --threads 1 --no-figures",
       {"s", "f", "c", "g"}},
      {"road iso8608", "road iso8608 --length-m 100", {}, true},
      {"analyze", "analyze {t} --column a --profile {p}", {"t", "p"}},
      {"tune",
       "tune {s} --controller pid --var kp=0:2000 --objective aw --generations 1 --population 4 "
       "--threads 1",
       {"s", "f", "c"}},
      {"response", "response {s} --output body_accel_m_s2 --points 3", {"s", "f", "c"}, true},
      {"fis from-lqr", "fis from-lqr {i} --controller lqr", {"i", "f"}, true},
      {"frontier", "frontier {i} --no-figures", {"i", "f"}},
      {"fit",
       "fit {s} --system passive --fit velocity.max --seeds 1 --generations 1 --population 2 "
       "--alternative 'other:controllers.fuzzy.fis=\"{g}\"'",
       {"s", "f", "c", "g"}},
  };
  return all;
}

class OutCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("ridelab_out_commands_" + std::to_string(getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    const std::string fis = read_file(source_path("data/paper.fis"));
    write_file(root_ / "f/paper.fis", fis);
    write_file(root_ / "g/other.fis", fis);  // fit's alternative and a sweep's sample read it
    std::string road = "t_s,height_m\n";
    for (int k = 0; k <= 30; ++k)
      road += std::to_string(0.1 * k) + "," + (k == 0 ? "0" : "-0.05") + "\n";
    write_file(root_ / "c/road.csv", road);
    std::string scen = read_file(source_path("data/paper.toml"));
    scen = replaced(scen, "duration_s = 5.0", "duration_s = 1.0");
    scen = replaced(scen, "fis = \"paper.fis\"", "fis = \"" + path("f/paper.fis") + "\"");
    scen =
        replaced(scen, "kind = \"step\"", "kind = \"csv\"\nfile = \"" + path("c/road.csv") + "\"");
    scen = replaced(scen, "height_m = -0.1\nstart_s = 0.0\n", "");
    write_file(root_ / "s/scenario.toml", scen);
    std::string iso = read_file(source_path("data/iso-c-72kmh.toml"));
    iso = replaced(iso, "duration_s = 60.0", "duration_s = 2.0");
    iso = replaced(iso, "fis = \"paper.fis\"", "fis = \"" + path("f/paper.fis") + "\"");
    iso += "\n[[controllers]]\nname = \"lqr\"\nkind = \"lqr\"\n";  // fis from-lqr's
    write_file(root_ / "i/iso.toml", iso);
    std::string trace = "t_s,a\n";
    for (int k = 0; k < 4000; ++k)
      trace +=
          std::to_string(0.001 * k) + "," + std::to_string(((k * 7919) % 200 - 100) * 0.01) + "\n";
    write_file(root_ / "t/trace.csv", trace);
    write_file(root_ / "p/truck.toml",
               read_file(source_path("data/profiles/astm-d4169-truck-al1.toml")));
    write_file(root_ / "data/paper.toml", read_file(source_path("data/paper.toml")));
    write_file(root_ / "data/paper.fis", fis);
    for (const auto& e : fs::directory_iterator(source_path("data/paper-fitted")))
      write_file(root_ / "data/paper-fitted" / e.path().filename(), read_file(e.path()));
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string path(const std::string& rel) const { return (root_ / rel).string(); }
  std::string args_of(const Case& c) const {
    std::string a = c.args;
    const std::map<std::string, std::string> slots = {
        {"{s}", path("s/scenario.toml")}, {"{i}", path("i/iso.toml")},
        {"{f}", path("f/paper.fis")},     {"{g}", path("g/other.fis")},
        {"{t}", path("t/trace.csv")},     {"{p}", path("p/truck.toml")}};
    for (const auto& [key, value] : slots)
      for (auto at = a.find(key); at != std::string::npos; at = a.find(key))
        a.replace(at, key.size(), value);
    return a;
  }
  // every entry under the sandbox with its content, for "nothing changed"
  std::string snapshot() const {
    std::string s;
    for (const auto& e : fs::recursive_directory_iterator(root_)) {
      s += e.path().lexically_relative(root_).string() + "\n";
      if (e.is_regular_file()) s += read_file(e.path()) + "\n";
    }
    return s;
  }
  fs::path root_;
};

TEST_F(OutCommands, EveryCommandWithOutHasACase) {
  const Result r = ridelab::test::run("--list-out-commands");
  ASSERT_EQ(r.code, 0) << r.err;
  std::set<std::string> listed;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) listed.insert(line);
  // the commands known to take --out are among them (the listing is not empty or partial)
  for (const char* known : {"simulate", "sweep", "fit", "analyze", "fis codegen", "road iso8608"})
    EXPECT_TRUE(listed.count(known)) << known << " not listed:\n" << r.out;
  std::set<std::string> covered;
  for (const Case& c : cases())
    covered.insert(c.command);
  for (const auto& name : listed)
    EXPECT_TRUE(covered.count(name))
        << "`ridelab " << name << "` takes --out but has no case in this test's table";
  for (const auto& name : covered)
    EXPECT_TRUE(listed.count(name)) << name << " has a case but does not take --out";
}

// A folder that holds an input is never replaced, with --force or not; here each input's folder
// even carries ridelab's marker listing the input (a tune's best_NAME.fis, say), so that only the
// declared inputs protect it. A file output is never an input either.
TEST_F(OutCommands, AnOutputThatHoldsAnInputIsRefusedWithAndWithoutForce) {
  for (const Case& c : cases()) {
    for (const std::string& slot : c.slots) {
      fs::path input;
      for (const auto& e : fs::directory_iterator(root_ / slot))
        if (e.is_regular_file()) input = e.path();
      ASSERT_FALSE(input.empty()) << slot;
      const fs::path out = c.file ? input : root_ / slot;
      if (!c.file) {
        std::string marker =
            "# ridelab output folder, written by `ridelab tune` (ridelab 0).\n# listed:\n";
        for (const auto& e : fs::directory_iterator(out))
          if (e.is_regular_file()) marker += e.path().filename().string() + "\n";
        write_file(out / ".ridelab-output", marker);
      }
      const std::string before = snapshot();
      for (const char* force : {"", " --force"}) {
        const Result r = run_in(root_, args_of(c) + " --out '" + out.string() + "'" + force);
        EXPECT_EQ(r.code, 2) << c.command << force << " into the folder of " << input << "\n"
                             << r.out << r.err;
        EXPECT_NE(r.err.find("input"), std::string::npos)
            << c.command << force << " into the folder of " << input << "\n"
            << r.err;
        EXPECT_EQ(snapshot(), before) << c.command << force << " changed the sandbox";
      }
      if (!c.file) fs::remove(out / ".ridelab-output");
    }
  }
}

// Run twice into one new folder: the second run replaces the first, and every file in the
// folder is one its marker lists (sweep's summary.csv and figures/, fit's --write-best inside it).
TEST_F(OutCommands, EveryCommandRunsTwiceIntoItsOwnFolder) {
  for (const Case& c : cases()) {
    std::string name = c.command;  // one folder a command: another's is refused without --force
    std::replace(name.begin(), name.end(), ' ', '_');
    const fs::path out = root_ / "o" / (name + "_out");
    std::string args = args_of(c) + " --out '" + out.string() + "'";
    if (c.file) args += " --force";  // a file output: replaced only with --force (no marker)
    if (c.command == "fit") args += " --write-best '" + (out / "best.toml").string() + "'";
    for (int pass = 1; pass <= 2; ++pass) {
      const Result r = run_in(root_, args);
      ASSERT_EQ(r.code, 0) << c.command << " pass " << pass << "\n" << r.out << r.err;
      ASSERT_TRUE(fs::exists(out)) << c.command;
    }
    if (c.file) continue;
    std::set<std::string> listed;
    std::istringstream marker(read_file(out / ".ridelab-output"));
    for (std::string line; std::getline(marker, line);)
      if (!line.empty() && line[0] != '#') listed.insert(line);
    std::size_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      const std::string rel = e.path().lexically_relative(out).generic_string();
      if (!e.is_regular_file() || rel == ".ridelab-output") continue;
      ++files;
      EXPECT_TRUE(listed.count(rel)) << c.command << " wrote " << rel << " without listing it";
    }
    EXPECT_GT(files, 0u) << c.command;
    if (c.command == "fit") EXPECT_TRUE(listed.count("best.toml"));
    if (c.command == "sweep") EXPECT_TRUE(listed.count("summary.csv"));
  }
}

// The gnuplot child runs inside figures/: a relative --out must still give every figure (and list
// them: the second run replaces the first), and a figure that is not drawn is always said.
TEST_F(OutCommands, ASweepIntoARelativeFolderDrawsItsFiguresAndRunsAgain) {
  std::string sweep = args_of(case_of("sweep"));
  sweep = replaced(sweep, " --no-figures", "");
  for (int pass = 1; pass <= 2; ++pass) {
    const Result r = run_in(root_, sweep + " --out vs");
    ASSERT_EQ(r.code, 0) << pass << "\n" << r.out << r.err;
    EXPECT_EQ(r.err.find("not drawn"), std::string::npos) << r.err;
  }
  std::size_t svg = 0, gp = 0;
  for (const auto& e : fs::directory_iterator(root_ / "vs/figures")) {
    svg += e.path().extension() == ".svg";
    gp += e.path().extension() == ".gp";
  }
  EXPECT_GT(gp, 0u);
  EXPECT_EQ(svg, gp);  // gnuplot is installed (a build dependency): every one drawn
  EXPECT_NE(read_file(root_ / "vs/.ridelab-output").find("\nfigures/"), std::string::npos);
  // and when gnuplot fails, the sweep says so
  fs::create_directories(root_ / "bin");
  write_file(root_ / "bin/gnuplot", "#!/bin/sh\nexit 3\n");
  fs::permissions(root_ / "bin/gnuplot", fs::perms::owner_all);
  const Result failed = run_in(root_, sweep + " --out vs2", "PATH='" + path("bin") + "':\"$PATH\"");
  ASSERT_EQ(failed.code, 0) << failed.err;
  EXPECT_NE(failed.err.find("gnuplot"), std::string::npos) << failed.err;
  EXPECT_NE(failed.err.find("figures not drawn"), std::string::npos) << failed.err;
}

// `--out FILE` is written through `.FILE.part-PID`: one of that name already there (a killed
// run's, or the user's) is neither written into nor removed
TEST_F(OutCommands, AFileOutputNeverWritesIntoAFileNamedLikeItsTemporary) {
  const fs::path out = root_ / "road.csv";
  const pid_t pid = fork();
  if (pid == 0) {  // the child plants the file its own pid names, then becomes ridelab
    std::ofstream(root_ / (".road.csv.part-" + std::to_string(getpid()))) << "the user's";
    const std::string bin = ridelab::test::ridelab_binary();
    execl(bin.c_str(), bin.c_str(), "road", "iso8608", "--length-m", "100", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(read_file(root_ / (".road.csv.part-" + std::to_string(pid))), "the user's");
  EXPECT_EQ(read_file(out).rfind("x_m,height_m\n", 0), 0u);
}

// --write-best goes through a temporary file of a fresh name (a fixed NAME.tmp-ridelab could be
// the user's), and never replaces an input, even one that is a fit ridelab wrote.
TEST_F(OutCommands, FitWriteBestTouchesNoFileButItsOwn) {
  const std::string fit =
      "fit {s} --system passive --fit velocity.max --seeds 1 --generations 1 --population 2";
  write_file(root_ / "b/best.toml.tmp-ridelab", "the user's");
  const Result r = run_in(root_, args_of(Case{"fit", fit, {}}) + " --write-best b/best.toml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_file(root_ / "b/best.toml.tmp-ridelab"), "the user's");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(root_ / "b"))
    entries += e.path().filename() != "best.toml" && e.path().filename() != "best.toml.tmp-ridelab";
  EXPECT_EQ(entries, 0u) << "a temporary file was left";
  const std::string best = read_file(root_ / "b/best.toml");
  const Result again = run_in(root_,
                              "fit b/best.toml --system passive --fit velocity.max --seeds 1 "
                              "--generations 1 --population 2 --write-best b/best.toml");
  EXPECT_EQ(again.code, 2) << again.out << again.err;
  EXPECT_NE(again.err.find("is the input"), std::string::npos) << again.err;
  EXPECT_EQ(read_file(root_ / "b/best.toml"), best);
}

}  // namespace
