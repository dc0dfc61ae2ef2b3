#include "ridelab/report/study.hpp"

namespace ridelab::report {

StudyResult run_study(const scenario::Scenario& s, const StudyProgress& progress) {
  StudyResult out;
  out.scenario = s;
  evaluation::Needs needs;
  needs.protection = true;
  for (std::size_t i = 0; i < s.controllers.size(); ++i) {
    const auto& spec = s.controllers[i];
    evaluation::Progress p;
    if (progress) p = [&](std::size_t done, std::size_t all) { progress(i, spec.name, done, all); };
    try {
      out.systems.push_back(evaluation::evaluate(s, spec, needs, p));
    } catch (const sim::SimulationError& e) {
      throw sim::SimulationError(s.path + ": controller '" + spec.name + "': " + e.what());
    }
    out.plant = out.systems.back().plant;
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
