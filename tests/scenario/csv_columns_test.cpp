// Named CSV columns (recorded traces for `ridelab analyze`): the values and the line of each row;
// every bad file gets one message naming the file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "ridelab/scenario/csv_columns.hpp"
#include "support/run.hpp"

namespace ridelab::scenario {
namespace {

CsvColumns parse(const std::string& text, const std::vector<std::string>& names = {"t_s", "a"}) {
  std::istringstream in(text);
  return read_columns(in, "log.csv", names);
}

TEST(CsvColumns, ValuesAndTheirLines) {
  const CsvColumns c = parse(
      "\xEF\xBB\xBF# logged 2026-12-01\r\n"  // 1: a BOM before a comment
      "a, t_s ,\"z\"\r\n"                    // 2: the header, columns in any order
      "\r\n"                                 // 3
      "1.5,0,x\r\n"                          // 4: other columns are not read as numbers
      "# pause\n"                            // 5
      "+2,1e-3,\"y, quoted\"\n"              // 6
      "-1e-400,2e-3,\n");                    // 7: underflow is zero; an empty last field
  ASSERT_EQ(c.values.size(), 2u);
  EXPECT_EQ(c.values[0], (std::vector<double>{0, 1e-3, 2e-3}));
  EXPECT_EQ(c.values[1], (std::vector<double>{1.5, 2, 0}));
  EXPECT_EQ(c.lines, (std::vector<std::size_t>{4, 6, 7}));
  EXPECT_EQ(parse("\xEF\xBB\xBFt_s,a\n0,1\n").values[1], std::vector<double>{1});
}

TEST(CsvColumns, EveryBadFileGetsOneMessage) {
  struct Case {
    const char* what;
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"extra field", "t_s,a\n0,1\n1,2,3\n",
       "log.csv:3: expected 2 fields as in the header (line 1), got 3: '1,2,3'"},
      {"missing field", "# c\nt_s,a,b\n0,1,2\n1,2\n",
       "log.csv:4: expected 3 fields as in the header (line 2), got 2: '1,2'"},
      {"missing column", "t_s,b\n0,1\n", "log.csv:1: no column 'a'; the header has 't_s', 'b'"},
      {"column twice", "t_s,a,a\n0,1,2\n",
       "log.csv:1: the header names column 'a' twice (fields 2 and 3)"},
      {"NaN", "t_s,a\n0,1\n1,nan\n", "log.csv:3: a: 'nan' is not a finite number"},
      {"inf", "t_s,a\n0,1\n-inf,1\n", "log.csv:3: t_s: '-inf' is not a finite number"},
      {"overflow", "t_s,a\n0,1e999\n", "log.csv:2: a: '1e999' is not a finite number"},
      {"text", "t_s,a\n0,1\n0.001,x\n", "log.csv:3: a: 'x' is not a finite number"},
      {"binary field", "t_s,a\n0,\x01\xfe\n", "log.csv:2: a: '\\x01\\xfe' is not a finite number"},
      {"binary header",
       std::string("\x7f"
                   "ELF\x02\x01,\0\0\n",
                   10),
       "log.csv:1: no column 't_s'; the header has '\\x7fELF\\x02\\x01', '\\x00\\x00'"},
      {"unclosed quote in the header", "t_s,\"a\n", "log.csv:1: the header has an unclosed quote"},
      {"unclosed quote", "t_s,a\n0,\"1\n", "log.csv:2: unclosed quote: '0,\"1'"},
      {"empty", "", "log.csv: the file is empty; expected a header row"},
      {"blank", "\n\n# only comments\n", "log.csv: the file is empty; expected a header row"},
      {"line too long", "t_s,a\n" + std::string(70000, '0') + ",1\n",
       "log.csv:2: the line is longer than 65536 bytes: not a CSV text file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      parse(c.text);
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
  // a long header is cut in the message
  std::string wide = "c0";
  for (int i = 1; i < 30; ++i)
    wide += ",c" + std::to_string(i);
  try {
    parse(wide + "\n");
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'c19', ... (30 columns)"), std::string::npos) << e.what();
  }
}

TEST(CsvColumns, FilesAndDirectories) {
  const std::string f = test::write_temp("ridelab_cols.csv", "t_s,a\n0,1\n1,2\n");
  EXPECT_EQ(read_csv_columns(f, {"a"}), (std::vector<std::vector<double>>{{1, 2}}));
  std::filesystem::remove(f);
  const std::string dir = std::filesystem::temp_directory_path().string();
  for (const auto& [path, message] : std::vector<std::pair<std::string, std::string>>{
           {dir, dir + ": is a directory, not a CSV file"},
           {"/nonexistent.csv", "/nonexistent.csv: cannot open the file"},
           {"/dev/zero",
            "/dev/zero:1: the line is longer than 65536 bytes: not a CSV text file"}}) {
    try {
      read_columns(path, {"a"});
      ADD_FAILURE() << path;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  }
}

TEST(CsvColumns, ReadTextLine) {
  std::istringstream in("a\r\nbb\n\nlast");
  std::string line;
  std::vector<std::string> got;
  while (read_text_line(in, line) == LineStatus::ok)
    got.push_back(line);
  EXPECT_EQ(got, (std::vector<std::string>{"a", "bb", "", "last"}));
  std::istringstream longer(std::string(10, 'x') + "\nok\n");
  EXPECT_EQ(read_text_line(longer, line, 9), LineStatus::too_long);
  EXPECT_EQ(line, std::string(9, 'x'));
  std::istringstream exact(std::string(9, 'x') + "\n");
  EXPECT_EQ(read_text_line(exact, line, 9), LineStatus::ok);
  EXPECT_EQ(read_text_line(exact, line, 9), LineStatus::end);
}

}  // namespace
}  // namespace ridelab::scenario
