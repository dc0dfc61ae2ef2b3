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

std::array<double, 3> reductions(const std::array<metrics::Peaks, 3>& base,
                                 const std::array<metrics::Peaks, 3>& s) {
  std::array<double, 3> out{};
  for (int k = 0; k < 3; ++k)
    out[k] = metrics::reduction_percent(base[k].width, s[k].width);
  return out;
}

std::vector<Table3Row> table3(const StudyResult& r) {
  std::vector<Table3Row> rows;
  if (r.baseline < 0) return rows;
  const SystemResult& base = r.systems[static_cast<std::size_t>(r.baseline)];
  for (const auto& s : r.systems) {
    if (&s == &base) continue;
    const auto red = reductions(base.peaks, s.peaks);
    for (int k = 0; k < 3; ++k)
      rows.push_back({s.name, k, red[k]});
  }
  return rows;
}

}  // namespace ridelab::report
