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
