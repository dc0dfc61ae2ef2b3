// The min/max envelope a long time history is drawn from (report/envelope.hpp).
#include "ridelab/report/envelope.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using ridelab::report::plot_rows;

TEST(Envelope, FewSamplesAreKeptAsTheyAre) {
  const std::vector<double> t = {0, 1, 2, 3, 4}, y = {5, -1, 3, 2, 7};
  const auto r = plot_rows(t, {&y}, 1, 4, 2);
  EXPECT_FALSE(r.envelope);
  EXPECT_EQ(r.t, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(r.y[0], (std::vector<double>{-1, 3, 2}));
}

TEST(Envelope, EachColumnKeepsItsExtremesInTheOrderTheyOccurred) {
  // 10 columns of 100 samples: a slow sine with one spike up and one spike down
  std::vector<double> t(1000), a(1000), b(1000);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    a[i] = std::sin(6.0 * t[i]);
    b[i] = -a[i];
  }
  a[437] = 40;   // column 4, a lone sample
  a[438] = -30;  // right after it
  b[999] = 9;    // the last sample
  const auto r = plot_rows(t, {&a, &b}, 0, t.size(), 10);
  ASSERT_TRUE(r.envelope);
  ASSERT_EQ(r.t.size(), 20u);
  ASSERT_EQ(r.y[0].size(), 20u);
  // the column's first and last times
  EXPECT_EQ(r.t[8], t[400]);
  EXPECT_EQ(r.t[9], t[499]);
  // the spike and the dip survive, up first because it came first
  EXPECT_EQ(r.y[0][8], 40);
  EXPECT_EQ(r.y[0][9], -30);
  EXPECT_EQ(r.y[1][19], 9);
  // every column covers exactly its samples' range
  for (std::size_t c = 0; c < 10; ++c) {
    const auto [lo, hi] = std::minmax_element(a.begin() + 100 * c, a.begin() + 100 * (c + 1));
    EXPECT_EQ(std::min(r.y[0][2 * c], r.y[0][2 * c + 1]), *lo) << c;
    EXPECT_EQ(std::max(r.y[0][2 * c], r.y[0][2 * c + 1]), *hi) << c;
  }
  EXPECT_EQ(*std::max_element(r.y[0].begin(), r.y[0].end()), 40);
  EXPECT_EQ(*std::min_element(r.y[0].begin(), r.y[0].end()), -30);
}

TEST(Envelope, ColumnsOfUnequalLengthCoverEverySampleOnce) {
  std::vector<double> t(1001), y(1001, 0.0);
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = static_cast<double>(i);
  y[1000] = 1;  // the very last sample lands in the last column
  y[0] = -1;    // the first in the first
  const auto r = plot_rows(t, {&y}, 0, t.size(), 7);
  ASSERT_TRUE(r.envelope);
  EXPECT_EQ(r.t.front(), 0);
  EXPECT_EQ(r.t.back(), 1000);
  EXPECT_EQ(r.y[0].front(), -1);
  EXPECT_EQ(r.y[0].back(), 1);
}

}  // namespace
