// `ridelab fis eval`, `fis plot`, `fis show` and `fis codegen`.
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
#include "ridelab/codegen/codegen.hpp"
#include "ridelab/field_error.hpp"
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

struct CodegenArgs {
  std::string fis_path;
  std::string out;
  std::string name;
  std::string centroid = "sampled";
  std::size_t points = 101;
  std::string scalar = "double";
  std::string table;
  bool force = false;
};

// "N1,N2,..." of grid sizes
std::vector<std::size_t> parse_grid(const std::string& text) {
  std::vector<std::size_t> g;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    std::size_t v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc{} || end != item.data() + item.size() || v < 2 ||
        v > 100000000)
      throw FisError("--table: " + excerpt(item) +
                     " is not a grid size (an integer from 2 to 100000000); expected N1,N2,... "
                     "with one size per FIS input");
    g.push_back(v);
    at = comma + 1;
  }
  return g;
}

int run_codegen(const CodegenArgs& a) {
  codegen::CodegenOptions opt;
  opt.name = a.name;
  opt.centroid = a.centroid == "exact" ? DefuzzMode::exact : DefuzzMode::sampled;
  opt.points = a.points;
  opt.scalar = codegen::scalar_from_string(a.scalar);
  if (!a.table.empty()) opt.table = parse_grid(a.table);
  const Fis fis = read_fis_file(a.fis_path);
  // the folder is checked before the work, as every command's
  report::OutputFolder folder(a.out, {a.fis_path}, a.force, "fis codegen");
  const codegen::Generated g = codegen::generate(fis, opt, a.fis_path);
  throw_if_interrupted();
  report::write_file(folder.path() + "/" + g.prefix + ".h", g.header);
  report::write_file(folder.path() + "/" + g.prefix + ".c", g.source);
  if (const std::string w = folder.commit(); !w.empty())
    std::cerr << "ridelab: warning: " << w << "\n";
  std::cout << a.out << "/" << g.prefix << ".h\n" << a.out << "/" << g.prefix << ".c\n";
  const auto& acc = g.accuracy;
  std::cerr << "codegen: " << codegen::to_string(opt.scalar)
            << (opt.table.empty() ? "" : ", lookup table") << "; constant tables " << g.table_bytes
            << " bytes; worst path " << acc.worst_ops << " arithmetic operations\n";
  for (const auto& o : acc.outputs)
    if (o.bound_rel > 0.01)
      std::cerr << "ridelab: warning: output '" << o.name << "': the bound stated is "
                << shown_number(o.bound_rel)
                << " of its range: this variant is of little use for this FIS (a discontinuous "
                   "defuzzifier or operator, too few points, or a range the scalar barely "
                   "resolves; see the header and docs/codegen.md)\n";
  for (const auto& o : acc.outputs)
    std::cerr << "codegen: output '" << o.name << "': max error against the engine "
              << shown_number(o.max_abs) << " (" << shown_number(o.max_rel) << " of its range) on "
              << acc.checked() << " check inputs, bit-identical on " << o.identical
              << "; bound stated in the header " << shown_number(o.bound_rel) << " of the range\n";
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

  auto cg = std::make_shared<CodegenArgs>();
  CLI::App* gen = fis->add_subcommand(
      "codegen",
      "Write dependency-free C99 for a FIS (DIR/PREFIX.h and DIR/PREFIX.c): double, float or "
      "integer-only q15/q31, the inference itself or a lookup table; the header states the "
      "error against the engine measured before writing (docs/codegen.md)");
  gen->add_option("fis", cg->fis_path, "The .fis file")->required();
  gen->add_option("--out", cg->out, "Output folder")->required();
  gen->add_option("--name", cg->name,
                  "C prefix of the files and the function (default: the FIS name, made a C "
                  "identifier)");
  gen->add_option("--centroid", cg->centroid,
                  "Defuzzification mode: sampled (MATLAB, --points) or exact (closed-form, "
                  "floating point and piecewise-linear output sets only)")
      ->check(CLI::IsMember({"sampled", "exact"}))
      ->capture_default_str();
  gen->add_option("--points", cg->points, "Sample points for --centroid sampled")
      ->check(CLI::Range(std::size_t{2}, kMaxPoints))
      ->capture_default_str();
  gen->add_option("--scalar", cg->scalar, "Number type: double, float, q15 or q31")
      ->check(CLI::IsMember({"double", "float", "q15", "q31"}))
      ->capture_default_str();
  gen->add_option("--table", cg->table,
                  "A lookup table instead: grid points per input, N1,N2,... (multilinear "
                  "interpolation; its measured error and size are printed)");
  add_force_flag(gen, cg->force);
  gen->callback([&run, cg] { run = [cg] { return run_codegen(*cg); }; });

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
