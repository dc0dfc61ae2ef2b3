// `ridelab fit`: which configuration reproduces the paper's cells (fit/fit.hpp).
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "ridelab/cli/commands.hpp"
#include "ridelab/fit/fit.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {
namespace {

// The first line of every fit --write-best writes (and the mark of one it may replace).
constexpr const char* kFitHeader = "# A FIT, not the paper's stated model: `ridelab fit`";

struct FitArgs {
  std::string scenario, system, fit, predict, out, write_best;
  std::vector<std::string> targets, alternatives, vars;
  unsigned seeds = 3, generations = 30, population = 16;
  bool force = false;
};

// `s` for a comment line: a control character (a line break in a path) shown as '?'.
std::string one_line(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s;
}

std::string percent(double r, bool sign = true) {
  char buf[32];
  std::snprintf(buf, sizeof buf, sign ? "%+.2f %%" : "%.2f %%", 100 * r);
  return buf;
}

std::string edits_text(const std::vector<std::pair<std::string, std::string>>& set) {
  std::string s;
  for (const auto& [k, v] : set)
    s += (s.empty() ? "" : "; ") + k + " = " + v;
  return s.empty() ? "(none)" : s;
}

std::string params_text(const fit::AlternativeResult& a) {
  std::string s;
  for (std::size_t i = 0; i < a.parameters.size() && i < a.x.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", a.x[i]);
    s += (s.empty() ? "" : ", ") + a.parameters[i].key + " = " + buf;
  }
  return s.empty() ? "(none)" : s;
}

// Writes `text` to `path` through a temporary file beside it that no other file had: created
// with O_EXCL under a fresh name, so that nothing of the user's is ever written into (a fixed
// name such as NAME.tmp-ridelab could be a file of theirs), then renamed over `path`.
void write_new_then_rename(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  std::string tmpl =
      (p.parent_path() / ("." + p.filename().string().substr(0, 200) + ".tmp-ridelab-XXXXXX"))
          .string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  ::close(fd);
  try {
    report::write_file(tmpl, text);
    std::filesystem::rename(tmpl, p);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmpl, ec);
    throw;
  }
}

int run_fit_command(const FitArgs& a) {
  fit::FitSpec spec;
  try {
    spec.scenario_path = a.scenario;
    spec.system = a.system;
    spec.fit = fit::parse_cells(a.fit, a.system != "passive");
    spec.predict = fit::parse_cells(a.predict, a.system != "passive");
    for (const auto& t : a.targets) {
      if (t == "paper") continue;
      const auto eq = t.find('=');
      double v = 0;
      if (eq == std::string::npos || !parse_finite(trim_blanks(t.substr(eq + 1)), v))
        throw std::invalid_argument("--target '" + t + "': expected paper or CELL=VALUE");
      spec.targets[fit::parse_cell(t.substr(0, eq)).name()] = v;
    }
    // their names and edits are written into --write-best's one-line header comments
    for (const auto& [option, texts] :
         {std::pair{"--alternative", &a.alternatives}, std::pair{"--var", &a.vars}})
      for (const auto& t : *texts)
        if (std::any_of(t.begin(), t.end(),
                        [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
          throw std::invalid_argument(std::string(option) + " " + excerpt(t) +
                                      ": holds a control character (a line break, a tab); a "
                                      "name and its edits are one line of plain text");
    for (const auto& s : a.alternatives)
      spec.alternatives.push_back(fit::parse_alternative(s, as_option));
    for (const auto& v : a.vars)
      spec.parameters.push_back(fit::parse_parameter(v, as_option));
    spec.seeds = a.seeds;
    spec.generations = a.generations;
    spec.population = a.population;
    spec.spelling = as_option;
    // the predicted cells default to every other cell of the system's row
    if (a.predict.empty()) {
      for (const auto& c : fit::parse_cells("all", a.system != "passive"))
        if (std::find(spec.fit.begin(), spec.fit.end(), c) == spec.fit.end())
          spec.predict.push_back(c);
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  // every file the fit reads: never replaced by --out nor by --write-best
  const std::vector<std::string> inputs = fit::input_files(spec);
  // --write-best replaces only a fit ridelab wrote (its first line says so), never another file
  // nor an input, and is checked before the work
  if (!a.write_best.empty()) {
    std::error_code ec;
    const auto same = [&](const std::string& in) {
      return std::filesystem::equivalent(in, a.write_best, ec) ||
             std::filesystem::weakly_canonical(std::filesystem::absolute(in), ec) ==
                 std::filesystem::weakly_canonical(std::filesystem::absolute(a.write_best), ec);
    };
    for (const auto& in : inputs)
      if (same(in)) {
        std::cerr << "ridelab: error: --write-best " << a.write_best << " is the input " << in
                  << " of this fit; ridelab never replaces an input (choose another file)\n";
        return kExitBadInput;
      }
  }
  if (!a.write_best.empty()) {
    std::error_code ec;
    const auto st = std::filesystem::status(a.write_best, ec);
    if (std::filesystem::exists(st)) {
      std::ifstream in(a.write_best);
      std::string first;
      std::getline(in, first);
      if (!std::filesystem::is_regular_file(st) || first.rfind(kFitHeader, 0) != 0) {
        std::cerr << "ridelab: error: --write-best " << a.write_best
                  << " exists and is not a fit ridelab wrote; ridelab never replaces it (choose "
                     "another file)\n";
        return kExitBadInput;
      }
    }
  }
  // and its folder must exist and take a new file: found now, not after the whole fit (a file
  // inside --out is written into that folder, which OutputFolder checks and creates)
  const auto inside_out = [&] {
    if (a.out.empty()) return false;
    const auto rel = std::filesystem::absolute(a.write_best)
                         .lexically_normal()
                         .lexically_relative(std::filesystem::absolute(a.out).lexically_normal());
    return !rel.empty() && *rel.begin() != "..";
  };
  if (!a.write_best.empty() && !inside_out()) {
    const std::filesystem::path dir = std::filesystem::absolute(a.write_best).parent_path();
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec) || ::access(dir.c_str(), W_OK | X_OK) != 0) {
      std::cerr << "ridelab: error: --write-best " << a.write_best << ": "
                << (std::filesystem::is_directory(dir, ec) ? "cannot write into its folder "
                                                           : "there is no folder ")
                << dir.string() << " (create it first, or choose another path)\n";
      return kExitBadInput;
    }
  }
  std::unique_ptr<report::OutputFolder> folder;
  if (!a.out.empty())
    folder = std::make_unique<report::OutputFolder>(a.out, inputs, a.force, "fit", as_option);
  fit::FitResult r;
  try {
    r = fit::run_fit(spec, [&](std::size_t alt, unsigned seed) {
      if (isatty(2)) std::fprintf(stderr, "\rfit: alternative %zu, seed %u   ", alt + 1, seed);
    });
    if (isatty(2)) std::fprintf(stderr, "\r%40s\r", "");
  } catch (const std::invalid_argument& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::printf("ridelab fit: '%s' of %s against %s: %zu cell%s fitted, %zu predicted, %u seed%s\n",
              a.system.c_str(), a.scenario.c_str(),
              spec.targets.empty() ? "the paper" : "the given targets (the rest the paper's)",
              r.fitted_cells, r.fitted_cells == 1 ? "" : "s", spec.predict.size(), a.seeds,
              a.seeds == 1 ? "" : "s");
  std::printf("\n  %-3s %-40s %9s %12s %9s  %s\n", "", "alternative", "fit rms", "predict rms",
              "overall", "seeds");
  for (std::size_t i = 0; i < r.alternatives.size(); ++i) {
    const auto& alt = r.alternatives[i];
    char seeds[80];
    if (alt.parameters.empty())
      std::snprintf(seeds, sizeof seeds, "-");
    else
      std::snprintf(seeds, sizeof seeds, "%s (spread %.2g %% of the range)",
                    alt.unique ? "agree" : "DISAGREE", 100 * alt.spread);
    std::printf("  %-3s %-40s %9s %12s %9s  %s\n", i == r.best ? "*" : "", alt.name.c_str(),
                alt.failure.empty() ? percent(alt.fit_rms, false).c_str() : "failed",
                alt.failure.empty() ? percent(alt.predict_rms, false).c_str() : "failed",
                alt.failure.empty() ? percent(alt.overall_rms, false).c_str() : "failed", seeds);
    std::printf("      edits: %s; %zu free parameter%s: %s\n", edits_text(alt.set).c_str(),
                alt.parameters.size(), alt.parameters.size() == 1 ? "" : "s",
                params_text(alt).c_str());
    if (!alt.parameters.empty() && alt.parameters.size() >= r.fitted_cells)
      std::printf(
          "      note: as many free parameters as cells fitted (or more): this fit proves "
          "nothing by itself; read its predicted cells\n");
    if (!alt.at_bound.empty()) {
      std::string b;
      for (const auto& k : alt.at_bound)
        b += (b.empty() ? "" : ", ") + k;
      std::printf("      note: at a bound of its range: %s (the search space may be too small)\n",
                  b.c_str());
    }
    if (!alt.failure.empty()) std::printf("      failed: %s\n", alt.failure.c_str());
  }
  const auto& best = r.alternatives[r.best];
  std::printf(
      "\nthe best (*: the lowest rms over the fitted and predicted cells together), cell by "
      "cell (F: fitted, P: predicted, residual = (value - target) "
      "/ |target|):\n");
  for (const auto& c : best.cells)
    std::printf("  %s %-24s target %12.6g  value %12.6g  residual %s\n", c.fitted ? "F" : "P",
                c.cell.name().c_str(), c.target, c.value, percent(c.residual).c_str());
  if (folder) {
    std::string cells = "alternative,cell,fitted,target,value,residual\n";
    std::string alts =
        "alternative,edits,parameters,fit_rms,predict_rms,seed_spread,seeds_agree,"
        "runs,failure\n";
    nlohmann::json j;
    j["scenario"] = a.scenario;
    j["system"] = a.system;
    j["fitted_cells"] = r.fitted_cells;
    j["best"] = best.name;
    for (const auto& alt : r.alternatives) {
      nlohmann::json ja;
      ja["name"] = alt.name;
      ja["edits"] = nlohmann::json::object();
      for (const auto& [k, v] : alt.set)
        ja["edits"][k] = v;
      ja["parameters"] = nlohmann::json::object();
      for (std::size_t i = 0; i < alt.parameters.size() && i < alt.x.size(); ++i)
        ja["parameters"][alt.parameters[i].key] = alt.x[i];
      ja["free_parameters"] = alt.parameters.size();
      ja["fit_rms"] = alt.fit_rms;
      ja["predict_rms"] = alt.predict_rms;
      ja["overall_rms"] = alt.overall_rms;
      ja["seed_spread"] = alt.spread;
      ja["seeds_agree"] = alt.unique;
      ja["seeds"] = alt.seeds;
      ja["seed_objective"] = alt.seed_objective;
      ja["failure"] = alt.failure;
      ja["at_bound"] = alt.at_bound;
      for (const auto& c : alt.cells) {
        ja["cells"].push_back({{"cell", c.cell.name()},
                               {"fitted", c.fitted},
                               {"target", c.target},
                               {"value", c.value},
                               {"residual", c.residual}});
        cells += csv_field(alt.name) + "," + c.cell.name() + "," + (c.fitted ? "1" : "0") + "," +
                 report::csv_number(c.target) + "," + report::csv_number(c.value) + "," +
                 report::csv_number(c.residual) + "\n";
      }
      alts += csv_field(alt.name) + "," + csv_field(edits_text(alt.set)) + "," +
              csv_field(params_text(alt)) + "," + report::csv_number(alt.fit_rms) + "," +
              report::csv_number(alt.predict_rms) + "," + report::csv_number(alt.spread) + "," +
              (alt.unique ? "1" : "0") + "," + std::to_string(alt.runs) + "," +
              csv_field(alt.failure) + "\n";
      j["alternatives"].push_back(ja);
    }
    report::write_file(folder->path() + "/cells.csv", cells);
    report::write_file(folder->path() + "/alternatives.csv", alts);
    report::write_file(folder->path() + "/fit.json", j.dump(2) + "\n");
  }
  if (!a.write_best.empty()) {
    // its own name, output folder and a description that says it is a fit, and of what
    const auto named = [&](std::vector<scenario::Override> o) {
      // a scenario's name is a plain file name: "my fit.toml" is named my_fit
      const std::string stem =
          plain_file_name(std::filesystem::path(a.write_best).stem().string(), "fit");
      std::string d = "fit of " + a.system + ": " + best.name + " (" + params_text(best) +
                      "); not the paper's stated model";
      std::string q;
      for (const char c : d)
        q += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
      o.push_back({"name", "\"" + stem + "\""});
      o.push_back({"description", "\"" + q + "\""});
      o.push_back({"output.dir", "\"out/" + stem + "\""});
      return o;
    };
    // the best configuration as a scenario: a fit, labelled as one
    const std::string head =
        std::string(kFitHeader) + " found this configuration of\n# " + one_line(a.scenario) +
        " closest to the paper's cells for '" + a.system + "'.\n# alternative: " + best.name +
        "; edits: " + edits_text(best.set) + "; parameters: " + params_text(best) + "\n# fit rms " +
        percent(best.fit_rms, false) + " over " + std::to_string(spec.fit.size()) +
        " cells; predicted rms " + percent(best.predict_rms, false) + " over " +
        std::to_string(spec.predict.size()) + " cells\n";
    const std::string text =
        head + scenario::scenario_text(
                   a.scenario, named(fit::overrides_of(spec, best)),
                   // the files it reads relative to where it is kept: it runs from any clone
                   std::filesystem::absolute(a.write_best).parent_path().string());
    // inside --out: written into the folder before its marker lists it, and moved in with it
    const std::string staged = folder ? folder->staged(a.write_best) : "";
    if (!staged.empty()) {
      std::filesystem::create_directories(std::filesystem::path(staged).parent_path());
      report::write_file(staged, text);
    } else {
      write_new_then_rename(a.write_best, text);
    }
  }
  if (folder) {
    if (const std::string w = folder->commit(); !w.empty())
      std::cerr << "ridelab: warning: " << w << "\n";
    std::printf("\nwrote %s/ (alternatives.csv, cells.csv, fit.json)\n", a.out.c_str());
  }
  if (!a.write_best.empty()) std::printf("wrote %s\n", a.write_best.c_str());
  return kExitOk;
}

}  // namespace

void add_fit_command(CLI::App& app, std::function<int()>& run) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* f = app.add_subcommand(
      "fit",
      "Forensics: search structural alternatives and free parameters for the configuration whose "
      "Table 2 (and 3) cells come closest to the paper's; every cell's residual, fitted and "
      "predicted, and whether several seeds agree (docs/reproduction.md)");
  f->add_option("scenario", a->scenario, "Scenario file (.toml)")->required();
  f->add_option("--system", a->system, "The controller whose row is fitted (passive, fuzzy, pid)")
      ->required();
  f->add_option("--target", a->targets,
                "paper (the default) or CELL=VALUE to fit another value; repeat");
  f->add_option("--fit", a->fit,
                "The cells to fit: SIGNAL.STAT,... (deflection.max, velocity.min, "
                "acceleration.width, deflection.reduction, ...) or all")
      ->required();
  f->add_option("--predict", a->predict,
                "The cells to predict, not fitted (default: the rest of the row)");
  f->add_option("--alternative", a->alternatives,
                "NAME:KEY=VALUE;KEY=VALUE: a structural alternative (scenario edits, "
                "measure.acceleration=exact|backward|central, measure.record_step_s=H); repeat; "
                "default: the scenario as stated");
  f->add_option("--var", a->vars, "KEY=LO:HI[:log]: a free parameter of every alternative; repeat");
  f->add_option("--seeds", a->seeds, "Seeds (independent searches) per alternative")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  f->add_option("--generations", a->generations, "Generations per search")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  f->add_option("--population", a->population, "Population per search")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  f->add_option("--out", a->out, "Output folder (alternatives.csv, cells.csv, fit.json)");
  f->add_option("--write-best", a->write_best,
                "Write the best configuration as a scenario file (it replaces only a fit written "
                "before, never another file)");
  add_force_flag(f, a->force);
  f->callback([&run, a] { run = [a] { return run_fit_command(*a); }; });
}

}  // namespace ridelab::cli
