#pragma once
// The ridelab command line: each subcommand registers itself on the CLI11 app.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "ridelab/spelling.hpp"

namespace ridelab::cli {

/// `s` as a plain file name, for a default output folder or a scenario name: every character
/// but ASCII letters, digits, '-', '_' and '.' becomes '_' ("my fit" -> "my_fit"); `fallback`
/// when nothing plain is left ("", ".", "..", only '_').
inline std::string plain_file_name(const std::string& s, const std::string& fallback) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || c == '.';
    out += plain ? ch : '_';
  }
  if (out == "." || out == ".." || out.find_first_not_of('_') == std::string::npos) return fallback;
  return out;
}

/// Exit codes: 0 success, 2 bad input (file, option, data or output path), 3 tune ran but found
/// no feasible point, 1 internal failure; 128 + the signal when interrupted (interrupt.hpp).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNoFeasiblePoint = 3;
inline constexpr int kExitInternal = 1;

/// --threads N: 1 ... kMaxThreads (limits.hpp), 0 for all cores; anything else is a clear error.
void add_threads_option(CLI::App* app, std::size_t& threads, const std::string& help);
/// --force: allow replacing an existing folder that ridelab did not write (never a file, nor a
/// folder that holds the inputs; report/output_folder.hpp).
void add_force_flag(CLI::App* app, bool& force);
/// Every integer option of `app` and its subcommands (called once, after they are declared)
/// reads plain decimal digits only (a signed one also a leading '-'): CLI11 2.1 reads an
/// unsigned "-5" as 2^64 - 5, "010" as octal 8, "0x10" as 16, and saturates beyond 2^64 - 1. A
/// bad value is a parse error (exit 2) that names the option; its own range check follows.
void check_integer_options(CLI::App& app);
/// The checks themselves: "" when `text` is a whole number 0 ... 2^64 - 1 (or -2^63 ... 2^63 - 1)
/// in decimal digits, then rewritten without leading zeros; else what was expected.
std::string unsigned_text_problem(std::string& text);
std::string signed_text_problem(std::string& text);

/// Registers `fis eval` and `fis show` (and later `fis plot`); sets `run` to the chosen action.
void add_fis_commands(CLI::App& app, std::function<int()>& run);
/// Registers `fis view` on the `fis` command (fis_view_command.cpp).
void add_fis_view_command(CLI::App* fis, std::function<int()>& run);
/// Registers `reproduce` and `simulate`.
void add_sim_commands(CLI::App& app, std::function<int()>& run);
/// Registers `sweep`.
void add_sweep_commands(CLI::App& app, std::function<int()>& run);
/// Registers `road iso8608`.
void add_road_commands(CLI::App& app, std::function<int()>& run);
/// Registers `analyze`.
void add_analyze_command(CLI::App& app, std::function<int()>& run);
/// Registers `tune`.
void add_tune_commands(CLI::App& app, std::function<int()>& run);
/// Registers `modes` and `response`.
void add_analysis_commands(CLI::App& app, std::function<int()>& run);
/// `reproduce --fitted`: reads and checks every data/paper-fitted/*.toml (beside `stated_path`)
/// first, throwing scenario::ScenarioError (exit 2) for the first that cannot be read or does
/// not say which system it fits, so that nothing runs; the result prints them against the paper
/// and the stated model (fitted.cpp).
std::function<int()> prepare_fitted(const std::string& stated_path);
/// The files prepare_fitted reads (the fits and their .fis), for the output folder's inputs.
std::vector<std::string> fitted_inputs(const std::string& stated_path);
/// Registers `fit` (fit_command.cpp).
void add_fit_command(CLI::App& app, std::function<int()>& run);
/// Registers `frontier`.
void add_frontier_commands(CLI::App& app, std::function<int()>& run);
/// Registers `scenario keys`.
void add_scenario_commands(CLI::App& app, std::function<int()>& run);
/// Registers `metrics list` (metrics_commands.cpp).
void add_metrics_commands(CLI::App& app, std::function<int()>& run);

}  // namespace ridelab::cli
