// ridelab: thin front end; parse, call, print.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>

#include "ridelab/cli/commands.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/version.hpp"

int main(int argc, char** argv) {
  using namespace ridelab::cli;
  CLI::App app{"ridelab: design, simulate and compare active vehicle suspension controllers"};
  app.name("ridelab");
  app.set_version_flag("--version", std::string("ridelab ") + ridelab::kVersion);
  app.require_subcommand(1);
  std::function<int()> run;
  add_fis_commands(app, run);
  add_sim_commands(app, run);
  add_road_commands(app, run);
  add_tune_commands(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return kExitBadInput;
  }
  try {
    return run ? run() : kExitBadInput;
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
