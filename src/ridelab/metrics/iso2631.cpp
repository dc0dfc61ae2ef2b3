#include "ridelab/metrics/iso2631.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "ridelab/model/iso2631_wk.hpp"

namespace ridelab::metrics {
namespace {

constexpr double kPi = std::numbers::pi;

double w(double f) {
  return 2 * kPi * f;
}

std::complex<double> eval(const model::WkSection& a, std::complex<double> s) {
  return (a.n2 * s * s + a.n1 * s + a.n0) / (a.d2 * s * s + a.d1 * s + a.d0);
}

// Bilinear transform s = K (z - 1)/(z + 1), K prewarped so that the section's corner maps
// exactly.
Biquad bilinear(const model::WkSection& a, double fs) {
  const double wp = w(a.corner_hz);
  const double k = wp / std::tan(wp / (2 * fs));
  const double k2 = k * k;
  const double b0 = a.n2 * k2 + a.n1 * k + a.n0, b1 = 2 * (a.n0 - a.n2 * k2),
               b2 = a.n2 * k2 - a.n1 * k + a.n0;
  const double a0 = a.d2 * k2 + a.d1 * k + a.d0, a1 = 2 * (a.d0 - a.d2 * k2),
               a2 = a.d2 * k2 - a.d1 * k + a.d0;
  return Biquad{b0 / a0, b1 / a0, b2 / a0, a1 / a0, a2 / a0};
}

}  // namespace

double wk_gain(double f) noexcept {
  const std::complex<double> s(0, w(f));
  std::complex<double> h = 1;
  for (const model::WkSection& a : model::wk_sections(true))
    h *= eval(a, s);
  return std::abs(h);
}

WkFilter::WkFilter(double fs) {
  if (!(fs > kWkMinSampleRate_hz && fs <= kWkMaxSampleRate_hz))
    throw std::invalid_argument(
        "the sampling rate must be above 25 Hz (twice the 12.5 Hz corner "
        "of Wk) and at most 1 MHz, got " +
        std::to_string(fs) + " Hz");
  band_limited_ = fs / 2 > 1.25 * model::kWkBandLimit_hz;
  for (const model::WkSection& a : model::wk_sections(band_limited_))
    sections_.push_back(bilinear(a, fs));
}

std::vector<double> WkFilter::apply(std::span<const double> a) const {
  std::vector<Biquad> st = sections_;
  std::vector<double> y(a.begin(), a.end());
  for (auto& s : st)
    for (double& v : y)
      v = s.step(v);
  return y;
}

double rms(std::span<const double> s) noexcept {
  if (s.empty()) return std::nan("");
  double sum = 0;
  for (double v : s)
    sum += v * v;
  return std::sqrt(sum / static_cast<double>(s.size()));
}

std::string comfort_label(double aw) noexcept {
  if (!(aw >= 0)) return "unknown";
  if (aw < 0.315) return "not uncomfortable";
  if (aw < 0.63) return "a little uncomfortable";
  if (aw < 1.0) return "fairly uncomfortable";
  if (aw < 1.6) return "uncomfortable";
  if (aw < 2.5) return "very uncomfortable";
  return "extremely uncomfortable";
}

AccelerationMetrics acceleration_metrics(std::span<const double> a, double fs) {
  if (a.size() < 2) throw std::invalid_argument("at least 2 samples are needed");
  if (!(fs > 0) || !std::isfinite(fs))
    throw std::invalid_argument("the sampling rate must be a positive number");
  AccelerationMetrics m;
  for (double v : a)
    m.peak = std::max(m.peak, std::fabs(v));
  // Squares and fourth powers of samples beyond 2^200 could overflow (and below 2^-200
  // underflow): such a signal is scaled by a power of two, which is exact, and the results
  // scaled back. Every other signal is used as it is, bit for bit.
  int scale = 0;
  std::vector<double> scaled;
  if (std::isfinite(m.peak) && m.peak > 0 && (m.peak > 0x1p200 || m.peak < 0x1p-200)) {
    std::frexp(m.peak, &scale);
    scaled.reserve(a.size());
    for (double v : a)
      scaled.push_back(std::ldexp(v, -scale));
    a = scaled;
  }
  const auto back = [scale](double v) { return std::ldexp(v, scale); };
  m.rms = back(rms(a));
  m.crest_factor = m.rms > 0 ? m.peak / m.rms : 0;
  if (!(fs > kWkMinSampleRate_hz && fs <= kWkMaxSampleRate_hz)) {
    const double nan = std::nan("");
    m.aw = m.vdv = m.weighted_peak = m.weighted_crest_factor = nan;
    m.comfort = comfort_label(nan);
    m.band_limited = false;
    return m;
  }
  const WkFilter wk(fs);
  const std::vector<double> aw = wk.apply(a);
  m.band_limited = wk.band_limited();
  const double aw_rms = rms(aw);
  double q = 0, wpeak = 0;
  for (double v : aw) {
    q += v * v * v * v;
    wpeak = std::max(wpeak, std::fabs(v));
  }
  m.aw = back(aw_rms);
  m.vdv = back(std::pow(q / fs, 0.25));
  m.weighted_peak = back(wpeak);
  m.weighted_crest_factor = aw_rms > 0 ? wpeak / aw_rms : 0;
  m.comfort = comfort_label(m.aw);
  return m;
}

AccelerationMetrics acceleration_metrics(std::span<const double> samples,
                                         std::span<const double> means, double fs) {
  if (samples.size() < 2 || means.size() < 2)
    throw std::invalid_argument("at least 2 samples and 2 periods are needed");
  AccelerationMetrics m = acceleration_metrics(means, fs);
  m.peak = 0;
  for (double v : samples)
    m.peak = std::max(m.peak, std::fabs(v));
  m.crest_factor = m.rms > 0 ? m.peak / m.rms : 0;
  return m;
}

std::vector<double> period_means(std::span<const double> v, double fs) {
  std::vector<double> d;
  if (v.size() < 2) return d;
  d.reserve(v.size() - 1);
  for (std::size_t k = 0; k + 1 < v.size(); ++k)
    d.push_back((v[k + 1] - v[k]) * fs);
  return d;
}

}  // namespace ridelab::metrics
