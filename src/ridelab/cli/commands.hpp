#pragma once
// The ridelab command line: each subcommand registers itself on the CLI11 app.
#include <CLI/CLI.hpp>
#include <functional>

namespace ridelab::cli {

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
/// `reproduce --fitted`: prints data/paper-fitted/*.toml (beside `stated_path`) against the paper
/// and the stated model (fitted.cpp).
int print_fitted(const std::string& stated_path);
/// Registers `fit` (fit_command.cpp).
void add_fit_command(CLI::App& app, std::function<int()>& run);
/// Registers `frontier`.
void add_frontier_commands(CLI::App& app, std::function<int()>& run);
/// Registers `scenario keys`.
void add_scenario_commands(CLI::App& app, std::function<int()>& run);

}  // namespace ridelab::cli
