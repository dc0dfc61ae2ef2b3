#include "ridelab/report/cargo.hpp"

#include <cmath>
#include <cstdio>
#include <functional>

namespace ridelab::report {
namespace {

std::string fmt(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "not settled";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

std::vector<CargoRow> cargo_rows(const std::vector<const metrics::RideMetrics*>& systems) {
  using M = metrics::RideMetrics;
  const std::vector<std::pair<std::string, std::function<std::string(const M&)>>> defs = {
      {"ISO 2631 a_w (Wk) [m/s^2]", [](const M& m) { return fmt(m.body.aw); }},
      {"comfort (ISO 2631-1 Annex C)", [](const M& m) { return m.body.comfort; }},
      {"VDV [m/s^1.75]", [](const M& m) { return fmt(m.body.vdv); }},
      {"body accel RMS [m/s^2]", [](const M& m) { return fmt(m.body.rms); }},
      {"body accel peak [m/s^2]", [](const M& m) { return fmt(m.body.peak); }},
      {"crest factor", [](const M& m) { return fmt(m.body.crest_factor, "%.3g"); }},
      {"floor peak [g] / fragility limit",
       [](const M& m) {
         return fmt(m.floor_peak_g, "%.3g") + (m.fragility_exceeded ? " > " : " <= ") +
                fmt(m.fragility_g, "%.3g");
       }},
      {"Grms in band [g]", [](const M& m) { return fmt(m.grms_g, "%.3g"); }},
      {"time floor < -1 g (lift-off) [s]", [](const M& m) { return fmt(m.time_liftoff_s); }},
      {"travel peak [m]", [](const M& m) { return fmt(m.travel_peak_m); }},
      {"travel RMS [m]", [](const M& m) { return fmt(m.travel_rms_m); }},
      {"margin to bump stop [m]", [](const M& m) { return fmt(m.travel_margin_m); }},
      {"time beyond bump stop [s]", [](const M& m) { return fmt(m.time_beyond_bump_stop_s); }},
      {"tyre load peak / static", [](const M& m) { return fmt(m.tyre_load_peak_fraction); }},
      {"tyre load RMS / static", [](const M& m) { return fmt(m.tyre_load_rms_fraction); }},
      {"time tyre unloaded [s]", [](const M& m) { return fmt(m.time_tyre_unloaded_s); }},
      {"settling, deflection 5% [s]", [](const M& m) { return fmt(m.settle_deflection_5pct_s); }},
      {"settling, body 5% [s]", [](const M& m) { return fmt(m.settle_body_5pct_s); }},
      {"settling, body 2% [s]", [](const M& m) { return fmt(m.settle_body_2pct_s); }},
      {"actuator force peak [N]", [](const M& m) { return fmt(m.force_peak_N); }},
      {"actuator force RMS [N]", [](const M& m) { return fmt(m.force_rms_N); }},
      {"actuator power peak [W]", [](const M& m) { return fmt(m.power_peak_W); }},
      {"actuator energy |P| dt [J]", [](const M& m) { return fmt(m.energy_J); }},
  };
  std::vector<CargoRow> rows;
  for (const auto& [label, get] : defs) {
    CargoRow row{label, {}};
    for (const auto* m : systems)
      row.values.push_back(get(*m));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace ridelab::report
