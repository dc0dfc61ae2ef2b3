// `ridelab fis eval` and `ridelab fis show`.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "ridelab/cli/commands.hpp"
#include "ridelab/fuzzy/describe.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/figures.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/csv_columns.hpp"
#include "ridelab/text.hpp"

namespace ridelab::cli {
namespace {

using namespace ridelab::fuzzy;

struct EvalArgs {
  std::string fis_path;
  std::string input = "-";
  std::string centroid = "sampled";
  std::size_t points = 101;
  std::string out_of_range = "clamp";
};

// A row of finite numbers, whitespace or comma separated.
std::vector<double> parse_row(const std::string& line, const std::string& source,
                              std::size_t line_no) {
  std::vector<double> v;
  std::string_view bad;
  if (!split_numbers(line, v, bad))
    throw FisError(excerpt(bad) + " is not a finite number", source, line_no);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw FisError("value " + std::to_string(i + 1) + " ('" + format_number(v[i]) +
                         "') is not a finite number",
                     source, line_no);
  return v;
}

int run_eval(const EvalArgs& a) {
  EvalOptions opt;
  opt.mode = a.centroid == "exact" ? DefuzzMode::exact : DefuzzMode::sampled;
  opt.points = a.points;
  opt.out_of_range = a.out_of_range == "as-is" ? InputPolicy::as_is : InputPolicy::clamp;
  const Engine engine(read_fis_file(a.fis_path), opt);
  Workspace ws = engine.make_workspace();

  std::ifstream file;
  std::istream* in = &std::cin;
  const std::string source = a.input == "-" ? "<stdin>" : a.input;
  if (a.input != "-") {
    std::error_code ec;
    if (std::filesystem::is_directory(a.input, ec))
      throw FisError("is a directory, not a file of input rows", a.input);
    file.open(a.input, std::ios::binary);
    if (!file) throw FisError("cannot open the input file", a.input);
    in = &file;
  }
  const std::size_t n_in = engine.fis().inputs().size();
  const std::size_t n_out = engine.fis().outputs().size();
  std::vector<double> out(n_out);
  std::string text;  // printed only when every row is good: no half output on bad input
  std::string line;
  std::size_t line_no = 0;
  std::map<std::size_t, std::size_t> unfired;  // output -> rows with no rule fired
  std::size_t first_unfired_line = 0;
  // one output line per input line, so that rows stay aligned: a blank or comment line gives
  // an empty line
  for (;;) {
    const scenario::LineStatus st = scenario::read_text_line(*in, line);
    if (st == scenario::LineStatus::end) break;
    ++line_no;
    if (st == scenario::LineStatus::too_long)
      throw FisError("the line is longer than " + std::to_string(scenario::kMaxCsvLineBytes) +
                         " bytes: not a file of input rows",
                     source, line_no);
    const auto first = line.find_first_not_of(" \t,");
    if (first == std::string::npos || line[first] == '#') {
      text += '\n';
      continue;
    }
    const auto row = parse_row(line, source, line_no);
    if (row.size() != n_in)
      throw FisError("expected " + std::to_string(n_in) + " value" + (n_in == 1 ? "" : "s") +
                         " (one per FIS input), got " + std::to_string(row.size()),
                     source, line_no);
    engine.evaluate(row, out, ws);
    for (std::size_t j = 0; j < n_out; ++j) {
      if (ws.statuses()[j] == Status::no_rule_fired) {
        if (unfired.empty()) first_unfired_line = line_no;
        ++unfired[j];
      }
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", out[j]);
      if (j) text += ' ';
      text += buf;
    }
    text += '\n';
  }
  if (in->bad()) throw FisError("read error", source);
  std::fwrite(text.data(), 1, text.size(), stdout);
  for (const auto& [j, count] : unfired)
    std::cerr << "ridelab: note: no rule fired for output '" << engine.fis().outputs()[j].name
              << "' on " << count << " row" << (count == 1 ? "" : "s") << " (first: " << source
              << ":" << first_unfired_line
              << "); the output there is the midpoint of its range, as in MATLAB\n";
  return kExitOk;
}

}  // namespace

void add_fis_commands(CLI::App& app, std::function<int()>& run) {
  CLI::App* fis = app.add_subcommand("fis", "Fuzzy inference systems (MATLAB .fis files)");
  fis->require_subcommand(1);

  auto eval_args = std::make_shared<EvalArgs>();
  CLI::App* eval = fis->add_subcommand(
      "eval",
      "Evaluate a FIS for rows of inputs (one value per FIS input, whitespace or comma "
      "separated); prints one line per input line, one value per output (%.17g); a blank or "
      "comment (#) line gives an empty line, so that output line N answers input line N");
  eval->add_option("fis", eval_args->fis_path, "The .fis file")->required();
  eval->add_option("--input", eval_args->input, "File of input rows; '-' or absent = stdin");
  eval->add_option("--centroid", eval_args->centroid,
                   "Defuzzification mode: sampled (MATLAB, --points evenly spaced points) or "
                   "exact (true integrals)")
      ->check(CLI::IsMember({"sampled", "exact"}))
      ->capture_default_str();
  eval->add_option("--points", eval_args->points, "Sample points for --centroid sampled")
      ->check(CLI::Range(std::size_t{2}, kMaxPoints))
      ->capture_default_str();
  eval->add_option("--out-of-range", eval_args->out_of_range,
                   "Inputs outside a variable's range: clamp to the range (default) or as-is")
      ->check(CLI::IsMember({"clamp", "as-is"}))
      ->capture_default_str();
  eval->callback([&run, eval_args] { run = [eval_args] { return run_eval(*eval_args); }; });

  auto plot_path = std::make_shared<std::string>();
  auto plot_out = std::make_shared<std::string>("out/fis");
  CLI::App* plot = fis->add_subcommand(
      "plot",
      "Draw the membership functions of every variable (Fig. 2) and the control surfaces over "
      "each pair of inputs (Fig. 3), as SVG and PNG with their data and gnuplot scripts");
  plot->add_option("fis", *plot_path, "The .fis file")->required();
  plot->add_option("--out", *plot_out, "Output folder")->capture_default_str();
  auto plot_force = std::make_shared<bool>(false);
  add_force_flag(plot, *plot_force);
  plot->callback([&run, plot_path, plot_out, plot_force] {
    run = [plot_path, plot_out, plot_force] {
      const Engine engine(read_fis_file(*plot_path));
      report::OutputFolder folder(*plot_out, {*plot_path}, *plot_force, "fis plot");
      std::vector<report::Figure> figs =
          report::membership_figures(engine.fis(), folder.path(), "");
      for (auto& f : report::surface_figures(engine, folder.path(), ""))
        figs.push_back(f);
      throw_if_interrupted();  // all or nothing
      if (const std::string w = folder.commit(); !w.empty())
        std::cerr << "ridelab: warning: " << w << "\n";
      for (const auto& f : figs) {
        if (f.drawn) {
          std::cout << *plot_out << "/" << f.name << ".svg\n";
        } else {
          std::cerr << "ridelab: figure not drawn: " << f.name << ": " << f.missing_why << "\n";
        }
      }
      return kExitOk;
    };
  });

  auto show_path = std::make_shared<std::string>();
  CLI::App* show =
      fis->add_subcommand("show", "Print a FIS: variables, terms and the rules in words");
  show->add_option("fis", *show_path, "The .fis file")->required();
  show->callback([&run, show_path] {
    run = [show_path] {
      const std::string text = describe(read_fis_file(*show_path));
      std::fwrite(text.data(), 1, text.size(), stdout);
      return kExitOk;
    };
  });
}

}  // namespace ridelab::cli
