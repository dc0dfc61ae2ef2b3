#include "ridelab/evaluation/catalog.hpp"

#include <algorithm>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "ridelab/metrics/ride.hpp"
#include "ridelab/model/half_car.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"

namespace ridelab::evaluation {
namespace {

struct Entry {
  const char* unit;
  const char* type;
  const char* group;
  const char* description;
};

// The meaning of each name metrics::named_values() and Evaluation::values() give, without an
// axle's prefix ("front_", "rear_": the same metric at that axle). A name missing here is a
// build-time omission that catalog() reports (CatalogTest fails on it).
const std::map<std::string, Entry>& entries() {
  static const std::map<std::string, Entry> e = {
      // Table 2
      {"deflection_max_m",
       {"m", "real", "table2", "Table 2: largest suspension deflection x1 - x2"}},
      {"deflection_min_m",
       {"m", "real", "table2", "Table 2: smallest suspension deflection x1 - x2"}},
      {"deflection_width_m", {"m", "real", "table2", "Table 2: deflection max - min"}},
      {"velocity_max_m_s", {"m/s", "real", "table2", "Table 2: largest relative velocity v1 - v2"}},
      {"velocity_min_m_s",
       {"m/s", "real", "table2", "Table 2: smallest relative velocity v1 - v2"}},
      {"velocity_width_m_s", {"m/s", "real", "table2", "Table 2: relative velocity max - min"}},
      {"acceleration_max_m_s2",
       {"m/s^2", "real", "table2", "Table 2: largest relative acceleration a1 - a2"}},
      {"acceleration_min_m_s2",
       {"m/s^2", "real", "table2", "Table 2: smallest relative acceleration a1 - a2"}},
      {"acceleration_width_m_s2",
       {"m/s^2", "real", "table2", "Table 2: relative acceleration max - min"}},
      // comfort
      {"body_accel_peak_m_s2", {"m/s^2", "real", "comfort", "peak |load floor acceleration|"}},
      {"body_accel_rms_m_s2", {"m/s^2", "real", "comfort", "RMS load floor acceleration"}},
      {"body_accel_crest_factor", {"1", "real", "comfort", "peak / RMS of the floor acceleration"}},
      {"iso2631_aw_m_s2", {"m/s^2", "real", "comfort", "ISO 2631-1 Wk-weighted RMS a_w"}},
      {"vdv_m_s1_75", {"m/s^1.75", "real", "comfort", "ISO 2631-1 vibration dose value (Wk)"}},
      // travel
      {"travel_peak_m", {"m", "real", "travel", "peak |suspension travel| (worst axle)"}},
      {"travel_rms_m", {"m", "real", "travel", "RMS suspension travel (worst axle)"}},
      {"travel_margin_m", {"m", "real", "travel", "bump stop - peak travel"}},
      {"time_beyond_bump_stop_s",
       {"s", "real", "travel", "time with |travel| beyond the bump stop"}},
      // road holding
      {"tyre_load_peak_fraction",
       {"1", "real", "road holding", "peak |dynamic tyre load| / static load"}},
      {"tyre_load_rms_fraction", {"1", "real", "road holding", "RMS dynamic tyre load / static"}},
      {"time_tyre_unloaded_s", {"s", "real", "road holding", "time the tyre leaves the road"}},
      // settling
      {"settle_deflection_2pct_s",
       {"s", "real", "settling", "deflection settles within 2% (NaN: not)"}},
      {"settle_deflection_5pct_s",
       {"s", "real", "settling", "deflection settles within 5% (NaN: not)"}},
      {"settle_body_2pct_s", {"s", "real", "settling", "body settles within 2% (NaN: not)"}},
      {"settle_body_5pct_s", {"s", "real", "settling", "body settles within 5% (NaN: not)"}},
      // goods
      {"floor_peak_g", {"g", "real", "goods", "peak |floor acceleration| in g"}},
      {"fragility_margin_g", {"g", "real", "goods", "fragility - floor peak"}},
      {"fragility_exceeded", {"0/1", "flag", "goods", "the floor peak exceeds the fragility"}},
      {"grms_g", {"g", "real", "goods", "floor Grms in the [metrics] band"}},
      {"time_liftoff_s", {"s", "real", "goods", "time with floor acceleration below -1 g"}},
      // actuator
      {"force_peak_N", {"N", "real", "actuator", "peak |actuator force|"}},
      {"force_rms_N", {"N", "real", "actuator", "RMS actuator force"}},
      {"power_peak_W", {"W", "real", "actuator", "peak |force x relative velocity|"}},
      {"energy_J", {"J", "real", "actuator", "integral of |force x relative velocity|"}},
      {"chatter_flip_share", {"1", "real", "chatter", "share of samples the force flips sign"}},
      {"chatter_flip_count", {"count", "count", "chatter", "sign flips of the force"}},
      {"chatter_first_s", {"s", "real", "chatter", "first flip (NaN: none)"}},
      {"chatter_last_s", {"s", "real", "chatter", "last flip (NaN: none)"}},
      {"chatter_zigzag_share", {"1", "real", "chatter", "share of acting samples that zig-zag"}},
      {"force_rms_above_50hz_N", {"N", "real", "chatter", "RMS force content above 50 Hz"}},
      {"force_hf_share", {"1", "real", "chatter", "force_rms_above_50hz_N / force_rms_N"}},
      {"chatter", {"0/1", "flag", "chatter", "the force chatters"}},
      {"actuator_demand_rms_N", {"N", "real", "actuator", "RMS of the controller's demand"}},
      {"actuator_tracking_rms_N", {"N", "real", "actuator", "RMS of demand - delivered"}},
      {"actuator_tracking_peak_N", {"N", "real", "actuator", "peak |demand - delivered|"}},
      {"actuator_delivered_share", {"1", "real", "actuator", "sum(u d) / sum(d^2)"}},
      {"actuator_at_limit_share", {"1", "real", "actuator", "share of samples at a limit"}},
      {"actuator_voltage_peak_V",
       {"V", "real", "piezo", "peak |stack voltage| (NaN: not a piezo)"}},
      {"actuator_current_peak_A",
       {"A", "real", "piezo", "peak |stack current| (NaN: not a piezo)"}},
      {"electrical_power_peak_W", {"W", "real", "piezo", "peak power into the stacks"}},
      {"electrical_power_mean_W", {"W", "real", "piezo", "mean power into the stacks"}},
      {"electrical_energy_J", {"J", "real", "piezo", "energy the amplifiers supplied"}},
      {"actuator_overstroke_share", {"1", "real", "piezo", "share of samples beyond free stroke"}},
      {"actuator_overload_share",
       {"1", "real", "piezo", "share of samples outside [-tensile limit, blocked force]"}},
      {"actuator_stack_stroke_peak_m", {"m", "real", "piezo", "peak |stack stroke| from rest"}},
      {"actuator_stack_load_min_N", {"N", "real", "piezo", "lowest stack load (compression +)"}},
      {"actuator_stack_load_max_N", {"N", "real", "piezo", "highest stack load (compression +)"}},
      // pitch
      {"pitch_peak_rad", {"rad", "real", "pitch", "peak |pitch angle|"}},
      {"pitch_rms_rad", {"rad", "real", "pitch", "RMS pitch angle"}},
      {"pitch_accel_rms_rad_s2", {"rad/s^2", "real", "pitch", "RMS pitch acceleration"}},
      // cargo
      {"cargo_accel_peak_m_s2", {"m/s^2", "real", "cargo", "peak |cargo acceleration|"}},
      {"cargo_accel_rms_m_s2", {"m/s^2", "real", "cargo", "RMS cargo acceleration"}},
      {"cargo_iso2631_aw_m_s2", {"m/s^2", "real", "cargo", "Wk-weighted RMS of the cargo"}},
      {"cargo_peak_g", {"g", "real", "cargo", "peak |cargo acceleration| in g"}},
      {"cargo_grms_g", {"g", "real", "cargo", "cargo Grms in the [metrics] band"}},
      {"cargo_fragility_margin_g", {"g", "real", "cargo", "fragility - cargo peak"}},
      {"cargo_fragility_exceeded",
       {"0/1", "flag", "cargo", "the cargo peak exceeds the fragility"}},
      {"cargo_contact_force_peak_N", {"N", "real", "cargo", "peak packaging contact force"}},
      {"cargo_time_lifted_s",
       {"s", "real", "cargo", "time unrestrained cargo is off its packaging"}},
      {"cargo_lift_offs", {"count", "count", "cargo", "times unrestrained cargo lifts off"}},
      {"cargo_gap_peak_m", {"m", "real", "cargo", "highest rise off the packaging"}},
      {"cargo_impact_velocity_m_s", {"m/s", "real", "cargo", "fastest closing speed on landing"}},
      // diagnostics
      {"no_rule_fired_samples",
       {"count", "count", "diagnostics", "fuzzy: samples where no rule fired (0 otherwise)"}},
      {"mpc_unconverged_samples",
       {"count", "count", "diagnostics",
        "mpc: samples whose QP stopped at its iteration limit (0 otherwise)"}},
  };
  return e;
}

const char* const kTable2[] = {
    "deflection_max_m",      "deflection_min_m",      "deflection_width_m",
    "velocity_max_m_s",      "velocity_min_m_s",      "velocity_width_m_s",
    "acceleration_max_m_s2", "acceleration_min_m_s2", "acceleration_width_m_s2"};

Metric metric(const std::string& name, const std::vector<std::string>& prefixes) {
  std::string base = name, axle;
  for (const auto& p : prefixes)
    if (name.rfind(p, 0) == 0) {
      base = name.substr(p.size());
      axle = p.substr(0, p.size() - 1);
    }
  const auto it = entries().find(base);
  if (it == entries().end())
    throw std::logic_error("metric " + name + " is not in the catalog (evaluation/catalog.cpp)");
  const Entry& e = it->second;
  Metric m{name, e.unit, e.type, e.group, "", e.description};
  if (!axle.empty()) {
    m.needs = "two axles";
    m.description = axle + " axle: " + m.description;
  } else if (m.group == "pitch") {
    m.needs = "pitch";
  } else if (m.group == "cargo") {
    m.needs = "cargo";
  }
  return m;
}

}  // namespace

std::span<const char* const> table2_metric_names() {
  return kTable2;
}

std::vector<Metric> catalog(const model::Plant& plant) {
  std::vector<std::string> prefixes;
  if (plant.corners().size() > 1)
    for (const auto& c : plant.corners())
      prefixes.push_back(c.prefix);
  std::vector<Metric> out;
  for (const char* n : kTable2)
    out.push_back(metric(n, prefixes));
  for (const auto& n : metrics::metric_names(plant))
    out.push_back(metric(n, prefixes));
  out.push_back(metric("no_rule_fired_samples", prefixes));
  out.push_back(metric("mpc_unconverged_samples", prefixes));
  return out;
}

std::vector<std::string> metric_names(const model::Plant& plant) {
  std::vector<std::string> n;
  for (auto& m : catalog(plant))
    n.push_back(std::move(m.name));
  return n;
}

std::vector<Metric> full_catalog() {
  std::vector<Metric> out = catalog(*model::quarter_car_plant({}));
  model::HalfCarParams h;
  h.cargo = model::CargoParams{};
  for (auto& m : catalog(*model::half_car_plant(h)))
    if (std::none_of(out.begin(), out.end(), [&](const Metric& o) { return o.name == m.name; }))
      out.push_back(std::move(m));
  return out;
}

std::span<const ReportRow> report_rows() {
  using enum Shown;
  static const ReportRow r[] = {
      {"ISO 2631 a_w (Wk) [m/s^2]", number, {"iso2631_aw_m_s2"}},
      {"comfort (ISO 2631-1 Annex C)", comfort, {"iso2631_aw_m_s2"}},
      {"VDV [m/s^1.75]", number, {"vdv_m_s1_75"}},
      {"body accel RMS [m/s^2]", number, {"body_accel_rms_m_s2"}},
      {"body accel peak [m/s^2]", number, {"body_accel_peak_m_s2"}},
      {"crest factor", number3, {"body_accel_crest_factor"}},
      {"floor peak [g] / fragility limit",
       limit,
       {"floor_peak_g", "fragility_exceeded", "fragility_margin_g"}},
      {"Grms in band [g]", number3, {"grms_g"}},
      {"time floor < -1 g (lift-off) [s]", number, {"time_liftoff_s"}},
      {"travel peak [m]", number, {"travel_peak_m"}, Shows::always, true},
      {"travel RMS [m]", number, {"travel_rms_m"}, Shows::always, true},
      {"margin to bump stop [m]", number, {"travel_margin_m"}},
      {"time beyond bump stop [s]", number, {"time_beyond_bump_stop_s"}, Shows::always, true},
      {"tyre load peak / static", number, {"tyre_load_peak_fraction"}, Shows::always, true},
      {"tyre load RMS / static", number, {"tyre_load_rms_fraction"}, Shows::always, true},
      {"time tyre unloaded [s]", number, {"time_tyre_unloaded_s"}, Shows::always, true},
      {"settling, deflection 5% [s]", settling, {"settle_deflection_5pct_s"}},
      {"settling, body 5% [s]", settling, {"settle_body_5pct_s"}},
      {"settling, body 2% [s]", settling, {"settle_body_2pct_s"}},
      {"actuator force peak [N]", number, {"force_peak_N"}, Shows::always, true},
      {"actuator force RMS [N]", number, {"force_rms_N"}, Shows::always, true},
      {"actuator power peak [W]", number, {"power_peak_W"}, Shows::always, true},
      {"actuator energy |P| dt [J]", number, {"energy_J"}, Shows::always, true},
      {"force flips [% of samples]", percent, {"chatter_flip_share"}, Shows::always, true},
      {"force flips, first-last [s]",
       span,
       {"chatter_flip_count", "chatter_first_s", "chatter_last_s"},
       Shows::always,
       true},
      {"force zig-zag [% acting]", percent, {"chatter_zigzag_share"}, Shows::always, true},
      {"force RMS > 50 Hz [N] (%)",
       with_share,
       {"force_rms_above_50hz_N", "force_hf_share"},
       Shows::always,
       true},
      {"force chatters", flag, {"chatter"}, Shows::always, true},
      {"demand delivered (projection) [%]",
       optional_percent,
       {"actuator_delivered_share"},
       Shows::demand},
      {"demand RMS [N]", number, {"actuator_demand_rms_N"}, Shows::demand},
      {"tracking error RMS [N]", number, {"actuator_tracking_rms_N"}, Shows::demand},
      {"tracking error peak [N]", number, {"actuator_tracking_peak_N"}, Shows::demand},
      {"time at a limit [%]", percent, {"actuator_at_limit_share"}, Shows::demand},
      {"stack voltage peak [V]", optional, {"actuator_voltage_peak_V"}, Shows::electrical},
      {"stack current peak [A]", optional, {"actuator_current_peak_A"}, Shows::electrical},
      {"electrical power peak [W]", optional, {"electrical_power_peak_W"}, Shows::electrical},
      {"electrical power mean [W]", optional, {"electrical_power_mean_W"}, Shows::electrical},
      {"electrical energy supplied [J]", optional, {"electrical_energy_J"}, Shows::electrical},
      {"stack beyond free stroke [% of time]",
       marked_percent,
       {"actuator_overstroke_share"},
       Shows::electrical},
      {"stack overloaded [% of time]",
       marked_percent,
       {"actuator_overload_share"},
       Shows::electrical},
      {"stack stroke peak [m]", optional, {"actuator_stack_stroke_peak_m"}, Shows::electrical},
      {"stack load min..max [N]",
       range,
       {"actuator_stack_load_min_N", "actuator_stack_load_max_N"},
       Shows::electrical},
      {"pitch peak [rad]", number, {"pitch_peak_rad"}, Shows::pitch},
      {"pitch RMS [rad]", number, {"pitch_rms_rad"}, Shows::pitch},
      {"pitch accel RMS [rad/s^2]", number, {"pitch_accel_rms_rad_s2"}, Shows::pitch},
      {"cargo a_w (Wk) [m/s^2]", number, {"cargo_iso2631_aw_m_s2"}, Shows::cargo},
      {"cargo accel RMS [m/s^2]", number, {"cargo_accel_rms_m_s2"}, Shows::cargo},
      {"cargo peak [g] / fragility limit",
       limit,
       {"cargo_peak_g", "cargo_fragility_exceeded", "cargo_fragility_margin_g"},
       Shows::cargo},
      {"cargo Grms in band [g]", number3, {"cargo_grms_g"}, Shows::cargo},
      {"cargo packaging force peak [N]", number, {"cargo_contact_force_peak_N"}, Shows::cargo},
      {"cargo off its packaging [s]", number, {"cargo_time_lifted_s"}, Shows::cargo},
      {"cargo lift-offs", whole, {"cargo_lift_offs"}, Shows::cargo},
      {"cargo highest gap [m]", number, {"cargo_gap_peak_m"}, Shows::cargo},
      {"cargo impact velocity [m/s]", number, {"cargo_impact_velocity_m_s"}, Shows::cargo},
  };
  return r;
}

std::span<const char* const> summary_metrics(Summary which) {
  static const char* const sweep[] = {"iso2631_aw_m_s2", "body_accel_rms_m_s2", "floor_peak_g",
                                      "travel_peak_m", "tyre_load_peak_fraction"};
  static const char* const tune[] = {
      "iso2631_aw_m_s2",        "vdv_m_s1_75",   "body_accel_rms_m_s2",
      "body_accel_peak_m_s2",   "travel_peak_m", "travel_margin_m",
      "tyre_load_rms_fraction", "force_peak_N",  "force_rms_N"};
  if (which == Summary::sweep) return sweep;
  return tune;
}

std::span<const Rename> renames() {
  // sweep's Table 2 columns before the catalog (the units came first, then the statistic)
  static const Rename r[] = {{"deflection_m_max", "deflection_max_m"},
                             {"deflection_m_min", "deflection_min_m"},
                             {"deflection_m_width", "deflection_width_m"},
                             {"velocity_m_per_s_max", "velocity_max_m_s"},
                             {"velocity_m_per_s_min", "velocity_min_m_s"},
                             {"velocity_m_per_s_width", "velocity_width_m_s"},
                             {"acceleration_m_per_s2_max", "acceleration_max_m_s2"},
                             {"acceleration_m_per_s2_min", "acceleration_min_m_s2"},
                             {"acceleration_m_per_s2_width", "acceleration_width_m_s2"}};
  return r;
}

std::span<const Alias> aliases() {
  static const Alias a[] = {{"aw", "iso2631_aw_m_s2"},
                            {"force_peak", "force_peak_N"},
                            {"force_rms", "force_rms_N"},
                            {"peak_accel", "body_accel_peak_m_s2"},
                            {"rms_accel", "body_accel_rms_m_s2"},
                            {"travel_peak", "travel_peak_m"},
                            {"travel_rms", "travel_rms_m"},
                            {"tyre_rms", "tyre_load_rms_fraction"},
                            {"vdv", "vdv_m_s1_75"}};
  return a;
}

std::string resolve_name(const std::string& name) {
  for (const Alias& a : aliases())
    if (name == a.alias) return a.name;
  return current_name(name);
}

std::string current_name(const std::string& name) {
  for (const Rename& r : renames())
    if (name == r.old_name) {
      static std::mutex m;
      static std::set<std::string> warned;
      std::lock_guard lock(m);
      if (warned.insert(name).second)
        std::cerr << "ridelab: warning: metric '" << r.old_name << "' is now '" << r.name
                  << "' (the old name still works, for now)\n";
      return r.name;
    }
  return name;
}

}  // namespace ridelab::evaluation
