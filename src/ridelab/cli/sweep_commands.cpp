// `ridelab sweep`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sweep/sweep.hpp"

namespace ridelab::cli {
namespace {

struct SweepArgs {
  std::string scenario, out;
  std::vector<std::string> vary;
  std::size_t threads = 0;
  bool force = false;
};

int run_sweep(const SweepArgs& a) {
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

}  // namespace

void add_sweep_commands(CLI::App& app, std::function<int()>& run) {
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
