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

std::string percent(double share) {
  return fmt(100 * share, "%.3g");
}

std::string flip_span(const metrics::ChatterMetrics& c) {
  if (c.flip_count == 0) return "-";
  return fmt(c.first_s, "%.3f") + "-" + fmt(c.last_s, "%.3f");
}

std::string above_50hz(const metrics::ChatterMetrics& c) {
  return fmt(c.rms_above_50hz_N) + " (" + percent(c.hf_share) + "%)";
}

std::string warning(const std::string& system, const std::string& axle,
                    const metrics::ChatterMetrics& c) {
  std::string s = system + ": the " + (axle.empty() ? "" : axle + " ") +
                  "force chatters (flips on " + percent(c.flip_share) + "% of samples";
  if (c.flip_count > 0) s += ", " + flip_span(c) + " s";
  return s + "; zig-zags on " + percent(c.zigzag_share) + "% of the samples where it acts; " +
         percent(c.hf_share) + "% of its RMS above 50 Hz)";
}

}  // namespace

std::vector<std::string> chatter_warnings(const std::string& system,
                                          const metrics::RideMetrics& m) {
  std::vector<std::string> lines;
  if (m.corners.empty()) {
    if (m.chatter.chatter) lines.push_back(warning(system, "", m.chatter));
    return lines;
  }
  for (const auto& c : m.corners) {
    if (!c.chatter.chatter) continue;
    std::string axle = c.prefix;
    if (!axle.empty() && axle.back() == '_') axle.pop_back();
    lines.push_back(warning(system, axle, c.chatter));
  }
  return lines;
}

std::vector<std::string> stack_limit_warnings(const std::string& system,
                                              const metrics::RideMetrics& m) {
  if (!m.stack_limits_broken()) return {};
  return {system + ": the piezo stack is driven beyond its limits: its stroke beyond its free " +
          "stroke on " + percent(m.overstroke_share) + "% of the samples (up to " +
          fmt(m.stack_stroke_peak_m, "%.3g") + " m from rest), its load beyond [-tensile " +
          "limit, blocked force] on " + percent(m.overload_share) + "% (" +
          fmt(m.stack_load_min_N, "%.3g") + " to " + fmt(m.stack_load_max_N, "%.3g") +
          " N); a real stack would not survive this run, and its forces are not a real stack's"};
}

std::string settling_not_applicable(const scenario::Scenario& s) {
  if (std::holds_alternative<road::Iso8608Road>(s.road)) return "n/a (random road)";
  if (std::holds_alternative<road::Sine>(s.road)) return "n/a (periodic road)";
  return "";
}

std::vector<CargoRow> cargo_rows(const std::vector<const metrics::RideMetrics*>& systems,
                                 const std::string& settling) {
  using M = metrics::RideMetrics;
  // a settling time, or why there is none on this road
  const auto settle = [settling](double v) { return settling.empty() ? fmt(v) : settling; };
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
      {"settling, deflection 5% [s]",
       [settle](const M& m) { return settle(m.settle_deflection_5pct_s); }},
      {"settling, body 5% [s]", [settle](const M& m) { return settle(m.settle_body_5pct_s); }},
      {"settling, body 2% [s]", [settle](const M& m) { return settle(m.settle_body_2pct_s); }},
      {"actuator force peak [N]", [](const M& m) { return fmt(m.force_peak_N); }},
      {"actuator force RMS [N]", [](const M& m) { return fmt(m.force_rms_N); }},
      {"actuator power peak [W]", [](const M& m) { return fmt(m.power_peak_W); }},
      {"actuator energy |P| dt [J]", [](const M& m) { return fmt(m.energy_J); }},
      {"force flips [% of samples]", [](const M& m) { return percent(m.chatter.flip_share); }},
      {"force flips, first-last [s]", [](const M& m) { return flip_span(m.chatter); }},
      {"force zig-zag [% acting]", [](const M& m) { return percent(m.chatter.zigzag_share); }},
      {"force RMS > 50 Hz [N] (%)", [](const M& m) { return above_50hz(m.chatter); }},
      {"force chatters", [](const M& m) { return std::string(m.chatter.chatter ? "YES" : "no"); }},
  };
  std::vector<CargoRow> rows;
  const auto add = [&](const std::string& label, const std::function<std::string(const M&)>& get) {
    CargoRow row{label, {}};
    for (const auto* m : systems)
      row.values.push_back(get(*m));
    rows.push_back(std::move(row));
  };
  for (const auto& [label, get] : defs)
    add(label, get);
  if (systems.empty()) return rows;
  const M& first = *systems.front();
  // per corner (the half car): each axle's travel, road holding and actuator
  for (std::size_t c = 0; c < first.corners.size(); ++c) {
    std::string axle = first.corners[c].prefix;
    if (!axle.empty() && axle.back() == '_') axle.pop_back();
    const auto corner = [c](const M& m) -> const metrics::CornerMetrics* {
      return c < m.corners.size() ? &m.corners[c] : nullptr;
    };
    const auto row = [&](const std::string& what,
                         const std::function<double(const metrics::CornerMetrics&)>& get) {
      add(axle + " " + what, [corner, get](const M& m) {
        const auto* k = corner(m);
        return k ? fmt(get(*k)) : std::string("-");
      });
    };
    row("travel peak [m]", [](const auto& k) { return k.travel_peak_m; });
    row("travel RMS [m]", [](const auto& k) { return k.travel_rms_m; });
    row("time beyond bump stop [s]", [](const auto& k) { return k.time_beyond_bump_stop_s; });
    row("tyre load peak / static", [](const auto& k) { return k.tyre_load_peak_fraction; });
    row("tyre load RMS / static", [](const auto& k) { return k.tyre_load_rms_fraction; });
    row("time tyre unloaded [s]", [](const auto& k) { return k.time_tyre_unloaded_s; });
    row("actuator force peak [N]", [](const auto& k) { return k.force_peak_N; });
    row("actuator force RMS [N]", [](const auto& k) { return k.force_rms_N; });
    row("actuator power peak [W]", [](const auto& k) { return k.power_peak_W; });
    row("actuator energy |P| dt [J]", [](const auto& k) { return k.energy_J; });
    const auto text = [&](const std::string& what,
                          const std::function<std::string(const metrics::ChatterMetrics&)>& get) {
      add(axle + " " + what, [corner, get](const M& m) {
        const auto* k = corner(m);
        return k ? get(k->chatter) : std::string("-");
      });
    };
    text("force flips [% of samples]", [](const auto& h) { return percent(h.flip_share); });
    text("force flips, first-last [s]", [](const auto& h) { return flip_span(h); });
    text("force zig-zag [% acting]", [](const auto& h) { return percent(h.zigzag_share); });
    text("force RMS > 50 Hz [N] (%)", [](const auto& h) { return above_50hz(h); });
    text("force chatters", [](const auto& h) { return std::string(h.chatter ? "YES" : "no"); });
  }
  bool demand = false, electrical = false;
  for (const auto* m : systems) {
    demand = demand || m->has_demand;
    electrical = electrical || !std::isnan(m->voltage_peak_V);
  }
  if (demand) {  // a real actuator: what it gave of the demand (control/actuator.hpp)
    add("demand delivered (projection) [%]", [](const M& m) {
      return std::isnan(m.delivered_share) ? std::string("-") : percent(m.delivered_share);
    });
    add("demand RMS [N]", [](const M& m) { return fmt(m.demand_rms_N); });
    add("tracking error RMS [N]", [](const M& m) { return fmt(m.tracking_rms_N); });
    add("tracking error peak [N]", [](const M& m) { return fmt(m.tracking_peak_N); });
    add("time at a limit [%]", [](const M& m) { return percent(m.at_limit_share); });
  }
  if (electrical) {
    const auto or_dash = [](double v) { return std::isnan(v) ? std::string("-") : fmt(v); };
    add("stack voltage peak [V]", [or_dash](const M& m) { return or_dash(m.voltage_peak_V); });
    add("stack current peak [A]", [or_dash](const M& m) { return or_dash(m.current_peak_A); });
    add("electrical power peak [W]",
        [or_dash](const M& m) { return or_dash(m.electrical_power_peak_W); });
    add("electrical power mean [W]",
        [or_dash](const M& m) { return or_dash(m.electrical_power_mean_W); });
    add("electrical energy supplied [J]",
        [or_dash](const M& m) { return or_dash(m.electrical_energy_J); });
    // the stack's mechanical limits (control/piezo.hpp): "!" marks a broken one
    const auto share = [](double v) {
      return std::isnan(v) ? std::string("-") : percent(v) + (v > 0 ? " !" : "");
    };
    add("stack beyond free stroke [% of time]",
        [share](const M& m) { return share(m.overstroke_share); });
    add("stack overloaded [% of time]", [share](const M& m) { return share(m.overload_share); });
    add("stack stroke peak [m]", [or_dash](const M& m) { return or_dash(m.stack_stroke_peak_m); });
    add("stack load min..max [N]", [](const M& m) {
      return std::isnan(m.stack_load_min_N)
                 ? std::string("-")
                 : fmt(m.stack_load_min_N, "%.3g") + ".." + fmt(m.stack_load_max_N, "%.3g");
    });
  }
  if (first.has_pitch) {
    add("pitch peak [rad]", [](const M& m) { return fmt(m.pitch_peak_rad); });
    add("pitch RMS [rad]", [](const M& m) { return fmt(m.pitch_rms_rad); });
    add("pitch accel RMS [rad/s^2]", [](const M& m) { return fmt(m.pitch_accel_rms_rad_s2); });
  }
  if (first.cargo) {
    const auto cargo = [](const std::function<std::string(const metrics::CargoMetrics&)>& get) {
      return [get](const M& m) { return m.cargo ? get(*m.cargo) : std::string("-"); };
    };
    add("cargo a_w (Wk) [m/s^2]", cargo([](const auto& c) { return fmt(c.accel.aw); }));
    add("cargo accel RMS [m/s^2]", cargo([](const auto& c) { return fmt(c.accel.rms); }));
    add("cargo peak [g] / fragility limit", [](const M& m) {
      if (!m.cargo) return std::string("-");
      return fmt(m.cargo->peak_g, "%.3g") + (m.cargo->fragility_exceeded ? " > " : " <= ") +
             fmt(m.fragility_g, "%.3g");
    });
    add("cargo Grms in band [g]", cargo([](const auto& c) { return fmt(c.grms_g, "%.3g"); }));
    add("cargo packaging force peak [N]",
        cargo([](const auto& c) { return fmt(c.contact_force_peak_N); }));
    add("cargo off its packaging [s]", cargo([](const auto& c) { return fmt(c.time_lifted_s); }));
    add("cargo lift-offs", cargo([](const auto& c) { return fmt(c.lift_offs, "%.0f"); }));
    add("cargo highest gap [m]", cargo([](const auto& c) { return fmt(c.gap_peak_m); }));
    add("cargo impact velocity [m/s]",
        cargo([](const auto& c) { return fmt(c.impact_velocity_m_s); }));
  }
  return rows;
}

}  // namespace ridelab::report
