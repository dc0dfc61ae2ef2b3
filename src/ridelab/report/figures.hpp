#pragma once
// Figures drawn by gnuplot (Debian gnuplot-nox), driven from C++. Each figure is written as
// NAME.dat (its data), NAME.gp (a gnuplot script that reads NAME.dat and writes NAME.svg and
// NAME.png), so that a user can restyle and re-run it: `gnuplot NAME.gp`. When gnuplot is
// missing the data and scripts are still written and the figure says why it has no image.
// The pieces every figure is made of (Figure, the script, running gnuplot) are gnuplot.hpp.
#include <filesystem>
#include <string>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/report/gnuplot.hpp"
#include "ridelab/report/study.hpp"

namespace ridelab::report {

/// How a FIS variable's axis is labelled: the value drawn is the FIS's divided by `scale`
/// (a controller's input_scale or 1 / output_scale), under `label` with its unit.
struct VariableAxis {
  std::string label;  // e.g. "x1 - x2 [m] (FIS deflection = 20 x)"
  double scale = 1;
};
/// Axes for every input, then every output, of a FIS (a plot without them labels each variable
/// "NAME [FIS units]" over the FIS's own range).
using VariableAxes = std::vector<VariableAxis>;

/// Fig. 2: the membership functions of every variable of a FIS, one figure per variable.
std::vector<Figure> membership_figures(const fuzzy::Fis& fis, const std::string& dir,
                                       const std::string& prefix, const VariableAxes& axes = {});

/// Fig. 3: control surfaces of output 0 over each pair of inputs (contour maps with a colour
/// bar), the other inputs held at the middle of their ranges (stated in the caption).
std::vector<Figure> surface_figures(const fuzzy::Engine& engine, const std::string& dir,
                                    const std::string& prefix, int grid = 41,
                                    const VariableAxes& axes = {});

/// What `fis plot` draws: which outputs (empty: every one), the held inputs' values (the rest
/// at the middle of their ranges) and the grid. Surfaces of output j > 0 of a FIS with several
/// outputs are named surface_A_B_oJ (J from 1); output 0 keeps surface_A_B.
struct SurfaceOptions {
  std::vector<std::size_t> outputs;
  std::vector<std::pair<std::size_t, double>> hold;  // input index, value
  int grid = 41;
  VariableAxes axes;  // empty: the FIS's own units
};
std::vector<Figure> surface_figures(const fuzzy::Engine& engine, const std::string& dir,
                                    const std::string& prefix, const SurfaceOptions& options);

/// Figs. 5-11 and beyond: deflection, velocity and acceleration of each controlled system
/// (solid) against the baseline (dashed), each system's force, and the body acceleration of all.
/// Each figure has the whole run beside a panel zoomed on the first second (or on the road's
/// event: a step's, a bump's start); a long run is drawn from its min/max envelope per pixel
/// column (envelope.hpp). A start that dwarfs the rest (the step's t = 0+ acceleration,
/// k2|W|/m2) is clipped, its extreme written on the plot.
std::vector<Figure> study_figures(const StudyResult& r, const std::string& dir);

/// The zoom of the time histories: [t0, t1] and how the figures name it.
struct ZoomWindow {
  double t0 = 0, t1 = 0;
  double event_s = 0;  // when the road's event begins (0: from the start)
  std::string what;    // "the first second", "the bump (t = 0.5 s)"
  bool shown() const { return t1 > t0; }
};
/// The first second, or from just before the road's event on; none when the run is too short
/// for a zoom to show more than the whole.
ZoomWindow zoom_window(const scenario::Scenario& s);

}  // namespace ridelab::report
