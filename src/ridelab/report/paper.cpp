#include "ridelab/report/paper.hpp"

#include <cmath>
#include <map>

namespace ridelab::report {
namespace {

struct Published {
  double max[3], min[3], width[3];
};

// Table 2 (max, min) and Section 4 (widths), in the order deflection, velocity, acceleration.
const std::map<std::string, Published>& published() {
  static const std::map<std::string, Published> p = {
      {"passive", {{4.96e-2, 1.003, 37.18}, {-5.03e-2, -0.675, -19.32}, {9.99e-2, 1.68, 56.5}}},
      {"fuzzy", {{3.42e-2, 0.907, 33.64}, {-3.94e-2, -0.973, -19.66}, {7.36e-2, 1.88, 53.3}}},
      {"pid", {{0.98e-2, 0.056, 1.47}, {-0.79e-2, -0.498, -1.42}, {1.78e-2, 0.1, 2.89}}},
  };
  return p;
}
// Table 3
const std::map<std::string, std::array<double, 3>>& published_reductions() {
  static const std::map<std::string, std::array<double, 3>> p = {
      {"fuzzy", {26.35, -12.02, 5.66}},
      {"pid", {82.43, 93.51, 94.31}},
  };
  return p;
}

std::string why(const std::string& system, int signal, const std::string& stat,
                const StudyResult& r) {
  const auto& v = std::get<model::QuarterCarParams>(r.scenario.vehicle);
  if (system == "pid" && signal == 1 && stat == "min")
    return "the paper's -0.498 is most likely a typo for -0.0498: the Discussion gives a PID "
           "velocity width of 0.1 m/s and Table 3's 93.51% needs it";
  if (system == "pid" && signal == 2 && stat == "reduction_percent")
    return "Table 3's 94.31% does not follow from the paper's own Table 2 (which gives 94.88%); "
           "and see the PID gains note";
  if (signal == 2) {
    return "exact model: at t = 0+ the tyre spring alone gives A1-A2 = k2|W|/m2 = " +
           std::to_string(
               static_cast<int>(std::lround(v.tyre_rate_N_per_m * 0.1 / v.wheel_mass_kg))) +
           " m/s^2; the paper's acceleration was most likely obtained by numerical "
           "differentiation in Simulink, which cannot be reproduced from the text";
  }
  if (system == "pid")
    return "the stated gains (Kp=1200, Ki=500, Kd=450) are small against the plant (k1=70500 "
           "N/m, b1=370 N s/m): the closed loop stays close to passive; the paper's PID row "
           "cannot come from these gains and this model";
  if (system == "fuzzy")
    return "the paper's Figure 2 (membership functions) is not in the text: ridelab assumes "
           "MATLAB's default evenly spaced triangles, so the fuzzy row is not expected to match";
  if (system == "passive" && signal == 0)
    return "not explained: the passive minimum deflection and both velocity peaks match within "
           "1%, so model, parameters and road input agree with the paper; its first maximum may "
           "depend on Simulink solver settings the paper does not give";
  return "see docs/reproduction.md";
}

}  // namespace

std::optional<double> published_value(const std::string& system, int signal,
                                      const std::string& stat) {
  if (signal < 0 || signal > 2) return std::nullopt;
  if (stat == "reduction_percent") {
    const auto it = published_reductions().find(system);
    if (it == published_reductions().end()) return std::nullopt;
    return it->second[static_cast<std::size_t>(signal)];
  }
  const auto it = published().find(system);
  if (it == published().end()) return std::nullopt;
  if (stat == "max") return it->second.max[signal];
  if (stat == "min") return it->second.min[signal];
  if (stat == "width") return it->second.width[signal];
  return std::nullopt;
}

std::vector<ComparisonRow> compare_with_paper(const StudyResult& r) {
  std::vector<ComparisonRow> rows;
  const auto find = [&](const std::string& name) -> const SystemResult* {
    for (const auto& s : r.systems)
      if (s.name == name) return &s;
    return nullptr;
  };
  const std::vector<Table3Row> t3 = table3(r);
  const auto add = [&](const std::string& sys, int sig, const std::string& stat, double paper,
                       double ours) {
    ComparisonRow row{
        sys, kSignals[sig], stat, paper, ours, 100.0 * (ours - paper) / std::fabs(paper), ""};
    if (std::fabs(row.difference_percent) > 2.0 || (sys == "pid" && sig == 1 && stat == "min"))
      row.note = why(sys, sig, stat, r);
    rows.push_back(row);
  };
  for (const char* sys : {"passive", "fuzzy", "pid"}) {
    const SystemResult* s = find(sys);
    if (!s) continue;
    const Published& p = published().at(sys);
    for (int k = 0; k < 3; ++k) {
      add(sys, k, "max", p.max[k], s->peaks[k].max);
      add(sys, k, "min", p.min[k], s->peaks[k].min);
      add(sys, k, "width", p.width[k], s->peaks[k].width);
    }
    if (published_reductions().count(sys))
      for (const Table3Row& t : t3)
        if (t.system == sys)
          add(sys, t.signal, "reduction_percent", published_reductions().at(sys)[t.signal],
              t.reduction_percent);
  }
  return rows;
}

}  // namespace ridelab::report
