#include "ridelab/metrics/cargo_protection.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/metrics/ride.hpp"

namespace ridelab::metrics {
namespace {

void positive_band(double lo, double hi, const char* key) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0 && hi > lo))
    throw FieldError(key, "must be [low, high] in Hz with 0 < low < high, got [" +
                              shown_number(lo) + ", " + shown_number(hi) + "]");
}

// The grid of a band: a given band must lie below Nyquist, and beyond fs / 10 it costs a note
// (peaks sampled fewer than 10 times a cycle read up to 5% low, 23% of damage at b = 5); a
// default band is clipped to fs / 10.
std::vector<double> grid(double lo, double hi, bool given, double fs, const char* key,
                         std::vector<std::string>& notes) {
  const double nyquist = fs / 2, accurate = fs / 10;
  if (given && hi >= nyquist)
    throw FieldError(key, "the band reaches " + shown_number(hi) + " Hz, at or beyond the " +
                              "Nyquist frequency of the record (" + shown_number(nyquist) +
                              " Hz at " + shown_number(fs) + " Hz sampling)");
  if (!given) hi = std::min(hi, accurate);
  if (!(hi > lo))
    throw FieldError(key, "at " + shown_number(fs) + " Hz sampling the band [" + shown_number(lo) +
                              ", " + shown_number(hi) + "] Hz is empty below " +
                              shown_number(accurate) + " Hz (a tenth of the sample rate)");
  if (given && hi > accurate)
    notes.push_back(std::string(key) + ": above " + shown_number(accurate) +
                    " Hz (a tenth of the sample rate) the responses' peaks are sampled fewer "
                    "than 10 times a cycle and read up to 5% low");
  return log_frequency_grid(lo, hi, 12);
}

// fds_rainflow with every oscillator sampled at least kFdsPointsPerPeriod times a period: the
// record linearly interpolated L times finer (what the ramp-invariant filter assumes between
// samples anyway, so the response at the record's own samples is unchanged), so that rainflow
// sees the response's peaks, not samples beside them (at 10 a period they read up to 5% low,
// 23% of the damage at b = 5).
constexpr double kFdsPointsPerPeriod = 40;
FatigueDamageSpectrum fds_oversampled(const std::vector<double>& x, double fs,
                                      const std::vector<double>& f, double q, double b,
                                      FdsStart start) {
  FatigueDamageSpectrum out;
  out.start = start;
  out.frequency_hz = f;
  out.damage.assign(f.size(), 0.0);
  std::size_t k = 0;
  while (k < f.size()) {
    const auto factor = [&](double fk) {
      return static_cast<std::size_t>(std::max(1.0, std::ceil(kFdsPointsPerPeriod * fk / fs)));
    };
    const std::size_t L = factor(f[k]);
    std::size_t end = k;
    while (end < f.size() && factor(f[end]) == L)
      ++end;
    std::vector<double> fine;
    if (L == 1) {
      fine = x;
    } else {
      fine.reserve((x.size() - 1) * L + 1);
      for (std::size_t i = 0; i + 1 < x.size(); ++i)
        for (std::size_t j = 0; j < L; ++j)
          fine.push_back(x[i] +
                         (x[i + 1] - x[i]) * static_cast<double>(j) / static_cast<double>(L));
      fine.push_back(x.back());
    }
    const std::vector<double> group(f.begin() + static_cast<std::ptrdiff_t>(k),
                                    f.begin() + static_cast<std::ptrdiff_t>(end));
    const FatigueDamageSpectrum part =
        fds_rainflow(fine, fs * static_cast<double>(L), group, q, b, start);
    out.b = part.b, out.q = part.q;
    for (std::size_t i = k; i < end; ++i)
      out.damage[i] = part.damage[i - k];
    k = end;
  }
  out.duration_s = static_cast<double>(x.size()) / fs;
  return out;
}

}  // namespace

void CargoProtectionConfig::validate() const {
  if (!(std::isfinite(grms_low_hz) && grms_low_hz >= 0 && std::isfinite(grms_high_hz) &&
        grms_high_hz > grms_low_hz))
    throw FieldError("grms_band_hz", "must be [low, high] with 0 <= low < high, got [" +
                                         shown_number(grms_low_hz) + ", " +
                                         shown_number(grms_high_hz) + "]");
  if (psd_segment != 0 && psd_segment < 16)
    throw FieldError("psd_segment",
                     "must be 0 (chosen from the record) or at least 16 samples, "
                     "got " +
                         std::to_string(psd_segment));
  if (psd_segment != 0) {  // a length with a large prime factor makes the FFT quadratic
    std::size_t n = psd_segment;
    for (std::size_t p : {2, 3, 5, 7})
      while (n % p == 0)
        n /= p;
    if (n != 1)
      throw FieldError("psd_segment",
                       "must have no prime factor above 7 (the FFT's length: "
                       "1000, 1024, 2048, ...), got " +
                           std::to_string(psd_segment));
  }
  if (!(std::isfinite(srs_q) && srs_q > 0.5))
    throw FieldError("srs_q", "must be a quality factor above 0.5, got " + shown_number(srs_q));
  positive_band(srs_low_hz, srs_high_hz, "srs_band_hz");
  // b between 3 (welded steel) and about 25 in the literature; beyond 30 the damage of a large
  // record overflows a double
  if (!(std::isfinite(fatigue_b) && fatigue_b > 0 && fatigue_b <= 30))
    throw FieldError("fatigue_b", "must be a fatigue exponent > 0 and at most 30, got " +
                                      shown_number(fatigue_b));
  if (!(std::isfinite(fds_q) && fds_q > 0.5))
    throw FieldError("fds_q", "must be a quality factor above 0.5, got " + shown_number(fds_q));
  positive_band(fds_low_hz, fds_high_hz, "fds_band_hz");
  if (!(std::isfinite(rms_window_s) && rms_window_s > 0))
    throw FieldError("rms_window_s",
                     "must be a positive time [s], got " + shown_number(rms_window_s));
  if (!(std::isfinite(critical_delta_v_m_s) && critical_delta_v_m_s >= 0))
    throw FieldError("critical_delta_v_m_s",
                     "must be >= 0 (0: not given), got " + shown_number(critical_delta_v_m_s));
  if (!(std::isfinite(critical_acceleration_g) && critical_acceleration_g >= 0))
    throw FieldError("critical_acceleration_g",
                     "must be >= 0 (0: not given), got " + shown_number(critical_acceleration_g));
  if ((critical_delta_v_m_s > 0) != (critical_acceleration_g > 0))
    throw FieldError(critical_delta_v_m_s > 0 ? "critical_acceleration_g" : "critical_delta_v_m_s",
                     "a damage boundary needs both critical_delta_v_m_s and "
                     "critical_acceleration_g");
}

namespace {

FatigueDamageSpectrum compute_profile_damage(const PsdProfile& profile,
                                             const FatigueDamageSpectrum& trip) {
  Spectrum s;
  s.df = 0.005;  // 20 bins across the narrowest SDOF (1 Hz, Q = 10) of a default grid
  // beyond the profile's last breakpoint its PSD is 0, and those bins add exact zeros to the
  // moments: the grid ends two bins past the last breakpoint or the last oscillator
  const double top = std::max(profile.frequency_hz.back(), trip.frequency_hz.back()) + 2 * s.df;
  for (std::size_t k = 0; static_cast<double>(k) * s.df <= top; ++k) {
    const double f = static_cast<double>(k) * s.df;
    s.f.push_back(f);
    s.psd.push_back(profile.psd_at(f));
  }
  return fds_dirlik(s, trip.frequency_hz, trip.q, trip.b, 1.0);
}

// The memo's key: every number the result depends on, bit for bit.
std::string damage_key(const PsdProfile& profile, const FatigueDamageSpectrum& trip) {
  std::string key;
  const auto put = [&key](double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  const auto put_all = [&](const std::vector<double>& v) {
    put(static_cast<double>(v.size()));
    for (const double x : v)
      put(x);
  };
  put_all(profile.frequency_hz);
  put_all(profile.psd_g2_per_hz);
  put_all(trip.frequency_hz);
  put(trip.q);
  put(trip.b);
  return key;
}

}  // namespace

FatigueDamageSpectrum profile_damage_per_second(const PsdProfile& profile,
                                                const FatigueDamageSpectrum& trip) {
  static std::mutex mutex;
  static std::map<std::string, FatigueDamageSpectrum> memo;
  const std::string key = damage_key(profile, trip);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = memo.find(key); it != memo.end()) return it->second;
  }
  // computed outside the lock: threads asking for different profiles do not wait on each other
  FatigueDamageSpectrum d = compute_profile_damage(profile, trip);
  const std::lock_guard<std::mutex> lock(mutex);
  if (memo.size() >= 64) memo.clear();
  memo.emplace(key, d);
  return d;
}

CargoProtection cargo_protection(std::span<const double> a, double fs,
                                 const CargoProtectionConfig& cfg,
                                 const std::vector<PsdProfile>& profiles, std::string signal,
                                 std::string column) {
  cfg.validate();
  if (!(fs > 0) || !std::isfinite(fs))
    throw std::invalid_argument("the sample rate must be positive, got " + shown_number(fs));
  CargoProtection out;
  out.signal = std::move(signal);
  out.column = std::move(column);
  out.sample_rate_hz = fs;
  out.duration_s = static_cast<double>(a.size()) / fs;
  std::vector<double> g(a.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    g[i] = a[i] / kStandardGravity;

  // PSD (Welch) and Grms
  if (cfg.psd_segment > a.size())
    throw FieldError("psd_segment", std::to_string(cfg.psd_segment) +
                                        " samples is longer than the record (" +
                                        std::to_string(a.size()) + " samples)");
  try {
    out.psd_segment = cfg.psd_segment ? cfg.psd_segment : default_psd_segment(a.size(), fs);
  } catch (const std::invalid_argument& e) {
    throw FieldError("psd_segment", std::string("the record is too short: ") + e.what());
  }
  out.psd_g2_per_hz = welch(g, fs, out.psd_segment);
  out.grms_low_hz = cfg.grms_low_hz;
  out.grms_high_hz = std::min(cfg.grms_high_hz, fs / 2);
  if (!(out.grms_high_hz > out.grms_low_hz))
    throw FieldError("grms_band_hz", "the band starts at " + shown_number(cfg.grms_low_hz) +
                                         " Hz, at or above the Nyquist frequency (" +
                                         shown_number(fs / 2) + " Hz)");
  out.grms_g = cell_band_rms(out.psd_g2_per_hz, out.grms_low_hz, out.grms_high_hz);

  // shocks and fatigue about the record's median, as largest_shock() measures them: a log that
  // records gravity (1 g at rest) would otherwise start with a 1 g step into every oscillator
  std::vector<double> centred = g;
  const double mid = median(g);
  for (double& v : centred)
    v -= mid;
  // shocks
  const std::vector<double> srs_f =
      grid(cfg.srs_low_hz, cfg.srs_high_hz, cfg.srs_band_given, fs, "srs_band_hz", out.notes);
  out.srs_g = shock_response_spectrum(centred, fs, srs_f, cfg.srs_q);
  out.largest_shock = largest_shock(a, fs);
  {
    const double t0 = out.largest_shock.t_begin_s - 1, t1 = out.largest_shock.t_end_s + 1;
    const auto i0 = static_cast<std::size_t>(std::max(0.0, std::floor(t0 * fs)));
    const auto i1 = std::min(centred.size(), static_cast<std::size_t>(std::ceil(t1 * fs)) + 1);
    if (i1 > i0 + 1)
      out.event_srs_g = shock_response_spectrum(
          std::span<const double>(centred.data() + i0, i1 - i0), fs, srs_f, cfg.srs_q);
    else
      out.event_srs_g = out.srs_g;
  }
  if (cfg.critical_delta_v_m_s > 0) {
    ShockJudgement& j = out.damage_boundary;
    j.given = true;
    j.delta_v_ratio = out.largest_shock.delta_v_m_s / cfg.critical_delta_v_m_s;
    j.acceleration_ratio =
        std::fabs(out.largest_shock.peak_m_s2) / kStandardGravity / cfg.critical_acceleration_g;
    j.exceeded = j.delta_v_ratio > 1 && j.acceleration_ratio > 1;
  }

  // fatigue
  const std::vector<double> fds_f =
      grid(cfg.fds_low_hz, cfg.fds_high_hz, cfg.fds_band_given, fs, "fds_band_hz", out.notes);
  out.fds = fds_oversampled(centred, fs, fds_f, cfg.fds_q, cfg.fatigue_b, cfg.fds_start);
  out.fds_dirlik = fds_dirlik(out.psd_g2_per_hz, fds_f, cfg.fds_q, cfg.fatigue_b, out.duration_s);
  std::vector<double> ratios;  // where the PSD resolves the SDOF: half-power band >= 2 bins
  for (std::size_t k = 0; k < fds_f.size(); ++k)
    if (fds_f[k] / cfg.fds_q >= 2 * out.psd_g2_per_hz.df && out.fds.damage[k] > 0)
      ratios.push_back(out.fds_dirlik.damage[k] / out.fds.damage[k]);
  out.dirlik_to_rainflow_median = median(ratios);

  for (const PsdProfile& p : profiles) {
    ProfileResult r;
    r.comparison = compare_to_profile(out.psd_g2_per_hz, p);
    r.profile_test_duration_s = p.test_duration_s;
    // the equivalence over the part of the FDS grid the profile covers
    FatigueDamageSpectrum trip = out.fds;
    trip.frequency_hz.clear();
    trip.damage.clear();
    // oscillators whose half-power band lies inside the profile: at its first breakpoint an
    // oscillator would lose half its resonance to the profile's zero below it, and its damage
    // per second with it
    const double half = 1 / (2 * cfg.fds_q);
    for (std::size_t k = 0; k < fds_f.size(); ++k)
      if (fds_f[k] * (1 - half) >= p.frequency_hz.front() &&
          fds_f[k] * (1 + half) <= p.frequency_hz.back()) {
        trip.frequency_hz.push_back(fds_f[k]);
        trip.damage.push_back(out.fds.damage[k]);
      }
    if (!trip.frequency_hz.empty())
      r.equivalence = equivalent_test_time(trip, profile_damage_per_second(p, trip));
    out.profiles.push_back(std::move(r));
  }

  // non-Gaussian statistics
  double window = cfg.rms_window_s;
  if (!cfg.rms_window_given && window > out.duration_s && out.duration_s > 0) {
    window = out.duration_s;
    out.notes.push_back("rms_window_s: the record (" + shown_number(out.duration_s) +
                        " s) is shorter than the default 1 s window: one window of the record");
  }
  try {
    out.stats_g = non_gaussian_stats(g, fs, window);
  } catch (const FieldError& e) {
    if (e.field() != "window_s") throw;
    throw FieldError("rms_window_s", e.message());
  }
  return out;
}

void check_record_length(std::size_t count, const std::string& name, const std::string& unit) {
  if (count < 8)
    throw FieldError(name, std::to_string(count) + " " + unit + "; at least 8 are needed");
}

void check_record_values(std::span<const double> accel_m_s2, const std::string& name) {
  for (std::size_t i = 0; i < accel_m_s2.size(); ++i) {
    const double a = accel_m_s2[i];
    if (!std::isfinite(a))
      throw SampleError(name, shown_number(a) + " m/s^2 is not a finite acceleration", i);
    if (std::fabs(a) > kMaxAcceleration_m_s2)
      throw SampleError(name,
                        shown_number(a) + " m/s^2 is beyond the physical bound of " +
                            shown_number(kMaxAcceleration_m_s2) +
                            " m/s^2 (a sensor fault, or not in m/s^2?)",
                        i);
  }
}

void check_record_step(double dt_s, const std::string& name) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) throw FieldError(name, "expected a positive step [s]");
  const double fs = 1.0 / dt_s;
  if (!(fs > kWkMinSampleRate_hz && fs <= kWkMaxSampleRate_hz))
    throw FieldError(name, "the samples are " + shown_number(dt_s) + " s apart (" +
                               shown_number(fs) + " Hz); the Wk weighting needs a sample rate " +
                               "above " + shown_number(kWkMinSampleRate_hz) + " Hz and at most " +
                               shown_number(kWkMaxSampleRate_hz) + " Hz");
}

}  // namespace ridelab::metrics
