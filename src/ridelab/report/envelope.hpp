#pragma once
// What a long time history is drawn from: every sample when there are few, else the min/max
// envelope per pixel column (the decimation oscilloscopes use). Each column keeps its smallest
// and largest sample in the order they occurred, so that a line through the rows covers exactly
// what a line through every sample covers at that width: every peak survives, the figure's size
// no longer grows with the run's length.
#include <cstddef>
#include <string>
#include <vector>

namespace ridelab::report {

/// Columns of a time-history panel: at least one per pixel of its plot area (figures.cpp: the
/// whole run 545 pixels wide, the zoom 290, in a figure 1000 pixels wide).
inline constexpr std::size_t kEnvelopeColumns = 560;
inline constexpr std::size_t kZoomColumns = 300;

/// Rows of a drawn time history: t and one value per series.
struct PlotRows {
  std::vector<double> t;
  std::vector<std::vector<double>> y;  // y[series][row]
  bool envelope = false;               // rows come in pairs, one pair per column
};

/// Samples [first, last) of `t` and of every series (each as long as t at least up to `last`):
/// the samples themselves when there are at most 2 * columns of them, else two rows per column
/// (the column's first and last time) with each series' extremes in the order they occurred.
PlotRows plot_rows(const std::vector<double>& t, const std::vector<const std::vector<double>*>& y,
                   std::size_t first, std::size_t last, std::size_t columns = kEnvelopeColumns);

}  // namespace ridelab::report
