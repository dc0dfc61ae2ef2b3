// The MR damper (control/mr_damper.hpp): Spencer et al.'s model as the drive integrates it
// between controller samples against an independent integration of the same equations
// (Boost.Odeint's Dormand-Prince on the exact sinusoidal motion) at the four voltages of a
// characterisation test; the loop's shape (more force with more field, a hysteresis loop that
// dissipates every cycle); passivity from rest; the clipped-optimal law and its tracking; and
// validation naming the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/control/mr_damper.hpp"
#include "ridelab/field_error.hpp"
#include "support/paths.hpp"

namespace {
using namespace ridelab;
using control::MrDamper;
using control::MrDamperSpec;
using State = std::vector<double>;

// Spencer et al.'s equations, written again: state y, z, u; motion x = X sin(w t)
struct Spencer {
  MrDamperSpec p;
  double X, w, v_cmd;
  void motion(double t, double& x, double& xd) const {
    x = X * std::sin(w * t);
    xd = X * w * std::cos(w * t);
  }
  double force(const State& s, double t) const {  // the force the damper resists with
    double x, xd;
    motion(t, x, xd);
    const double u = s[2];
    const double a = p.alpha_a + p.alpha_b * u, c0 = p.c0a + p.c0b * u, c1 = p.c1a + p.c1b * u;
    const double yd = (a * s[1] + c0 * xd + p.k0 * (x - s[0])) / (c0 + c1);
    return p.force_scale * (c1 * yd + p.k1 * x);
  }
  void operator()(const State& s, State& d, double t) const {
    double x, xd;
    motion(t, x, xd);
    const double u = s[2];
    const double a = p.alpha_a + p.alpha_b * u, c0 = p.c0a + p.c0b * u, c1 = p.c1a + p.c1b * u;
    const double yd = (a * s[1] + c0 * xd + p.k0 * (x - s[0])) / (c0 + c1);
    const double r = xd - yd, az = std::fabs(s[1]);
    d[0] = yd;
    d[1] = -p.gamma * std::fabs(r) * s[1] * std::pow(az, p.n - 1) - p.beta * r * std::pow(az, p.n) +
           p.A * r;
    d[2] = -p.eta * (u - v_cmd);
  }
};

struct Loop {
  std::vector<double> t, x, v, drive_F, reference_F;
};

// 2.5 Hz, +-15 mm, at a fixed command, 1 kHz samples, 3 cycles
Loop run_loop(const MrDamperSpec& p, double volts) {
  const double X = 0.015, w = 2 * std::numbers::pi * 2.5, dt = 1e-3;
  const Spencer ref{p, X, w, volts};
  MrDamper d(p);
  State s = {0, 0, 0};
  auto stepper = boost::numeric::odeint::make_dense_output(
      1e-10, 1e-10, boost::numeric::odeint::runge_kutta_dopri5<State>());
  Loop l;
  for (int k = 0; k <= 1200; ++k) {
    const double t = k * dt;
    double x, xd;
    ref.motion(t, x, xd);
    if (k > 0) boost::numeric::odeint::integrate_adaptive(stepper, ref, s, t - dt, t, dt / 100);
    l.t.push_back(t);
    l.x.push_back(x);
    l.v.push_back(xd);
    l.drive_F.push_back(-d.step_at(volts, x, xd, dt));  // the body gets -F
    l.reference_F.push_back(ref.force(s, t));
  }
  return l;
}

TEST(MrDamper, MatchesAnIndependentIntegrationAtEachVoltage) {
  const MrDamperSpec p;  // the published parameters
  double previous_peak = 0;
  for (const double volts : {0.0, 0.75, 1.5, 2.25}) {
    const Loop l = run_loop(p, volts);
    double worst = 0, peak = 0;
    for (std::size_t k = 0; k < l.t.size(); ++k) {
      worst = std::max(worst, std::fabs(l.drive_F[k] - l.reference_F[k]));
      peak = std::max(peak, std::fabs(l.reference_F[k]));
    }
    // the drive follows the cubic through each sample's position and velocity (not the sine)
    EXPECT_LT(worst, 2e-3 * peak) << volts << " V: " << worst << " N of " << peak << " N";
    // more field, more force
    EXPECT_GT(peak, previous_peak * 1.2) << volts << " V";
    previous_peak = peak;
  }
  // the published damper: about 1.5 kN at full field, 2.5 Hz and 15 mm (x' up to 0.24 m/s)
  EXPECT_GT(previous_peak, 1000);
  EXPECT_LT(previous_peak, 2500);
}

TEST(MrDamper, EveryCycleDissipatesAndFromRestItNeverGivesMoreThanItTook) {
  const MrDamperSpec p;
  for (const double volts : {0.0, 1.0, 2.25}) {
    const Loop l = run_loop(p, volts);
    // the work the suspension did on the damper, the trapezoid of F x' (F = -the body's force)
    double w = 0, lowest = 0;
    for (std::size_t k = 1; k < l.t.size(); ++k) {
      w += 0.5 * (l.drive_F[k] * l.v[k] + l.drive_F[k - 1] * l.v[k - 1]) * 1e-3;
      lowest = std::min(lowest, w);
      if (k % 400 == 0) EXPECT_GT(w, 0) << volts << " V after cycle " << k / 400;
    }
    EXPECT_GT(lowest, -1e-3 * w) << volts << " V";
  }
  // random motion (a sum of sines), random field changes: the work done on the damper stays
  // above zero from rest
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> phase(0, 2 * std::numbers::pi), volts(0, 2.25);
  double ph[4];
  for (double& q : ph)
    q = phase(rng);
  const double amp[4] = {0.01, 0.005, 0.002, 0.0005}, hz[4] = {1.1, 3.7, 9.3, 17.0};
  MrDamper d(p);
  double w = 0, lowest = 0, cmd = 0, f_prev = 0, v_prev = 0;
  const double dt = 1e-3;
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * dt;
    double x = 0, v = 0;
    for (int j = 0; j < 4; ++j) {
      const double om = 2 * std::numbers::pi * hz[j];
      x += amp[j] * (std::sin(om * t + ph[j]) - std::sin(ph[j]));
      v += amp[j] * om * std::cos(om * t + ph[j]);
    }
    if (k % 50 == 0) cmd = volts(rng);
    const double f = -d.step_at(cmd, x, k == 0 ? 0.0 : v, dt);
    if (k > 0) w += 0.5 * (f * v + f_prev * v_prev) * dt;
    f_prev = f;
    v_prev = k == 0 ? 0.0 : v;
    lowest = std::min(lowest, w);
  }
  EXPECT_GT(w, 0);
  EXPECT_GT(lowest, -1e-3 * w);
}

TEST(MrDamper, ClippedOptimalSwitchesByTheLawAndTracks) {
  const MrDamperSpec p;
  const double X = 0.015, om = 2 * std::numbers::pi * 2.5, dt = 1e-3;
  // a demand the damper can give in the middle of its range: a 6000 N s/m viscous damper
  const auto demand_at = [&](double v) { return -6000 * v; };
  MrDamper d(p), off(p), on(p);
  double e_ctl = 0, e_off = 0, e_on = 0;
  std::size_t high = 0;
  for (int k = 0; k <= 1200; ++k) {
    const double t = k * dt;
    const double x = X * std::sin(om * t), v = X * om * std::cos(om * t);
    const double demand = demand_at(v);
    const double f = d.step(demand, x, v, dt);
    // the law: full voltage exactly when the demand exceeds the force in the force's direction
    EXPECT_EQ(d.command_V(), (demand - f) * f > 0 ? 2.25 : 0.0) << t;
    if (d.command_V() > 0) ++high;
    const double f_off = off.step_at(0, x, v, dt), f_on = on.step_at(2.25, x, v, dt);
    if (k >= 400) {  // after the first cycle
      e_ctl += (f - demand) * (f - demand);
      e_off += (f_off - demand) * (f_off - demand);
      e_on += (f_on - demand) * (f_on - demand);
    }
  }
  EXPECT_GT(high, 100u);
  EXPECT_LT(high, 1100u);                         // it switches
  EXPECT_LT(e_ctl, 0.5 * std::min(e_off, e_on));  // and follows the demand better than either
}

// Measured: Dyke's prototype damper under random motion and a randomly switched field
// (tests/data/mr_damper/README.md: NEES-2012-1158, 5 s at 1 kHz). The model with the published
// parameters, driven by the measured displacement, velocity and voltage, against the measured
// force. The accumulator's preload (k1 x0, left out of the model: a static force) and any offset
// of the load cell are taken out as each record's mean.
TEST(MrDamper, FollowsTheMeasuredForceOfThePrototypeDamper) {
  std::ifstream in(test::source_path("tests/data/mr_damper/nees_white_noise.csv"));
  ASSERT_TRUE(in) << "tests/data/mr_damper/nees_white_noise.csv";
  std::string line;
  std::vector<double> model, measured;
  MrDamper d{MrDamperSpec{}};
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      EXPECT_EQ(line, "t_s,displacement_m,velocity_m_per_s,voltage_V,force_N");
      header = true;
      continue;
    }
    double t, x, v, volts, f;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &x, &v, &volts, &f), 5) << line;
    model.push_back(-d.step_at(volts, x, v, 1e-3));  // the force the damper resists with
    measured.push_back(f);
  }
  ASSERT_EQ(model.size(), 5000u);
  const auto mean = [](const std::vector<double>& a) {
    double s = 0;
    for (double x : a)
      s += x;
    return s / static_cast<double>(a.size());
  };
  // from 0.1 s on: the model starts at rest, the damper did not
  const std::size_t from = 100;
  std::vector<double> a(model.begin() + from, model.end()),
      b(measured.begin() + from, measured.end());
  const double ma = mean(a), mb = mean(b);
  double saa = 0, sbb = 0, sab = 0, see = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double p = a[i] - ma, q = b[i] - mb;
    saa += p * p;
    sbb += q * q;
    sab += p * q;
    see += (p - q) * (p - q);
  }
  const double r = sab / std::sqrt(saa * sbb), nrmse = std::sqrt(see / sbb);
  std::printf(
      "model against the measured force: r = %.4f, normalised RMS error %.3f, "
      "RMS measured %.1f N, mean offset %.1f N\n",
      r, nrmse, std::sqrt(sbb / static_cast<double>(b.size())), mb - ma);
  // what this model does on this record (measured 2026-12-22: r 0.974, error 0.229): a check
  // that the model and its parameters are the prototype's, not a fit
  EXPECT_GT(r, 0.96);
  EXPECT_LT(nrmse, 0.28);
}

TEST(MrDamper, ValidatesEveryKey) {
  for (const control::MrKey& k : control::mr_damper_keys()) {
    MrDamperSpec s;
    s.*k.field = std::numeric_limits<double>::quiet_NaN();
    try {
      s.validate();
      ADD_FAILURE() << k.key << " = nan accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), k.key);
    }
  }
  struct Bad {
    double MrDamperSpec::*field;
    double value;
    const char* key;
  };
  const Bad bad[] = {{&MrDamperSpec::c0a, -1, "c0a_N_s_per_m"},
                     {&MrDamperSpec::k1, -1, "k1_N_per_m"},
                     {&MrDamperSpec::A, 0, "A"},
                     {&MrDamperSpec::eta, 0, "eta_per_s"},
                     {&MrDamperSpec::max_voltage_V, 0, "max_voltage_V"},
                     {&MrDamperSpec::force_scale, -2, "force_scale"},
                     {&MrDamperSpec::n, 0.5, "n"},
                     {&MrDamperSpec::gamma, -3.63e6, "gamma_per_m2"}};
  for (const Bad& b : bad) {
    MrDamperSpec s;
    s.*b.field = b.value;
    try {
      s.validate();
      ADD_FAILURE() << b.key << " accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), b.key) << e.what();
    }
  }
  // valid but far too stiff to integrate: said so at once, not after hours
  MrDamperSpec stiff;
  stiff.eta = 1e12;
  MrDamper fast(stiff);
  fast.step(0, 0, 0.1, 1e-3);
  EXPECT_THROW(fast.step(0, 1e-4, 0.1, 1e-3), control::ActuatorError);
  const auto act = control::make_actuator(MrDamperSpec{});
  const auto cols = act->columns("", "");
  ASSERT_EQ(cols.size(), 4u);
  EXPECT_EQ(cols[2].name, "damper_voltage_V");
  EXPECT_EQ(cols[3].name, "command_voltage_V");
  MrDamperSpec no_scale;
  no_scale.force_scale = 0;
  EXPECT_THROW(control::make_actuator(no_scale), FieldError);
}

}  // namespace
