// Fatigue (metrics/fatigue.hpp): rainflow against the worked example of ASTM E1049-85 (2017)
// Fig. 6 and hand-derived cases, the SDOF filter against the closed-form response to a ramp,
// the narrow-band FDS of white noise against Miles' equation with Basquin's law, the rainflow and
// Dirlik FDS of white noise against it, the test time of a run of a profile against the run's
// own duration, the generator's mean square and statistics, and the errors by field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/fatigue.hpp"
#include "ridelab/metrics/spectrum.hpp"

namespace ridelab {
namespace {

using metrics::RainflowCycle;
using metrics::Spectrum;

constexpr double kPi = std::numbers::pi;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The counts by range, summed.
std::map<double, double> by_range(const std::vector<RainflowCycle>& cycles) {
  std::map<double, double> m;
  for (const RainflowCycle& c : cycles)
    m[c.range] += c.count;
  return m;
}

std::vector<double> log_grid(double from, double to, int n) {
  std::vector<double> f;
  for (int i = 0; i < n; ++i)
    f.push_back(from * std::pow(to / from, i / static_cast<double>(n - 1)));
  return f;
}

// Miles' rms of the pseudo-acceleration on white noise G, sqrt(pi / 2 f Q G), and Basquin's law
// on Rayleigh amplitudes at f cycles per second over T: f T (sqrt 2 sigma)^b Gamma(1 + b / 2).
double miles_damage(double f, double q, double g, double b, double t) {
  const double sigma = std::sqrt(kPi / 2 * f * q * g);
  return f * t * std::pow(std::sqrt(2.0) * sigma, b) * std::tgamma(1 + b / 2);
}

Spectrum flat_spectrum(double g, double to_hz) {
  Spectrum s;
  s.f = {0, to_hz};
  s.psd = {g, g};
  s.df = to_hz;
  return s;
}

// A truck-like profile shape (log-log straight lines between breakpoints, 1 to 200 Hz, 0.52
// grms): the shape of ASTM D4169's truck spectra, for the equivalence test only (the shipped
// profiles are data files elsewhere).
double truck_like_g2_per_hz(double f) {
  static constexpr double fb[] = {1, 4, 16, 40, 80, 200};
  static constexpr double gb[] = {1e-4, 1e-2, 1e-2, 1e-3, 1e-3, 1e-5};
  if (f < fb[0] || f > fb[5]) return 0;
  int i = 0;
  while (f > fb[i + 1])
    ++i;
  return gb[i] * std::pow(gb[i + 1] / gb[i], std::log(f / fb[i]) / std::log(fb[i + 1] / fb[i]));
}

Spectrum sampled_spectrum(double (*g)(double), double to_hz, double df) {
  Spectrum s;
  s.df = df;
  const auto n = static_cast<std::size_t>(std::llround(to_hz / df));
  for (std::size_t k = 0; k <= n; ++k) {
    s.f.push_back(static_cast<double>(k) * df);
    s.psd.push_back(g(s.f.back()));
  }
  return s;
}

double geometric_mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += std::log(x);
  return std::exp(s / static_cast<double>(v.size()));
}

// --- rainflow -------------------------------------------------------------------------------

// ASTM E1049-85 (2017) Fig. 6(a): A..I = -2, 1, -3, 5, -1, 3, -4, 4, -2. The standard's table
// (Fig. 6, counts by range): 9: 0.5, 8: 1.0, 6: 0.5, 4: 1.5, 3: 0.5, every other range 0 (as
// transcribed by the ffpack project's tests, and derived by hand by 5.4.4's steps:
//   S=A. C read: X=|C-B|=4 >= Y=|B-A|=3, Y holds S: A-B half (3), S=B.
//   D read: X=8 >= Y=|C-B|=4, Y holds S: B-C half (4), S=C.
//   E: X=6 < Y=8. F: X=4 < Y=6. G: X=7 >= Y=|F-E|=4, S not in Y: E-F one cycle (4), E, F
//   discarded; then X=|G-D|=9 >= Y=|D-C|=8, Y holds S: C-D half (8), S=D.
//   H: X=8 < Y=9. I: X=6 < Y=8. End: residue D-G (9), G-H (8), H-I (6) half cycles.)
const std::vector<double> kAstmFig6 = {-2, 1, -3, 5, -1, 3, -4, 4, -2};

TEST(Rainflow, AstmE1049Fig6CountsByRange) {
  const std::map<double, double> expected = {{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(by_range(metrics::rainflow(kAstmFig6)), expected);
}

TEST(Rainflow, AstmE1049Fig6CyclesInTheOrderCounted) {
  struct Row {
    double from, to, count;
  };
  const std::vector<Row> expected = {{-2, 1, 0.5}, {1, -3, 0.5}, {-1, 3, 1.0}, {-3, 5, 0.5},
                                     {5, -4, 0.5}, {-4, 4, 0.5}, {4, -2, 0.5}};
  const auto cycles = metrics::rainflow(kAstmFig6);
  ASSERT_EQ(cycles.size(), expected.size());
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    EXPECT_EQ(cycles[i].range, std::abs(expected[i].to - expected[i].from)) << i;
    EXPECT_EQ(cycles[i].mean, (expected[i].to + expected[i].from) / 2) << i;
    EXPECT_EQ(cycles[i].count, expected[i].count) << i;
  }
}

TEST(Rainflow, SamplesBetweenTurningPointsChangeNothing) {
  // Fig. 6 with points on the slopes and plateaus at the peaks: the same turning points.
  const std::vector<double> x = {-2, -2, -0.5, 1, 1, 1, 0,  -1.5, -3, -1, 2.5, 5,  5, 3,
                                 1,  -1, 2,    3, 3, 0, -4, -4,   2,  4,  1,   -2, -2};
  EXPECT_EQ(metrics::turning_points(x), kAstmFig6);
  EXPECT_EQ(by_range(metrics::rainflow(x)), by_range(metrics::rainflow(kAstmFig6)));
}

TEST(Rainflow, HandDerivedSecondExample) {
  // -1, 3, -0.5, 1, -2: X=|1-(-0.5)|... read to -2: X=3 >= Y=1.5, S not in Y: -0.5..1 one cycle
  // (1.5); then X=|-2-3|=5 >= Y=4, Y holds S: -1..3 half (4); residue 3..-2 half (5).
  const std::map<double, double> expected = {{1.5, 1.0}, {4, 0.5}, {5, 0.5}};
  EXPECT_EQ(by_range(metrics::rainflow(std::vector<double>{-1, 3, -0.5, 1, -2})), expected);
}

TEST(Rainflow, TurningPointsCollapsePlateaus) {
  using V = std::vector<double>;
  EXPECT_EQ(metrics::turning_points(V{0, 1, 1, 1, 0, 0, 2, 2}), (V{0, 1, 0, 2}));
  EXPECT_EQ(metrics::turning_points(V{0, 1, 1, 2}), (V{0, 2}));  // plateau on a slope
  EXPECT_EQ(metrics::turning_points(V{3, 3, 1, 1}), (V{3, 1}));  // plateaus at both ends
  EXPECT_EQ(metrics::turning_points(V{0, 2, 1}), (V{0, 2, 1}));
}

TEST(Rainflow, MonotoneRecordIsOneHalfCycle) {
  const std::vector<double> x = {-1, 0, 0.5, 0.5, 2, 7};
  EXPECT_EQ(metrics::turning_points(x), (std::vector<double>{-1, 7}));
  const auto cycles = metrics::rainflow(x);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0].range, 8);
  EXPECT_EQ(cycles[0].mean, 3);
  EXPECT_EQ(cycles[0].count, 0.5);
}

TEST(Rainflow, ConstantEmptyAndSingleSampleRecordsHaveNoCycles) {
  const std::vector<double> constant(100, 4.2);
  EXPECT_EQ(metrics::turning_points(constant), (std::vector<double>{4.2}));
  EXPECT_TRUE(metrics::rainflow(constant).empty());
  EXPECT_TRUE(metrics::rainflow(std::vector<double>{}).empty());
  EXPECT_TRUE(metrics::turning_points(std::vector<double>{}).empty());
  EXPECT_TRUE(metrics::rainflow(std::vector<double>{1}).empty());
}

TEST(Rainflow, SineWithoutRearrangementIsHalfCycles) {
  // sin at 40 samples per period, N periods from 0: turning points 0, 1, -1, ..., 1, -1, 0. Every
  // range of 2 is met with the stack at 3 points (it contains S), so 5.4.4 counts them as half
  // cycles: the first and last ranges (1) are halves, the 2N - 1 ranges of 2 are halves, and
  // Miner's damage is (N - 1/2) 1^b + 2 (1/2)^b / 2.
  const int periods = 25;
  std::vector<double> x;
  for (int n = 0; n <= 40 * periods; ++n)
    x.push_back(std::sin(2 * kPi * n / 40.0));
  const auto cycles = metrics::rainflow(x);
  ASSERT_EQ(cycles.size(), static_cast<std::size_t>(2 * periods + 1));
  double halves_of_2 = 0;
  for (const auto& c : cycles)
    if (std::abs(c.range - 2) < 1e-12) halves_of_2 += c.count;
  EXPECT_DOUBLE_EQ(halves_of_2, (2 * periods - 1) * 0.5);
  const double b = 5;
  EXPECT_NEAR(metrics::miner_damage(cycles, b), (periods - 0.5) + std::pow(0.5, b), 1e-9);
}

TEST(Rainflow, EveryRangeIsCountedOnceAndTheLargestIsKept) {
  // On any record, each range between consecutive turning points ends up in exactly one half
  // of a cycle: sum of 2 count = turning points - 1; and the overall max - min is a cycle's range.
  std::mt19937_64 gen(7);
  std::vector<double> x;
  for (int i = 0; i < 5000; ++i)
    x.push_back(static_cast<double>(gen() >> 40) / 1e4 - 800);
  const auto tp = metrics::turning_points(x);
  const auto cycles = metrics::rainflow(x);
  double halves = 0, largest = 0;
  for (const auto& c : cycles) {
    halves += 2 * c.count;
    largest = std::max(largest, c.range);
  }
  EXPECT_EQ(halves, static_cast<double>(tp.size() - 1));
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  EXPECT_EQ(largest, *hi - *lo);
}

TEST(Rainflow, RejectsNonFiniteSamples) {
  EXPECT_THROW(metrics::rainflow(std::vector<double>{0, kNan, 1}), std::invalid_argument);
  EXPECT_THROW(metrics::turning_points(std::vector<double>{0, kInf}), std::invalid_argument);
}

// --- the SDOF filter ------------------------------------------------------------------------

// Relative displacement of z'' + 2 zeta w z' + w^2 z = -t (a unit ramp of base acceleration)
// from rest: the particular solution -t / w^2 + 2 zeta / w^3 and the homogeneous part that
// makes z(0) = z'(0) = 0.
double ramp_response(double t, double w, double zeta) {
  if (t <= 0) return 0;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  return -t / (w * w) + 2 * zeta / (w * w * w) +
         std::exp(-zeta * w * t) * (-2 * zeta / (w * w * w) * std::cos(wd * t) +
                                    (1 - 2 * zeta * zeta) / (w * w * wd) * std::sin(wd * t));
}

TEST(Sdof, RampInvariantResponseIsExactForAPiecewiseLinearInput) {
  // a(t) rises linearly from 0 to A over t1 (10 samples) and holds: a = A / t1 (R(t) - R(t - t1)).
  const double fs = 1000, a = 0.8, t1 = 0.01;
  for (const auto& [fn, q] : {std::pair{7.3, 10.0}, std::pair{31.0, 0.7}, std::pair{120.0, 50.0}}) {
    const double w = 2 * kPi * fn, zeta = 1 / (2 * q);
    std::vector<double> x;
    for (int n = 0; n < 2000; ++n)
      x.push_back(a * std::min(1.0, (n / fs) / t1));
    const auto y = metrics::sdof_pseudo_acceleration(x, fs, fn, q);
    ASSERT_EQ(y.size(), x.size());
    double err = 0, peak = 0;
    for (int n = 0; n < 2000; ++n) {
      const double t = n / fs;
      const double z = a / t1 * (ramp_response(t, w, zeta) - ramp_response(t - t1, w, zeta));
      err = std::max(err, std::abs(y[static_cast<std::size_t>(n)] - (-w * w * z)));
      peak = std::max(peak, std::abs(w * w * z));
    }
    EXPECT_LT(err, 1e-10 * peak) << fn << " Hz, q " << q;
    EXPECT_GT(peak, a);  // it did respond
  }
}

TEST(Sdof, StartsAtRest) {
  // a constant record is a step from rest: 0 at the first sample, the step's value once the
  // oscillator has settled (12 Hz, Q 10: it decays by e in Q / (pi f) = 0.27 s)
  const std::vector<double> x(5000, -0.37);
  const auto y = metrics::sdof_pseudo_acceleration(x, 1000, 12, 10);
  EXPECT_EQ(y.front(), 0.0);
  EXPECT_NEAR(y.back(), -0.37, 1e-6);
  // a large first sample on a quiet record is one sample's impulse, not a step: the slow
  // oscillator barely moves (from the first sample's static equilibrium it would ring at 0.5)
  std::vector<double> kick(5000, 0.0);
  kick[0] = 0.5;
  double peak = 0;
  for (double v : metrics::sdof_pseudo_acceleration(kick, 1000, 1, 10))
    peak = std::max(peak, std::fabs(v));
  EXPECT_LT(peak, 0.01);
}

// --- the FDS of white noise -----------------------------------------------------------------

TEST(Fds, NarrowbandOnWhiteNoiseIsMilesClosedForm) {
  // Flat G to 20 kHz: the spectrum's end cuts |H|^2 (~ r^-4) so little that m0 is Miles' to
  // 1e-7, and m2 short of its infinite-band value by (1 / R) / (pi Q / 2), R = 20000 / f >= 200:
  // nu0 = sqrt(m2 / m0) is f to 0.016% at 100 Hz and Q = 10. Tolerance 5e-4 on the damage, on the
  // two-point spectrum and on the same flat G on a Welch-like grid 0.5 Hz apart.
  const double g = 0.004, t = 3600;
  const Spectrum coarse = flat_spectrum(g, 20000);
  Spectrum welch_like;
  welch_like.df = 0.5;
  for (int k = 0; k <= 40000; ++k) {
    welch_like.f.push_back(0.5 * k);
    welch_like.psd.push_back(g);
  }
  const auto freqs = log_grid(1, 100, 12);
  double worst = 0;
  for (double q : {10.0, 25.0}) {
    for (double f : freqs) {
      const auto m = metrics::sdof_response_moments(coarse, f, q);
      EXPECT_NEAR(m.m0 / (kPi / 2 * f * q * g), 1, 1e-6) << f;
      EXPECT_NEAR(std::sqrt(m.m2 / m.m0) / f, 1, 2e-4) << f;
    }
    for (double b : {3.0, 5.0, 8.0}) {
      for (const Spectrum* s : {&coarse, static_cast<const Spectrum*>(&welch_like)}) {
        const auto fds = metrics::fds_narrowband(*s, freqs, q, b, t);
        EXPECT_EQ(fds.b, b);
        EXPECT_EQ(fds.q, q);
        EXPECT_EQ(fds.duration_s, t);
        ASSERT_EQ(fds.frequency_hz, freqs);
        for (std::size_t i = 0; i < freqs.size(); ++i) {
          const double rel = fds.damage[i] / miles_damage(freqs[i], q, g, b, t) - 1;
          worst = std::max(worst, std::abs(rel));
          EXPECT_NEAR(rel, 0, 5e-4) << freqs[i] << " Hz, q " << q << ", b " << b;
        }
      }
    }
  }
  RecordProperty("max_rel_err_vs_miles", std::to_string(worst));
}

// White noise to Nyquist at 4 kHz, 200 s, SDOFs from 20 to 100 Hz (fs / f >= 40: the sampled
// peaks short of the true ones by 0.1% of amplitude on average, 0.5% of damage at b = 5).
struct WhiteNoiseCase {
  static constexpr double fs = 4000, t = 200, g = 0.01, q = 10, b = 5;
  static std::vector<double> freqs() { return log_grid(20, 100, 30); }
};

TEST(Fds, RainflowOnWhiteNoiseIsSlightlyBelowNarrowband) {
  // Over 30 seeds (records of this length), the geometric mean over the grid of rainflow /
  // closed form was 0.948 (sd 0.012, 0.927 to 0.978), each point within 0.84 to 1.06: below the
  // narrow-band damage, as it must be on average for a Gaussian process (Rychlik 1993: the
  // narrow-band damage bounds the expected rainflow damage), the response being not perfectly
  // narrow (irregularity factor 0.37 at 20 Hz to 0.66 at 100 Hz: the white input's content far
  // above resonance adds small cycles). Asserted for seed 1 (0.927): the geometric mean in
  // [0.90, 1.0] (3 sd below the mean, the bound above), each point in [0.75, 1.2] (the b = 5 damage
  // of one SDOF scatters by 5 to 12% over 200 s: 4000 to 20000 cycles of correlated amplitudes).
  using C = WhiteNoiseCase;
  const auto freqs = C::freqs();
  const auto x = metrics::gaussian_time_history([](double) { return C::g; }, C::fs, C::t, 1);
  const auto rf = metrics::fds_rainflow(x, C::fs, freqs, C::q, C::b);
  const auto dl = metrics::fds_dirlik(flat_spectrum(C::g, C::fs / 2), freqs, C::q, C::b, C::t);
  EXPECT_DOUBLE_EQ(rf.duration_s, C::t);
  std::vector<double> rf_ratio, dl_ratio;
  for (std::size_t i = 0; i < freqs.size(); ++i) {
    const double closed = miles_damage(freqs[i], C::q, C::g, C::b, C::t);
    rf_ratio.push_back(rf.damage[i] / closed);
    dl_ratio.push_back(dl.damage[i] / closed);
    EXPECT_GT(rf_ratio.back(), 0.75) << freqs[i];
    EXPECT_LT(rf_ratio.back(), 1.2) << freqs[i];
  }
  const double gm = geometric_mean(rf_ratio);
  EXPECT_GT(gm, 0.90);
  EXPECT_LT(gm, 1.0);
  // Dirlik, the spectral estimate of the rainflow damage, above the rainflow damage
  // (geometric mean 1.004 against 0.948).
  EXPECT_GT(geometric_mean(dl_ratio), gm);
  RecordProperty("rainflow_over_miles_geometric_mean", std::to_string(gm));
  RecordProperty("dirlik_over_miles_geometric_mean", std::to_string(geometric_mean(dl_ratio)));
}

TEST(Fds, DirlikOnWhiteNoiseLiesNearNarrowband) {
  // Dirlik is not always below the narrow-band damage: on white noise to Nyquist the response's
  // irregularity factor gamma = m2 / sqrt(m0 m4) falls to 0.37 at 20 Hz (m4 is dominated by the
  // input far above resonance), where Dirlik's R turns negative and his damage is 6.0% above the
  // narrow band's. (The same ratio, 1.0597, came during development from an independent
  // evaluation in plain Python: moments by the trapezoid rule on a fine grid, Dirlik's density
  // integrated numerically. The closed form used is also FLife's, ladisk/FLife dirlik.py.)
  // Above 46 Hz (gamma > 0.51) it is below, by 4% at 100 Hz (gamma 0.66).
  using C = WhiteNoiseCase;
  const auto freqs = C::freqs();
  const auto spectrum = flat_spectrum(C::g, C::fs / 2);
  const auto dl = metrics::fds_dirlik(spectrum, freqs, C::q, C::b, C::t);
  const auto nb = metrics::fds_narrowband(spectrum, freqs, C::q, C::b, C::t);
  for (std::size_t i = 0; i < freqs.size(); ++i) {
    const double r = dl.damage[i] / nb.damage[i];
    EXPECT_NEAR(r, 1, 0.07) << freqs[i];
    if (freqs[i] > 50) {
      EXPECT_LT(r, 1) << freqs[i];
    }
  }
  EXPECT_NEAR(dl.damage.front() / nb.damage.front(), 1.060, 0.003);  // 20 Hz
  EXPECT_NEAR(dl.damage.back() / nb.damage.back(), 0.960, 0.003);    // 100 Hz
}

TEST(Fds, DirlikOfANarrowResponseIsRayleigh) {
  // Moments of a single frequency (m_k = f^k m0): gamma = 1, Dirlik's density is Rayleigh's.
  const double f = 40, m0 = 2.5, b = 5, t = 10;
  const metrics::SpectralMoments m{m0, f * m0, f * f * m0, f * f * f * f * m0};
  const double expected = f * t * std::pow(std::sqrt(2 * m0), b) * std::tgamma(1 + b / 2);
  EXPECT_NEAR(metrics::narrowband_damage(m, b, t) / expected, 1, 1e-12);
  EXPECT_NEAR(metrics::dirlik_damage(m, b, t) / expected, 1, 1e-12);
  // A narrow band (flat input 39.6 to 40.4 Hz through a Q = 10 SDOF at 40 Hz): gamma 0.99994,
  // Dirlik's full formula is within 1% of Rayleigh's.
  Spectrum band;
  band.f = {0, 39.6, 39.6 + 1e-9, 40.4, 40.4 + 1e-9, 100};
  band.psd = {0, 0, 1, 1, 0, 0};
  const auto mb = metrics::sdof_response_moments(band, f, 10);
  EXPECT_GT(mb.m2 / std::sqrt(mb.m0 * mb.m4), 0.9999);
  EXPECT_NEAR(metrics::dirlik_damage(mb, b, t) / metrics::narrowband_damage(mb, b, t), 1, 0.01);
  EXPECT_EQ(metrics::dirlik_damage(metrics::SpectralMoments{}, b, t), 0);
}

TEST(Fds, RainflowFdsIsMinerOfTheRainflowOfTheSdofResponse) {
  // The streamed FDS (no response or cycle list kept) held bit for bit to the plain composition.
  const auto x = metrics::gaussian_time_history(truck_like_g2_per_hz, 1024, 20, 9);
  const std::vector<double> freqs = {3, 17, 60};
  const auto fds = metrics::fds_rainflow(x, 1024, freqs, 12, 6);
  for (std::size_t i = 0; i < freqs.size(); ++i) {
    const auto y = metrics::sdof_pseudo_acceleration(x, 1024, freqs[i], 12);
    EXPECT_EQ(fds.damage[i], metrics::miner_damage(metrics::rainflow(y), 6)) << freqs[i];
  }
}

TEST(Fds, RainflowScalesAsTheAmplitudeToTheB) {
  // Basquin and a linear SDOF: c x does c^b the damage, to rounding.
  const auto x = metrics::gaussian_time_history([](double) { return 0.01; }, 2000, 5, 3);
  std::vector<double> x3;
  for (double v : x)
    x3.push_back(3 * v);
  const std::vector<double> freqs = {10, 40};
  const auto d1 = metrics::fds_rainflow(x, 2000, freqs, 10, 4.5);
  const auto d3 = metrics::fds_rainflow(x3, 2000, freqs, 10, 4.5);
  for (std::size_t i = 0; i < freqs.size(); ++i)
    EXPECT_NEAR(d3.damage[i] / d1.damage[i], std::pow(3.0, 4.5), 1e-9 * std::pow(3.0, 4.5));
}

// --- test-time equivalence ------------------------------------------------------------------

metrics::FatigueDamageSpectrum fds(std::vector<double> f, std::vector<double> d, double t) {
  metrics::FatigueDamageSpectrum s;
  s.frequency_hz = std::move(f);
  s.damage = std::move(d);
  s.duration_s = t;
  return s;
}

TEST(TestTime, RatiosMaxAndTripPerTestMinuteByHand) {
  // Profile: 2 s of it do {2, 4, 6}, so {1, 2, 3} per second; the trip (100 s) does {4, 10, 6}:
  // ratios {4, 5, 2} s, T = 5 s at 2 Hz, and one test minute does the damage of 60 * 100 / 5 =
  // 1200 s of the trip.
  const auto e =
      metrics::equivalent_test_time(fds({1, 2, 3}, {4, 10, 6}, 100), fds({1, 2, 3}, {2, 4, 6}, 2));
  EXPECT_EQ(e.ratio, (std::vector<double>{4, 5, 2}));
  EXPECT_EQ(e.test_time_s, 5);
  EXPECT_EQ(e.governing_frequency_hz, 2);
  EXPECT_EQ(e.trip_duration_s, 100);
  EXPECT_EQ(e.trip_s_per_test_minute, 1200);
}

TEST(TestTime, WhereOnlyTheTripDoesDamageNoTestTimeIsEnough) {
  auto e = metrics::equivalent_test_time(fds({1, 2}, {3, 1}, 10), fds({1, 2}, {0, 1}, 1));
  EXPECT_EQ(e.ratio, (std::vector<double>{kInf, 1}));
  EXPECT_EQ(e.test_time_s, kInf);
  EXPECT_EQ(e.governing_frequency_hz, 1);
  EXPECT_EQ(e.trip_s_per_test_minute, 0);
  e = metrics::equivalent_test_time(fds({1, 2}, {0, 0}, 10), fds({1, 2}, {0, 1}, 1));
  EXPECT_EQ(e.ratio, (std::vector<double>{0, 0}));
  EXPECT_EQ(e.test_time_s, 0);
  EXPECT_EQ(e.trip_s_per_test_minute, kInf);
}

TEST(TestTime, RejectsDifferentGridsExponentsAndQualityFactors) {
  const auto a = fds({1, 2}, {1, 1}, 10);
  EXPECT_THROW(metrics::equivalent_test_time(a, fds({1, 2, 3}, {1, 1, 1}, 1)),
               std::invalid_argument);
  EXPECT_THROW(metrics::equivalent_test_time(a, fds({1, 2.001}, {1, 1}, 1)), std::invalid_argument);
  EXPECT_THROW(metrics::equivalent_test_time(fds({}, {}, 1), fds({}, {}, 1)),
               std::invalid_argument);
  EXPECT_THROW(metrics::equivalent_test_time(a, fds({1, 2}, {1, 1}, 0)), std::invalid_argument);
  auto other_b = fds({1, 2}, {1, 1}, 1);
  other_b.b = 8;
  EXPECT_THROW(metrics::equivalent_test_time(a, other_b), std::invalid_argument);
  auto other_q = fds({1, 2}, {1, 1}, 1);
  other_q.q = 20;
  EXPECT_THROW(metrics::equivalent_test_time(a, other_q), std::invalid_argument);
  EXPECT_NO_THROW(metrics::equivalent_test_time(a, fds({1, 2 * (1 + 1e-12)}, {1, 1}, 1)));
}

TEST(TestTime, ARunOfTheProfileGivesItsOwnDuration) {
  // 120 s of a Gaussian record with the truck-like profile's PSD (4096 Hz), its rainflow FDS
  // from 5 to 100 Hz (40 SDOFs, Q = 10, b = 5) against the profile's Dirlik FDS per second.
  // Over 30 seeds: the median ratio over the grid was 1.033 T (sd 0.018, 0.990 to 1.069); the
  // max, which is the test time, 1.186 T (sd 0.057, 1.098 to 1.344). The max is biased up twice:
  // it is the largest of 40 scattered ratios (the b = 5 damage of a 5 Hz SDOF over 120 s scatters
  // by 11%: 600 cycles), and Dirlik under-predicts the rainflow damage of the SDOFs above 40 Hz
  // (mean of 30 seeds: 1.00 +- 0.02 up to 26 Hz, 1.03 at 34, 1.06 to 1.08 from 44 to 76, 1.14 at
  // 100 Hz; standard errors 0.004 to 0.02), their response being bimodal (the 4-16 Hz plateau seen
  // quasi-statically under the resonance; the time-domain variance and crossing rates match the
  // spectral moments to 1%, so this is Dirlik's model, not the record). The statistic asserted
  // is therefore the median, within [0.97, 1.10] T (3 sd), and the test time within [1.0, 1.4] T.
  const double fs = 4096, t = 120, q = 10, b = 5;
  const auto freqs = log_grid(5, 100, 40);
  const Spectrum profile = sampled_spectrum(truck_like_g2_per_hz, fs / 2, 0.125);
  const auto per_second = metrics::fds_dirlik(profile, freqs, q, b, 1.0);
  const auto x = metrics::gaussian_time_history(truck_like_g2_per_hz, fs, t, 1);
  const auto e =
      metrics::equivalent_test_time(metrics::fds_rainflow(x, fs, freqs, q, b), per_second);
  auto sorted = e.ratio;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2] / t;
  EXPECT_GT(median, 0.97);
  EXPECT_LT(median, 1.10);
  EXPECT_GE(e.test_time_s / t, 1.0);
  EXPECT_LT(e.test_time_s / t, 1.4);
  EXPECT_DOUBLE_EQ(e.trip_duration_s, t);
  EXPECT_NEAR(e.trip_s_per_test_minute, 60 * t / e.test_time_s, 1e-9);
  RecordProperty("median_ratio_over_T", std::to_string(median));
  RecordProperty("test_time_over_T", std::to_string(e.test_time_s / t));
}

// --- the start of a record in motion ----------------------------------------------------------

// Where in x's first `lead` samples the floor moves fastest and where it is stillest: the
// running sum of the acceleration (the velocity; the record has no content below 1 Hz). An
// oscillator started at rest there misses the relative velocity the motion before gave it.
std::pair<std::size_t, std::size_t> fastest_and_stillest(const std::vector<double>& x,
                                                         std::size_t lead, double fs) {
  double v = 0, fast = -1, still = std::numeric_limits<double>::infinity();
  std::size_t i_fast = 0, i_still = 0;
  for (std::size_t i = 0; i < lead; ++i) {
    v += x[i] / fs;
    if (std::abs(v) > fast) fast = std::abs(v), i_fast = i;
    if (std::abs(v) < still) still = std::abs(v), i_still = i;
  }
  return {i_fast, i_still};
}

TEST(FdsStart, SettlingTimeIsThreeTimeConstantsAtMostHalfTheRecord) {
  EXPECT_NEAR(metrics::fds_settling_time_s(1, 10, 1000), 30 / kPi, 1e-12);
  EXPECT_NEAR(metrics::fds_settling_time_s(20, 5, 1000), 15 / (20 * kPi), 1e-12);
  EXPECT_DOUBLE_EQ(metrics::fds_settling_time_s(1, 10, 8), 4);
  EXPECT_STREQ(metrics::to_string(metrics::FdsStart::rest), "rest");
  EXPECT_STREQ(metrics::to_string(metrics::FdsStart::settled), "settled");
}

TEST(FdsStart, SettledDamageIsTheCountedPartScaledToTheRecord) {
  // settled: the cycles after the settling time, their damage times duration / time counted
  const double fs = 256, f = 4, q = 10, b = 5;
  const auto x = metrics::gaussian_time_history(truck_like_g2_per_hz, fs, 60, 4);
  const auto y = metrics::sdof_pseudo_acceleration(x, fs, f, q);
  const auto skip =
      static_cast<std::size_t>(std::ceil(metrics::fds_settling_time_s(f, q, 60) * fs));
  const std::vector<double> counted(y.begin() + static_cast<std::ptrdiff_t>(skip), y.end());
  const double expected = metrics::miner_damage(metrics::rainflow(counted), b) *
                          static_cast<double>(y.size()) / static_cast<double>(counted.size());
  const std::vector<double> freqs = {f};
  const auto fds = metrics::fds_rainflow(x, fs, freqs, q, b, metrics::FdsStart::settled);
  EXPECT_NEAR(fds.damage[0], expected, 1e-12 * expected);
  EXPECT_EQ(fds.start, metrics::FdsStart::settled);
  EXPECT_EQ(metrics::fds_rainflow(x, fs, freqs, q, b).start, metrics::FdsStart::rest);
}

// The case: a stationary record, cut where the floor is stillest and where it moves
// fastest (in its first 100 s), 300 s each, the two windows sharing most of their samples. The
// equivalent shaker time (1-8 Hz, against the record's own PSD; Q 10, b 5) at 256 Hz over seeds
// 1-6 changed by +0.3, -1.9, +3.9, -2.2, -2.4, -4.3% with the oscillators settled; started at
// rest it changed by +71, +91, +7.7, +2.3, +42 and +210%: the rest start kicks the slow
// oscillators (1-1.5 Hz, where the time is governed) far above their own steady response.
TEST(FdsStart, ShiftingAStationaryRecordBarelyChangesTheShakerTime) {
  const double fs = 256, t = 300, lead = 100, q = 10, b = 5;
  const auto freqs = log_grid(1, 8, 37);
  const Spectrum psd = sampled_spectrum(truck_like_g2_per_hz, fs / 2, 0.01);
  const auto per_second = metrics::fds_dirlik(psd, freqs, q, b, 1.0);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto x = metrics::gaussian_time_history(truck_like_g2_per_hz, fs, t + lead, seed);
    const auto n = static_cast<std::size_t>(t * fs);
    const auto [fast, still] = fastest_and_stillest(x, static_cast<std::size_t>(lead * fs), fs);
    const auto time_from = [&](std::size_t i0) {
      const std::span<const double> window(x.data() + i0, n);
      return metrics::equivalent_test_time(
                 metrics::fds_rainflow(window, fs, freqs, q, b, metrics::FdsStart::settled),
                 per_second)
          .test_time_s;
    };
    const double change = time_from(fast) / time_from(still) - 1;
    EXPECT_LT(std::abs(change), 0.10) << "seed " << seed;
    RecordProperty("change_seed_" + std::to_string(seed), std::to_string(change));
  }
}

// A long stationary record started where the floor moves fastest: its rainflow FDS, settled,
// stays within 15% of the closed form (Dirlik on its PSD) at every frequency from 1 to 8 Hz.
// Measured (max over the grid of rainflow / Dirlik): seed 1 1.108, seed 3 1.125; from rest
// 1.337 and 1.274.
TEST(FdsStart, LongStationaryRecordStaysWithinFifteenPercentOfTheClosedForm) {
  const double fs = 256, t = 3000, lead = 100, q = 10, b = 5;
  const auto freqs = log_grid(1, 8, 37);
  const Spectrum psd = sampled_spectrum(truck_like_g2_per_hz, fs / 2, 0.01);
  const auto closed = metrics::fds_dirlik(psd, freqs, q, b, t);
  for (std::uint64_t seed : {1, 3}) {
    const auto x = metrics::gaussian_time_history(truck_like_g2_per_hz, fs, t + lead, seed);
    const auto fast = fastest_and_stillest(x, static_cast<std::size_t>(lead * fs), fs).first;
    const std::span<const double> window(x.data() + fast, static_cast<std::size_t>(t * fs));
    const auto fds = metrics::fds_rainflow(window, fs, freqs, q, b, metrics::FdsStart::settled);
    double worst = 0;
    for (std::size_t k = 0; k < freqs.size(); ++k)
      worst = std::max(worst, std::abs(fds.damage[k] / closed.damage[k] - 1));
    EXPECT_LT(worst, 0.15) << "seed " << seed;
    RecordProperty("worst_seed_" + std::to_string(seed), std::to_string(worst));
  }
}

// --- the generator --------------------------------------------------------------------------

TEST(GaussianTimeHistory, MeanSquareIsThePsdSummedOverItsGrid) {
  // n = M = 2^16: every component is whole over the record, mean square = sum G(f_k) df exactly.
  const double fs = 1024, t = 64;
  const auto x = metrics::gaussian_time_history(truck_like_g2_per_hz, fs, t, 11);
  ASSERT_EQ(x.size(), 65536u);
  double ms = 0, mean = 0;
  for (double v : x) {
    ms += v * v;
    mean += v;
  }
  ms /= static_cast<double>(x.size());
  double expected = 0;
  for (int k = 1; k < 32768; ++k)
    expected += truck_like_g2_per_hz(k * fs / 65536) * fs / 65536;
  EXPECT_NEAR(ms / expected, 1, 1e-12);
  EXPECT_NEAR(mean / static_cast<double>(x.size()), 0, 1e-12);
  // and Welch's PSD integrates to it over the profile's band
  const auto s = metrics::welch(x, fs, 4096);
  EXPECT_NEAR(metrics::band_rms(s, 1, 200) / std::sqrt(expected), 1, 0.01);
}

TEST(GaussianTimeHistory, IsGaussianAndSeeded) {
  // 2^17 samples of white noise: skewness 0 and kurtosis 3 within 4 standard errors
  // (sqrt(6 / n) = 0.0068, sqrt(24 / n) = 0.0135).
  const auto x = metrics::gaussian_time_history([](double) { return 1.0; }, 1000, 131.072, 5);
  ASSERT_EQ(x.size(), 131072u);
  double m2 = 0, m3 = 0, m4 = 0;
  for (double v : x) {
    m2 += v * v;
    m3 += v * v * v;
    m4 += v * v * v * v;
  }
  const double n = static_cast<double>(x.size());
  m2 /= n;
  m3 /= n;
  m4 /= n;
  EXPECT_NEAR(m3 / std::pow(m2, 1.5), 0, 0.03);
  EXPECT_NEAR(m4 / (m2 * m2), 3, 0.055);
  EXPECT_EQ(x, metrics::gaussian_time_history([](double) { return 1.0; }, 1000, 131.072, 5));
  EXPECT_NE(x, metrics::gaussian_time_history([](double) { return 1.0; }, 1000, 131.072, 6));
  // a record shorter than its power of two: the first n samples
  EXPECT_EQ(metrics::gaussian_time_history([](double) { return 1.0; }, 1000, 1.5, 5).size(), 1500u);
}

TEST(GaussianTimeHistory, RejectsBadArguments) {
  const auto one = [](double) { return 1.0; };
  EXPECT_THROW(metrics::gaussian_time_history(one, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(metrics::gaussian_time_history(one, 100, -1, 1), std::invalid_argument);
  EXPECT_THROW(metrics::gaussian_time_history(one, 100, 0.001, 1), std::invalid_argument);
  EXPECT_THROW(metrics::gaussian_time_history([](double) { return -1.0; }, 100, 1, 1),
               std::invalid_argument);
  EXPECT_THROW(metrics::gaussian_time_history([](double) { return kNan; }, 100, 1, 1),
               std::invalid_argument);
}

// --- errors by field ------------------------------------------------------------------------

template <class F>
std::string field_of(F&& f) {
  try {
    f();
  } catch (const FieldError& e) {
    return e.field();
  } catch (const std::exception& e) {
    return std::string("not a FieldError: ") + e.what();
  }
  return "no error";
}

TEST(FatigueErrors, NameTheField) {
  const std::vector<double> x(1000, 0.0);
  const double fs = 1000;
  auto rainflow_fds = [&](std::vector<double> f, double q, double b) {
    return [=, &x] { metrics::fds_rainflow(x, fs, f, q, b); };
  };
  const Spectrum s = flat_spectrum(0.01, 500);
  auto dirlik = [&](std::vector<double> f, double q, double b) {
    return [=, &s] { metrics::fds_dirlik(s, f, q, b, 1); };
  };
  auto narrow = [&](std::vector<double> f, double q, double b) {
    return [=, &s] { metrics::fds_narrowband(s, f, q, b, 1); };
  };
  for (double b : {0.0, -1.0, kNan, kInf}) {
    EXPECT_EQ(field_of(rainflow_fds({10}, 10, b)), "b") << b;
    EXPECT_EQ(field_of(dirlik({10}, 10, b)), "b") << b;
    EXPECT_EQ(field_of(narrow({10}, 10, b)), "b") << b;
    EXPECT_EQ(field_of([&] { metrics::miner_damage(std::vector<RainflowCycle>{}, b); }), "b");
  }
  for (double q : {0.5, 0.2, -1.0, kNan, kInf}) {
    EXPECT_EQ(field_of(rainflow_fds({10}, q, 5)), "q") << q;
    EXPECT_EQ(field_of(dirlik({10}, q, 5)), "q") << q;
    EXPECT_EQ(field_of([&] { metrics::sdof_pseudo_acceleration(x, fs, 10, q); }), "q") << q;
  }
  for (double f : {500.0, 501.0, 1e6, kInf}) {  // at or beyond Nyquist / the spectrum's end
    EXPECT_EQ(field_of(rainflow_fds({10, f}, 10, 5)), "to_hz") << f;
    EXPECT_EQ(field_of(dirlik({10, f}, 10, 5)), "to_hz") << f;
    EXPECT_EQ(field_of(narrow({f}, 10, 5)), "to_hz") << f;
  }
  for (double f : {0.0, -3.0, kNan}) {
    EXPECT_EQ(field_of(rainflow_fds({f, 10}, 10, 5)), "from_hz") << f;
    EXPECT_EQ(field_of(dirlik({f}, 10, 5)), "from_hz") << f;
  }
  EXPECT_EQ(field_of(rainflow_fds({10}, 10, 5)), "no error");
  EXPECT_EQ(field_of(rainflow_fds({}, 10, 5)), "no error");
}

TEST(FatigueErrors, RejectBadRecordsAndSpectra) {
  const std::vector<double> f = {10};
  EXPECT_THROW(metrics::fds_rainflow(std::vector<double>(10, 0.0), 0, f), std::invalid_argument);
  EXPECT_THROW(metrics::fds_rainflow(std::vector<double>{0, kNan}, 100, f), std::invalid_argument);
  Spectrum bad = flat_spectrum(0.01, 500);
  EXPECT_THROW(metrics::fds_dirlik(bad, f, 10, 5, 0), std::invalid_argument);  // duration
  bad.psd[1] = -1;
  EXPECT_THROW(metrics::fds_dirlik(bad, f, 10, 5, 1), std::invalid_argument);
  bad.psd = {0.01};
  EXPECT_THROW(metrics::fds_dirlik(bad, f, 10, 5, 1), std::invalid_argument);
  bad.f = {0, 0};
  bad.psd = {1, 1};
  EXPECT_THROW(metrics::fds_narrowband(bad, f, 10, 5, 1), std::invalid_argument);
  // an empty record has no damage
  const auto empty = metrics::fds_rainflow(std::vector<double>{}, 100, f);
  EXPECT_EQ(empty.damage, (std::vector<double>{0}));
  EXPECT_EQ(empty.duration_s, 0);
}

}  // namespace
}  // namespace ridelab
