#include "ridelab/report/gnuplot.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ridelab/interrupt.hpp"
#include "ridelab/process.hpp"

namespace ridelab::report {
namespace fs = std::filesystem;

bool gnuplot_available() {
  return !find_on_path("gnuplot").empty();
}

std::string missing_figures_line(const std::vector<Figure>& figures) {
  std::vector<std::string> reasons;  // distinct reasons, in order
  std::vector<std::vector<std::string>> names;
  std::size_t missing = 0;
  for (const auto& f : figures) {
    if (f.drawn) continue;
    ++missing;
    // the reason without the figure's own file names, so that figures missing for the same
    // reason share it
    const std::string why = f.missing_reason.empty() ? f.missing_why : f.missing_reason;
    const auto it = std::find(reasons.begin(), reasons.end(), why);
    if (it == reasons.end()) {
      reasons.push_back(why);
      names.push_back({f.name});
    } else {
      names[static_cast<std::size_t>(it - reasons.begin())].push_back(f.name);
    }
  }
  if (missing == 0) return "";
  std::string line = "figures not drawn: " + std::to_string(missing) + " of " +
                     std::to_string(figures.size()) +
                     " (their .dat data and .gp scripts are written)";
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    const auto& n = names[i];
    line += (i ? "; " : ": ") + reasons[i] + " (" +
            (n.size() == 1 ? n.front()
             : n.size() == figures.size()
                 ? std::string("all")
                 : n.front() + " and " + std::to_string(n.size() - 1) + " more") +
            ")";
  }
  return line;
}

namespace {

// Set once gnuplot has run out of time: the figures after it are not tried (each would wait
// the whole bound again), and say why.
std::atomic<bool> g_gnuplot_stalled{false};

}  // namespace

namespace gnuplot {

std::string quote(const std::string& s) {
  std::string r = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    r += c;
  }
  return r + "\"";
}

std::string terminal_block(const std::string& name, const std::string& plot_body, int width,
                           int height) {
  // the body once per terminal (not `replot`, which repeats only the last plot of a multiplot)
  std::ostringstream gp;
  gp << "# ridelab figure: gnuplot " << name << ".gp writes " << name << ".svg and " << name
     << ".png from " << name << ".dat\n"
     << "set terminal svg size " << width << "," << height
     << " dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
     << "set output '" << name << ".svg'\n"
     << plot_body << "set terminal pngcairo size " << width << "," << height
     << " enhanced font 'Helvetica,11' background rgb 'white'\n"
     << "set output '" << name << ".png'\n"
     << plot_body;
  return gp.str();
}

std::string colour(std::size_t k) {
  // Tableau 10 without its grey: distinct on screen and in print, none too pale on white
  static const char* const colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                        "#8c564b", "#e377c2", "#bcbd22", "#17becf"};
  return colours[k % (sizeof colours / sizeof colours[0])];
}

Figure run(const fs::path& dir, Figure f, const std::string& script) {
  throw_if_interrupted();
  { std::ofstream(dir / (f.name + ".gp")) << script; }
  if (g_gnuplot_stalled.load()) {
    f.missing_reason = "not tried: gnuplot ran out of time on an earlier figure";
    f.missing_why = f.missing_reason + "; the data and the script are in " + f.name + ".dat and " +
                    f.name + ".gp";
    return f;
  }
  if (!report::gnuplot_available()) {
    f.missing_reason = "gnuplot is not installed (Debian: apt-get install gnuplot-nox)";
    f.missing_why = f.missing_reason + "; the data and the script are in " + f.name + ".dat and " +
                    f.name + ".gp";
    return f;
  }
  // bounded: a gnuplot that hangs or dies costs this figure, never the run (process.hpp)
  const ChildResult rc = run_child({"gnuplot", f.name + ".gp"}, dir.string(),
                                   (dir / (f.name + ".log")).string(), child_timeout_s());
  if (rc.outcome == ChildResult::Outcome::timed_out) g_gnuplot_stalled = true;
  std::error_code ec;
  const bool ok = rc.ok() && fs::file_size(dir / (f.name + ".svg"), ec) > 0 && !ec &&
                  fs::file_size(dir / (f.name + ".png"), ec) > 0 && !ec;
  if (ok) {
    f.drawn = true;
    fs::remove(dir / (f.name + ".log"), ec);
  } else {
    f.missing_why = "gnuplot failed on " + f.name + ".gp (" +
                    (rc.why.empty() ? std::string("no image written") : rc.why) + "; see " +
                    f.name + ".log)";
  }
  return f;
}

}  // namespace gnuplot
}  // namespace ridelab::report
