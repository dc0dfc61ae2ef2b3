#pragma once
// Result files of a study, written into a folder (an OutputFolder's temporary folder, renamed
// into place when the command commits it, so that a failed run never leaves half a result):
//   table2.csv             system,signal,max,min,width
//   table3.csv             system,signal,reduction_percent (against the baseline)
//   paper_comparison.csv   system,signal,stat,paper,ridelab,difference_percent,note (paper only)
//   traces/<system>.csv    one row per controller sample
//   metrics.json           the same numbers, machine-readable
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ridelab/report/figures.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"

namespace ridelab::report {

///   figures/NAME.{dat,gp,svg,png}  every figure, with its data and gnuplot script
///   report.html            the self-contained report
/// Returns one line on the figures that could not be drawn, each reason once (gnuplot
/// missing...), or "" when every one was. Throws std::runtime_error on I/O failure, Interrupted
/// on Ctrl-C (between figures). With `figures` false, no figures are drawn (report.html has the
/// tables only).
std::string write_results(const StudyResult& r, const std::vector<ComparisonRow>* paper,
                          const std::string& folder, bool figures = true);

/// The physical axes of a fuzzy controller's FIS (figures.hpp): each input as the signal it
/// reads, in its unit, through the controller's input_scale; the force through output_scale.
/// `fis` is the FIS the controller evaluates. Empty for a controller without a FIS.
VariableAxes controller_axes(const scenario::ControllerSpec& spec, const fuzzy::Fis& fis);

/// metrics.json without its "figures" list: the scenario, the limits, every system's Table 2
/// and 3 numbers, ride metrics and packaging analyses, and the comparison with the paper when
/// `paper` is given (what the Python module returns as a run's metrics).
nlohmann::json metrics_json(const StudyResult& r, const std::vector<ComparisonRow>* paper);

/// A number as the result tables write it (9 significant digits).
std::string csv_number(double v);

/// The heading of the cargo metrics table, with the limits used, and the table as text.
std::string cargo_heading(const StudyResult& r);
std::string cargo_text(const StudyResult& r);

/// Tables 2 and 3 (and the comparison, when given) as text for the terminal: every table with
/// its units, every line within 100 columns (report/terminal.hpp).
std::string summary_text(const StudyResult& r, const std::vector<ComparisonRow>* paper);

/// The unit of Table 2's signal k (0 deflection, 1 velocity, 2 acceleration) of the study's
/// plant ("m", "m/s", "m/s^2" for the quarter car), and of a comparison row's numbers.
std::string table2_unit(const StudyResult& r, std::size_t k);
std::string comparison_unit(const StudyResult& r, const ComparisonRow& row);

}  // namespace ridelab::report
