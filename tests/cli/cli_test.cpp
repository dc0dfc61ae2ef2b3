// The ridelab command as a user runs it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support/paths.hpp"
#include "support/run.hpp"

namespace {

using ridelab::test::Result;
using ridelab::test::run;
using ridelab::test::write_temp;

TEST(Cli, EvalPrintsAForce) {
  const Result r = run("fis eval data/paper.fis", "0.05 0.3 0.02\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "-859.45945945945869\n");
}

TEST(Cli, EvalRowsCommaOrSpaceAndOptions) {
  // one output line per input line: the blank line gives an empty line, so rows stay aligned
  const Result r = run("fis eval data/paper.fis --input -", "0.05,0.3,0.02\n\n  -0.2  0.7 -0.05\n");
  EXPECT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string first, blank, third, more;
  ASSERT_TRUE(std::getline(lines, first));
  ASSERT_TRUE(std::getline(lines, blank));
  ASSERT_TRUE(std::getline(lines, third));
  EXPECT_FALSE(std::getline(lines, more)) << r.out;
  EXPECT_EQ(first, "-859.45945945945869");
  EXPECT_EQ(blank, "");
  EXPECT_LT(std::stod(third), 0);
  const Result exact = run("fis eval data/paper.fis --centroid exact", "0.05 0.3 0.02\n");
  EXPECT_EQ(exact.code, 0);
  EXPECT_NE(exact.out, r.out.substr(0, r.out.find('\n') + 1));
  const Result pts = run("fis eval data/paper.fis --points 1001 --out-of-range as-is", "0 0 0\n");
  EXPECT_EQ(pts.code, 0) << pts.err;
  const std::string file = write_temp("ridelab_rows.txt", "0.05 0.3 0.02\r\n");
  EXPECT_EQ(run("fis eval data/paper.fis --input " + file).out, "-859.45945945945869\n");
}

// Output line N answers input line N: blank lines, lines of blanks and commas, and comments
// give empty lines; a last line without its newline still counts.
TEST(Cli, EvalKeepsRowsAligned) {
  const std::string row = "0.05 0.3 0.02", value = "-859.45945945945869";
  const Result r = run("fis eval data/paper.fis",
                       "# header\n" + row + "\n\n \t, \n" + row + "\r\n\r\n# end\n" + row);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "\n" + value + "\n\n\n" + value + "\n\n\n" + value + "\n");
  EXPECT_EQ(run("fis eval data/paper.fis", "\n\n").out, "\n\n");
  EXPECT_EQ(run("fis eval data/paper.fis", "").out, "");
}

// Binary input is shown escaped, never raw; a directory is named as one.
TEST(Cli, EvalBadInputIsQuotedSafely) {
  const Result r = run("fis eval data/paper.fis", std::string("0 0 0\n1 \x01\x7f\xfe\0 2\n", 14));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("<stdin>:2: '\\x01\\x7f\\xfe\\x00' is not a finite number"),
            std::string::npos)
      << r.err;
  for (char c : r.err)
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << static_cast<int>(c);
  const std::string dir = std::filesystem::temp_directory_path().string();
  const Result d = run("fis eval data/paper.fis --input " + dir);
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find(dir + ": is a directory, not a file of input rows"), std::string::npos)
      << d.err;
  const Result z = run("fis eval data/paper.fis --input /dev/zero");
  EXPECT_EQ(z.code, 2);
  EXPECT_NE(z.err.find("/dev/zero:1: the line is longer than 65536 bytes"), std::string::npos)
      << z.err;
}

TEST(Cli, NoRuleFiredIsReportedOnStderr) {
  const std::string fis = write_temp("ridelab_narrow.fis",
                                     "[System]\nType='mamdani'\nNumInputs=1\nNumOutputs=1\n"
                                     "[Input1]\nName='x'\nRange=[0 1]\nNumMFs=1\n"
                                     "MF1='hi':'trimf',[0.5 1 1]\n"
                                     "[Output1]\nName='y'\nRange=[0 10]\nNumMFs=1\n"
                                     "MF1='a':'trimf',[0 5 10]\n[Rules]\n1, 1 (1) : 1\n");
  const Result r = run("fis eval " + fis, "0.1\n0.9\n");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.substr(0, 2), "5\n");
  EXPECT_NE(r.err.find("no rule fired for output 'y' on 1 row"), std::string::npos) << r.err;
}

TEST(Cli, BadRowNamesItsLine) {
  Result r = run("fis eval data/paper.fis", "0 0 0\n0.1 0.2\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("<stdin>:2: expected 3 values (one per FIS input), got 2"),
            std::string::npos)
      << r.err;
  r = run("fis eval data/paper.fis", "0 0 0\n0 0 0\n0.1 x 0\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("<stdin>:3: 'x' is not a finite number"), std::string::npos) << r.err;
  r = run("fis eval data/paper.fis", "0 nan 0\n");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, MalformedFisExitsTwoWithNothingOnStdout) {
  const std::string fis = write_temp("ridelab_bad.fis",
                                     "[System]\nType='mamdani'\nNumInputs=1\n"
                                     "NumOutputs=1\n[Input1]\nName='x'\n"
                                     "Range=[1 0]\nNumMFs=0\n[Output1]\n"
                                     "Name='y'\nRange=[0 1]\nNumMFs=0\n");
  const Result r = run("fis eval " + fis, "0\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(fis + ":7: Input1 Range [1 0] is empty or inverted"), std::string::npos)
      << r.err;
  const Result missing = run("fis show /nonexistent.fis");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.out, "");
  EXPECT_NE(missing.err.find("/nonexistent.fis: cannot open the file"), std::string::npos);
  const Result usage = run("fis eval data/paper.fis --centroid middle", "");
  EXPECT_EQ(usage.code, 2);
  EXPECT_EQ(usage.out, "");
}

TEST(Cli, VersionAndHelp) {
  const Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("ridelab ", 0), 0u) << v.out;
  for (const char* sub : {"--help", "fis --help", "fis eval --help", "fis show --help"}) {
    const Result h = run(sub);
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub << h.out;
  }
}

// `fis show` reads the 50 rules back exactly as Table 1 of the paper lists them; the table is
// tests/data/table1.txt, copied verbatim from the paper's text.
TEST(Cli, ShowReadsBackTable1) {
  std::ifstream in(ridelab::test::source_path("tests/data/table1.txt"));
  std::string line;
  std::getline(in, line);  // header
  std::map<int, std::string> expected;
  const auto number = [](std::string s) {
    // "R ₂₆" -> 26: subscript digits are U+2080..U+2089, UTF-8 E2 82 80..89
    int n = 0;
    for (std::size_t i = 0; i + 2 < s.size(); ++i)
      if (static_cast<unsigned char>(s[i]) == 0xE2 && static_cast<unsigned char>(s[i + 1]) == 0x82)
        n = n * 10 + (static_cast<unsigned char>(s[i + 2]) - 0x80);
    return n;
  };
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t'))
      f.push_back(cell);
    ASSERT_EQ(f.size(), 10u) << line;
    for (int k : {0, 5})
      expected[number(f[k])] = "if deflection is " + f[k + 1] + " and velocity is " + f[k + 2] +
                               " and acceleration is " + f[k + 3] + " then force is " + f[k + 4];
  }
  ASSERT_EQ(expected.size(), 50u);
  const Result r = run("fis show data/paper.fis");
  ASSERT_EQ(r.code, 0) << r.err;
  int found = 0;
  std::stringstream out(r.out);
  while (std::getline(out, line)) {
    const auto p = line.find("  R");
    const auto colon = line.find(": ");
    if (p != 0 || colon == std::string::npos) continue;
    const int n = std::stoi(line.substr(3, colon - 3));
    EXPECT_EQ(line.substr(colon + 2), expected[n]) << "R" << n;
    ++found;
  }
  EXPECT_EQ(found, 50);
  EXPECT_NE(r.out.find("deflection  range [-1, 1], 5 terms"), std::string::npos);
}

// `metrics list` gives a metric's short and old names in every format, as tune takes them.
TEST(Cli, MetricsListGivesShortAndOldNamesInEveryFormat) {
  const Result csv = run("metrics list --format csv");
  ASSERT_EQ(csv.code, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("name,unit,type,group,needs,description,short_names,old_names\n", 0), 0u);
  EXPECT_NE(
      csv.out.find("\niso2631_aw_m_s2,m/s^2,real,comfort,,ISO 2631-1 Wk-weighted RMS a_w,aw,\n"),
      std::string::npos)
      << csv.out;
  EXPECT_NE(csv.out.find(",,deflection_m_width\n"), std::string::npos);
  const Result json = run("metrics list --format json");
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_NE(json.out.find("\"short_names\": [\n      \"vdv\"\n    ]"), std::string::npos)
      << json.out.substr(0, 2000);
  const Result table = run("metrics list");
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("ISO 2631-1 Wk-weighted RMS a_w; short name aw\n"), std::string::npos)
      << table.out;
  EXPECT_NE(table.out.find("; was deflection_m_width\n"), std::string::npos) << table.out;
}

}  // namespace
