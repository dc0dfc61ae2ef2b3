#pragma once
// Figures drawn by gnuplot (Debian gnuplot-nox), driven from C++. Each figure is written as
// NAME.dat (its data), NAME.gp (a gnuplot script that reads NAME.dat and writes NAME.svg and
// NAME.png), so that a user can restyle and re-run it: `gnuplot NAME.gp`. When gnuplot is
// missing the data and scripts are still written and the figure says why it has no image.
#include <filesystem>
#include <string>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/report/study.hpp"

namespace ridelab::report {

struct Figure {
  std::string name;  // file stem inside the figure folder
  std::string title;
  std::string caption;
  bool drawn = false;       // NAME.svg and NAME.png exist
  std::string missing_why;  // when not drawn
};

namespace detail {
/// The pieces every figure is made of (figures.cpp), for the figure writers in other files.
/// A gnuplot string literal.
std::string quote(const std::string& s);
/// The script around a plot: SVG then PNG terminals, NAME.svg and NAME.png.
std::string terminal_block(const std::string& name, const std::string& plot_body);
/// Writes NAME.gp into `dir` and runs gnuplot on it (bounded; the figure says why it has no
/// image when gnuplot is missing, failed or stalled). NAME.dat must be there already.
Figure run_gnuplot(const std::filesystem::path& dir, Figure f, const std::string& script);
}  // namespace detail

/// True when a gnuplot executable is on PATH.
bool gnuplot_available();

/// Fig. 2: the membership functions of every variable of a FIS, one figure per variable.
std::vector<Figure> membership_figures(const fuzzy::Fis& fis, const std::string& dir,
                                       const std::string& prefix);

/// Fig. 3: control surfaces of output 0 over each pair of inputs (heat maps), the other inputs
/// held at the middle of their ranges (stated in the caption).
std::vector<Figure> surface_figures(const fuzzy::Engine& engine, const std::string& dir,
                                    const std::string& prefix, int grid = 41);

/// What `fis plot` draws: which outputs (empty: every one), the held inputs' values (the rest
/// at the middle of their ranges) and the grid. Surfaces of output j > 0 of a FIS with several
/// outputs are named surface_A_B_oJ (J from 1); output 0 keeps surface_A_B.
struct SurfaceOptions {
  std::vector<std::size_t> outputs;
  std::vector<std::pair<std::size_t, double>> hold;  // input index, value
  int grid = 41;
};
std::vector<Figure> surface_figures(const fuzzy::Engine& engine, const std::string& dir,
                                    const std::string& prefix, const SurfaceOptions& options);

/// Figs. 5-11 and beyond: deflection, velocity and acceleration of each controlled system
/// (solid) against the baseline (dashed), each system's force, and the body acceleration of all.
std::vector<Figure> study_figures(const StudyResult& r, const std::string& dir);

}  // namespace ridelab::report
