#include "ridelab/evaluation/evaluation.hpp"

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/metrics/table2_reading.hpp"
#include "ridelab/scenario/run.hpp"

namespace ridelab::evaluation {
namespace {

// The packaging analyses of the floor and the cargo. Sampled at the trace's rate; a record too
// short for them (a PSD segment, a moving-RMS window) costs them, with the reason, not the run.
void protect(Evaluation& r, const model::Plant& plant, const scenario::Scenario& s) {
  const auto& t = r.trace.t_s();
  if (t.size() < 2) return;
  const double fs = 1.0 / (t[1] - t[0]);
  const auto& info = plant.signals();
  std::vector<std::pair<std::string, std::string>> signals = {
      {"floor", info[plant.floor_acceleration()].name}};
  if (plant.cargo().present) signals.emplace_back("cargo", info[plant.cargo().acceleration].name);
  try {
    for (const auto& [signal, column] : signals)
      r.protection.push_back(
          metrics::cargo_protection(r.trace[column], fs, s.protection, s.profiles, signal, column));
  } catch (const FieldError& e) {
    r.protection.clear();
    r.protection_note =
        "the packaging analyses were not computed: [metrics] " + e.field() + ": " + e.message();
  }
}

}  // namespace

void evaluate_into(Evaluation& r, const scenario::Scenario& s,
                   const scenario::ControllerSpec& controller, const Needs& needs,
                   const Progress& progress) {
  scenario::SystemRun run = scenario::prepare_run(s, controller);
  r.name = controller.name;
  run.simulate_into(r.trace, s, progress ? sim::Progress(progress) : sim::Progress());
  r.table2_columns = run.table2_columns();
  // as [metrics] table2_record_step_s and table2_acceleration say (by default every sample,
  // the acceleration as simulated)
  r.peaks = metrics::table2_peaks(r.trace[r.table2_columns[0]], r.trace[r.table2_columns[1]],
                                  r.trace[r.table2_columns[2]], s.sim.controller_rate_hz, s.table2);
  r.ride = metrics::ride_metrics(r.trace, *run.plant, s.metrics);
  r.protection.clear();
  r.protection_note.clear();
  if (needs.protection) protect(r, *run.plant, s);
  r.diagnostics = {};
  for (const auto& c : run.controllers) {
    const control::Diagnostics d = c->diagnostics();
    r.diagnostics.unfired_samples += d.unfired_samples;
    r.diagnostics.unconverged_samples += d.unconverged_samples;
    if (d.engine) r.diagnostics.engine = d.engine;
  }
  r.plant = std::move(run.plant);
}

Evaluation evaluate(const scenario::Scenario& s, const scenario::ControllerSpec& controller,
                    const Needs& needs, const Progress& progress) {
  Evaluation r;
  evaluate_into(r, s, controller, needs, progress);
  return r;
}

std::vector<std::pair<std::string, double>> Evaluation::values() const {
  const auto names = table2_metric_names();  // per signal: max, min, width
  std::vector<std::pair<std::string, double>> v;
  for (std::size_t k = 0; k < 3; ++k) {
    const double x[] = {peaks[k].max, peaks[k].min, peaks[k].width};
    for (std::size_t i = 0; i < 3; ++i)
      v.emplace_back(names[3 * k + i], x[i]);
  }
  for (auto& nv : metrics::named_values(ride))
    v.push_back(std::move(nv));
  v.emplace_back("no_rule_fired_samples", static_cast<double>(diagnostics.unfired_samples));
  v.emplace_back("mpc_unconverged_samples", static_cast<double>(diagnostics.unconverged_samples));
  return v;
}

}  // namespace ridelab::evaluation
