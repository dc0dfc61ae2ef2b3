// `ridelab fis eval`, `fis plot`, `fis show` and `fis codegen`.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/row_sink.hpp"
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
#include "ridelab/scenario/lqr_fis.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/scenario.hpp"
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
  bool rules = false;
  std::string format = "text";
};

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// `fis eval --rules`: per rule its firing strength (weight included) and, for a Mamdani FIS,
// the height of its implied consequent per output: implication(strength, the clause's peak).
struct RuleView {
  const Engine& engine;
  std::vector<std::vector<double>>
      peak;  // [rule][output]: the consequent clause's maximum; NaN: none
  std::string text, csv;
  nlohmann::json json = nlohmann::json::array();
  std::size_t row = 0;

  explicit RuleView(const Engine& e) : engine(e) {
    const Fis& fis = e.fis();
    for (const auto& rule : fis.rules()) {
      std::vector<double> p;
      for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
        const Clause& c = rule.consequents[j];
        if (!c.used() || fis.type() != FisType::mamdani) {
          p.push_back(std::numeric_limits<double>::quiet_NaN());
          continue;
        }
        const auto& v = fis.outputs()[j];
        const Term& t = v.terms[static_cast<std::size_t>(c.term)];
        double top = 0;
        auto at = [&](double y) {
          top = std::max(top, clause_degree(membership(t, y), c.negated, c.hedge_code));
        };
        for (int k = 0; k <= 2000; ++k)  // the clause on a fine grid, and at its parameters
          at(v.min + (v.max - v.min) * k / 2000.0);
        for (double y : t.params)
          if (y >= v.min && y <= v.max) at(y);
        p.push_back(top);
      }
      peak.push_back(std::move(p));
    }
  }

  void add(const std::vector<double>& in, const std::vector<double>& out, const Workspace& ws,
           std::size_t line, const std::string& format) {
    const Fis& fis = engine.fis();
    ++row;
    const auto w = ws.rule_strengths();
    const bool mamdani = fis.type() == FisType::mamdani;
    auto height = [&](std::size_t r, std::size_t j) {
      const double p = peak[r][j];
      return std::isnan(p) ? p : apply(fis.implication(), w[r], p);
    };
    if (format == "csv") {
      if (row == 1) {
        csv += "row,line,rule,strength";
        if (mamdani)
          for (const auto& v : fis.outputs())
            csv += "," + csv_field("height:" + v.name);
        csv += "\n";
      }
      for (std::size_t r = 0; r < w.size(); ++r) {
        csv += std::to_string(row) + "," + std::to_string(line) + "," + std::to_string(r + 1) +
               "," + g17(w[r]);
        if (mamdani)
          for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
            const double h = height(r, j);
            csv += "," + (std::isnan(h) ? std::string() : g17(h));
          }
        csv += "\n";
      }
    } else if (format == "json") {
      nlohmann::json rules = nlohmann::json::array();
      for (std::size_t r = 0; r < w.size(); ++r) {
        nlohmann::json o = {{"rule", r + 1}, {"strength", w[r]}, {"text", rule_text(fis, r)}};
        if (mamdani) {
          nlohmann::json hs = nlohmann::json::object();
          for (std::size_t j = 0; j < fis.outputs().size(); ++j)
            if (!std::isnan(height(r, j))) hs[fis.outputs()[j].name] = height(r, j);
          o["heights"] = hs;
        }
        rules.push_back(o);
      }
      nlohmann::json ins = nlohmann::json::object(), outs = nlohmann::json::object();
      for (std::size_t i = 0; i < in.size(); ++i)
        ins[fis.inputs()[i].name] = in[i];
      for (std::size_t j = 0; j < out.size(); ++j)
        outs[fis.outputs()[j].name] = out[j];
      json.push_back(
          {{"row", row}, {"line", line}, {"inputs", ins}, {"outputs", outs}, {"rules", rules}});
    } else {
      // a table a person reads: the row, then one line per rule, fired rules marked
      text += "row " + std::to_string(row) + " (line " + std::to_string(line) + "):";
      for (std::size_t i = 0; i < in.size(); ++i)
        text += " " + fis.inputs()[i].name + " = " + shown_number(in[i]) +
                (i + 1 < in.size() ? "," : "");
      text += "  ->";
      for (std::size_t j = 0; j < out.size(); ++j)
        text += " " + fis.outputs()[j].name + " = " + shown_number(out[j]) +
                (j + 1 < out.size() ? "," : "");
      text += "\n";
      char head[160];
      std::snprintf(head, sizeof head, "  %5s  %9s", "rule", "strength");
      text += head;
      if (mamdani)
        for (const auto& v : fis.outputs()) {
          std::snprintf(head, sizeof head, "  %12.12s", ("height:" + v.name).c_str());
          text += head;
        }
      text += "  if ... then ...\n";
      std::size_t fired = 0;
      for (std::size_t r = 0; r < w.size(); ++r) {
        char cell[64];
        std::snprintf(cell, sizeof cell, "%s %4zu  %9.4f", w[r] > 0 ? "*" : " ", r + 1, w[r]);
        text += " ";
        text += cell;
        if (mamdani)
          for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
            const double h = height(r, j);
            if (std::isnan(h))
              std::snprintf(cell, sizeof cell, "  %12s", "-");
            else
              std::snprintf(cell, sizeof cell, "  %12.4f", h);
            text += cell;
          }
        text += "  " + rule_text(fis, r) + "\n";
        fired += w[r] > 0;
      }
      text +=
          "  " + std::to_string(fired) + " of " + std::to_string(w.size()) + " rules fired (*)\n\n";
    }
  }

  std::string result(const std::string& format) const {
    if (format == "csv") return csv;
    if (format == "json") return json.dump(2) + "\n";
    return text;
  }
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
      throw FisError("value " + std::to_string(i + 1) + " ('" + shortest_number(v[i]) +
                         "') is not a finite number",
                     source, line_no);
  return v;
}

int run_eval(const EvalArgs& a) {
  EvalOptions opt;
  opt.mode = a.centroid == "exact" ? DefuzzMode::exact : DefuzzMode::sampled;
  opt.points = a.points;
  opt.out_of_range = a.out_of_range == "as-is" ? InputPolicy::as_is : InputPolicy::clamp;
  if (a.format != "text" && !a.rules)
    throw FisError("--format " + a.format + " is the form of the --rules table: add --rules");
  const Engine engine(read_fis_file(a.fis_path), opt);
  Workspace ws = engine.make_workspace();
  std::optional<RuleView> view;
  if (a.rules) view.emplace(engine);

  // Ctrl-C while a read waits on a terminal or a pipe: the read returns, the loop ends and the
  // check after it stops the command (nothing is printed of a half-read input)
  interrupt_blocking_reads();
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
    throw_if_interrupted();
    const scenario::LineStatus st = scenario::read_text_line(*in, line);
    if (st == scenario::LineStatus::end) break;
    ++line_no;
    if (st == scenario::LineStatus::too_long)
      throw FisError("the line is longer than " + std::to_string(scenario::kMaxCsvLineBytes) +
                         " bytes: not a file of input rows",
                     source, line_no);
    const auto first = line.find_first_not_of(" \t,");
    if (first == std::string::npos || line[first] == '#') {
      if (!view) text += '\n';
      continue;
    }
    const auto row = parse_row(line, source, line_no);
    if (row.size() != n_in)
      throw FisError("expected " + std::to_string(n_in) + " value" + (n_in == 1 ? "" : "s") +
                         " (one per FIS input), got " + std::to_string(row.size()),
                     source, line_no);
    engine.evaluate(row, out, ws);
    if (view) view->add(row, out, ws, line_no, a.format);
    for (std::size_t j = 0; j < n_out; ++j) {
      if (ws.statuses()[j] == Status::no_rule_fired) {
        if (unfired.empty()) first_unfired_line = line_no;
        ++unfired[j];
      }
      if (view) continue;
      if (j) text += ' ';
      text += g17(out[j]);
    }
    if (!view) text += '\n';
  }
  throw_if_interrupted();
  if (in->bad()) throw FisError("read error", source);
  if (view) text = view->result(a.format);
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
        v > 10000000)
      throw FisError("--table: " + excerpt(item) +
                     " is not a grid size (an integer from 2 to 10000000); expected N1,N2,... "
                     "with one size per FIS input");
    g.push_back(v);
    at = comma + 1;
  }
  return g;
}

struct FromLqrArgs {
  std::string scenario, controller, out;
  double sigmas = 6;
  bool force = false;
};

int run_from_lqr(const FromLqrArgs& a) {
  if (!(a.sigmas >= 1e-3 && a.sigmas <= 1e3))
    throw FisError("--range-sigmas: expected a number from 0.001 to 1000, got " +
                   shown_number(a.sigmas));
  std::optional<scenario::Scenario> read;
  try {
    read.emplace(scenario::read_scenario(a.scenario));
  } catch (const scenario::ScenarioError& e) {
    // the scenario is read whole: a twin whose .fis is missing or stale stops it too
    if (e.field().rfind("controllers[", 0) != 0) throw;
    throw scenario::ScenarioError(
        e.file(), e.line(), e.field(),
        e.message() +
            " (fis from-lqr reads the whole scenario: to write the FIS a controller of it reads, "
            "leave that controller out until the FIS is written)",
        e.overridden());
  }
  const scenario::Scenario& sc = *read;
  std::optional<Fis> fis;
  try {
    fis.emplace(scenario::lqr_as_fis(sc, a.controller, a.sigmas));
  } catch (const std::invalid_argument& e) {
    throw FisError("--controller " + excerpt(a.controller) + ": " + e.what());
  }
  std::unique_ptr<RowSink> made;
  try {
    made = std::make_unique<RowSink>(a.out, a.force, scenario::input_files(sc));
  } catch (const std::runtime_error& e) {
    std::cerr << "ridelab: error: --out: " << e.what() << "\n";
    return kExitBadInput;
  }
  RowSink& sink = *made;
  sink.write(write_fis(*fis));
  throw_if_interrupted();
  sink.commit();
  if (!a.out.empty()) {
    // the scenario reads a .fis relative to its own folder
    std::error_code ec;
    const auto from_scenario =
        std::filesystem::relative(std::filesystem::absolute(a.out, ec),
                                  std::filesystem::absolute(a.scenario, ec).parent_path(), ec);
    const std::string fis_key = ec || from_scenario.empty() ? a.out : from_scenario.string();
    std::cerr << "wrote " << a.out << " (" << fis->inputs().size() << " design states of '"
              << a.controller << "'); in the scenario, use it as\n  [[controllers]]\n  name = \""
              << a.controller << "-fis\"\n  kind = \"fuzzy\"\n  fis = \"" << fis_key
              << "\"\n  states_from = \"" << a.controller << "\"\n  out_of_range = \"as-is\"\n";
  }
  return kExitOk;
}

int run_codegen(const CodegenArgs& a) {
  codegen::CodegenOptions opt;
  opt.name = a.name;
  opt.centroid = a.centroid == "exact" ? DefuzzMode::exact : DefuzzMode::sampled;
  opt.points = a.points;
  opt.scalar = codegen::scalar_from_string(a.scalar, as_option);
  opt.spelling = as_option;
  if (!a.table.empty()) opt.table = parse_grid(a.table);
  const Fis fis = read_fis_file(a.fis_path);
  // the folder is checked before the work, as every command's
  report::OutputFolder folder(a.out, {a.fis_path}, a.force, "fis codegen", as_option);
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

  add_fis_view_command(fis, run);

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
  eval->add_flag("--rules", eval_args->rules,
                 "Per input row, each rule's firing strength (weight included) and, for a "
                 "Mamdani FIS, the height of its implied consequent per output (MATLAB's rule "
                 "viewer, as a table); fired rules are marked *");
  eval->add_option("--format", eval_args->format,
                   "The --rules table as text (for a person), csv or json")
      ->check(CLI::IsMember({"text", "csv", "json"}))
      ->capture_default_str();
  eval->callback([&run, eval_args] { run = [eval_args] { return run_eval(*eval_args); }; });

  struct PlotArgs {
    std::string fis, out, controller, scenario;
    std::vector<std::string> outputs, holds;
    int grid = 41;
    bool force = false;
  };
  auto pa = std::make_shared<PlotArgs>();
  CLI::App* plot = fis->add_subcommand(
      "plot",
      "Draw the membership functions of every variable (Fig. 2) and the control surfaces of "
      "each output over each pair of inputs (Fig. 3), as SVG and PNG with their data and "
      "gnuplot scripts; prints every file it wrote");
  plot->add_option("fis", pa->fis, "The .fis file (not needed with --controller)");
  plot->add_option("--controller", pa->controller,
                   "The fuzzy, blend, fuzzy_c or fuzzy_pid controller of --scenario: its FIS "
                   "(mf_warp applied) drawn in physical units through its input and output "
                   "scaling");
  plot->add_option("--scenario", pa->scenario, "The scenario of --controller");
  plot->add_option("--out", pa->out,
                   "Output folder (default: out/<FIS name>, with --controller "
                   "out/<scenario name>-<controller>; any character but letters, digits, '-', "
                   "'_' and '.' as '_')");
  plot->add_option("--output", pa->outputs,
                   "The output whose surfaces to draw (repeat for several; default: every one)");
  plot->add_option("--hold", pa->holds,
                   "NAME=VALUE: the value an input not on a surface's axes is held at (repeat "
                   "for several; default: the middle of its range)");
  plot->add_option("--grid", pa->grid, "Points per axis of a surface")
      ->check(CLI::Range(2, 1001))
      ->capture_default_str();
  add_force_flag(plot, pa->force);
  plot->callback([&run, pa] {
    run = [pa] {
      // a controller's FIS (its warps applied, its own evaluation options) with its axes in
      // physical units, or a .fis file in its own
      std::optional<Fis> plotted;
      EvalOptions options;
      report::VariableAxes axes;
      std::vector<std::string> inputs = {pa->fis};
      std::string stem;  // the default folder's name
      if (!pa->controller.empty() || !pa->scenario.empty()) {
        if (pa->controller.empty() || pa->scenario.empty())
          throw FisError(
              "--controller and --scenario go together: the controller NAME of the "
              "scenario FILE");
        // as fis view: the controller's FIS comes from its scenario, a FILE would be ignored
        if (!pa->fis.empty())
          throw FisError(
              "give a .fis FILE or --controller NAME --scenario S, not both: the "
              "controller's FIS is the one its scenario names (" +
              excerpt(pa->fis) + " would be ignored)");
        const scenario::Scenario sc = scenario::read_scenario(pa->scenario);
        try {
          const scenario::ControllerSpec& c = scenario::controller_named(sc, pa->controller);
          scenario::ControllerFis cf = scenario::controller_fis(c);
          plotted.emplace(std::move(cf.fis));
          options = cf.eval;
          axes = report::controller_axes(c, *plotted);
        } catch (const std::invalid_argument& e) {
          throw FisError("--controller " + excerpt(pa->controller) + ": " + e.what());
        }
        inputs = scenario::input_files(sc);
        stem = sc.name + "-" + pa->controller;
      } else {
        if (pa->fis.empty())
          throw FisError("a .fis file is needed (or --controller and --scenario)");
        plotted.emplace(read_fis_file(pa->fis));
        stem = plotted->name();
      }
      // one folder per FIS by default: two plots never replace each other's
      const std::string out =
          !pa->out.empty()
              ? pa->out
              : "out/" + plain_file_name(
                             stem, plain_file_name(std::filesystem::path(pa->fis).stem().string(),
                                                   "fis"));
      const Engine engine(*plotted, options);
      const Fis& f = engine.fis();
      report::SurfaceOptions so;
      so.grid = pa->grid;
      so.axes = axes;
      auto names = [](const std::vector<Variable>& vs) {
        std::string n;
        for (const auto& v : vs)
          n += (n.empty() ? "'" : ", '") + v.name + "'";
        return n;
      };
      // the variable of that name, or vs.size()
      auto index_of = [](const std::vector<Variable>& vs, const std::string& name) {
        std::size_t k = 0;
        while (k < vs.size() && vs[k].name != name)
          ++k;
        return k;
      };
      for (const auto& name : pa->outputs) {
        const std::size_t j = index_of(f.outputs(), name);
        if (j == f.outputs().size())
          throw FisError("--output " + excerpt(name) + ": no such output; the FIS has " +
                         names(f.outputs()));
        so.outputs.push_back(j);
      }
      for (const auto& h : pa->holds) {
        const auto eq = h.find('=');
        const std::string name = h.substr(0, eq == std::string::npos ? h.size() : eq);
        const std::size_t i = index_of(f.inputs(), name);
        if (eq == std::string::npos || i == f.inputs().size())
          throw FisError("--hold " + excerpt(h) + ": expected NAME=VALUE with NAME one of " +
                         names(f.inputs()));
        std::vector<double> v;
        std::string_view bad;
        const auto& var = f.inputs()[i];
        if (!split_numbers(h.substr(eq + 1), v, bad) || v.size() != 1 || !std::isfinite(v[0]) ||
            v[0] < var.min || v[0] > var.max)
          throw FisError("--hold " + excerpt(h) + ": the value must be a number in the range of '" +
                         var.name + "', " + shown_number(var.min) + " to " + shown_number(var.max));
        so.hold.emplace_back(i, v[0]);
      }
      report::OutputFolder folder(out, inputs, pa->force, "fis plot", as_option);
      std::vector<report::Figure> figs = report::membership_figures(f, folder.path(), "", axes);
      for (auto& fig : report::surface_figures(engine, folder.path(), "", so))
        figs.push_back(fig);
      throw_if_interrupted();  // all or nothing
      // every file written, in order (the marker aside)
      std::vector<std::string> files;
      for (const auto& e : std::filesystem::directory_iterator(folder.path()))
        if (e.path().filename().string().rfind(".ridelab", 0) != 0)  // ridelab's own markers
          files.push_back(e.path().filename().string());
      std::sort(files.begin(), files.end());
      if (const std::string w = folder.commit(); !w.empty())
        std::cerr << "ridelab: warning: " << w << "\n";
      for (const auto& name : files)
        std::cout << out << "/" << name << "\n";
      // one line, not one per figure
      if (const std::string missing = report::missing_figures_line(figs); !missing.empty())
        std::cerr << "ridelab: " << missing << "\n";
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

  auto fl = std::make_shared<FromLqrArgs>();
  CLI::App* from_lqr = fis->add_subcommand(
      "from-lqr",
      "Write a FIS that reproduces a scenario's lqr controller: one rule of a first-order Sugeno "
      "system over the LQR's design states, for a fuzzy controller with states_from = NAME and "
      "out_of_range = \"as-is\" to start from (bit for bit the LQR's force; "
      "docs/fuzzy-control.md)");
  from_lqr->add_option("scenario", fl->scenario, "The scenario file")->required();
  from_lqr->add_option("--controller", fl->controller, "The lqr controller's name")->required();
  from_lqr->add_option("--out", fl->out,
                       "The .fis file to write (default: stdout); an existing file is not "
                       "replaced");
  from_lqr
      ->add_option("--range-sigmas", fl->sigmas,
                   "Each variable's range: this many RMS values of it each side, from the exact "
                   "closed loop on the road the design assumes")
      ->check(CLI::Range(1e-3, 1e3))
      ->capture_default_str();
  from_lqr->add_flag("--force", fl->force, "With --out: replace an existing regular file");
  from_lqr->callback([&run, fl] { run = [fl] { return run_from_lqr(*fl); }; });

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
