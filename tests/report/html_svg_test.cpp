// The report's inlined SVG at half the size, the drawing kept to a tenth of a pixel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "ridelab/report/html.hpp"
#include "ridelab/report/svg.hpp"

namespace {

using ridelab::report::detail::compact_path;
using ridelab::report::detail::compact_polygon;

// The absolute points a path of M, l (relative) and L commands draws, as a browser does.
std::vector<std::pair<double, double>> points(const std::string& d) {
  std::vector<std::pair<double, double>> p;
  const char* c = d.c_str();
  char cmd = 0;
  double x = 0, y = 0;
  while (*c) {
    if (*c == ' ' || *c == ',' || *c == '\t' || *c == '\n') {
      ++c;
      continue;
    }
    if (*c == 'M' || *c == 'L' || *c == 'l' || *c == 'z') {
      cmd = *c++;
      continue;
    }
    char* end = nullptr;
    const double a = std::strtod(c, &end);
    c = end;
    while (*c == ',' || *c == ' ')
      ++c;
    const double b = std::strtod(c, &end);
    c = end;
    if (cmd == 'l') {
      x += a, y += b;
    } else {
      x = a, y = b;
    }
    p.emplace_back(x, y);
  }
  return p;
}

TEST(HtmlSvg, CurvesBecomeRelativeLinesThatDrawTheSamePoints) {
  const std::string d =
      "M80.00,181.43 L80.96,193.25 L80.97,193.97 L81.93,18.50\n\t\tL82.92,198.62 L83.88,177.05 "
      "M462.95,424.60 L490.90,424.60 L490.94,424.64 L0.05,0.04";
  const std::string c = compact_path(d);
  EXPECT_LT(c.size(), d.size() * 6 / 10) << c;
  const auto a = points(d), b = points(c);  // no three of them on a line
  ASSERT_EQ(a.size(), b.size()) << c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].first, b[i].first, 0.05 + 1e-9) << i << " " << c;
    EXPECT_NEAR(a[i].second, b[i].second, 0.05 + 1e-9) << i << " " << c;
  }
  EXPECT_EQ(c.rfind("M80,181.4l1,11.9 0,.7 .9-175.5 1,180.1", 0), 0u) << c;
  // points on a straight run are dropped, a turn back along it is kept
  EXPECT_EQ(compact_path("M0,0 L1,1 L2,2 L3,3 L3,0 L2,0 L1,0 L1.5,0"), "M0,0l3,3 0-3-2,0 .5,0");
  EXPECT_EQ(compact_path("M0,0 L1,0 L2,0 M5,5 L6,5 L7,5"), "M0,0l2,0M5,5l2,0");
  // twenty points in one pixel column: the first, the lowest and the highest, the last
  std::string dense = "M10.00,50.00";
  for (int k = 1; k < 20; ++k)
    dense +=
        " L10." + std::to_string(10 + 4 * k) + "," + std::to_string(50 + (k * 7) % 13 - 6) + ".00";
  dense += " L11.50,50.00";
  const auto few = points(compact_path(dense));
  ASSERT_LE(few.size(), 5u) << compact_path(dense);
  double lo = 1e9, hi = -1e9;
  for (const auto& [x, y] : few)
    lo = std::min(lo, y), hi = std::max(hi, y);
  EXPECT_NEAR(lo, 44.0, 1e-9) << compact_path(dense);
  EXPECT_NEAR(hi, 56.0, 1e-9) << compact_path(dense);
  EXPECT_NEAR(few.back().first, 11.5, 1e-9);
  // anything but absolute moves and lines is kept as it is
  for (const std::string keep : {"M-1,0 h2 M0,-1 v2", "M0,1.330 L1.265,0.411 z", "", "M1 L2,3"})
    EXPECT_EQ(compact_path(keep), keep);
}

TEST(HtmlSvg, SurfaceCellsBecomeShortPaths) {
  const std::string cell =
      "<polygon fill = 'rgb(133, 255, 177)' points = '98.50,413.86 113.96,413.86 113.96,405.66 "
      "98.50,405.66 '/>";
  EXPECT_EQ(compact_polygon(cell), "<path fill='#85ffb1' d='M98.5,413.9l15.5,0 0-8.2-15.5,0z'/>");
  EXPECT_EQ(compact_polygon("<polygon points = '1,2 3,4'/>"), "");
  EXPECT_EQ(compact_polygon("<polygon fill = 'rgb(1, 2, 3)' points = '1,2 3,4' opacity='0.5'/>"),
            "");
}

}  // namespace
