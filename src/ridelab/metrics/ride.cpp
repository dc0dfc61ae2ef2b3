#include "ridelab/metrics/ride.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/spectrum.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"

namespace ridelab::metrics {

void RideConfig::validate() const {
  if (!(std::isfinite(bump_stop_m) && bump_stop_m > 0))
    throw FieldError("bump_stop_m", "must be > 0, got " + shown_number(bump_stop_m));
  if (!(std::isfinite(fragility_g) && fragility_g > 0))
    throw FieldError("fragility_g", "must be > 0, got " + shown_number(fragility_g));
  if (!(std::isfinite(grms_low_hz) && grms_low_hz >= 0 && std::isfinite(grms_high_hz) &&
        grms_high_hz > grms_low_hz))
    throw FieldError("grms_band_hz", "must be [low, high] with 0 <= low < high, got [" +
                                         shown_number(grms_low_hz) + ", " +
                                         shown_number(grms_high_hz) + "]");
}

double settling_time(std::span<const double> t, std::span<const double> x, double fraction) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double final_value = x.back();
  double excursion = 0;
  for (double v : x)
    excursion = std::max(excursion, std::fabs(v - final_value));
  if (excursion == 0) return t.front();
  const double band = fraction * excursion;
  std::size_t last_out = 0;
  bool any_out = false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::fabs(x[i] - final_value) > band) {
      last_out = i;
      any_out = true;
    }
  if (!any_out) return t.front();
  const std::size_t settled = last_out + 1;
  if (settled >= x.size()) return std::numeric_limits<double>::quiet_NaN();
  const double t_settled = t[settled];
  if (t_settled > t.front() + 0.9 * (t.back() - t.front()))
    return std::numeric_limits<double>::quiet_NaN();
  return t_settled;
}

namespace {

CornerMetrics corner_metrics(const sim::Trace& tr, const model::Plant& plant,
                             const model::Corner& c, const RideConfig& cfg, double dt) {
  const auto& names = plant.signals();
  const auto& defl = tr[names[c.deflection].name];
  const auto& tyre = tr[names[c.tyre_force].name];
  const auto& force = tr[names[c.force].name];
  const auto& vel = tr[names[c.velocity].name];
  CornerMetrics m;
  m.prefix = c.prefix;
  for (double d : defl) {
    m.travel_peak_m = std::max(m.travel_peak_m, std::fabs(d));
    if (std::fabs(d) > cfg.bump_stop_m) m.time_beyond_bump_stop_s += dt;
  }
  m.travel_rms_m = rms(defl);
  m.travel_margin_m = cfg.bump_stop_m - m.travel_peak_m;
  m.static_load_N = c.static_load_N;
  double tyre_peak = 0;
  for (double f : tyre) {
    tyre_peak = std::max(tyre_peak, std::fabs(f));
    if (f <= -m.static_load_N) m.time_tyre_unloaded_s += dt;
  }
  m.tyre_load_peak_fraction = tyre_peak / m.static_load_N;
  m.tyre_load_rms_fraction = rms(tyre) / m.static_load_N;
  for (std::size_t i = 0; i < force.size(); ++i) {
    m.force_peak_N = std::max(m.force_peak_N, std::fabs(force[i]));
    const double power = std::fabs(force[i] * vel[i]);
    m.power_peak_W = std::max(m.power_peak_W, power);
    m.energy_J += power * dt;
  }
  m.force_rms_N = rms(force);
  m.chatter = chatter_metrics(tr.t_s(), force);
  return m;
}

// A piezo stack's limits from one corner's columns (prefix p, n samples), merged into m: the
// largest share and peak, the extremes over the corners.
void stack_limits(RideMetrics& m, const sim::Trace& tr, const std::string& p, double n) {
  if (!tr.has(p + "stack_overstroke")) return;
  const auto& stroke = tr[p + "stack_stroke_m"];
  const auto& load = tr[p + "stack_load_N"];
  const auto& over_s = tr[p + "stack_overstroke"];
  const auto& over_l = tr[p + "stack_overload"];
  double os = 0, ol = 0, peak = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < stroke.size(); ++i) {
    os += over_s[i] != 0 ? 1 : 0;
    ol += over_l[i] != 0 ? 1 : 0;
    peak = std::max(peak, std::fabs(stroke[i]));
    lo = std::min(lo, load[i]);
    hi = std::max(hi, load[i]);
  }
  const bool none = std::isnan(m.overstroke_share);  // fmax/fmin: NaN gives way
  m.overstroke_share = none ? os / n : std::max(m.overstroke_share, os / n);
  m.overload_share = none ? ol / n : std::max(m.overload_share, ol / n);
  m.stack_stroke_peak_m = std::fmax(m.stack_stroke_peak_m, peak);
  m.stack_load_min_N = std::fmin(m.stack_load_min_N, lo);
  m.stack_load_max_N = std::fmax(m.stack_load_max_N, hi);
}

// The actuator columns control::Actuator records: each corner's tracking, the worst in m; the
// piezo stack's electrical side summed, its limits' worst.
void actuator_metrics(RideMetrics& m, const sim::Trace& tr, const model::Plant& plant) {
  const auto& info = plant.signals();
  bool first = true;
  std::vector<double> power;
  for (const model::Corner& c : plant.corners()) {
    const std::string& p = c.prefix;
    if (!tr.has(p + "demand_N")) continue;
    const auto& d = tr[p + "demand_N"];
    const auto& u = tr[info[c.force].name];
    const auto& lim = tr[p + "at_limit"];
    double ss = 0, peak = 0, ud = 0, dd = 0, limited = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double e = d[i] - u[i];
      ss += e * e;
      peak = std::max(peak, std::fabs(e));
      ud += u[i] * d[i];
      dd += d[i] * d[i];
      limited += lim[i] != 0 ? 1 : 0;
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, d.size()));
    const double share = dd > 0 ? ud / dd : kNoValue;  // no demand: no share of it
    m.demand_rms_N = first ? std::sqrt(dd / n) : std::max(m.demand_rms_N, std::sqrt(dd / n));
    m.tracking_rms_N = first ? std::sqrt(ss / n) : std::max(m.tracking_rms_N, std::sqrt(ss / n));
    m.tracking_peak_N = first ? peak : std::max(m.tracking_peak_N, peak);
    m.delivered_share = first ? share : std::fmin(m.delivered_share, share);
    m.at_limit_share = first ? limited / n : std::max(m.at_limit_share, limited / n);
    first = false;
    m.has_demand = true;
    if (!tr.has(p + "electrical_energy_J")) continue;
    const auto peak_abs = [](const std::vector<double>& x) {
      double v = 0;
      for (double a : x)
        v = std::max(v, std::fabs(a));
      return v;
    };
    const auto& pw = tr[p + "electrical_power_W"];
    const auto& en = tr[p + "electrical_energy_J"];
    const bool none = std::isnan(m.voltage_peak_V);
    m.voltage_peak_V = none ? peak_abs(tr[p + "voltage_V"])
                            : std::max(m.voltage_peak_V, peak_abs(tr[p + "voltage_V"]));
    m.current_peak_A = none ? peak_abs(tr[p + "current_A"])
                            : std::max(m.current_peak_A, peak_abs(tr[p + "current_A"]));
    power.resize(pw.size(), 0.0);
    for (std::size_t i = 0; i < pw.size(); ++i)
      power[i] += pw[i];
    m.electrical_energy_J = (none ? 0.0 : m.electrical_energy_J) + (en.empty() ? 0.0 : en.back());
    stack_limits(m, tr, p, n);
  }
  if (!power.empty()) {
    double peak = 0, sum = 0;
    // the power column is each sample's mean over the period before it: row 0 has none
    for (std::size_t i = 1; i < power.size(); ++i) {
      peak = std::max(peak, std::fabs(power[i]));
      sum += power[i];
    }
    m.electrical_power_peak_W = peak;
    m.electrical_power_mean_W =
        power.size() > 1 ? sum / static_cast<double>(power.size() - 1) : 0.0;
  }
}

CargoMetrics cargo_metrics(const sim::Trace& tr, const model::Plant& plant, const RideConfig& cfg,
                           double fs, double dt) {
  const auto& info = plant.signals();
  const model::CargoSignals& cs = plant.cargo();
  const auto& a = tr[info[cs.acceleration].name];
  const auto& gap = tr[info[cs.gap].name];
  const auto& force = tr[info[cs.contact_force].name];
  const auto& rel = tr[info[cs.relative_velocity].name];
  CargoMetrics m;
  m.accel = signal_acceleration_metrics(tr, plant, cs.acceleration);
  m.peak_g = m.accel.peak / kStandardGravity;
  m.fragility_margin_g = cfg.fragility_g - m.peak_g;
  m.fragility_exceeded = m.peak_g > cfg.fragility_g;
  const Spectrum sp = periodogram(a, fs);
  m.grms_g = band_rms(sp, cfg.grms_low_hz, std::min(cfg.grms_high_hz, fs / 2)) / kStandardGravity;
  for (double f : force)
    m.contact_force_peak_N = std::max(m.contact_force_peak_N, std::fabs(f));
  bool lifted = false;
  for (std::size_t i = 0; i < gap.size(); ++i) {
    const bool now = gap[i] > 0;
    if (now) m.time_lifted_s += dt;
    m.gap_peak_m = std::max(m.gap_peak_m, gap[i]);
    if (now && !lifted) m.lift_offs += 1;
    // landing between samples i-1 and i: the closing speed is the cargo's velocity relative
    // to the floor at the last sample of the flight
    if (!now && lifted) m.impact_velocity_m_s = std::max(m.impact_velocity_m_s, -rel[i - 1]);
    lifted = now;
  }
  return m;
}

}  // namespace

AccelerationMetrics signal_acceleration_metrics(const sim::Trace& tr, const model::Plant& plant,
                                                std::size_t signal, std::size_t first) {
  const auto& t = tr.t_s();
  if (t.size() < first + 3)
    throw std::invalid_argument("fewer than 3 samples for the acceleration's metrics");
  const auto tail = [&](std::size_t column) {
    return std::span<const double>(tr[plant.signals().at(column).name]).subspan(first);
  };
  // the rate as ride_metrics takes it, 1 / (t1 - t0): a trace's clock is t0 + k dt, so this is
  // 1 / dt, as Python's analyze(dt = 1 / rate) takes it too
  const double fs = 1.0 / (t[1] - t[0]);
  const std::size_t v = plant.velocity_signal(signal);
  if (v >= plant.signals().size()) return acceleration_metrics(tail(signal), fs);
  return acceleration_metrics(tail(signal), period_means(tail(v), fs), fs);
}

RideMetrics ride_metrics(const sim::Trace& tr, const model::QuarterCarParams& vehicle,
                         const RideConfig& cfg) {
  return ride_metrics(tr, *model::quarter_car_plant(vehicle), cfg);
}

RideMetrics ride_metrics(const sim::Trace& tr, const model::Plant& plant, const RideConfig& cfg) {
  const std::size_t n = tr.size();
  if (n < kMinTraceSamples)
    throw std::invalid_argument("the trace is too short for metrics (" + std::to_string(n) +
                                " samples, fewer than " + std::to_string(kMinTraceSamples) + ")");
  const auto& t = tr.t_s();
  const double dt = t[1] - t[0];
  const double fs = 1.0 / dt;
  const auto& info = plant.signals();
  const auto& floor = tr[info[plant.floor_acceleration()].name];
  RideMetrics m;
  m.body = signal_acceleration_metrics(tr, plant, plant.floor_acceleration());

  m.bump_stop_m = cfg.bump_stop_m;
  std::vector<CornerMetrics> corners;
  for (const auto& c : plant.corners())
    corners.push_back(corner_metrics(tr, plant, c, cfg, dt));
  // the worst corner in the summary fields
  double force_ss = 0, hf_ss = 0;
  ChatterMetrics& ch = m.chatter;
  ch.threshold_N = corners.front().chatter.threshold_N;
  for (const auto& c : corners) {
    m.travel_peak_m = std::max(m.travel_peak_m, c.travel_peak_m);
    m.travel_rms_m = std::max(m.travel_rms_m, c.travel_rms_m);
    m.time_beyond_bump_stop_s = std::max(m.time_beyond_bump_stop_s, c.time_beyond_bump_stop_s);
    m.tyre_load_peak_fraction = std::max(m.tyre_load_peak_fraction, c.tyre_load_peak_fraction);
    m.tyre_load_rms_fraction = std::max(m.tyre_load_rms_fraction, c.tyre_load_rms_fraction);
    m.time_tyre_unloaded_s = std::max(m.time_tyre_unloaded_s, c.time_tyre_unloaded_s);
    m.force_peak_N = std::max(m.force_peak_N, c.force_peak_N);
    force_ss += c.force_rms_N * c.force_rms_N;
    const ChatterMetrics& k = c.chatter;
    ch.threshold_N = std::min(ch.threshold_N, k.threshold_N);
    ch.flip_count = std::max(ch.flip_count, k.flip_count);
    ch.flip_share = std::max(ch.flip_share, k.flip_share);
    ch.zigzag_share = std::max(ch.zigzag_share, k.zigzag_share);
    // fmin / fmax: NaN (no flip) gives way to a corner's time
    ch.first_s = std::fmin(ch.first_s, k.first_s);
    ch.last_s = std::fmax(ch.last_s, k.last_s);
    hf_ss += k.rms_above_50hz_N * k.rms_above_50hz_N;
    ch.chatter = ch.chatter || k.chatter;
  }
  m.travel_margin_m = cfg.bump_stop_m - m.travel_peak_m;
  m.static_load_N = corners.front().static_load_N;
  for (const auto& c : corners)
    m.static_load_N = std::min(m.static_load_N, c.static_load_N);
  m.force_rms_N = corners.size() == 1 ? corners.front().force_rms_N : std::sqrt(force_ss);
  if (corners.size() == 1) {
    ch = corners.front().chatter;
  } else {
    ch.rms_above_50hz_N = std::sqrt(hf_ss);
    ch.hf_share = m.force_rms_N > 0 ? ch.rms_above_50hz_N / m.force_rms_N : 0.0;
  }

  const auto& first_defl = tr[info[plant.corners().front().deflection].name];
  m.settle_deflection_2pct_s = settling_time(t, first_defl, 0.02);
  m.settle_deflection_5pct_s = settling_time(t, first_defl, 0.05);
  const auto& body = tr["body_m"];
  m.settle_body_2pct_s = settling_time(t, body, 0.02);
  m.settle_body_5pct_s = settling_time(t, body, 0.05);

  m.floor_peak_g = m.body.peak / kStandardGravity;
  m.fragility_g = cfg.fragility_g;
  m.fragility_margin_g = cfg.fragility_g - m.floor_peak_g;
  m.fragility_exceeded = m.floor_peak_g > cfg.fragility_g;
  m.grms_low_hz = cfg.grms_low_hz;
  m.grms_high_hz = std::min(cfg.grms_high_hz, fs / 2);
  const Spectrum sp = periodogram(floor, fs);
  m.grms_g = band_rms(sp, m.grms_low_hz, m.grms_high_hz) / kStandardGravity;
  for (double a : floor)
    if (a < -kStandardGravity) m.time_liftoff_s += dt;

  // power: each actuator's force times its suspension velocity, summed over the actuators
  std::vector<std::pair<const std::vector<double>*, const std::vector<double>*>> fv;
  for (const auto& c : plant.corners())
    fv.emplace_back(&tr[info[c.force].name], &tr[info[c.velocity].name]);
  for (std::size_t i = 0; i < n; ++i) {
    double p = 0, e = 0;
    for (const auto& [force, velocity] : fv) {
      const double pc = (*force)[i] * (*velocity)[i];
      p += pc;
      e += std::fabs(pc);
    }
    m.power_peak_W = std::max(m.power_peak_W, std::fabs(p));
    m.energy_J += e * dt;
  }
  actuator_metrics(m, tr, plant);
  if (corners.size() > 1) m.corners = std::move(corners);
  if (tr.has("pitch_rad")) {
    m.has_pitch = true;
    for (double v : tr["pitch_rad"])
      m.pitch_peak_rad = std::max(m.pitch_peak_rad, std::fabs(v));
    m.pitch_rms_rad = rms(tr["pitch_rad"]);
    m.pitch_accel_rms_rad_s2 = rms(tr["pitch_accel_rad_s2"]);
  }
  if (plant.cargo().present) m.cargo = cargo_metrics(tr, plant, cfg, fs, dt);
  return m;
}

std::vector<std::pair<std::string, double>> named_values(const RideMetrics& m) {
  std::vector<std::pair<std::string, double>> v = {
      {"body_accel_peak_m_s2", m.body.peak},
      {"body_accel_rms_m_s2", m.body.rms},
      {"body_accel_crest_factor", m.body.crest_factor},
      {"iso2631_aw_m_s2", m.body.aw},
      {"vdv_m_s1_75", m.body.vdv},
      {"travel_peak_m", m.travel_peak_m},
      {"travel_rms_m", m.travel_rms_m},
      {"travel_margin_m", m.travel_margin_m},
      {"time_beyond_bump_stop_s", m.time_beyond_bump_stop_s},
      {"tyre_load_peak_fraction", m.tyre_load_peak_fraction},
      {"tyre_load_rms_fraction", m.tyre_load_rms_fraction},
      {"time_tyre_unloaded_s", m.time_tyre_unloaded_s},
      {"settle_deflection_2pct_s", m.settle_deflection_2pct_s},
      {"settle_deflection_5pct_s", m.settle_deflection_5pct_s},
      {"settle_body_2pct_s", m.settle_body_2pct_s},
      {"settle_body_5pct_s", m.settle_body_5pct_s},
      {"floor_peak_g", m.floor_peak_g},
      {"fragility_margin_g", m.fragility_margin_g},
      {"fragility_exceeded", m.fragility_exceeded ? 1.0 : 0.0},
      {"grms_g", m.grms_g},
      {"time_liftoff_s", m.time_liftoff_s},
      {"force_peak_N", m.force_peak_N},
      {"force_rms_N", m.force_rms_N},
      {"power_peak_W", m.power_peak_W},
      {"energy_J", m.energy_J}};
  const auto chatter = [&v](const std::string& p, const ChatterMetrics& c) {
    v.insert(v.end(), {{p + "chatter_flip_share", c.flip_share},
                       {p + "chatter_flip_count", static_cast<double>(c.flip_count)},
                       {p + "chatter_first_s", c.first_s},
                       {p + "chatter_last_s", c.last_s},
                       {p + "chatter_zigzag_share", c.zigzag_share},
                       {p + "force_rms_above_50hz_N", c.rms_above_50hz_N},
                       {p + "force_hf_share", c.hf_share},
                       {p + "chatter", c.chatter ? 1.0 : 0.0}});
  };
  chatter("", m.chatter);
  v.insert(v.end(), {{"actuator_demand_rms_N", m.has_demand ? m.demand_rms_N : m.force_rms_N},
                     {"actuator_tracking_rms_N", m.tracking_rms_N},
                     {"actuator_tracking_peak_N", m.tracking_peak_N},
                     {"actuator_delivered_share", m.delivered_share},
                     {"actuator_at_limit_share", m.at_limit_share},
                     {"actuator_voltage_peak_V", m.voltage_peak_V},
                     {"actuator_current_peak_A", m.current_peak_A},
                     {"electrical_power_peak_W", m.electrical_power_peak_W},
                     {"electrical_power_mean_W", m.electrical_power_mean_W},
                     {"electrical_energy_J", m.electrical_energy_J},
                     {"actuator_overstroke_share", m.overstroke_share},
                     {"actuator_overload_share", m.overload_share},
                     {"actuator_stack_stroke_peak_m", m.stack_stroke_peak_m},
                     {"actuator_stack_load_min_N", m.stack_load_min_N},
                     {"actuator_stack_load_max_N", m.stack_load_max_N}});
  for (const CornerMetrics& c : m.corners) {
    const std::string& p = c.prefix;
    v.insert(v.end(), {{p + "travel_peak_m", c.travel_peak_m},
                       {p + "travel_rms_m", c.travel_rms_m},
                       {p + "travel_margin_m", c.travel_margin_m},
                       {p + "time_beyond_bump_stop_s", c.time_beyond_bump_stop_s},
                       {p + "tyre_load_peak_fraction", c.tyre_load_peak_fraction},
                       {p + "tyre_load_rms_fraction", c.tyre_load_rms_fraction},
                       {p + "time_tyre_unloaded_s", c.time_tyre_unloaded_s},
                       {p + "force_peak_N", c.force_peak_N},
                       {p + "force_rms_N", c.force_rms_N},
                       {p + "power_peak_W", c.power_peak_W},
                       {p + "energy_J", c.energy_J}});
    chatter(p, c.chatter);
  }
  if (m.has_pitch)
    v.insert(v.end(), {{"pitch_peak_rad", m.pitch_peak_rad},
                       {"pitch_rms_rad", m.pitch_rms_rad},
                       {"pitch_accel_rms_rad_s2", m.pitch_accel_rms_rad_s2}});
  if (m.cargo) {
    const CargoMetrics& c = *m.cargo;
    v.insert(v.end(), {{"cargo_accel_peak_m_s2", c.accel.peak},
                       {"cargo_accel_rms_m_s2", c.accel.rms},
                       {"cargo_iso2631_aw_m_s2", c.accel.aw},
                       {"cargo_peak_g", c.peak_g},
                       {"cargo_grms_g", c.grms_g},
                       {"cargo_fragility_margin_g", c.fragility_margin_g},
                       {"cargo_fragility_exceeded", c.fragility_exceeded ? 1.0 : 0.0},
                       {"cargo_contact_force_peak_N", c.contact_force_peak_N},
                       {"cargo_time_lifted_s", c.time_lifted_s},
                       {"cargo_lift_offs", c.lift_offs},
                       {"cargo_gap_peak_m", c.gap_peak_m},
                       {"cargo_impact_velocity_m_s", c.impact_velocity_m_s}});
  }
  return v;
}

std::vector<std::string> metric_names(const model::Plant& plant) {
  RideMetrics m;
  if (plant.corners().size() > 1)
    for (const auto& c : plant.corners()) {
      CornerMetrics k;
      k.prefix = c.prefix;
      m.corners.push_back(k);
    }
  m.has_pitch = plant.signal_index("pitch_rad") < plant.signals().size();
  if (plant.cargo().present) m.cargo = CargoMetrics{};
  std::vector<std::string> names;
  for (const auto& [name, value] : named_values(m))
    names.push_back(name);
  return names;
}

}  // namespace ridelab::metrics
