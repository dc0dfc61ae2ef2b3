// `ridelab fis view`: MATLAB's Rule Viewer and Surface Viewer for a .fis file, as one
// self-contained view.html computed by ridelab's engine in WebAssembly (viewer/page.hpp).
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/text.hpp"
#include "ridelab/viewer/page.hpp"

namespace ridelab::cli {
namespace {

struct ViewArgs {
  std::string fis, out, centroid = "sampled", out_of_range = "clamp";
  std::size_t points = 101;
  std::vector<double> at;
  bool force = false;
};

int run_view(const ViewArgs& a) {
  using namespace ridelab::fuzzy;
  if (!viewer::available()) {
    std::cerr << "ridelab: error: " << viewer::unavailable_reason() << "\n";
    return kExitBadInput;
  }
  EvalOptions opt;
  opt.mode = a.centroid == "exact" ? DefuzzMode::exact : DefuzzMode::sampled;
  opt.points = a.points;
  opt.out_of_range = a.out_of_range == "as-is" ? InputPolicy::as_is : InputPolicy::clamp;
  const Engine engine(read_fis_file(a.fis), opt);  // the checks `fis eval` makes, here first
  const Fis& f = engine.fis();
  if (!a.at.empty() && a.at.size() != f.inputs().size())
    throw FisError("--at: " + std::to_string(a.at.size()) + " value" +
                   (a.at.size() == 1 ? "" : "s") + " for " + std::to_string(f.inputs().size()) +
                   " inputs; give one per input, in order");
  for (double v : a.at)
    if (!std::isfinite(v)) throw FisError("--at: every value must be a finite number");
  const std::string stem = std::filesystem::path(a.fis).stem().string();
  const std::string out = a.out.empty() ? "out/" + stem + "-view" : a.out;
  report::OutputFolder folder(out, {a.fis}, a.force, "fis view");
  viewer::View v;
  v.id = "fis-view";
  v.title = f.name() + " (" + a.fis + ")";
  v.fis_text = write_fis(f);
  v.options = opt;
  v.start = a.at;
  report::write_file(folder.path() + "/view.html",
                     viewer::page({v}, "ridelab fis view: " + f.name()));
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
  view->add_option("fis", a->fis, "The .fis file")->required();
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
  view->callback([&run, a] { run = [a] { return run_view(*a); }; });
}

}  // namespace ridelab::cli
