// `ridelab road iso8608` and `ridelab analyze`.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ridelab/cli/commands.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/road/iso8608.hpp"
#include "ridelab/scenario/csv_columns.hpp"

namespace ridelab::cli {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

int print_iso8608(const road::Iso8608Spec& spec) {
  try {
    spec.validate();
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();  // "road.step_m must ..." -> "--step-m must ..."
    if (msg.rfind("road.", 0) == 0) {
      std::string opt = msg.substr(5, msg.find(' ') - 5);
      for (char& c : opt)
        if (c == '_') c = '-';
      msg = "--" + opt + msg.substr(msg.find(' '));
    }
    std::cerr << "ridelab: error: " << msg << "\n";
    return kExitBadInput;
  }
  const road::Iso8608Profile profile(spec);
  std::string out = "x_m,height_m\n";
  const auto rows = static_cast<std::size_t>(std::floor(spec.length_m / spec.step_m + 1e-9));
  for (std::size_t k = 0; k <= rows; ++k) {
    const double x = static_cast<double>(k) * spec.step_m;
    double h = 0, slope = 0;
    profile.at(x, h, slope);
    out += report::csv_number(x) + "," + report::csv_number(h) + "\n";
  }
  std::cout << out;
  return std::cout.good() ? kExitOk : kExitInternal;
}

int analyze(const std::string& path, const std::string& column) {
  const auto csv = scenario::read_columns(path, {"t_s", column});
  const auto& t = csv.values[0];
  const auto& a = csv.values[1];
  const auto fail = [&](std::size_t line, const std::string& msg) {
    std::cerr << "ridelab: error: " << path << ":" << (line ? std::to_string(line) + ":" : "")
              << " " << msg << "\n";
    return kExitBadInput;
  };
  if (t.size() < 8) return fail(0, std::to_string(t.size()) + " rows; at least 8 are needed");
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::fabs(a[i]) > metrics::kMaxAcceleration_m_s2)
      return fail(csv.lines[i], column + ": " + num(a[i]) +
                                    " m/s^2 is beyond the physical bound of " +
                                    num(metrics::kMaxAcceleration_m_s2) +
                                    " m/s^2 (a sensor fault, or not in m/s^2?)");
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double d = t[i] - t[i - 1];
    if (!(d > 0) || !std::isfinite(dt) || std::fabs(d - dt) > 0.01 * dt)
      return fail(csv.lines[i], "t_s must increase in equal steps (within 1%); from line " +
                                    std::to_string(csv.lines[i - 1]) + " it steps by " + num(d) +
                                    " s against " + num(dt) +
                                    " s on average: resample the log first");
  }
  const double fs = 1.0 / dt;
  if (!(fs > metrics::kWkMinSampleRate_hz && fs <= metrics::kWkMaxSampleRate_hz))
    return fail(0, "t_s: the samples are " + num(dt) + " s apart (" + num(fs) +
                       " Hz); the Wk weighting needs a sample rate above " +
                       num(metrics::kWkMinSampleRate_hz) + " Hz and at most " +
                       num(metrics::kWkMaxSampleRate_hz) + " Hz");
  const auto m = metrics::acceleration_metrics(a, fs);
  nlohmann::json j;
  j["file"] = path;
  j["column"] = column;
  j["samples"] = a.size();
  j["sample_rate_hz"] = fs;
  j["duration_s"] = t.back() - t.front();
  j["iso2631_aw_m_s2"] = m.aw;
  j["vdv_m_s1_75"] = m.vdv;
  j["rms_m_s2"] = m.rms;
  j["peak_m_s2"] = m.peak;
  j["crest_factor"] = m.crest_factor;
  j["weighted_peak_m_s2"] = m.weighted_peak;
  j["weighted_crest_factor"] = m.weighted_crest_factor;
  j["comfort"] = m.comfort;
  if (m.weighted_crest_factor > 9)
    j["note"] = "weighted crest factor above 9: ISO 2631-1 asks for the VDV, not a_w";
  if (!m.band_limited)
    j["band_limit_note"] = "sampled at or below 250 Hz: the Wk 100 Hz band limit is left out";
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return kExitOk;
}

}  // namespace

void add_road_commands(CLI::App& app, std::function<int()>& run) {
  CLI::App* road = app.add_subcommand("road", "Generate road profiles");
  road->require_subcommand(1);
  auto spec = std::make_shared<road::Iso8608Spec>();
  auto cls = std::make_shared<std::string>("C");
  CLI::App* iso = road->add_subcommand(
      "iso8608",
      "A random ISO 8608 road profile of class A-H (Gd(n) = Gd(0.1) (n/0.1)^-2, sum of "
      "sinusoids from a seed) as CSV x_m,height_m on stdout");
  iso->add_option("--class", *cls, "Road class A ... H")->capture_default_str();
  iso->add_option("--length-m", spec->length_m, "Length [m]")->capture_default_str();
  iso->add_option("--step-m", spec->step_m, "Step between rows [m]")->capture_default_str();
  iso->add_option("--seed", spec->seed, "Seed of the random phases")->capture_default_str();
  iso->add_option("--n-min", spec->n_min, "Lowest spatial frequency [cycle/m]")
      ->capture_default_str();
  iso->add_option("--n-max", spec->n_max, "Highest spatial frequency [cycle/m]")
      ->capture_default_str();
  iso->callback([&run, spec, cls] {
    run = [spec, cls] {
      if (cls->size() != 1 || (*cls)[0] < 'A' || (*cls)[0] > 'H') {
        std::cerr << "ridelab: error: --class: '" << *cls << "' is not one of A ... H\n";
        return kExitBadInput;
      }
      spec->road_class = (*cls)[0];
      return print_iso8608(*spec);
    };
  });

  auto file = std::make_shared<std::string>();
  auto column = std::make_shared<std::string>("body_accel_m_s2");
  CLI::App* an = app.add_subcommand(
      "analyze",
      "Acceleration metrics of a recorded trace (a t_s column and an acceleration column "
      "[m/s^2]): ISO 2631-1 a_w, VDV, RMS, peak, crest factor, comfort, as JSON");
  an->add_option("trace", *file, "CSV file with a header row")->required();
  an->add_option("--column", *column, "The acceleration column")->capture_default_str();
  an->callback([&run, file, column] { run = [file, column] { return analyze(*file, *column); }; });
}

}  // namespace ridelab::cli
