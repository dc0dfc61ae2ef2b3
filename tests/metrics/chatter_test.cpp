// Chatter of an actuator force (metrics/chatter.hpp): synthetic forces whose flips are known by
// construction, the zero-phase high pass against its closed-form gain and against the
// periodogram, the edge cases, and the per-corner metrics of a half car.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "ridelab/metrics/chatter.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/metrics/spectrum.hpp"
#include "ridelab/model/half_car.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"

namespace ridelab {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 1000;  // the controller rate of the shipped scenarios

std::vector<double> times(std::size_t n, double fs = kFs) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i)
    t[i] = static_cast<double>(i) / fs;
  return t;
}

// uniform in [-1, 1), from the generator's raw 32-bit words (the same on every platform, which
// std::uniform_real_distribution does not promise)
double uniform(std::mt19937& g) {
  return 2.0 * static_cast<double>(g()) / 4294967296.0 - 1.0;
}

// |H|^2 of the forward-backward 2nd-order Butterworth high pass (bilinear, prewarped at fc):
// |H(e^jw)|^2 = tan^4(w/2) / (tan^4(w/2) + tan^4(pi fc / fs)), squared again by the two passes
double zero_phase_gain(double f, double fc, double fs) {
  const double a = std::pow(std::tan(kPi * f / fs), 4), k = std::pow(std::tan(kPi * fc / fs), 4);
  return a / (a + k);
}

struct Case {
  std::string name;
  std::vector<double> force_N;
  bool chatter;
};

// A smooth force, the paper's step response in shape: a fast 3000 N transient, then a slow
// decaying oscillation, 5 s at 1 kHz.
std::vector<double> smooth_force(std::size_t n = 5001) {
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kFs;
    u[i] = -3000 * std::exp(-t / 0.03) * (1 - std::exp(-t / 0.005)) +
           600 * std::exp(-t / 0.8) * std::sin(2 * kPi * 1.5 * t);
  }
  return u;
}

TEST(Chatter, SmoothForceFlipsOnlyAtItsExtrema) {
  const auto u = smooth_force();
  const auto m = metrics::chatter_metrics(times(u.size()), u);
  // extrema of the oscillation while it is above the threshold (1% of the 3000 N peak): a few
  // per second, never on consecutive samples
  EXPECT_GT(m.flip_count, 0u);
  EXPECT_LT(m.flip_share, 0.005);
  EXPECT_EQ(m.zigzag_share, 0.0);
  // the 30 ms transient's own content above 50 Hz, well under the 20% limit
  EXPECT_GT(m.hf_share, 0.03);
  EXPECT_LT(m.hf_share, 0.1);
  EXPECT_FALSE(m.chatter);
  EXPECT_FALSE(std::isnan(m.first_s));
  EXPECT_LE(m.first_s, m.last_s);
}

TEST(Chatter, AlternatingForceFlipsOnEveryInteriorSample) {
  // 500 N with a +-100 N zig-zag at 500 Hz (half the controller rate)
  const std::size_t n = 2000;
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i)
    u[i] = 500 + (i % 2 ? -100.0 : 100.0);
  const auto t = times(n);
  const auto m = metrics::chatter_metrics(t, u);
  EXPECT_DOUBLE_EQ(m.threshold_N, 6.0);  // 1% of the 600 N peak
  EXPECT_EQ(m.flip_count, n - 2);
  EXPECT_DOUBLE_EQ(m.flip_share, 1.0);
  EXPECT_DOUBLE_EQ(m.zigzag_share, 1.0);
  EXPECT_DOUBLE_EQ(m.first_s, t[1]);
  EXPECT_DOUBLE_EQ(m.last_s, t[n - 2]);
  // the zig-zag is all at 500 Hz, where the high pass passes everything: RMS 100 N of the
  // force's sqrt(500^2 + 100^2)
  EXPECT_NEAR(m.rms_above_50hz_N, 100, 0.5);
  EXPECT_NEAR(m.hf_share, 100 / std::hypot(500.0, 100.0), 0.005);
  EXPECT_TRUE(m.chatter);
}

// Every case and its flag, the rule's two sides: smooth forces (one with the rounding noise of a
// real run, one following a random road) and chattering ones (a burst like the paper's fuzzy
// run, noise as large as the force, a buzz above 50 Hz).
TEST(Chatter, FlagsAZigzagAndNotASmoothForce) {
  std::vector<Case> cases;
  cases.push_back({"smooth", smooth_force(), false});
  {
    auto u = smooth_force();
    std::mt19937 g(7);
    for (double& v : u)
      v += 0.5 * uniform(g);  // +-0.5 N on a 3000 N force: far below the 50 Hz gate
    cases.push_back({"smooth + rounding noise", u, false});
  }
  {
    auto u = smooth_force();
    std::mt19937 g(7);
    for (double& v : u)
      v += 20 * uniform(g);  // +-20 N: reversals beyond 0.25% of the peak on most samples
    cases.push_back({"smooth + noise", u, true});
  }
  {
    // a road-following force: 300 tones from 0.5 to 57 Hz (the class C road at 72 km/h), their
    // amplitudes falling as 1/f as a damper force on a road velocity does through the car
    std::vector<double> u(60001, 0.0);
    std::mt19937 g(8608);
    for (int k = 0; k < 300; ++k) {
      const double f = 0.5 + 56.5 * k / 299.0, phase = kPi * uniform(g);
      for (std::size_t i = 0; i < u.size(); ++i)
        u[i] += 30 / f * std::sin(2 * kPi * f * static_cast<double>(i) / kFs + phase);
    }
    cases.push_back({"random-road force", u, false});
  }
  {
    // the paper's fuzzy run in shape: a +-30 N zig-zag on a 200 N force for 0.15 s
    auto u = smooth_force();
    for (std::size_t i = 900; i < 1050; ++i)
      u[i] += i % 2 ? -30.0 : 30.0;
    cases.push_back({"zig-zag burst", u, true});
  }
  {
    std::vector<double> u(5000);
    std::mt19937 g(3);
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = 400 * std::sin(2 * kPi * 2 * static_cast<double>(i) / kFs) + 400 * uniform(g);
    cases.push_back({"noise as large as the force", u, true});
  }
  {
    // a 120 Hz buzz: extrema 4 samples apart, never on consecutive ones, yet all of it above
    // 50 Hz (the rule's second arm)
    std::vector<double> u(5000);
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = 200 * std::sin(2 * kPi * 120 * static_cast<double>(i) / kFs);
    cases.push_back({"120 Hz buzz", u, true});
  }
  for (const auto& c : cases) {
    const auto m = metrics::chatter_metrics(times(c.force_N.size()), c.force_N);
    EXPECT_EQ(m.chatter, c.chatter) << c.name << ": flips " << m.flip_share << ", zig-zag "
                                    << m.zigzag_share << ", above 50 Hz " << m.hf_share;
    if (c.name == "random-road force") {
      // many flips (the reason the flag does not read the flip share alone), no zig-zag
      EXPECT_GT(m.flip_share, 0.02) << c.name;
      EXPECT_EQ(m.zigzag_share, 0.0) << c.name;
    }
  }
}

// Flips need both increments strictly of opposite signs and |u| above the threshold.
TEST(Chatter, FlipsAreStrictAndAboveTheThreshold) {
  struct Row {
    std::vector<double> u;
    std::size_t flips;
  };
  const std::vector<Row> rows = {
      {{0, 5, 5, 0}, 0},               // a plateau: 0 increment, not a flip
      {{0, 5, 0}, 1},                  // a peak
      {{0, -5, 0}, 1},                 // a trough
      {{0, 1, 2, 3}, 0},               // monotonic
      {{0, 0.5, 0, 0.5, 0}, 0},        // a zig-zag below the 1 N floor
      {{0, 1.5, 0, 1.5, 0}, 2},        // above it (peak 1.5 N: the floor holds)
      {{1000, 5, 6, 5, 6, 0}, 0},      // below 1% of the 1000 N peak: off
      {{1000, 50, 60, 50, 60, 0}, 4},  // 50 after the fall from 1000 is a trough too
  };
  for (const auto& r : rows) {
    const auto m = metrics::chatter_metrics(times(r.u.size()), r.u);
    std::string shown;
    for (double v : r.u)
      shown += std::to_string(v) + " ";
    EXPECT_EQ(m.flip_count, r.flips) << shown;
  }
}

// Edge cases: nothing throws for any size, every output is a number (the flip times NaN only
// when there is no flip), nothing chatters.
TEST(Chatter, EdgeCasesGiveNumbers) {
  const std::vector<std::vector<double>> forces = {{},
                                                   {3},
                                                   {3, -3},
                                                   {7, 7, 7, 7, 7, 7, 7, 7},
                                                   std::vector<double>(5000, 0.0),
                                                   std::vector<double>(5000, -250.0)};
  for (const auto& u : forces) {
    const auto m = metrics::chatter_metrics(times(u.size()), u);
    EXPECT_EQ(m.flip_count, 0u) << u.size();
    EXPECT_EQ(m.flip_share, 0.0) << u.size();
    EXPECT_EQ(m.zigzag_share, 0.0) << u.size();
    EXPECT_TRUE(std::isnan(m.first_s) && std::isnan(m.last_s)) << u.size();
    EXPECT_TRUE(std::isfinite(m.rms_above_50hz_N)) << u.size();
    EXPECT_NEAR(m.rms_above_50hz_N, 0.0, 1e-9) << u.size();
    EXPECT_TRUE(std::isfinite(m.hf_share)) << u.size();
    EXPECT_TRUE(std::isfinite(m.threshold_N)) << u.size();
    EXPECT_FALSE(m.chatter) << u.size();
  }
  // two samples: no interior sample to flip, and too few for a spectrum (fewer than 8)
  const auto two = metrics::chatter_metrics(times(2), std::vector<double>{0, 100});
  EXPECT_EQ(two.flip_count, 0u);
  EXPECT_EQ(two.hf_share, 0.0);
  EXPECT_FALSE(two.chatter);
  // three: the middle one can flip
  const auto three = metrics::chatter_metrics(times(3), std::vector<double>{0, 100, 0});
  EXPECT_EQ(three.flip_count, 1u);
  EXPECT_DOUBLE_EQ(three.flip_share, 1.0);
  EXPECT_DOUBLE_EQ(three.first_s, 0.001);
  // sampled at 100 Hz there is nothing above 50 Hz
  std::vector<double> slow(100);
  for (std::size_t i = 0; i < slow.size(); ++i)
    slow[i] = i % 2 ? 2.0 : -2.0;
  const auto s = metrics::chatter_metrics(times(slow.size(), 100), slow);
  EXPECT_EQ(s.rms_above_50hz_N, 0.0);
  EXPECT_DOUBLE_EQ(s.zigzag_share, 1.0);
  // bad input
  EXPECT_THROW(metrics::chatter_metrics(times(3), std::vector<double>{1, 2}),
               std::invalid_argument);
  EXPECT_THROW(metrics::chatter_metrics(std::vector<double>{0, 0}, std::vector<double>{1, 2}),
               std::invalid_argument);
}

// The high pass against its closed-form gain, tone by tone, and against the periodogram's sum
// above 50 Hz (spectrum.cpp, an FFT) where the gain is 1 within 1%: a record of 2^15 samples
// holding whole periods, where the periodogram is exact.
TEST(Chatter, HighPassMatchesItsGainAndThePeriodogram) {
  const std::size_t n = 32768;
  const std::vector<std::pair<double, double>> tones = {
      // frequency [Hz], amplitude
      {1000.0 * 40 / n, 300},
      {1000.0 * 800 / n, 200},
      {1000.0 * 4000 / n, 50},
      {1000.0 * 12000 / n, 20}};  // 1.2, 24.4, 122 and 366 Hz
  std::vector<double> x(n, 0.0);
  for (const auto& [f, a] : tones)
    for (std::size_t i = 0; i < n; ++i)
      x[i] += a * std::cos(2 * kPi * f * static_cast<double>(i) / kFs);
  double expect = 0, above = 0;
  for (const auto& [f, a] : tones) {
    const double g = zero_phase_gain(f, 50, kFs);
    expect += a * a / 2 * g * g;
    if (f > 50) above += a * a / 2;
  }
  const double hp = metrics::high_pass_rms(x, kFs, 50);
  EXPECT_NEAR(hp, std::sqrt(expect), 0.005 * std::sqrt(expect));
  const double pg = metrics::band_rms(metrics::periodogram(x, kFs), 50, kFs / 2);
  EXPECT_NEAR(pg, std::sqrt(above), 1e-6 * std::sqrt(above));
  EXPECT_NEAR(hp, pg, 0.02 * pg);
  // the gain itself: -6 dB at the corner, 1 at Nyquist
  EXPECT_NEAR(zero_phase_gain(50, 50, kFs), 0.5, 1e-12);
  EXPECT_NEAR(zero_phase_gain(499.999, 50, kFs), 1.0, 1e-6);
}

// A step of the force is one jump, no flip; its content above 50 Hz is small (the run's ends make
// no step: each pass starts from the signal's first value).
TEST(Chatter, AStepIsNotChatter) {
  std::vector<double> u(5000, 0.0);
  std::fill(u.begin() + 100, u.end(), 800.0);
  const auto m = metrics::chatter_metrics(times(u.size()), u);
  EXPECT_EQ(m.flip_count, 0u);
  EXPECT_LT(m.hf_share, 0.05);
  EXPECT_FALSE(m.chatter);
  // a constant force of 800 N from the first sample has nothing at all above 50 Hz
  const std::vector<double> c(5000, 800.0);
  EXPECT_NEAR(metrics::chatter_metrics(times(c.size()), c).rms_above_50hz_N, 0.0, 1e-9);
}

// A half car's forces: the front zig-zags, the rear is smooth. Each corner has its own
// metrics (front_..., rear_...), the summary flags the run and takes the worst corner.
TEST(Chatter, PerCornerOnAHalfCar) {
  const auto plant = model::half_car_plant(model::HalfCarParams{});
  sim::Trace tr = sim::Trace::for_plant(*plant);
  const std::size_t n = 3000;
  for (std::size_t c = 1; c < tr.column_count(); ++c)
    tr.column(c).assign(n, 0.0);
  tr.t_s() = times(n);
  auto& front = tr["front_force_N"];
  auto& rear = tr["rear_force_N"];
  auto& front_v = tr["front_velocity_m_s"];
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kFs;
    rear[i] = 400 * std::sin(2 * kPi * 2 * t);
    front[i] = 300 + (i >= 1000 && i < 1500 ? (i % 2 ? -40.0 : 40.0) : 0.0);
    front_v[i] = 0.5;
  }
  const auto m = metrics::ride_metrics(tr, *plant, {});
  ASSERT_EQ(m.corners.size(), 2u);
  const auto& f = m.corners[0].prefix == "front_" ? m.corners[0] : m.corners[1];
  const auto& r = m.corners[0].prefix == "front_" ? m.corners[1] : m.corners[0];
  EXPECT_TRUE(f.chatter.chatter);
  EXPECT_FALSE(r.chatter.chatter);
  EXPECT_EQ(f.chatter.flip_count, 500u);
  EXPECT_DOUBLE_EQ(f.chatter.first_s, 1.0);
  EXPECT_DOUBLE_EQ(f.chatter.last_s, 1.499);
  EXPECT_TRUE(m.chatter.chatter);
  EXPECT_EQ(m.chatter.flip_count, 500u);
  EXPECT_DOUBLE_EQ(m.chatter.first_s, std::fmin(f.chatter.first_s, r.chatter.first_s));
  EXPECT_NEAR(m.chatter.rms_above_50hz_N,
              std::hypot(f.chatter.rms_above_50hz_N, r.chatter.rms_above_50hz_N), 1e-9);
  // power per corner: the front's 340 N at 0.5 m/s
  EXPECT_NEAR(f.power_peak_W, 340 * 0.5, 1e-9);
  EXPECT_EQ(r.power_peak_W, 0.0);

  // the names: in named_values and metric_names, the same order
  const auto values = metrics::named_values(m);
  const auto names = metrics::metric_names(*plant);
  ASSERT_EQ(values.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    EXPECT_EQ(values[i].first, names[i]);
  const auto value = [&](const std::string& name) {
    for (const auto& [k, v] : values)
      if (k == name) return v;
    ADD_FAILURE() << "no metric " << name;
    return std::nan("");
  };
  EXPECT_EQ(value("front_chatter"), 1.0);
  EXPECT_EQ(value("rear_chatter"), 0.0);
  EXPECT_EQ(value("chatter"), 1.0);
  EXPECT_EQ(value("front_chatter_flip_count"), 500.0);
  EXPECT_NEAR(value("front_power_peak_W"), 170, 1e-9);
  for (const char* k : {"chatter_flip_share", "chatter_first_s", "chatter_last_s",
                        "chatter_zigzag_share", "force_rms_above_50hz_N", "force_hf_share",
                        "rear_force_rms_above_50hz_N", "rear_force_hf_share", "rear_energy_J"})
    EXPECT_FALSE(std::isnan(value(k))) << k;
}

// The quarter car's summary metrics carry the chatter names once, after the actuator's.
TEST(Chatter, QuarterCarNames) {
  const auto names = metrics::metric_names(*model::quarter_car_plant({}));
  const auto at = [&](const std::string& k) {
    return std::find(names.begin(), names.end(), k) - names.begin();
  };
  EXPECT_EQ(names.size(), 48u);  // 43, and the piezo stack's limits (5)
  EXPECT_EQ(at("chatter_flip_share"), at("energy_J") + 1);
  for (const char* k :
       {"chatter_flip_count", "chatter_first_s", "chatter_last_s", "chatter_zigzag_share",
        "force_rms_above_50hz_N", "force_hf_share", "chatter"})
    EXPECT_LT(at(k), static_cast<std::ptrdiff_t>(names.size())) << k;
}

}  // namespace
}  // namespace ridelab
