// Metrics against known answers: the ISO 2631-1 Wk table, signals whose every metric is known in
// closed form, ISO 8608 road spectra, and the passive quarter car on a random road against the
// stationary covariance of its Lyapunov equation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ridelab/control/controller.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/metrics/spectrum.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/road/iso8608.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/sim/simulate.hpp"

namespace ridelab {
namespace {

constexpr double kPi = std::numbers::pi;

// ISO 2631-1:1997 Table 3, Wk (the factors x 1000 printed there, divided by 1000)
const std::pair<double, double> kWkTable[] = {{0.5, 0.418},  {1, 0.482}, {2, 0.531},
                                              {4, 0.967},    {8, 1.036}, {16, 0.768},
                                              {31.5, 0.405}, {80, 0.132}};

TEST(Iso2631, AnalogueWeightingMatchesTheTable) {
  for (const auto& [f, wk] : kWkTable)
    EXPECT_NEAR(metrics::wk_gain(f), wk, 0.005 * wk) << f << " Hz";
}

// The digital filter, driven by sinusoids: the steady-state RMS ratio at each table frequency.
TEST(Iso2631, DigitalFilterMatchesTheTableWithin2Percent) {
  for (double fs : {1000.0, 2000.0}) {
    const metrics::WkFilter wk(fs);
    for (const auto& [f, table] : kWkTable) {
      const double seconds = std::max(20.0, 40.0 / f);
      const auto n = static_cast<std::size_t>(seconds * fs);
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i)
        x[i] = std::sin(2 * kPi * f * static_cast<double>(i) / fs);
      const std::vector<double> y = wk.apply(x);
      // the second half, a whole number of periods
      const std::size_t period = static_cast<std::size_t>(std::llround(fs / f));
      const std::size_t start = n / 2, count = ((n - start) / period) * period;
      const double gain = metrics::rms(std::span(y).subspan(start, count)) /
                          metrics::rms(std::span(x).subspan(start, count));
      EXPECT_NEAR(gain, table, 0.02 * table) << f << " Hz at fs " << fs;
    }
  }
}

TEST(Iso2631, SineHasKnownMetrics) {
  const double fs = 1000, f = 8, amp = 2.0, seconds = 30;
  const auto n = static_cast<std::size_t>(seconds * fs);
  std::vector<double> a(n);
  for (std::size_t i = 0; i < n; ++i)
    a[i] = amp * std::sin(2 * kPi * f * static_cast<double>(i) / fs);
  const auto m = metrics::acceleration_metrics(a, fs);
  EXPECT_NEAR(m.peak, amp, 1e-3 * amp);  // the samples miss the crest by a quarter step
  EXPECT_NEAR(m.rms, amp / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(m.crest_factor, std::sqrt(2.0), 1e-3);
  const double wk = metrics::wk_gain(f);
  EXPECT_NEAR(m.aw, wk * amp / std::sqrt(2.0), 0.01 * m.aw);
  // VDV of A sin: (int A^4 sin^4)^(1/4) = A (3 T / 8)^(1/4)
  EXPECT_NEAR(m.vdv, wk * amp * std::pow(3 * seconds / 8, 0.25), 0.01 * m.vdv);
  EXPECT_EQ(m.comfort, metrics::comfort_label(m.aw));
  EXPECT_EQ(metrics::comfort_label(0.2), "not uncomfortable");
  EXPECT_EQ(metrics::comfort_label(0.5), "a little uncomfortable");
  EXPECT_EQ(metrics::comfort_label(0.9), "fairly uncomfortable");
  EXPECT_EQ(metrics::comfort_label(1.2), "uncomfortable");
  EXPECT_EQ(metrics::comfort_label(2.0), "very uncomfortable");
  EXPECT_EQ(metrics::comfort_label(3.0), "extremely uncomfortable");
  EXPECT_TRUE(m.band_limited);
  EXPECT_FALSE(metrics::WkFilter(200).band_limited());
}

// Samples of any finite size: a signal beyond 2^200 (or below 2^-200) is scaled by a power of
// two, so every metric is the unscaled one times that power exactly; one 1e308 sample among
// ordinary ones still gives finite numbers.
TEST(Iso2631, HugeAndTinySignalsNeitherOverflowNorUnderflow) {
  const double fs = 1000;
  std::vector<double> a(5000);
  for (std::size_t i = 0; i < a.size(); ++i)
    a[i] = 2 * std::sin(2 * kPi * 8 * static_cast<double>(i) / fs);
  const auto m = metrics::acceleration_metrics(a, fs);
  for (int e : {900, -900}) {
    std::vector<double> b(a);
    for (double& v : b)
      v = std::ldexp(v, e);
    const auto s = metrics::acceleration_metrics(b, fs);
    EXPECT_EQ(s.peak, std::ldexp(m.peak, e)) << e;
    EXPECT_EQ(s.rms, std::ldexp(m.rms, e)) << e;
    EXPECT_EQ(s.aw, std::ldexp(m.aw, e)) << e;
    EXPECT_EQ(s.weighted_peak, std::ldexp(m.weighted_peak, e)) << e;
    EXPECT_NEAR(s.vdv, std::ldexp(m.vdv, e), 1e-15 * std::ldexp(m.vdv, e)) << e;
    EXPECT_EQ(s.crest_factor, m.crest_factor) << e;
    EXPECT_EQ(s.weighted_crest_factor, m.weighted_crest_factor) << e;
  }
  std::vector<double> spike(a);
  spike[2500] = 1e308;
  const auto k = metrics::acceleration_metrics(spike, fs);
  EXPECT_EQ(k.peak, 1e308);
  EXPECT_NEAR(k.rms, 1e308 / std::sqrt(5000.0), 1e-9 * k.rms);
  EXPECT_NEAR(k.crest_factor, std::sqrt(5000.0), 1e-6);
  EXPECT_TRUE(std::isfinite(k.aw) && k.aw > 1e300) << k.aw;
  EXPECT_TRUE(std::isfinite(k.vdv) && k.vdv > 1e300) << k.vdv;
  EXPECT_EQ(k.comfort, "extremely uncomfortable");
}

// Wk needs its 12.5 Hz corner below Nyquist (fs > 25 Hz); up to 1 MHz it still matches the table.
TEST(Iso2631, SampleRateBounds) {
  EXPECT_THROW(metrics::WkFilter(25), std::invalid_argument);
  EXPECT_THROW(metrics::WkFilter(0), std::invalid_argument);
  EXPECT_THROW(metrics::WkFilter(1.0001e6), std::invalid_argument);
  EXPECT_THROW(metrics::WkFilter(std::nan("")), std::invalid_argument);
  std::vector<double> a(100, 1.0);
  const auto low = metrics::acceleration_metrics(a, 20);  // the simulator's metrics at 20 Hz
  EXPECT_TRUE(std::isnan(low.aw));
  EXPECT_TRUE(std::isnan(low.vdv));
  EXPECT_EQ(low.comfort, "unknown");
  EXPECT_EQ(low.rms, 1);
  EXPECT_EQ(low.peak, 1);
  for (double fs : {1e5, 1e6}) {
    const metrics::WkFilter wk(fs);
    for (double f : {1.0, 4.0, 16.0}) {
      const std::size_t period = static_cast<std::size_t>(std::llround(fs / f));
      const std::size_t n = 8 * period;
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i)
        x[i] = std::sin(2 * kPi * f * static_cast<double>(i) / fs);
      const std::vector<double> y = wk.apply(x);
      const double gain =
          metrics::rms(std::span(y).subspan(n / 2)) / metrics::rms(std::span(x).subspan(n / 2));
      EXPECT_NEAR(gain, metrics::wk_gain(f), 0.01 * metrics::wk_gain(f)) << f << " Hz at " << fs;
    }
  }
}

// A trace built by hand, every metric known.
TEST(RideMetrics, HandMadeTraceHasKnownAnswers) {
  const double dt = 1e-3;
  const std::size_t n = 10001;        // 10 s
  const model::QuarterCarParams car;  // 500 + 200 kg
  sim::Trace tr = sim::Trace::for_plant(*model::quarter_car_plant(car));
  const double g = metrics::kStandardGravity, static_load = 700 * g;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    tr.t_s().push_back(t);
    // deflection: 0.1 m for the first second, then an exponential decay from 0.05 (tau 0.5 s)
    tr["deflection_m"].push_back(t < 1 ? 0.1 : 0.05 * std::exp(-(t - 1) / 0.5));
    tr["body_m"].push_back(t < 2 ? -0.2 : 0.0);  // settles at t = 2
    // floor acceleration: -1.5 g for 0.25 s, then +3 m/s^2
    tr["body_accel_m_s2"].push_back(t >= 5 && t < 5.25 ? -1.5 * g : 3.0);
    // dynamic tyre load: -1.2 static for 0.1 s (unloaded), else +0.5 static
    tr["tyre_force_N"].push_back(t >= 3 && t < 3.1 ? -1.2 * static_load : 0.5 * static_load);
    tr["force_N"].push_back(1000.0);
    tr["velocity_m_s"].push_back(0.2);
  }
  for (auto* v : {&tr["road_m"], &tr["road_rate_m_s"], &tr["wheel_m"], &tr["body_velocity_m_s"],
                  &tr["wheel_velocity_m_s"], &tr["acceleration_m_s2"], &tr["wheel_accel_m_s2"]})
    v->assign(n, 0.0);
  metrics::RideConfig cfg;
  cfg.bump_stop_m = 0.08;
  cfg.fragility_g = 1.0;
  const auto m = metrics::ride_metrics(tr, car, cfg);
  EXPECT_NEAR(m.travel_peak_m, 0.1, 1e-12);
  EXPECT_NEAR(m.travel_margin_m, -0.02, 1e-12);
  EXPECT_NEAR(m.time_beyond_bump_stop_s, 1.0, 1.5 * dt);
  double ms = 0;
  for (double d : tr["deflection_m"])
    ms += d * d;
  EXPECT_NEAR(m.travel_rms_m, std::sqrt(ms / n), 1e-12);
  EXPECT_NEAR(m.static_load_N, static_load, 1e-9);
  EXPECT_NEAR(m.tyre_load_peak_fraction, 1.2, 1e-12);
  EXPECT_NEAR(m.time_tyre_unloaded_s, 0.1, 1.5 * dt);
  EXPECT_NEAR(m.tyre_load_rms_fraction, std::sqrt((0.1 * 1.44 + 9.9 * 0.25) / 10), 1e-3);
  // deflection: final 0.05 e^-18, largest excursion 0.1: 2% band = 0.002 reached at
  // t = 1 + 0.5 ln(0.05 / 0.002)
  EXPECT_NEAR(m.settle_deflection_2pct_s, 1 + 0.5 * std::log(0.05 / 0.002), 1.5 * dt);
  EXPECT_NEAR(m.settle_deflection_5pct_s, 1 + 0.5 * std::log(0.05 / 0.005), 1.5 * dt);
  EXPECT_NEAR(m.settle_body_2pct_s, 2.0, 1.5 * dt);
  EXPECT_NEAR(m.floor_peak_g, 1.5, 1e-12);
  EXPECT_TRUE(m.fragility_exceeded);
  EXPECT_NEAR(m.fragility_margin_g, -0.5, 1e-12);
  EXPECT_NEAR(m.time_liftoff_s, 0.25, 1.5 * dt);
  EXPECT_NEAR(m.force_peak_N, 1000, 1e-12);
  EXPECT_NEAR(m.force_rms_N, 1000, 1e-9);
  EXPECT_NEAR(m.power_peak_W, 200, 1e-12);
  EXPECT_NEAR(m.energy_J, 200 * 10.001, 1e-6);
  // a still signal has not settled when it is still moving at the end
  std::vector<double> t(1000), x(1000);
  for (std::size_t i = 0; i < 1000; ++i) {
    t[i] = static_cast<double>(i);
    x[i] = std::sin(0.1 * t[i]);
  }
  EXPECT_TRUE(std::isnan(metrics::settling_time(t, x, 0.05)));
}

TEST(RideMetrics, GrmsInABand) {
  // two tones, 0.5 Hz (outside the 1-200 Hz band) and 10 Hz (inside): Grms = the 10 Hz tone's RMS
  sim::Trace tr = sim::Trace::for_plant(*model::quarter_car_plant({}));
  const std::size_t n = 20000;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * 1e-3;
    tr.t_s().push_back(t);
    tr["body_accel_m_s2"].push_back(3 * std::sin(2 * kPi * 0.5 * t) +
                                    2 * std::sin(2 * kPi * 10 * t));
  }
  for (auto* v : {&tr["road_m"], &tr["road_rate_m_s"], &tr["body_m"], &tr["wheel_m"],
                  &tr["body_velocity_m_s"], &tr["wheel_velocity_m_s"], &tr["deflection_m"],
                  &tr["velocity_m_s"], &tr["acceleration_m_s2"], &tr["wheel_accel_m_s2"],
                  &tr["tyre_force_N"], &tr["force_N"]})
    v->assign(n, 0.0);
  const auto m = metrics::ride_metrics(tr, model::QuarterCarParams{}, {});
  EXPECT_NEAR(m.grms_g * metrics::kStandardGravity, 2 / std::sqrt(2.0), 0.02 * std::sqrt(2.0));
}

// The generated road's spectrum, estimated by Welch's method, follows Gd(n) = Gd(n0) (n/n0)^-2.
TEST(Iso8608, WelchSpectrumFollowsTheClassPsd) {
  for (char cls : {'A', 'C', 'E'}) {
    road::Iso8608Spec spec;
    spec.road_class = cls;
    spec.length_m = 4000;
    spec.step_m = 0.02;
    spec.seed = 11;
    const road::Iso8608Profile prof(spec);
    const auto& h = prof.heights();
    const metrics::Spectrum s = metrics::welch(h, 1 / spec.step_m, 8192);
    std::vector<double> lx, ly;
    for (double n : {0.03, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0}) {
      double sum = 0, expect = 0;
      int count = 0;
      for (std::size_t k = 0; k < s.f.size(); ++k)
        if (s.f[k] > n / 1.15 && s.f[k] < n * 1.15) {
          sum += s.psd[k];
          expect += road::iso8608_psd(cls, s.f[k]);
          ++count;
        }
      ASSERT_GT(count, 0);
      EXPECT_NEAR(sum / expect, 1.0, 0.2) << cls << " at n = " << n;
      lx.push_back(std::log(n));
      ly.push_back(std::log(sum / count));
    }
    // least-squares slope of log PSD against log n
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) {
      mx += lx[i] / static_cast<double>(lx.size());
      my += ly[i] / static_cast<double>(ly.size());
    }
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) {
      sxy += (lx[i] - mx) * (ly[i] - my);
      sxx += (lx[i] - mx) * (lx[i] - mx);
    }
    EXPECT_NEAR(sxy / sxx, -2.0, 0.1) << cls;
  }
  EXPECT_DOUBLE_EQ(road::iso8608_gd_n0('A'), 16e-6);
  EXPECT_DOUBLE_EQ(road::iso8608_gd_n0('H'), 262144e-6);
}

TEST(Iso8608, RateIsTheTrueDerivativeAndSeedsRepeat) {
  road::Iso8608Spec spec;
  spec.length_m = 200;
  const auto prof = std::make_shared<const road::Iso8608Profile>(spec);
  const road::Profile rd = road::Iso8608Road{20.0, prof};
  for (double t = 0.0137; t < 9; t += 0.731) {
    const double h = 1e-6;
    const double num =
        (road::evaluate(rd, t + h).height_m - road::evaluate(rd, t - h).height_m) / (2 * h);
    EXPECT_NEAR(road::evaluate(rd, t).rate_m_per_s, num, 1e-6 * (1 + std::fabs(num))) << t;
  }
  const road::Iso8608Profile again(spec);
  EXPECT_EQ(again.heights(), prof->heights());
  spec.seed = 2;
  EXPECT_NE(road::Iso8608Profile(spec).heights(), prof->heights());
  spec.step_m = 0.5;  // cannot resolve n_max = 2.83
  EXPECT_THROW(spec.validate(), std::invalid_argument);
}

// The generator holds its peak memory to two complex spectra (kIso8608BytesPerPoint): the
// profile is still the one of the plain form (spectra for heights and slopes side by side),
// bit for bit; these values come from that form (commit 88df501).
TEST(Iso8608, SameProfileBitForBit) {
  road::Iso8608Spec spec;
  spec.road_class = 'E';
  spec.length_m = 300;
  spec.step_m = 0.05;
  spec.seed = 42;
  const road::Iso8608Profile p(spec);
  const double expected[][3] = {
      {0, -0.047568627539890836, -0.05234715848581762},
      {17.3, -0.011932160852115275, -0.10163385804195937},
      {123.456, 0.081752600470646558, -0.024466111015503715},
      {299.99, -0.023995297378677602, -0.05198718524875573},
  };
  for (const auto& [x, h, d] : expected) {
    double hh = 0, dd = 0;
    p.at(x, hh, dd);
    EXPECT_EQ(hh, h) << x;
    EXPECT_EQ(dd, d) << x;
  }
  double sum = 0;
  for (double v : p.heights())
    sum += v * v;
  EXPECT_EQ(p.heights().size(), 8192u);
  EXPECT_EQ(sum, 30.299862474956583);
}

// Beyond kIso8608MaxGridPoints the spec is refused with the size, the memory and what to change.
TEST(Iso8608, GridLimit) {
  road::Iso8608Spec spec;
  spec.length_m = 1e6;
  spec.step_m = 0.02;
  EXPECT_EQ(spec.grid_points(), 67108864.0);
  try {
    spec.validate();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "length_m: length_m / step_m = 1e+06 m / 0.02 m needs a grid of 67108864 points "
              "(rounded up to a power of two), about 4.3 GB of memory to generate; the limit is "
              "16777216 points (about 1.1 GB): make step_m at least 0.0597 m or "
              "length_m at most 335000 m");
  }
  spec.step_m = 0.0597;  // the suggestions are within the limit
  EXPECT_NO_THROW(spec.validate());
  spec.step_m = 0.02;
  spec.length_m = 335000;
  EXPECT_NO_THROW(spec.validate());
  EXPECT_EQ(spec.grid_points(), 16777216.0);
  spec.length_m = 335545;
  EXPECT_THROW(spec.validate(), std::invalid_argument);
}

// Passive quarter car on a class C road at 20 m/s: the RMS body acceleration over one period of
// the profile against the stationary covariance of the Lyapunov equation. In road-relative
// coordinates r = (x1 - W, x1', x2 - W, x2') the car is driven by W' alone, white for an n^-2
// road: its one-sided PSD is (2 pi)^2 Gd(n0) n0^2 v.
TEST(Iso8608, PassiveBodyAccelerationMatchesLyapunov) {
  const model::QuarterCarParams p;
  const double v = 20, n0 = 0.1, gd = road::iso8608_gd_n0('C');
  const double m1 = p.body_mass_kg, m2 = p.wheel_mass_kg, k1 = p.spring_rate_N_per_m,
               k2 = p.tyre_rate_N_per_m, b1 = p.damping_N_s_per_m, b2 = p.tyre_damping_N_s_per_m;
  Eigen::Matrix4d F;
  F << 0, 1, 0, 0,                           //
      -k1 / m1, -b1 / m1, k1 / m1, b1 / m1,  //
      0, 0, 0, 1,                            //
      k1 / m2, b1 / m2, -(k1 + k2) / m2, -(b1 + b2) / m2;
  const Eigen::Vector4d G(-1, 0, -1, b2 / m2);
  const double q = 4 * kPi * kPi * gd * n0 * n0 * v / 2;  // two-sided intensity of W'
  // F P + P F^T + q G G^T = 0 by Kronecker products
  Eigen::Matrix<double, 16, 16> K = Eigen::Matrix<double, 16, 16>::Zero();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) {
        K(a + 4 * b, c + 4 * b) += F(a, c);  // F P
        K(a + 4 * b, a + 4 * c) += F(b, c);  // P F^T
      }
  const Eigen::Matrix4d Qm = q * G * G.transpose();
  const Eigen::Matrix<double, 16, 1> rhs =
      -Eigen::Map<const Eigen::Matrix<double, 16, 1>>(Qm.data());
  const Eigen::Matrix<double, 16, 1> vecP = K.fullPivLu().solve(rhs);
  const Eigen::Matrix4d P = Eigen::Map<const Eigen::Matrix4d>(vecP.data());
  const Eigen::RowVector4d c(-k1 / m1, -b1 / m1, k1 / m1, b1 / m1);
  const double expected = std::sqrt(c * P * c.transpose());

  road::Iso8608Spec spec;
  spec.road_class = 'C';
  spec.length_m = 2000;
  spec.step_m = 0.02;
  spec.n_min = 0.005;
  spec.n_max = 10;
  spec.seed = 5;
  const auto prof = std::make_shared<const road::Iso8608Profile>(spec);
  sim::SimConfig cfg;
  const double warmup = 5, period = prof->period_m() / v;
  cfg.duration_s = warmup + period;
  control::Passive passive;
  const sim::Trace tr = sim::simulate(p, road::Iso8608Road{v, prof}, passive, {}, cfg);
  const std::size_t start = static_cast<std::size_t>(warmup * cfg.controller_rate_hz);
  const double got = metrics::rms(std::span(tr["body_accel_m_s2"]).subspan(start));
  EXPECT_NEAR(got, expected, 0.05 * expected);
  std::printf(
      "passive body acceleration RMS on class C at 20 m/s: simulated %.5f, Lyapunov "
      "%.5f m/s^2\n",
      got, expected);
}

}  // namespace
}  // namespace ridelab
