// Text for a terminal of 100 columns (report/terminal.hpp).
#include "ridelab/report/terminal.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace {

using ridelab::report::column_blocks;
using ridelab::report::wrap_lines;

std::size_t longest(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line))
    n = std::max(n, line.size());
  return n;
}

TEST(Terminal, LongLinesWrapAtSpacesIndentedDeeper) {
  EXPECT_EQ(wrap_lines("short\n  also short\n", 20), "short\n  also short\n");
  EXPECT_EQ(wrap_lines("  one two three four five six", 16),
            "  one two three\n      four five\n      six");
  // a word longer than the width stays whole
  EXPECT_EQ(wrap_lines("a " + std::string(30, 'x') + " b", 10),
            "a\n    " + std::string(30, 'x') + "\n    b");
}

TEST(Terminal, ColumnsThatDoNotFitComeInBlocksWithTheLabelsAgain) {
  std::vector<std::string> headers;
  std::vector<std::string> values;
  for (int i = 0; i < 9; ++i) {
    headers.push_back("controller-" + std::to_string(i + 1));
    values.push_back(std::to_string(1000 * i));
  }
  const auto text =
      column_blocks("metric", headers, {{"a_w [m/s^2]", values}, {"VDV", values}}, 60);
  EXPECT_LE(longest(text), 60u) << text;
  EXPECT_NE(text.find("(columns 1-3 of 9)"), std::string::npos) << text;
  EXPECT_NE(text.find("(columns 7-9 of 9)"), std::string::npos) << text;
  EXPECT_NE(text.find("controller-9"), std::string::npos);
  // each block repeats the labels
  std::size_t labels = 0;
  for (auto p = text.find("a_w [m/s^2]"); p != std::string::npos; p = text.find("a_w", p + 1))
    ++labels;
  EXPECT_EQ(labels, 3u);
  // fits: one block, no heading
  const auto one = column_blocks("metric", {"a", "b"}, {{"x", {"1", "22"}}}, 60);
  EXPECT_EQ(one, "  metric  a   b\n  x       1  22\n");
}

}  // namespace
