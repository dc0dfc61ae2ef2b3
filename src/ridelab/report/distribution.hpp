#pragma once
// A distribution figure: one box per label (a sweep's controllers) from p5 to p95 with its
// median, whiskers to the extremes, and the p99 and the mean as points. Plain numbers in, so
// that any layer above can draw its statistics (sweep/ draws its summary's).
#include <filesystem>
#include <string>
#include <vector>

#include "ridelab/report/gnuplot.hpp"

namespace ridelab::report {

/// One box: its label on the x axis and its statistics.
struct DistributionBox {
  std::string label;
  double p5 = 0, min = 0, max = 0, p95 = 0, p50 = 0, p99 = 0, mean = 0;
};

/// distribution_METRIC.dat, .gp, .svg, .png in `dir` (which must exist), titled "METRIC per
/// controller", the boxes in the order given. Returns the figure, drawn or not (gnuplot::run).
Figure distribution_figure(const std::filesystem::path& dir, const std::string& metric,
                           const std::vector<DistributionBox>& boxes);

}  // namespace ridelab::report
