// `ridelab fis view`: MATLAB's Rule Viewer and Surface Viewer for a .fis file, as one
// self-contained view.html computed by ridelab's engine in WebAssembly (viewer/page.hpp).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "ridelab/cli/commands.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/text.hpp"
#include "ridelab/viewer/page.hpp"

namespace ridelab::cli {
namespace {

struct ViewArgs {
  std::string fis, out, centroid = "sampled", out_of_range = "clamp", controller, scenario;
  bool eval_options_given = false;
  std::size_t points = 101;
  std::vector<double> at;
  bool force = false;
};

int run_view(const ViewArgs& a) {
  using namespace ridelab::fuzzy;
  // the controller's FIS comes from its scenario: a FILE beside it would be ignored
  if (!a.fis.empty() && (!a.scenario.empty() || !a.controller.empty()))
    throw FisError(
        "give a .fis FILE or --controller NAME --scenario S, not both: the "
        "controller's FIS is the one its scenario names (" +
        excerpt(a.fis) + " would be ignored)");
  if (!viewer::available()) {
    std::cerr << "ridelab: error: " << viewer::unavailable_reason() << "\n";
    return kExitBadInput;
  }
  EvalOptions opt;
  opt.mode = a.centroid == "exact" ? DefuzzMode::exact : DefuzzMode::sampled;
  opt.points = a.points;
  opt.out_of_range = a.out_of_range == "as-is" ? InputPolicy::as_is : InputPolicy::clamp;
  viewer::View v;
  v.id = "fis-view";
  std::vector<std::string> inputs;  // what the view reads, for the output folder's rules
  std::string stem;
  std::optional<Fis> fis;
  if (!a.scenario.empty() || !a.controller.empty()) {
    // the FIS the controller evaluates, in physical units, with the controller's own options
    if (a.scenario.empty() || a.controller.empty())
      throw FisError(
          "--controller and --scenario go together: the controller NAME of the "
          "scenario FILE");
    if (a.eval_options_given)
      throw FisError(
          "--centroid, --points and --out-of-range are the controller's own with "
          "--controller (its [[controllers]] table sets them)");
    const scenario::Scenario sc = scenario::read_scenario(a.scenario);
    const scenario::ControllerSpec* c = nullptr;
    const scenario::PhysicalFis p = [&] {
      try {
        c = &scenario::controller_named(sc, a.controller);
        return scenario::physical_fis(*c);
      } catch (const std::invalid_argument& e) {
        throw FisError("--controller " + excerpt(a.controller) + ": " + e.what());
      }
    }();
    opt = p.eval;
    fis.emplace(p.fis);
    v.input_units = p.input_units;
    v.output_units = p.output_units;
    v.title = "controller '" + c->name + "' of " + a.scenario + ", in physical units";
    v.note = p.what;
    inputs = scenario::input_files(sc);
    if (!a.fis.empty()) inputs.push_back(a.fis);  // named, even if not read
    stem = sc.name + "-" + c->name;
  } else {
    if (a.fis.empty()) throw FisError("a .fis file is needed (or --controller and --scenario)");
    fis.emplace(read_fis_file(a.fis));
    v.title = fis->name() + " (" + a.fis + ")";
    inputs = {a.fis};
    stem = std::filesystem::path(a.fis).stem().string();
  }
  const Engine engine(*fis, opt);  // the checks `fis eval` makes, here first
  const Fis& f = engine.fis();
  if (!a.at.empty() && a.at.size() != f.inputs().size())
    throw FisError("--at: " + std::to_string(a.at.size()) + " value" +
                   (a.at.size() == 1 ? "" : "s") + " for " + std::to_string(f.inputs().size()) +
                   " inputs; give one per input, in order");
  for (double x : a.at)
    if (!std::isfinite(x)) throw FisError("--at: every value must be a finite number");
  const std::string out = a.out.empty() ? "out/" + stem + "-view" : a.out;
  report::OutputFolder folder(out, inputs, a.force, "fis view", as_option);
  v.fis_text = write_fis(f);
  v.options = opt;
  v.start = a.at;
  report::write_file(
      folder.path() + "/view.html",
      viewer::page({v}, "ridelab fis view: " + (a.controller.empty() ? f.name() : a.controller)));
  if (const std::string w = folder.commit(); !w.empty())
    std::cerr << "ridelab: warning: " << w << "\n";
  std::cout << out << "/view.html\n";
  return kExitOk;
}

}  // namespace

void add_fis_view_command(CLI::App* fis, std::function<int()>& run) {
  auto a = std::make_shared<ViewArgs>();
  CLI::App* view = fis->add_subcommand(
      "view",
      "MATLAB's Rule Viewer and Surface Viewer for a FIS in one self-contained page (view.html: "
      "sliders for the inputs, each rule's firing, the aggregated set and the crisp outputs, a "
      "rotatable surface), computed by ridelab's engine compiled to WebAssembly; no network");
  view->add_option("fis", a->fis, "The .fis file (or --controller and --scenario instead)");
  view->add_option("--controller", a->controller,
                   "The fuzzy, blend, fuzzy_c or fuzzy_pid controller of --scenario: its FIS in "
                   "physical units (mf_warp, input and output scaling folded in)");
  view->add_option("--scenario", a->scenario, "The scenario of --controller");
  view->add_option("--out", a->out, "Output folder (default: out/<fis name>-view)");
  view->add_option("--centroid", a->centroid, "As for fis eval: sampled or exact")
      ->check(CLI::IsMember({"sampled", "exact"}))
      ->capture_default_str();
  view->add_option("--points", a->points, "As for fis eval: points of --centroid sampled")
      ->check(CLI::Range(std::size_t{2}, fuzzy::kMaxPoints))
      ->capture_default_str();
  view->add_option("--out-of-range", a->out_of_range, "As for fis eval: clamp or as-is")
      ->check(CLI::IsMember({"clamp", "as-is"}))
      ->capture_default_str();
  view->add_option("--at", a->at,
                   "The sliders' first point, one value per input (default: the "
                   "middle of each range)")
      ->delimiter(',');
  add_force_flag(view, a->force);
  view->callback([&run, a, view] {
    a->eval_options_given =
        view->count("--centroid") + view->count("--points") + view->count("--out-of-range") > 0;
    run = [a] { return run_view(*a); };
  });
}

}  // namespace ridelab::cli
