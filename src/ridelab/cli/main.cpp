// ridelab: thin front end; parse, call, print.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cluster/world.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/version.hpp"

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

// A word where a subcommand of `app` is expected that names none: a message with the nearest
// one, or "" when the word is a subcommand (or an option, left to CLI11).
std::string unknown_subcommand(CLI::App& app, const std::string& word, const std::string& path) {
  if (word.empty() || word[0] == '-') return "";
  std::vector<std::string> names;
  const CLI::App& capp = app;
  for (const CLI::App* sub : capp.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  if (names.empty() || std::find(names.begin(), names.end(), word) != names.end()) return "";
  std::string best, list;
  std::size_t best_d = std::string::npos;
  for (const auto& n : names) {
    list += (list.empty() ? "" : ", ") + n;
    const std::size_t d = edit_distance(word, n);
    if (d < best_d) best_d = d, best = n;
  }
  std::string msg = "'" + word + "' is not a " + path + " command";
  if (best_d <= std::max<std::size_t>(2, word.size() / 3)) msg += "; did you mean '" + best + "'?";
  return msg + " (commands: " + list + "; --help for more)";
}

// Every command (its path: "fis codegen") that takes --out, one a line: `ridelab
// --list-out-commands`, not in --help, for the test that runs each of them into a folder that holds
// its inputs (tests/cli/out_commands_test.cpp), so that a new command cannot be forgotten there.
void list_out_commands(const CLI::App& app, const std::string& path) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string name = (path.empty() ? "" : path + " ") + sub->get_name();
    if (sub->get_option_no_throw("--out")) std::cout << name << "\n";
    list_out_commands(*sub, name);
  }
}

int run_main(int argc, char** argv) {
  using namespace ridelab::cli;
  // MPI when a launcher (mpirun, srun) started this process as one rank of several
  ridelab::cluster::World world(argc, argv);
  CLI::App app{"ridelab: design, simulate and compare active vehicle suspension controllers"};
  app.name("ridelab");
  const std::string mpi = ridelab::cluster::mpi_library();
  app.set_version_flag("--version", std::string("ridelab ") + ridelab::kVersion + "\n" +
                                        (mpi.empty() ? "MPI: not built in (one process only)"
                                                     : "MPI: " + mpi +
                                                           " (sweep and tune run on the ranks of "
                                                           "mpirun or srun; docs/scaling.md)"));
  app.require_subcommand(1);
  std::function<int()> run;
  add_fis_commands(app, run);
  add_sim_commands(app, run);
  add_sweep_commands(app, run);
  add_road_commands(app, run);
  add_analyze_command(app, run);
  add_tune_commands(app, run);
  add_analysis_commands(app, run);
  add_frontier_commands(app, run);
  add_fit_command(app, run);
  add_scenario_commands(app, run);
  add_metrics_commands(app, run);
  if (argc == 2 && std::string(argv[1]) == "--list-out-commands") {
    list_out_commands(app, "");
    return kExitOk;
  }
  check_integer_options(app);
  // a mistyped command gets the nearest one, not CLI11's "A subcommand is required"
  if (argc > 1) {
    std::string msg = unknown_subcommand(app, argv[1], "ridelab");
    if (msg.empty() && argc > 2) {
      CLI::App* sub = nullptr;
      try {
        sub = app.get_subcommand(argv[1]);
      } catch (const CLI::OptionNotFound&) {
      }
      if (sub && sub->get_require_subcommand_min() > 0)
        msg = unknown_subcommand(*sub, argv[2], std::string("ridelab ") + argv[1]);
    }
    if (!msg.empty()) {
      std::cerr << "ridelab: error: " << msg << "\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11's own message, in ridelab's form: one "ridelab: error:" line, then where to look
    std::cerr << "ridelab: error: " << e.what() << "\nRun with --help for more information.\n";
    return kExitBadInput;
  }
  // Every command stops cleanly on Ctrl-C and SIGTERM: the long ones poll the flag, the others
  // see it at their next check (a folder is committed only when none came; `fis eval` stops
  // reading stdin), and main prints the one line below; temporary results are removed.
  ridelab::install_interrupt_handlers();
  const bool shared_out = app.got_subcommand("sweep") || app.got_subcommand("tune");
  if (world.ranks_unseen() && shared_out) {
    std::cerr << "ridelab: error: the launcher started this as one task of several, but MPI "
              << (ridelab::cluster::mpi_library().empty() ? "is not built in"
                                                          : "sees only this one")
              << ": every task would run the whole "
              << (app.got_subcommand("sweep") ? "sweep" : "tune")
              << " into the same folder (with srun, try "
                 "--mpi=pmix; or mpirun)\n";
    return kExitBadInput;
  }
  // the ranks of a job: sweep and tune share out their work; every other command runs on rank 0
  if (world.distributed() && !shared_out) {
    if (world.rank() > 0) return kExitOk;
    std::cerr << "ridelab: note: only sweep and tune run on several ranks; this command runs on "
                 "rank 0, "
                 "the other "
              << world.size() - 1 << " have nothing to do\n";
  }
  try {
    return run ? run() : kExitBadInput;
  } catch (const ridelab::Interrupted& e) {
    std::cout.flush();
    // a progress line may be open on a terminal: end it first
    std::cerr << (isatty(2) ? "\n" : "") << "ridelab: " << e.what()
              << ": stopped; nothing half-written was left behind\n";
    return e.exit_code();
  } catch (const ridelab::report::OutputError& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ridelab::scenario::ScenarioError& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ridelab::sim::SimulationError& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const ridelab::fuzzy::FisError& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "ridelab: error: cannot write the output: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "ridelab: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace

// Output to a full disk (>/dev/full) fails only when it is flushed, after the command has done
// its work and chosen its exit code: checked here, once, for every command.
int main(int argc, char** argv) {
  const int code = run_main(argc, argv);
  std::cout.flush();
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;
  const int why = errno;
  if (!flush_failed && !std::ferror(stdout) && std::cout) return code;
  if (code != ridelab::cli::kExitOk) return code;  // its own error was said already
  std::cerr << "ridelab: error: cannot write the output to stdout ("
            << (flush_failed && why != 0 ? std::strerror(why)
                                         : "a write failed: a full disk, or a closed file")
            << ")\n";
  return ridelab::cli::kExitBadInput;
}
