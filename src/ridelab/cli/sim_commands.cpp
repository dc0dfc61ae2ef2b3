// `ridelab reproduce` and `ridelab simulate`.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sweep/sweep.hpp"

namespace ridelab::cli {
namespace {

int run_scenario(const std::string& path, std::string out, bool paper, bool figures) {
  const scenario::Scenario s = scenario::read_scenario(path);
  if (out.empty()) out = s.output_dir.empty() ? "out/" + s.name : s.output_dir;
  const report::StudyResult r = report::run_study(s);
  std::vector<report::ComparisonRow> rows;
  if (paper) rows = report::compare_with_paper(r);
  const auto missing = report::write_results(r, paper ? &rows : nullptr, out, figures);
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
  const std::string csv = (std::filesystem::path(out) / "sweep.csv").string();
  sweep::write_csv(r, csv);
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
  CLI::App* rep = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's study (data/paper.toml: passive, fuzzy and PID on the quarter car; "
      "Tables 2 and 3 beside the paper's values)");
  rep->add_option("--out", *out, "Output folder")->capture_default_str();
  rep->add_flag("--no-figures", *no_figures, "Write the tables and traces only (no gnuplot)");
  rep->callback([&run, out, no_figures] {
    run = [out, no_figures] {
      return run_scenario(default_paper_scenario(), *out, true, !*no_figures);
    };
  });

  auto scen = std::make_shared<std::string>();
  auto sim_out = std::make_shared<std::string>();
  auto sim_no_figures = std::make_shared<bool>(false);
  CLI::App* simc = app.add_subcommand("simulate", "Run any scenario file and write its results");
  simc->add_option("scenario", *scen, "Scenario file (.toml)")->required();
  simc->add_option("--out", *sim_out,
                   "Output folder (default: [output] dir of the scenario, else out/<name>)");
  simc->add_flag("--no-figures", *sim_no_figures, "Write the tables and traces only (no gnuplot)");
  simc->callback([&run, scen, sim_out, sim_no_figures] {
    run = [scen, sim_out, sim_no_figures] {
      return run_scenario(*scen, *sim_out, false, !*sim_no_figures);
    };
  });

  struct SweepArgs {
    std::string scenario, out;
    std::vector<std::string> vary;
    std::size_t threads = 0;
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
  swc->add_option("--threads", sw->threads, "Worker threads (default: all cores)");
  swc->add_option("--out", sw->out, "Output folder (default: out/<scenario name>-sweep)");
  swc->callback([&run, sw] { run = [sw] { return run_sweep(*sw); }; });
}

}  // namespace ridelab::cli
