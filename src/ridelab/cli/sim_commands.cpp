// `ridelab reproduce` and `ridelab simulate`.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sweep/sweep.hpp"

namespace ridelab::cli {
namespace {

int run_scenario(const std::string& path, std::string out, bool paper, bool figures, bool force,
                 const char* command) {
  const scenario::Scenario s = scenario::read_scenario(path);
  if (out.empty()) out = s.output_dir.empty() ? "out/" + s.name : s.output_dir;
  // checked before any simulation: refused paths and unwritable ones cost nothing
  report::OutputFolder folder(out, scenario::input_files(s), force, command);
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
  folder.commit();
  std::cout << "ridelab: " << s.name << " (" << path << ")\n\n"
            << report::summary_text(r, paper ? &rows : nullptr) << "\nwrote " << out
            << "/ (report: " << out << "/report.html)\n";
  for (const auto& m : missing)
    std::cerr << "ridelab: figure not drawn: " << m << "\n";
  return kExitOk;
}

template <class Args>
int run_sweep(const Args& a) {
  std::vector<sweep::Axis> axes;
  for (const auto& v : a.vary) {
    try {
      axes.push_back(sweep::parse_axis(v));
    } catch (const std::invalid_argument& e) {
      std::cerr << "ridelab: error: --vary " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  std::vector<sweep::Case> cases;
  try {
    cases = sweep::expand(a.scenario, axes);
  } catch (const std::invalid_argument& e) {
    std::cerr << "ridelab: error: --vary: " << e.what() << "\n";
    return kExitBadInput;
  }
  const std::string out = a.out.empty() ? "out/" + cases.front().scenario.name + "-sweep" : a.out;
  report::OutputFolder folder(out, scenario::input_files(cases.front().scenario), a.force, "sweep");
  ProgressLine line;
  auto progress = [&](std::size_t done, std::size_t total) {
    const double el = line.elapsed_s();
    char buf[160];
    std::snprintf(buf, sizeof buf, "sweep: %zu/%zu cases, %.1f s elapsed", done, total, el);
    std::string text = buf;
    if (done > 0 && done < total) {
      std::snprintf(buf, sizeof buf, ", ~%.1f s left",
                    el * static_cast<double>(total - done) / static_cast<double>(done));
      text += buf;
    }
    line.show(text, done == total);
  };
  const sweep::Result r = sweep::run(std::move(cases), axes, a.threads, progress);
  sweep::write_csv(r, (std::filesystem::path(folder.path()) / "sweep.csv").string());
  folder.commit();
  const std::string csv = (std::filesystem::path(out) / "sweep.csv").string();
  std::size_t failed = 0;
  for (const auto& row : r.rows)
    failed += row.status != "ok";
  std::printf("ridelab: sweep of %s: %zu cases x %zu controllers on %zu threads in %.3f s\n",
              a.scenario.c_str(), r.cases.size(),
              r.rows.size() / std::max<std::size_t>(1, r.cases.size()), r.threads, r.seconds);
  if (failed) std::printf("%zu runs failed (status column)\n", failed);
  std::printf("wrote %s\n", csv.c_str());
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
  rep->callback([&run, out, no_figures, force] {
    run = [out, no_figures, force] {
      return run_scenario(default_paper_scenario(), *out, true, !*no_figures, *force, "reproduce");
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

  struct SweepArgs {
    std::string scenario, out;
    std::vector<std::string> vary;
    std::size_t threads = 0;
    bool force = false;
  };
  auto sw = std::make_shared<SweepArgs>();
  CLI::App* swc = app.add_subcommand(
      "sweep",
      "Run every combination of the values given for some scenario keys (one simulation of "
      "each controller per combination, on all cores) into one CSV of metrics");
  swc->add_option("scenario", sw->scenario, "Scenario file (.toml)")->required();
  swc->add_option("--vary", sw->vary,
                  "KEY=V1,V2,...: a dotted scenario key (vehicle.body_mass_kg, road.height_m, "
                  "controllers.pid.kp, ...) and its values; repeat for more keys")
      ->required();
  add_threads_option(swc, sw->threads, "Worker threads");
  swc->add_option("--out", sw->out, "Output folder (default: out/<scenario name>-sweep)");
  add_force_flag(swc, sw->force);
  swc->callback([&run, sw] { run = [sw] { return run_sweep(*sw); }; });
}

}  // namespace ridelab::cli
