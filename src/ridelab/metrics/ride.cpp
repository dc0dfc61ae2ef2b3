#include "ridelab/metrics/ride.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/spectrum.hpp"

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

RideMetrics ride_metrics(const sim::Trace& tr, const model::QuarterCarParams& vehicle,
                         const RideConfig& cfg) {
  const std::size_t n = tr.size();
  if (n < kMinTraceSamples)
    throw std::invalid_argument("the trace is too short for metrics (" + std::to_string(n) +
                                " samples, fewer than " + std::to_string(kMinTraceSamples) + ")");
  const double dt = tr.t_s[1] - tr.t_s[0];
  const double fs = 1.0 / dt;
  RideMetrics m;
  m.body = acceleration_metrics(tr.body_accel_m_per_s2, fs);

  m.bump_stop_m = cfg.bump_stop_m;
  for (double d : tr.deflection_m) {
    m.travel_peak_m = std::max(m.travel_peak_m, std::fabs(d));
    if (std::fabs(d) > cfg.bump_stop_m) m.time_beyond_bump_stop_s += dt;
  }
  m.travel_rms_m = rms(tr.deflection_m);
  m.travel_margin_m = cfg.bump_stop_m - m.travel_peak_m;

  m.static_load_N = (vehicle.body_mass_kg + vehicle.wheel_mass_kg) * kStandardGravity;
  double tyre_peak = 0;
  for (double f : tr.tyre_force_N) {
    tyre_peak = std::max(tyre_peak, std::fabs(f));
    if (f <= -m.static_load_N) m.time_tyre_unloaded_s += dt;
  }
  m.tyre_load_peak_fraction = tyre_peak / m.static_load_N;
  m.tyre_load_rms_fraction = rms(tr.tyre_force_N) / m.static_load_N;

  m.settle_deflection_2pct_s = settling_time(tr.t_s, tr.deflection_m, 0.02);
  m.settle_deflection_5pct_s = settling_time(tr.t_s, tr.deflection_m, 0.05);
  m.settle_body_2pct_s = settling_time(tr.t_s, tr.body_m, 0.02);
  m.settle_body_5pct_s = settling_time(tr.t_s, tr.body_m, 0.05);

  m.floor_peak_g = m.body.peak / kStandardGravity;
  m.fragility_g = cfg.fragility_g;
  m.fragility_margin_g = cfg.fragility_g - m.floor_peak_g;
  m.fragility_exceeded = m.floor_peak_g > cfg.fragility_g;
  m.grms_low_hz = cfg.grms_low_hz;
  m.grms_high_hz = std::min(cfg.grms_high_hz, fs / 2);
  const Spectrum sp = periodogram(tr.body_accel_m_per_s2, fs);
  m.grms_g = band_rms(sp, m.grms_low_hz, m.grms_high_hz) / kStandardGravity;
  for (double a : tr.body_accel_m_per_s2)
    if (a < -kStandardGravity) m.time_liftoff_s += dt;

  for (std::size_t i = 0; i < n; ++i) {
    const double f = tr.force_N[i];
    const double p = f * tr.velocity_m_per_s[i];  // force times suspension velocity
    m.force_peak_N = std::max(m.force_peak_N, std::fabs(f));
    m.power_peak_W = std::max(m.power_peak_W, std::fabs(p));
    m.energy_J += std::fabs(p) * dt;
  }
  m.force_rms_N = rms(tr.force_N);
  return m;
}

std::vector<std::pair<std::string, double>> named_values(const RideMetrics& m) {
  return {{"body_accel_peak_m_s2", m.body.peak},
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
}

}  // namespace ridelab::metrics
