#pragma once
// What tune's files share and nothing outside tune/ reads: the number reader of --var and
// --constraint bounds, the controller tuned, a variable's text, and the rows and writes of the
// run's files (checkpoint.cpp, results.cpp).
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "ridelab/tune/spec.hpp"

namespace ridelab::tune::detail {

/// `s` as a finite number, or std::invalid_argument "WHAT: 'S' is not a number".
double parse_number(const std::string& s, const std::string& what);
/// The scenario's controller of that name, or std::invalid_argument naming the ones it has.
const scenario::ControllerSpec& tuned_controller(const scenario::Scenario& s,
                                                 const std::string& name, const Spelling& spelling);
/// "KEY=LO:HI" with the bounds in their shortest exact form.
std::string variable_text(const Variable& v);

inline constexpr const char* kCheckpointFile = "checkpoint.toml";
inline constexpr const char* kHistoryHeader = "generation,best,mean\n";
/// A file a tune writes into its folder (best_<controller>.fis included).
bool is_run_file(const std::string& name);
/// The exact bits of x (a tie-break for sorting the log: 0 and -0).
std::string key_of(const std::vector<double>& x);
std::string evaluations_header(const TuneSpec& t);
/// A number in its shortest exact form (read back, it gives the same bits); NaN as "nan".
std::string exact(double v);
std::string evaluation_row(const Evaluation& e);
bool parse_evaluation(const std::string& line, std::size_t nx, std::size_t nf, Evaluation& e);
std::string history_row(const HistoryRow& row);
/// What a checkpoint must match to be resumed by a command, field by field ([run]).
std::vector<std::pair<std::string, std::string>> identity(const TuneSpec& t);
std::string checkpoint_text(const TuneSpec& t, bool finished, unsigned done, std::size_t rows,
                            std::uintmax_t evaluations_bytes, std::uintmax_t history_bytes);
/// Whole-file and append writes through the file descriptor, so that they can be synced.
void write_whole(const std::filesystem::path& p, const std::string& text, bool sync = false);
void append(const std::filesystem::path& p, const std::string& text);

}  // namespace ridelab::tune::detail
