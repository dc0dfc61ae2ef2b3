// `ridelab reproduce` and `ridelab simulate`.
#include <filesystem>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::cli {
namespace {

int run_scenario(const std::string& path, std::string out, bool paper) {
  const scenario::Scenario s = scenario::read_scenario(path);
  if (out.empty()) out = s.output_dir.empty() ? "out/" + s.name : s.output_dir;
  const report::StudyResult r = report::run_study(s);
  std::vector<report::ComparisonRow> rows;
  if (paper) rows = report::compare_with_paper(r);
  const auto missing = report::write_results(r, paper ? &rows : nullptr, out);
  std::cout << "ridelab: " << s.name << " (" << path << ")\n\n"
            << report::summary_text(r, paper ? &rows : nullptr) << "\nwrote " << out
            << "/ (report: " << out << "/report.html)\n";
  for (const auto& m : missing)
    std::cerr << "ridelab: figure not drawn: " << m << "\n";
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
  CLI::App* rep = app.add_subcommand(
      "reproduce",
      "Reproduce the paper's study (data/paper.toml: passive, fuzzy and PID on the quarter car; "
      "Tables 2 and 3 beside the paper's values)");
  rep->add_option("--out", *out, "Output folder")->capture_default_str();
  rep->callback(
      [&run, out] { run = [out] { return run_scenario(default_paper_scenario(), *out, true); }; });

  auto scen = std::make_shared<std::string>();
  auto sim_out = std::make_shared<std::string>();
  CLI::App* simc = app.add_subcommand("simulate", "Run any scenario file and write its results");
  simc->add_option("scenario", *scen, "Scenario file (.toml)")->required();
  simc->add_option(
      "--out", *sim_out,
      "Output folder (default: [output] dir of the scenario, else out/<scenario name>)");
  simc->callback([&run, scen, sim_out] {
    run = [scen, sim_out] {
      const std::string folder =
          sim_out->empty() ? "out/" + std::filesystem::path(*scen).stem().string() : *sim_out;
      return run_scenario(*scen, folder, false);
    };
  });
}

}  // namespace ridelab::cli
