// Bad scenarios and .fis files at the command line: one clear message, exit code 2, nothing
// written, and nothing raw from a binary file on the terminal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

namespace fs = std::filesystem;
using ridelab::test::run;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool printable(const std::string& s) {
  for (const char ch : s)
    if (!((ch >= 0x20 && ch < 0x7f) || ch == '\n')) return false;
  return true;
}

const char* kPassive = "[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n";

// issue 12: a 5 ms scenario was "internal error: the trace is too short", exit 1
TEST(ScenarioCli, TooShortARunIsAnInputError) {
  const fs::path root = fresh_dir("ridelab_short");
  std::ofstream(root / "short.toml") << "name = \"short\"\n[simulation]\nduration_s = 0.005\n"
                                     << kPassive;
  const auto r = run("simulate " + (root / "short.toml").string() + " --out " +
                     (root / "out").string() + " --no-figures");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("short.toml:3: simulation.duration_s: the run is too short: it needs at "
                       "least 8 controller samples (duration_s * controller_rate_hz >= 8), got "
                       "0.005 s * 1000 Hz = 5"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root / "out"));
  // through a sweep's override too, before any run
  const auto sw = run("sweep data/paper.toml --vary simulation.duration_s=1,0.004 --out " +
                      (root / "sweep").string());
  EXPECT_EQ(sw.code, 2) << sw.err;
  EXPECT_NE(sw.err.find("simulation.duration_s (as overridden): the run is too short"),
            std::string::npos)
      << sw.err;
  EXPECT_FALSE(fs::exists(root / "sweep"));
  // 8 samples are enough
  std::ofstream(root / "ok.toml") << "name = \"ok\"\n[simulation]\nduration_s = 0.008\n"
                                  << kPassive;
  const auto ok = run("simulate " + (root / "ok.toml").string() + " --out " +
                      (root / "ok").string() + " --no-figures");
  EXPECT_EQ(ok.code, 0) << ok.err;
  fs::remove_all(root);
}

// issue 12: name = "../../../somewhere" wrote outside out/
TEST(ScenarioCli, ANameThatIsAPathIsRefused) {
  const fs::path root = fresh_dir("ridelab_name");
  // from the source folder's out/, this name would land in the temporary folder
  const std::string escape = "ridelab_escape_" + std::to_string(::getpid());
  const fs::path target = fs::temp_directory_path() / escape;
  fs::remove_all(target);
  const std::string name = "../../.." + fs::temp_directory_path().string() + "/" + escape;
  std::ofstream(root / "s.toml") << "name = \"" << name << "\"\n" << kPassive;
  const auto r = run("simulate " + (root / "s.toml").string() + " --no-figures");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("s.toml:1: name: must be a plain file name (letters, digits, '-', '_', "
                       "'.'), got '../../../"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(target));
  fs::remove_all(target);
  fs::remove_all(root);
}

TEST(ScenarioCli, DirectoriesAndBinaryFilesAreSaidSo) {
  const fs::path root = fresh_dir("ridelab_binary");
  const auto dir = run("simulate " + root.string() + " --out " + (root / "out").string());
  EXPECT_EQ(dir.code, 2);
  EXPECT_NE(dir.err.find(root.string() + ": is a directory, not a scenario file"),
            std::string::npos)
      << dir.err;
  // the ridelab executable itself, as a scenario and as a .fis
  const std::string binary = ridelab::test::ridelab_binary();
  const auto scen = run("simulate " + binary + " --out " + (root / "out").string());
  EXPECT_EQ(scen.code, 2);
  EXPECT_NE(scen.err.find(binary + ":1: not a text file"), std::string::npos) << scen.err;
  EXPECT_TRUE(printable(scen.err)) << scen.err;
  EXPECT_LT(scen.err.size(), 300u) << scen.err;
  const auto fis = run("fis show " + binary);
  EXPECT_EQ(fis.code, 2);
  EXPECT_EQ(fis.out, "");
  EXPECT_NE(fis.err.find(binary + ":1: unexpected control character"), std::string::npos)
      << fis.err;
  EXPECT_TRUE(printable(fis.err)) << fis.err;
  EXPECT_LT(fis.err.size(), 300u) << fis.err;
  // bytes that are not ASCII, without control characters: escaped too
  std::ofstream(root / "high.fis", std::ios::binary) << "[System]\nName='\x9b\xff'\nType='\xe9'\n";
  const auto high = run("fis show " + (root / "high.fis").string());
  EXPECT_EQ(high.code, 2);
  EXPECT_NE(high.err.find("high.fis:3: Type '\\xe9' is not valid"), std::string::npos) << high.err;
  EXPECT_TRUE(printable(high.err)) << high.err;
  EXPECT_FALSE(fs::exists(root / "out"));
  fs::remove_all(root);
}

}  // namespace
