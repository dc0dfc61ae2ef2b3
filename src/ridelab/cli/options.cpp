// Options shared by several subcommands.
#include "ridelab/cli/commands.hpp"
#include "ridelab/limits.hpp"

namespace ridelab::cli {

void add_threads_option(CLI::App* app, std::size_t& threads, const std::string& help) {
  app->add_option_function<long long>(
         "--threads", [&threads](long long n) { threads = static_cast<std::size_t>(n); },
         help + " (1 ... " + std::to_string(kMaxThreads) + "; default or 0: all cores)")
      ->check(CLI::Range(0LL, kMaxThreads));
}

void add_force_flag(CLI::App* app, bool& force) {
  app->add_flag("--force", force,
                "Replace the output folder even if ridelab did not write it (never a file, the "
                "current folder, or a folder that holds the inputs)");
}

}  // namespace ridelab::cli
