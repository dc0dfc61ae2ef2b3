#include "ridelab/metrics/fatigue.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/FFT>
#include <unsupported/Eigen/MatrixFunctions>

#include "ridelab/field_error.hpp"

namespace ridelab::metrics {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_b(double b) {
  if (!(std::isfinite(b) && b > 0))
    throw FieldError("b",
                     "must be a finite number > 0 (the exponent of Basquin's N S^b = C), got " +
                         shown_number(b));
}

void check_q(double q) {
  if (!(std::isfinite(q) && q > 0.5))
    throw FieldError("q",
                     "must be a finite number > 0.5 (an underdamped SDOF: damping ratio 1 / (2 q) "
                     "below 1), got " +
                         shown_number(q));
}

/// Each natural frequency finite, > 0 and below `limit_hz` (what the input resolves).
void check_frequencies(std::span<const double> frequency_hz, double limit_hz, const char* limit) {
  for (double f : frequency_hz) {
    if (!(f > 0))
      throw FieldError("from_hz", "the natural frequencies must be > 0, got " + shown_number(f));
    if (f >= limit_hz)
      throw FieldError("to_hz", "a natural frequency must be below " + std::string(limit) + " " +
                                    shown_number(limit_hz) + " Hz, got " + shown_number(f));
  }
}

void check_rate(double fs_hz) {
  if (!(std::isfinite(fs_hz) && fs_hz > 0))
    throw std::invalid_argument("the sampling rate must be a finite number > 0 Hz, got " +
                                shown_number(fs_hz));
}

void check_samples(std::span<const double> x) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument("sample " + std::to_string(i) + " is not finite (" +
                                  shown_number(x[i]) + ")");
}

void check_spectrum(const Spectrum& s) {
  if (s.f.size() != s.psd.size())
    throw std::invalid_argument("the spectrum has " + std::to_string(s.f.size()) +
                                " frequencies but " + std::to_string(s.psd.size()) + " values");
  if (s.f.size() < 2) throw std::invalid_argument("the spectrum needs at least 2 points");
  for (std::size_t i = 0; i < s.f.size(); ++i) {
    if (!std::isfinite(s.f[i]) || s.f[i] < 0 || (i > 0 && !(s.f[i] > s.f[i - 1])))
      throw std::invalid_argument("the spectrum's frequencies must be finite, >= 0 and increasing");
    if (!(std::isfinite(s.psd[i]) && s.psd[i] >= 0))
      throw std::invalid_argument("the spectrum's values must be finite and >= 0, got " +
                                  shown_number(s.psd[i]) + " at " + shown_number(s.f[i]) + " Hz");
  }
}

void check_duration(double duration_s) {
  if (!(std::isfinite(duration_s) && duration_s > 0))
    throw std::invalid_argument("the duration must be a finite number > 0 s, got " +
                                shown_number(duration_s));
}

/// Turning points of a stream of samples (plateaus collapsed, ends included), handed to `emit`.
/// `last_` is always the latest sample's value; `dir_` the direction it is moving in (0 before
/// the first change).
class TurningPoints {
 public:
  template <class Emit>
  void push(double v, Emit&& emit) {
    if (!started_) {
      started_ = true;
      last_ = v;
      emit(v);
      return;
    }
    if (v == last_) return;
    const int d = v > last_ ? 1 : -1;
    if (dir_ != 0 && d != dir_) emit(last_);
    dir_ = d;
    last_ = v;
  }
  template <class Emit>
  void finish(Emit&& emit) {
    if (dir_ != 0) emit(last_);
  }

 private:
  bool started_ = false;
  int dir_ = 0;
  double last_ = 0;
};

/// ASTM E1049-85 (2017) 5.4.4 on a stream of turning points. The stack holds the points not yet
/// discarded; its first point is the starting point S. `emit(a, b, count)` for each cycle from a
/// to b.
class RainflowStack {
 public:
  template <class Emit>
  void push(double p, Emit&& emit) {
    s_.push_back(p);
    while (s_.size() >= 3) {  // step 2: X the most recent range, Y the one before it
      const std::size_t n = s_.size();
      const double x = std::abs(s_[n - 1] - s_[n - 2]);
      const double y = std::abs(s_[n - 2] - s_[n - 3]);
      if (x < y) break;  // step 3
      if (n == 3) {      // step 5: Y contains S: a half cycle, S moves to Y's second point
        emit(s_[0], s_[1], 0.5);
        s_.erase(s_.begin());
      } else {  // step 4: a cycle; Y's two points are discarded
        emit(s_[n - 3], s_[n - 2], 1.0);
        s_[n - 3] = s_[n - 1];
        s_.resize(n - 2);
      }
    }
  }
  template <class Emit>
  void finish(Emit&& emit) {  // step 6: the residue, half cycles in time order
    for (std::size_t i = 0; i + 1 < s_.size(); ++i)
      emit(s_[i], s_[i + 1], 0.5);
    s_.clear();
  }

 private:
  std::vector<double> s_;
};

/// The ramp-invariant SDOF step x[n+1] = Phi x[n] + G0 a[n] + G1 a[n+1], x = (z, z').
struct SdofStep {
  double phi[2][2];
  double g0[2];
  double g1[2];
  double w2;  ///< (2 pi f)^2
};

SdofStep sdof_step(double fs_hz, double f_hz, double q) {
  const double w = 2 * std::numbers::pi * f_hz;
  const double zeta = 1 / (2 * q);
  const double t = 1 / fs_hz;
  // The augmented system (z, z', u, r): z'' = -w^2 z - 2 zeta w z' - u, u' = r / T, r' = 0, so
  // that over one step u runs linearly from a[n] to a[n] + r, r = a[n+1] - a[n].
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1;
  m(1, 0) = -w * w;
  m(1, 1) = -2 * zeta * w;
  m(1, 2) = -1;
  m(2, 3) = 1 / t;
  const Eigen::Matrix4d e = (m * t).exp();
  SdofStep s{};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j)
      s.phi[i][j] = e(i, j);
    s.g0[i] = e(i, 2) - e(i, 3);
    s.g1[i] = e(i, 3);
  }
  s.w2 = w * w;
  return s;
}

/// Runs the SDOF over accel, handing each pseudo-acceleration sample to `out`.
template <class Out>
void run_sdof(std::span<const double> accel, const SdofStep& s, Out&& out) {
  if (accel.empty()) return;
  double z = 0, v = 0;  // at rest: the input was 0 before the record
  out(-s.w2 * z);
  for (std::size_t n = 0; n + 1 < accel.size(); ++n) {
    const double a0 = accel[n], a1 = accel[n + 1];
    const double z1 = s.phi[0][0] * z + s.phi[0][1] * v + s.g0[0] * a0 + s.g1[0] * a1;
    const double v1 = s.phi[1][0] * z + s.phi[1][1] * v + s.g0[1] * a0 + s.g1[1] * a1;
    z = z1;
    v = v1;
    out(-s.w2 * z);
  }
}

double transmissibility2(double f_hz, double fn_hz, double q) {
  const double r = f_hz / fn_hz;
  const double a = 1 - r * r, c = r / q;
  return 1 / (a * a + c * c);
}

}  // namespace

std::vector<double> turning_points(std::span<const double> x) {
  check_samples(x);
  std::vector<double> out;
  TurningPoints tp;
  auto emit = [&](double v) { out.push_back(v); };
  for (double v : x)
    tp.push(v, emit);
  tp.finish(emit);
  return out;
}

std::vector<RainflowCycle> rainflow(std::span<const double> x) {
  const std::vector<double> points = turning_points(x);
  std::vector<RainflowCycle> cycles;
  RainflowStack stack;
  auto emit = [&](double a, double b, double count) {
    cycles.push_back({std::abs(a - b), (a + b) / 2, count});
  };
  for (double p : points)
    stack.push(p, emit);
  stack.finish(emit);
  return cycles;
}

double miner_damage(std::span<const RainflowCycle> cycles, double b) {
  check_b(b);
  double d = 0;
  for (const RainflowCycle& c : cycles)
    d += c.count * std::pow(c.range / 2, b);
  return d;
}

std::vector<double> sdof_pseudo_acceleration(std::span<const double> accel, double fs_hz,
                                             double f_hz, double q) {
  check_rate(fs_hz);
  check_q(q);
  check_frequencies(std::span<const double>(&f_hz, 1), fs_hz / 2, "the Nyquist frequency");
  check_samples(accel);
  std::vector<double> y;
  y.reserve(accel.size());
  run_sdof(accel, sdof_step(fs_hz, f_hz, q), [&](double v) { y.push_back(v); });
  return y;
}

const char* to_string(FdsStart start) noexcept {
  return start == FdsStart::settled ? "settled" : "rest";
}

double fds_settling_time_s(double f_hz, double q, double duration_s) {
  return std::min(kFdsSettlingTimeConstants * q / (std::numbers::pi * f_hz), duration_s / 2);
}

FatigueDamageSpectrum fds_rainflow(std::span<const double> accel, double fs_hz,
                                   std::span<const double> frequency_hz, double q, double b,
                                   FdsStart start) {
  check_rate(fs_hz);
  check_b(b);
  check_q(q);
  check_frequencies(frequency_hz, fs_hz / 2, "the Nyquist frequency");
  check_samples(accel);
  FatigueDamageSpectrum fds;
  fds.b = b;
  fds.q = q;
  fds.duration_s = static_cast<double>(accel.size()) / fs_hz;
  fds.start = start;
  fds.frequency_hz.assign(frequency_hz.begin(), frequency_hz.end());
  for (double f : frequency_hz) {
    double damage = 0;
    RainflowStack stack;
    TurningPoints tp;
    auto cycle = [&](double lo, double hi, double count) {
      damage += count * std::pow(std::abs(hi - lo) / 2, b);
    };
    auto point = [&](double p) { stack.push(p, cycle); };
    // settled: the samples before the settling time are run but not counted
    std::size_t skip = 0;
    if (start == FdsStart::settled)
      skip = static_cast<std::size_t>(std::ceil(fds_settling_time_s(f, q, fds.duration_s) * fs_hz));
    std::size_t n = 0;
    run_sdof(accel, sdof_step(fs_hz, f, q), [&](double y) {
      if (n++ >= skip) tp.push(y, point);
    });
    tp.finish(point);
    stack.finish(cycle);
    const std::size_t counted = accel.size() - std::min(skip, accel.size());
    if (skip > 0 && counted > 0)
      damage *= static_cast<double>(accel.size()) / static_cast<double>(counted);
    fds.damage.push_back(damage);
  }
  return fds;
}

SpectralMoments sdof_response_moments(const Spectrum& psd, double f_hz, double q) {
  check_spectrum(psd);
  check_q(q);
  check_frequencies(std::span<const double>(&f_hz, 1), psd.f.back(), "the spectrum's last point");
  const double h0 = f_hz / (16 * q);
  SpectralMoments m;
  auto add = [&](double f, double g, double weight) {
    const double v = weight * g * transmissibility2(f, f_hz, q);
    const double f2 = f * f;
    m.m0 += v;
    m.m1 += v * f;
    m.m2 += v * f2;
    m.m4 += v * f2 * f2;
  };
  for (std::size_t i = 0; i + 1 < psd.f.size(); ++i) {
    const double fa = psd.f[i], fb = psd.f[i + 1];
    const double ga = psd.psd[i], gb = psd.psd[i + 1];
    if (ga == 0 && gb == 0) continue;
    auto g_at = [&](double f) { return ga + (gb - ga) * (f - fa) / (fb - fa); };
    double lo = fa;
    while (lo < fb) {
      // Steps of h0 at resonance (1/8 of the half-power half width f_n / (2 Q)), a sixteenth of the
      // distance to f_n away from it: |H|^2 changes little over a step anywhere.
      const double h = std::max(h0, std::abs(lo - f_hz) / 16);
      double hi = lo + h;
      if (hi > fb || fb - hi < 1e-3 * h) hi = fb;
      const double mid = (lo + hi) / 2, w = (hi - lo) / 6;  // Simpson
      add(lo, g_at(lo), w);
      add(mid, g_at(mid), 4 * w);
      add(hi, g_at(hi), w);
      lo = hi;
    }
  }
  return m;
}

double narrowband_damage(const SpectralMoments& m, double b, double duration_s) {
  check_b(b);
  if (!(m.m0 > 0) || !(m.m2 > 0)) return 0;
  const double nu0 = std::sqrt(m.m2 / m.m0);
  return nu0 * duration_s * std::pow(std::sqrt(2 * m.m0), b) * std::tgamma(1 + b / 2);
}

double dirlik_damage(const SpectralMoments& m, double b, double duration_s) {
  check_b(b);
  if (!(m.m0 > 0) || !(m.m2 > 0) || !(m.m4 > 0)) return 0;
  const double nu_p = std::sqrt(m.m4 / m.m2);
  const double gamma = m.m2 / std::sqrt(m.m0 * m.m4);
  if (1 - gamma < 1e-6)  // Dirlik's density tends to Rayleigh's as gamma -> 1
    return nu_p * duration_s * std::pow(std::sqrt(2 * m.m0), b) * std::tgamma(1 + b / 2);
  const double xm = (m.m1 / m.m0) * std::sqrt(m.m2 / m.m4);
  const double d1 = 2 * (xm - gamma * gamma) / (1 + gamma * gamma);
  const double r = (gamma - xm - d1 * d1) / (1 - gamma - d1 + d1 * d1);
  const double d2 = (1 - gamma - d1 + d1 * d1) / (1 - r);
  const double d3 = 1 - d1 - d2;
  const double qd = 1.25 * (gamma - d3 - d2 * r) / d1;
  const double ez =
      d1 * std::pow(qd, b) * std::tgamma(1 + b) +
      std::pow(2.0, b / 2) * std::tgamma(1 + b / 2) * (d2 * std::pow(std::abs(r), b) + d3);
  return nu_p * duration_s * std::pow(m.m0, b / 2) * ez;
}

namespace {

template <class Damage>
FatigueDamageSpectrum spectral_fds(const Spectrum& psd, std::span<const double> frequency_hz,
                                   double q, double b, double duration_s, Damage&& damage) {
  check_b(b);
  check_q(q);
  check_spectrum(psd);
  check_duration(duration_s);
  check_frequencies(frequency_hz, psd.f.back(), "the spectrum's last point");
  FatigueDamageSpectrum fds;
  fds.b = b;
  fds.q = q;
  fds.duration_s = duration_s;
  fds.frequency_hz.assign(frequency_hz.begin(), frequency_hz.end());
  for (double f : frequency_hz)
    fds.damage.push_back(damage(sdof_response_moments(psd, f, q), b, duration_s));
  return fds;
}

}  // namespace

FatigueDamageSpectrum fds_dirlik(const Spectrum& psd, std::span<const double> frequency_hz,
                                 double q, double b, double duration_s) {
  return spectral_fds(psd, frequency_hz, q, b, duration_s, dirlik_damage);
}

FatigueDamageSpectrum fds_narrowband(const Spectrum& psd, std::span<const double> frequency_hz,
                                     double q, double b, double duration_s) {
  return spectral_fds(psd, frequency_hz, q, b, duration_s, narrowband_damage);
}

TestTimeEquivalence equivalent_test_time(const FatigueDamageSpectrum& trip,
                                         const FatigueDamageSpectrum& profile_per_second) {
  const FatigueDamageSpectrum& p = profile_per_second;
  if (trip.frequency_hz.size() != p.frequency_hz.size() ||
      trip.damage.size() != trip.frequency_hz.size() || p.damage.size() != p.frequency_hz.size())
    throw std::invalid_argument(
        "the trip's and the profile's FDS must be on the same frequency "
        "grid (sizes " +
        std::to_string(trip.frequency_hz.size()) + " and " + std::to_string(p.frequency_hz.size()) +
        ")");
  if (trip.frequency_hz.empty()) throw std::invalid_argument("the FDS have no frequencies");
  for (std::size_t i = 0; i < trip.frequency_hz.size(); ++i) {
    const double a = trip.frequency_hz[i], c = p.frequency_hz[i];
    if (!(std::abs(a - c) <= 1e-9 * std::max(std::abs(a), std::abs(c))))
      throw std::invalid_argument(
          "the trip's and the profile's FDS must be on the same frequency "
          "grid: " +
          shown_number(a) + " Hz against " + shown_number(c) + " Hz");
  }
  if (trip.b != p.b)
    throw std::invalid_argument("the trip's and the profile's FDS must have the same b (" +
                                shown_number(trip.b) + " and " + shown_number(p.b) + ")");
  if (trip.q != p.q)
    throw std::invalid_argument("the trip's and the profile's FDS must have the same q (" +
                                shown_number(trip.q) + " and " + shown_number(p.q) + ")");
  if (!(std::isfinite(p.duration_s) && p.duration_s > 0))
    throw std::invalid_argument("the profile's FDS must have a duration > 0 s, got " +
                                shown_number(p.duration_s));
  TestTimeEquivalence t;
  t.trip_duration_s = trip.duration_s;
  t.test_time_s = -1;
  for (std::size_t i = 0; i < trip.damage.size(); ++i) {
    const double per_s = p.damage[i] / p.duration_s;
    const double r = per_s > 0 ? trip.damage[i] / per_s : (trip.damage[i] > 0 ? kInf : 0.0);
    t.ratio.push_back(r);
    if (r > t.test_time_s) {
      t.test_time_s = r;
      t.governing_frequency_hz = trip.frequency_hz[i];
    }
  }
  t.trip_s_per_test_minute = t.test_time_s > 0 ? 60 * t.trip_duration_s / t.test_time_s : kInf;
  return t;
}

std::vector<double> gaussian_time_history(const std::function<double(double)>& psd_at, double fs_hz,
                                          double duration_s, std::uint64_t seed) {
  check_rate(fs_hz);
  check_duration(duration_s);
  const double samples = std::round(fs_hz * duration_s);
  if (!(samples >= 2) || samples > 1e9)
    throw std::invalid_argument("a time history needs between 2 and 1e9 samples, got " +
                                shown_number(samples));
  const auto n = static_cast<std::size_t>(samples);
  std::size_t m = 2;
  while (m < n)
    m *= 2;
  const double df = fs_hz / static_cast<double>(m);
  std::mt19937_64 gen(seed);
  std::vector<std::complex<double>> spectrum(m, {0.0, 0.0});
  for (std::size_t k = 1; k < m / 2; ++k) {
    const double f = static_cast<double>(k) * df;
    const double g = psd_at(f);
    if (!(std::isfinite(g) && g >= 0))
      throw std::invalid_argument("the PSD must be finite and >= 0, got " + shown_number(g) +
                                  " at " + shown_number(f) + " Hz");
    const double phase =
        2 * std::numbers::pi * static_cast<double>(gen() >> 11) * 0x1.0p-53;  // [0, 2 pi)
    const double amplitude = std::sqrt(2 * g * df);
    const std::complex<double> c =
        std::polar(amplitude * static_cast<double>(m) / 2, phase);  // inv() divides by m
    spectrum[k] = c;
    spectrum[m - k] = std::conj(c);
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> x;
  fft.inv(x, spectrum);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = x[i].real();
  return out;
}

}  // namespace ridelab::metrics
