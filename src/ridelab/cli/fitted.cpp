// `ridelab reproduce --fitted`: the configurations `ridelab fit` found (data/paper-fitted/), each
// beside the paper and the stated model, cell by cell with the residuals. Labelled as fits: they
// never replace the stated model, whose numbers `reproduce` prints first.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "ridelab/cli/commands.hpp"
#include "ridelab/fit/fit.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {

namespace {

// The fitted configurations beside `stated_path` (data/paper-fitted/*.toml), sorted.
std::vector<std::filesystem::path> fitted_files(const std::string& stated_path) {
  const std::filesystem::path dir =
      std::filesystem::path(stated_path).parent_path() / "paper-fitted";
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::vector<std::string> fitted_inputs(const std::string& stated_path) {
  std::vector<std::string> inputs;
  for (const auto& f : fitted_files(stated_path)) {
    inputs.push_back(f.string());
    try {
      for (auto& in : scenario::input_files(scenario::read_scenario(f.string())))
        inputs.push_back(std::move(in));
    } catch (const scenario::ScenarioError&) {  // prepare_fitted says what is wrong with it
    }
  }
  return inputs;
}

std::function<int()> prepare_fitted(const std::string& stated_path) {
  const std::filesystem::path dir =
      std::filesystem::path(stated_path).parent_path() / "paper-fitted";
  const std::vector<std::filesystem::path> files = fitted_files(stated_path);
  if (files.empty())
    throw scenario::ScenarioError("--fitted: no fitted configurations (*.toml) in " + dir.string());
  // every file read and checked before anything runs: a broken one costs nothing
  struct Fit {
    std::filesystem::path file;
    scenario::Scenario s;
    std::string system;
  };
  std::vector<Fit> fits;
  for (const auto& f : files) {
    scenario::Scenario s = scenario::read_scenario(f.string());
    const std::string prefix = "fit of ";
    const auto colon = s.description.find(':');
    if (s.description.rfind(prefix, 0) != 0 || colon == std::string::npos)
      throw scenario::ScenarioError(
          f.string(), 0, "description",
          "does not say which system it fits; expected \"fit of SYSTEM: ...\", got " +
              excerpt(s.description));
    std::string system = s.description.substr(prefix.size(), colon - prefix.size());
    try {
      scenario::controller_named(s, system);
    } catch (const std::invalid_argument& e) {
      throw scenario::ScenarioError(f.string(), 0, "description",
                                    "fits " + excerpt(system) + ": " + e.what());
    }
    fits.push_back({f, std::move(s), std::move(system)});
  }
  scenario::Scenario stated = scenario::read_scenario(stated_path);
  return [dir, stated = std::move(stated), fits = std::move(fits)] {
    std::map<std::string, std::map<std::string, double>> stated_cells;
    std::printf(
        "\nFits (%s/): configurations `ridelab fit` found closest to the paper's cells. They "
        "are fits,\nnot the paper's stated model (above); docs/reproduction.md says what each "
        "assumes and how it\npredicts the cells it was not fitted to.\n",
        dir.string().c_str());
    for (const Fit& fit : fits) {
      const std::string& system = fit.system;
      if (!stated_cells.count(system)) stated_cells[system] = fit::cells_of(stated, system);
      const auto ours = fit::cells_of(fit.s, system);
      std::printf("\n%s: %s\n  %-22s %11s %11s %11s %10s %10s\n",
                  fit.file.filename().string().c_str(), fit.s.description.c_str(), "cell", "paper",
                  "stated", "fitted", "stated %", "fitted %");
      for (const auto& c : fit::parse_cells("all", system != "passive")) {
        const auto paper = report::published_value(
            system, c.signal, c.stat == "reduction" ? "reduction_percent" : c.stat);
        if (!paper || !ours.count(c.name())) continue;
        const double st = stated_cells[system].at(c.name()), fv = ours.at(c.name());
        std::printf("  %-22s %11.5g %11.5g %11.5g %+10.1f %+10.1f\n", c.name().c_str(), *paper, st,
                    fv, 100 * (st - *paper) / std::fabs(*paper),
                    100 * (fv - *paper) / std::fabs(*paper));
      }
    }
    return kExitOk;
  };
}

}  // namespace ridelab::cli
