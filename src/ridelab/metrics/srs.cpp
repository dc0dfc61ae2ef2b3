#include "ridelab/metrics/srs.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ridelab/field_error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/metrics/peaks.hpp"

namespace ridelab::metrics {

namespace {

constexpr double kPi = std::numbers::pi;

void check_record(std::span<const double> x, double fs_hz) {
  if (x.empty()) throw std::invalid_argument("the record is empty: no samples to analyse");
  if (!(fs_hz > 0) || !std::isfinite(fs_hz))
    throw std::invalid_argument("the sampling rate must be positive and finite, got " +
                                shown_number(fs_hz) + " Hz");
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument("sample " + std::to_string(i) + " is not finite (" +
                                  shown_number(x[i]) + ")");
}

void check_q(double q) {
  if (!(q > 0.5) || !std::isfinite(q))
    throw FieldError("q",
                     "must be finite and > 0.5 (an underdamped SDOF, damping ratio 1 / (2 q) "
                     "below 1), got " +
                         shown_number(q));
}

void check_frequency(double fn_hz, double fs_hz) {
  if (!(fn_hz > 0))
    throw FieldError("from_hz", "natural frequencies must be > 0, got " + shown_number(fn_hz));
  if (!(fn_hz < fs_hz / 2))
    throw FieldError("to_hz", "must be below the Nyquist frequency fs / 2 = " +
                                  shown_number(fs_hz / 2) + " Hz, got " + shown_number(fn_hz));
  if (fn_hz < fs_hz * kSrsMinFrequencyRatio)
    throw FieldError("from_hz", "must be at least fs * " + shown_number(kSrsMinFrequencyRatio) +
                                    " = " + shown_number(fs_hz * kSrsMinFrequencyRatio) +
                                    " Hz (below, the recursive filter loses its precision: "
                                    "decimate the record), got " +
                                    shown_number(fn_hz));
}

// Smallwood's absolute-acceleration filter at step h (srs.hpp):
// y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] + c1 y[n-1] - c2 y[n-2].
struct Smallwood {
  double b0, b1, b2, c1, c2;
  double alpha, wd, wn, h;  // the decay rate zeta wn, the damped frequency [rad/s], the step
};

Smallwood smallwood(double fn_hz, double q, double h) {
  const double wn = 2 * kPi * fn_hz, zeta = 1 / (2 * q);
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  const double e = std::exp(-zeta * wn * h), k = wd * h;
  const double c = e * std::cos(k), sp = e * std::sin(k) / k;
  return {1 - sp, 2 * (sp - c), e * e - sp, 2 * c, e * e, zeta * wn, wd, wn, h};
}

std::size_t oversample_for(double fn_hz, double fs_hz) {
  return static_cast<std::size_t>(std::max(1.0, std::ceil(kSrsPointsPerPeriod * fn_hz / fs_hz)));
}

// The largest |y| over tau >= 0 of the free response y(tau) = e^{-alpha tau} (A cos wd tau +
// B sin wd tau) given y(0) = y0 and y(h) = yh. Writing it R e^{-alpha tau} cos(wd tau - phi),
// its extrema are where tan(wd tau - phi) = -alpha / wd, every half damped period, each smaller
// than the last by e^{-alpha pi / wd}: the largest is the first one after 0, or y(0).
double free_peak(double y0, double yh, const Smallwood& c) {
  const double b =
      (yh * std::exp(c.alpha * c.h) - y0 * std::cos(c.wd * c.h)) / std::sin(c.wd * c.h);
  const double r = std::hypot(y0, b);
  if (r == 0) return 0;
  const double phi = std::atan2(b, y0), theta = -std::atan(c.alpha / c.wd);
  const double k = std::ceil(-(phi + theta) / kPi);
  const double tau = std::max(0.0, (phi + theta + k * kPi) / c.wd);
  return std::max(std::abs(y0), r * std::exp(-c.alpha * tau) * c.wd / c.wn);
}

struct Extremes {
  double primary = 0, residual = 0;
};

// Runs the filter at fs * oversample over the record interpolated linearly between its samples
// (from 0 at t = -1 / fs), handing each response at t = 0 ... t_last to on_record; then over
// the ramp to 0 and the free response after it.
template <class OnRecord>
Extremes respond(std::span<const double> x, double fs_hz, double fn_hz, double q,
                 std::size_t oversample, OnRecord&& on_record) {
  const Smallwood c = smallwood(fn_hz, q, 1 / (fs_hz * static_cast<double>(oversample)));
  double u1 = 0, u2 = 0, y1 = 0, y2 = 0;
  auto step = [&](double u) {
    const double y = c.b0 * u + c.b1 * u1 + c.b2 * u2 + c.c1 * y1 - c.c2 * y2;
    u2 = u1;
    u1 = u;
    y2 = y1;
    y1 = y;
    return y;
  };
  const double inv = 1 / static_cast<double>(oversample);
  Extremes e;
  double prev = 0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    const double d = x[n] - prev;
    for (std::size_t j = 1; j <= oversample; ++j) {
      const double y = step(j == oversample ? x[n] : prev + d * (static_cast<double>(j) * inv));
      if (n > 0 || j == oversample) {
        on_record(y);
        e.primary = std::max(e.primary, std::abs(y));
      }
    }
    prev = x[n];
  }
  e.residual = std::abs(y1);  // the residual's interval starts at the last sample, included
  for (std::size_t j = 1; j <= oversample; ++j) {
    const double y = step(j == oversample ? 0.0 : prev * (1 - static_cast<double>(j) * inv));
    e.residual = std::max(e.residual, std::abs(y));
  }
  const double y0 = y1, yh = step(0.0);  // the input is 0 from y0 on
  e.residual = std::max(e.residual, free_peak(y0, yh, c));
  return e;
}

}  // namespace

std::vector<double> log_frequency_grid(double from_hz, double to_hz, int per_octave) {
  if (!(from_hz > 0) || !std::isfinite(from_hz))
    throw FieldError("from_hz", "must be > 0 and finite, got " + shown_number(from_hz));
  if (!std::isfinite(to_hz) || !(to_hz > from_hz))
    throw FieldError("to_hz", "must be finite and above from_hz = " + shown_number(from_hz) +
                                  ", got " + shown_number(to_hz));
  if (per_octave < 1 || per_octave > kMaxPerOctave)
    throw FieldError("per_octave", "must be 1 ... " + std::to_string(kMaxPerOctave) + ", got " +
                                       std::to_string(per_octave));
  const double ratio = to_hz / from_hz;
  // 1e-9: a whole number of steps (1 ... 2 Hz at 12 per octave) must not gain one to rounding
  const auto steps =
      static_cast<std::size_t>(std::max(1.0, std::ceil(per_octave * std::log2(ratio) - 1e-9)));
  std::vector<double> f(steps + 1);
  for (std::size_t k = 0; k < steps; ++k)
    f[k] = from_hz * std::pow(ratio, static_cast<double>(k) / static_cast<double>(steps));
  f[steps] = to_hz;
  return f;
}

std::vector<double> sdof_absolute_acceleration(std::span<const double> accel, double fs_hz,
                                               double fn_hz, double q, std::size_t oversample) {
  check_record(accel, fs_hz);
  check_q(q);
  check_frequency(fn_hz, fs_hz);
  if (oversample == 0 || oversample > kMaxOversample)
    throw std::invalid_argument("oversample must be 1 ... " + std::to_string(kMaxOversample) +
                                ", got " + std::to_string(oversample));
  std::vector<double> y;
  y.reserve((accel.size() - 1) * oversample + 1);
  respond(accel, fs_hz, fn_hz, q, oversample, [&](double v) { y.push_back(v); });
  return y;
}

ShockResponseSpectrum shock_response_spectrum(std::span<const double> accel, double fs_hz,
                                              std::span<const double> frequency_hz, double q) {
  check_record(accel, fs_hz);
  check_q(q);
  if (frequency_hz.empty()) throw std::invalid_argument("no natural frequencies to compute at");
  for (double f : frequency_hz)
    check_frequency(f, fs_hz);
  ShockResponseSpectrum s;
  s.q = q;
  s.frequency_hz.assign(frequency_hz.begin(), frequency_hz.end());
  for (double f : frequency_hz) {
    throw_if_interrupted();  // each frequency is a pass over the record: long on an hour's run
    const Extremes e = respond(accel, fs_hz, f, q, oversample_for(f, fs_hz), [](double) {});
    s.primary.push_back(e.primary);
    s.residual.push_back(e.residual);
    s.srs.push_back(std::max(e.primary, e.residual));
  }
  return s;
}

ShockEvent largest_shock(std::span<const double> accel_m_s2, double fs_hz) {
  check_record(accel_m_s2, fs_hz);
  return largest_shock(accel_m_s2, fs_hz, median(accel_m_s2));
}

ShockEvent largest_shock(std::span<const double> a, double fs_hz, double baseline_m_s2) {
  check_record(a, fs_hz);
  if (!std::isfinite(baseline_m_s2))
    throw std::invalid_argument("the baseline must be finite, got " + shown_number(baseline_m_s2));
  ShockEvent e;
  e.baseline_m_s2 = baseline_m_s2;
  std::size_t peak = 0;
  for (std::size_t i = 1; i < a.size(); ++i)
    if (std::abs(a[i] - baseline_m_s2) > std::abs(a[peak] - baseline_m_s2)) peak = i;
  const double height = a[peak] - baseline_m_s2;
  if (height == 0) return e;
  const double sign = height > 0 ? 1.0 : -1.0, dt = 1 / fs_hz;
  auto d = [&](std::size_t i) { return sign * (a[i] - baseline_m_s2); };  // > 0 in the pulse
  auto t = [&](std::size_t i) { return static_cast<double>(i) * dt; };
  std::size_t first = peak, last = peak;
  while (first > 0 && d(first - 1) > 0)
    --first;
  while (last + 1 < a.size() && d(last + 1) > 0)
    ++last;
  double area = 0;
  for (std::size_t i = first; i < last; ++i)
    area += 0.5 * (d(i) + d(i + 1)) * dt;
  e.t_begin_s = t(first);
  if (first > 0) {  // the crossing between first - 1 (<= 0) and first (> 0)
    const double lead = d(first) / (d(first) - d(first - 1)) * dt;
    e.t_begin_s -= lead;
    area += 0.5 * d(first) * lead;
  }
  e.t_end_s = t(last);
  if (last + 1 < a.size()) {
    const double trail = d(last) / (d(last) - d(last + 1)) * dt;
    e.t_end_s += trail;
    area += 0.5 * d(last) * trail;
  }
  e.t_peak_s = t(peak);
  e.peak_m_s2 = height;
  e.duration_s = e.t_end_s - e.t_begin_s;
  e.delta_v_m_s = area;
  return e;
}

}  // namespace ridelab::metrics
