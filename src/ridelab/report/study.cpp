#include "ridelab/report/study.hpp"

#include "ridelab/control/fuzzy_c.hpp"
#include "ridelab/control/hybrid.hpp"
#include "ridelab/field_error.hpp"
#include "ridelab/scenario/run.hpp"

namespace ridelab::report {
namespace {

// The packaging analyses of the floor and the cargo. Sampled at the trace's rate; a record too
// short for them (a PSD segment, a moving-RMS window) costs them, with the reason, not the run.
void protect(SystemResult& r, const model::Plant& plant, const scenario::Scenario& s) {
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

StudyResult run_study(const scenario::Scenario& s, const StudyProgress& progress) {
  StudyResult out;
  out.scenario = s;
  for (std::size_t i = 0; i < s.controllers.size(); ++i) {
    const auto& spec = s.controllers[i];
    scenario::SystemRun run = scenario::prepare_run(s, spec);
    SystemResult r;
    r.name = spec.name;
    sim::Progress p;
    if (progress) p = [&](std::size_t done, std::size_t all) { progress(i, spec.name, done, all); };
    try {
      run.simulate_into(r.trace, s, p);
    } catch (const sim::SimulationError& e) {
      throw sim::SimulationError(s.path + ": controller '" + spec.name + "': " + e.what());
    }
    r.table2_columns = run.table2_columns();
    // as [metrics] table2_record_step_s and table2_acceleration say (by default every sample,
    // the acceleration as simulated)
    const auto read =
        metrics::table2_peaks(r.trace[r.table2_columns[0]], r.trace[r.table2_columns[1]],
                              r.trace[r.table2_columns[2]], s.sim.controller_rate_hz, s.table2);
    std::copy(read.begin(), read.end(), r.peaks);
    r.ride = metrics::ride_metrics(r.trace, *run.plant, s.metrics);
    protect(r, *run.plant, s);
    for (const auto& controller : run.controllers) {
      if (auto* f = dynamic_cast<control::Fuzzy*>(controller.get())) {
        r.unfired += f->unfired_samples();
        r.engine = f->engine();
      } else if (auto* b = dynamic_cast<control::Blend*>(controller.get())) {
        r.unfired += b->fuzzy().unfired_samples();
        r.engine = b->fuzzy().engine();
      } else if (auto* g = dynamic_cast<control::FuzzyPid*>(controller.get())) {
        r.engine = g->engine();
      } else if (auto* c = dynamic_cast<control::FuzzyC*>(controller.get())) {
        // no engine: the generated code is what it evaluated, and the engine's surfaces are not
        // the code's (fixed point, a table)
        r.unfired += c->unfired_samples();
      }
    }
    out.plant = std::move(run.plant);
    out.systems.push_back(std::move(r));
  }
  for (std::size_t i = 0; i < s.controllers.size(); ++i)
    if (s.controllers[i].name == "passive") out.baseline = static_cast<int>(i);
  if (out.baseline < 0)
    for (std::size_t i = 0; i < s.controllers.size(); ++i)
      if (s.controllers[i].kind() == scenario::ControllerKind::passive) {
        out.baseline = static_cast<int>(i);
        break;
      }
  return out;
}

}  // namespace ridelab::report
