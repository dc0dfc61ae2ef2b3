#pragma once
// The pieces every gnuplot figure is made of, for every figure writer (figures.cpp, frontier,
// transmissibility, cargo protection, distributions): a Figure (NAME.dat, NAME.gp, NAME.svg,
// NAME.png in one folder, or why it has no image), a string literal, the terminals' script
// around a plot body, the colours, and gnuplot run bounded on NAME.gp.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace ridelab::report {

struct Figure {
  std::string name;  // file stem inside the figure folder
  std::string title;
  std::string caption;
  bool drawn = false;       // NAME.svg and NAME.png exist
  std::string missing_why;  // when not drawn
  /// missing_why without this figure's own file names (figures missing for the same reason
  /// share it in missing_figures_line); empty when missing_why names none.
  std::string missing_reason;
};

namespace gnuplot {
/// A gnuplot string literal.
std::string quote(const std::string& s);
/// The script around a plot: SVG then PNG terminals, NAME.svg and NAME.png, the body written
/// once for each (so that it may be a multiplot).
std::string terminal_block(const std::string& name, const std::string& plot_body, int width = 900,
                           int height = 500);
/// The k-th of a set of distinct colours (membership terms, series), as gnuplot's "#rrggbb".
std::string colour(std::size_t k);
/// Writes NAME.gp into `dir` and runs gnuplot on it (bounded; the figure says why it has no
/// image when gnuplot is missing, failed or stalled). NAME.dat must be there already.
Figure run(const std::filesystem::path& dir, Figure f, const std::string& script);
}  // namespace gnuplot

/// True when a gnuplot executable is on PATH.
bool gnuplot_available();

/// One line for the terminal on the figures that were not drawn: how many, and each distinct
/// reason once with the figures it cost ("" when every figure was drawn).
std::string missing_figures_line(const std::vector<Figure>& figures);

}  // namespace ridelab::report
