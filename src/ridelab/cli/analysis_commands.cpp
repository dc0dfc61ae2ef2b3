// `ridelab modes` and `ridelab response`: the linear analysis of a scenario's vehicle.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/cli/row_sink.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/limits.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/transmissibility.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab::cli {
namespace {

int print_modes(const std::string& path) {
  std::cout << report::modes_json(scenario::read_scenario(path)).dump(2) << "\n";
  return kExitOk;
}

struct ResponseArgs {
  std::string scenario, output, controller, method, out;
  double from_hz = 0.5, to_hz = 50.0, amplitude_m = 0.01;
  std::size_t points = 200;
  bool force = false;
};

int bad(const std::string& msg) {
  std::cerr << "ridelab: error: " << msg << "\n";
  return kExitBadInput;
}

int print_response(const ResponseArgs& a) {
  if (!(a.from_hz > 0) || !std::isfinite(a.from_hz))
    return bad("--from-hz: must be a positive frequency, got " + shown_number(a.from_hz));
  if (!(a.to_hz > a.from_hz) || !std::isfinite(a.to_hz))
    return bad("--to-hz: must be above --from-hz (" + shown_number(a.from_hz) + " Hz), got " +
               shown_number(a.to_hz));
  if (a.points < 2 || a.points > kMaxResponsePoints)
    return bad("--points: expected 2 ... " + std::to_string(kMaxResponsePoints) +
               " frequencies, got " + std::to_string(a.points));
  if (!(a.amplitude_m > 0) || !std::isfinite(a.amplitude_m))
    return bad("--amplitude-m: must be a positive amplitude [m], got " +
               shown_number(a.amplitude_m));
  const scenario::Scenario s = scenario::read_scenario(a.scenario);
  scenario::ControllerSpec spec = report::default_response_controller(s);
  if (!a.controller.empty()) {
    const scenario::ControllerSpec* found = scenario::find_controller(s, a.controller);
    if (found) spec = *found;
    if (!found && a.controller != "passive") {
      const std::string list = scenario::controller_names(s);
      return bad("--controller: no controller \"" + a.controller + "\" in " + a.scenario +
                 " (its controllers: " + (list.empty() ? "none" : list) + ")");
    }
  }
  const std::string refusal = report::exact_refusal(s, spec);
  report::ResponseMethod method =
      refusal.empty() ? report::ResponseMethod::exact : report::ResponseMethod::sine;
  if (a.method == "exact") {
    if (!refusal.empty())
      return bad("--method exact: " + refusal + ", so its response has no exact form: use " +
                 "--method sine (simulated sine dwells)");
    method = report::ResponseMethod::exact;
  } else if (a.method == "sine") {
    method = report::ResponseMethod::sine;
  }
  if (method == report::ResponseMethod::sine && a.to_hz > s.sim.controller_rate_hz / 4)
    return bad("--to-hz: " + shown_number(a.to_hz) +
               " Hz is above a quarter of the controller rate (" +
               shown_number(s.sim.controller_rate_hz) + " Hz) the sine dwells are sampled at");
  // checked before any work: a refused path costs nothing
  std::unique_ptr<RowSink> sink;
  try {
    sink = std::make_unique<RowSink>(a.out, a.force, scenario::input_files(s));
  } catch (const std::runtime_error& e) {
    return bad(std::string("--out: ") + e.what());
  }
  if (method == report::ResponseMethod::exact)
    if (const std::string note = report::exact_note(s); !note.empty())
      std::cerr << "ridelab: note: " << note << "; --method sine measures it\n";
  const std::vector<double> f = model::log_frequencies(a.from_hz, a.to_hz, a.points);
  sim::SineDwellConfig dwell;
  dwell.amplitude_m = a.amplitude_m;
  ProgressLine line;
  bool shown = false;
  const auto progress = [&](std::size_t done, std::size_t all) {
    if (!shown && line.elapsed_s() < 1) return;
    shown = true;
    char buf[120];
    std::snprintf(buf, sizeof buf, "response: sine dwell %zu of %zu, %.1f s", done, all,
                  line.elapsed_s());
    line.show(buf, done == all);
  };
  model::FrequencyResponse r;
  try {
    r = report::scenario_response(s, spec, a.output, f, method, dwell, progress);
  } catch (const report::UnknownSignal& e) {
    return bad(std::string("--output: ") + e.what());
  } catch (const report::NoExactResponse& e) {
    return bad(e.why() + ": its response has no exact form (use --method sine)");
  } catch (const std::invalid_argument& e) {
    return bad(e.what());
  }
  std::string text = "frequency_hz,magnitude,phase_deg\n";
  for (std::size_t k = 0; k < r.frequency_hz.size(); ++k)
    text += report::csv_number(r.frequency_hz[k]) + "," + report::csv_number(r.magnitude[k]) + "," +
            report::csv_number(r.phase_deg[k]) + "\n";
  throw_if_interrupted();
  sink->write(text);
  sink->commit();
  return kExitOk;
}

}  // namespace

void add_analysis_commands(CLI::App& app, std::function<int()>& run) {
  auto mpath = std::make_shared<std::string>();
  CLI::App* modes = app.add_subcommand(
      "modes",
      "The passive vehicle's modes as JSON, sorted by frequency: frequency_hz, the natural "
      "frequency wn/2pi of the damped system (wn = |lambda| for an eigenvalue pair lambda = "
      "-zeta wn +- j wn sqrt(1 - zeta^2); not eig(M^-1 K)), damped_frequency_hz Im(lambda)/2pi "
      "(0 when overdamped), damping_ratio zeta (above 1 when overdamped; null for a rigid mode, "
      "frequency 0, shape \"rigid ...\"), the dominant motion and each dof's share");
  modes->add_option("scenario", *mpath, "Scenario file (.toml)")->required();
  modes->callback([&run, mpath] { run = [mpath] { return print_modes(*mpath); }; });

  auto a = std::make_shared<ResponseArgs>();
  CLI::App* resp = app.add_subcommand(
      "response",
      "The frequency response from the road height to a signal (transmissibility) as CSV "
      "frequency_hz,magnitude,phase_deg (the signal's unit per metre of road; phase relative to "
      "the leading wheel's road, unwrapped): exact from the state space for passive and ideal PID "
      "controllers, measured by simulated sine dwells (--method sine) for any controller");
  resp->add_option("scenario", a->scenario, "Scenario file (.toml)")->required();
  resp->add_option("--output", a->output, "The signal (a trace column: body_accel_m_s2, ...)")
      ->required();
  resp->add_option("--controller", a->controller,
                   "A controller of the scenario by name (default: its passive one, else u = 0)");
  resp->add_option("--from-hz", a->from_hz, "Lowest frequency [Hz]")->capture_default_str();
  resp->add_option("--to-hz", a->to_hz, "Highest frequency [Hz]")->capture_default_str();
  resp->add_option("--points", a->points, "Frequencies, log-spaced")->capture_default_str();
  resp->add_option("--method", a->method,
                   "exact (state space; passive and ideal PID) or sine (sine dwells; any "
                   "controller); default exact when it applies")
      ->check(CLI::IsMember({"exact", "sine"}));
  resp->add_option("--amplitude-m", a->amplitude_m, "Road amplitude of the sine dwells [m]")
      ->capture_default_str();
  resp->add_option("--out", a->out,
                   "Write the CSV to this file (atomically) instead of stdout; an existing file "
                   "is not replaced");
  resp->add_flag("--force", a->force, "With --out: replace an existing regular file");
  resp->callback([&run, a] { run = [a] { return print_response(*a); }; });
}

}  // namespace ridelab::cli
