// `ridelab reproduce` and `ridelab simulate`.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::cli {
namespace {

// `also_reads`: files the command reads besides the scenario's (reproduce --fitted: the fits)
int run_scenario(const std::string& path, std::string out, bool paper, bool figures, bool force,
                 const char* command, const std::vector<std::string>& also_reads = {}) {
  const scenario::Scenario s = scenario::read_scenario(path);
  for (const std::string& w : s.warnings)
    std::cerr << "ridelab: warning: " << w << "\n";
  const bool from_scenario = out.empty() && !s.output_dir.empty();
  if (out.empty()) out = s.output_dir.empty() ? "out/" + s.name : s.output_dir;
  while (out.size() > 1 && out.back() == '/')
    out.pop_back();
  // checked before any simulation: refused paths and unwritable ones cost nothing
  std::unique_ptr<report::OutputFolder> made;
  try {
    std::vector<std::string> inputs = scenario::input_files(s);
    inputs.insert(inputs.end(), also_reads.begin(), also_reads.end());
    made = std::make_unique<report::OutputFolder>(out, inputs, force, command, as_option);
  } catch (const report::OutputError& e) {
    if (!from_scenario) throw;
    throw report::OutputError(std::string(e.what()) +
                              " (the path is the scenario's [output] dir, " + "in " + path +
                              ", taken relative to the current folder)");
  }
  report::OutputFolder& folder = *made;
  ProgressLine line;
  bool shown = false;
  auto progress = [&](std::size_t i, const std::string& name, std::size_t done, std::size_t all) {
    const double el = line.elapsed_s();
    if (el < 1.0 && !shown) return;  // short runs stay quiet
    shown = true;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: controller %zu/%zu (%s): %.0f%%, %.1f s elapsed", command,
                  i + 1, s.controllers.size(), name.c_str(),
                  100.0 * static_cast<double>(done) / static_cast<double>(all), el);
    line.show(buf, done == all && i + 1 == s.controllers.size());
  };
  const report::StudyResult r = report::run_study(s, progress);
  std::vector<report::ComparisonRow> rows;
  if (paper) rows = report::compare_with_paper(r);
  const auto missing = report::write_results(r, paper ? &rows : nullptr, folder.path(), figures);
  throw_if_interrupted();  // all or nothing: an interrupt until here leaves DIR as it was
  const std::string warning = folder.commit();
  std::cout << "ridelab: " << s.name << " (" << path << ")\n\n"
            << report::summary_text(r, paper ? &rows : nullptr) << "\nwrote " << out
            << "/ (report: " << out << "/report.html)\n";
  if (!missing.empty()) std::cerr << "ridelab: " << missing << "\n";
  if (!warning.empty()) std::cerr << "ridelab: warning: " << warning << "\n";
  return kExitOk;
}

std::string default_paper_scenario() {
  // the source tree's data/ (make reproduce runs from there), else beside the executable
  for (const char* dir : {"data", RIDELAB_DATA_DIR}) {
    const auto p = std::filesystem::path(dir) / "paper.toml";
    if (std::filesystem::exists(p)) return p.string();
  }
  return "data/paper.toml";
}

}  // namespace

void add_sim_commands(CLI::App& app, std::function<int()>& run) {
  auto out = std::make_shared<std::string>("out/paper");
  auto no_figures = std::make_shared<bool>(false);
  auto force = std::make_shared<bool>(false);
  CLI::App* rep = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's study (data/paper.toml: passive, fuzzy and PID on the quarter car; "
      "Tables 2 and 3 beside the paper's values)");
  rep->add_option("--out", *out, "Output folder")->capture_default_str();
  rep->add_flag("--no-figures", *no_figures, "Write the tables and traces only (no gnuplot)");
  add_force_flag(rep, *force);
  auto fitted = std::make_shared<bool>(false);
  rep->add_flag("--fitted", *fitted,
                "Also print the configurations `ridelab fit` found (data/paper-fitted/), each "
                "beside the paper and the stated model, labelled as fits");
  rep->callback([&run, out, no_figures, force, fitted] {
    run = [out, no_figures, force, fitted] {
      // every fit read and checked before the study runs (a broken one costs nothing)
      const std::string stated = default_paper_scenario();
      const std::function<int()> print_fits =
          *fitted ? prepare_fitted(stated) : std::function<int()>();
      const int rc = run_scenario(stated, *out, true, !*no_figures, *force, "reproduce",
                                  *fitted ? fitted_inputs(stated) : std::vector<std::string>{});
      if (rc != kExitOk || !print_fits) return rc;
      return print_fits();
    };
  });

  auto scen = std::make_shared<std::string>();
  auto sim_out = std::make_shared<std::string>();
  auto sim_no_figures = std::make_shared<bool>(false);
  auto sim_force = std::make_shared<bool>(false);
  CLI::App* simc = app.add_subcommand("simulate", "Run any scenario file and write its results");
  simc->add_option("scenario", *scen, "Scenario file (.toml)")->required();
  simc->add_option("--out", *sim_out,
                   "Output folder (default: [output] dir of the scenario, else out/<name>)");
  simc->add_flag("--no-figures", *sim_no_figures, "Write the tables and traces only (no gnuplot)");
  add_force_flag(simc, *sim_force);
  simc->callback([&run, scen, sim_out, sim_no_figures, sim_force] {
    run = [scen, sim_out, sim_no_figures, sim_force] {
      return run_scenario(*scen, *sim_out, false, !*sim_no_figures, *sim_force, "simulate");
    };
  });
}

}  // namespace ridelab::cli
