// The piezo stack actuator (control/piezo.hpp): the datasheet's force-stroke line with and
// without a lever and a series spring, the slew rate at the current limit, the voltage limit,
// the Bouc-Wen loop under a sinusoid against an independent integration (Boost.Odeint's
// Dormand-Prince in time, not the drive's RK4 in voltage), the electrical energy bookkeeping,
// and validation naming the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/control/piezo.hpp"
#include "ridelab/field_error.hpp"

namespace {
using namespace ridelab;
using control::PiezoDrive;
using control::PiezoSpec;

// PiezoDrive SR120620 with the PDu150CL amplifier (data/paper-piezo.toml)
PiezoSpec stack() {
  PiezoSpec s;
  s.blocked_force_N = 3000;
  s.free_stroke_m = 30e-6;
  s.capacitance_F = 5e-6;
  s.max_voltage_V = 150;
  s.min_voltage_V = -30;
  s.max_current_A = 0.3;
  return s;
}

TEST(PiezoLine, BlockedForceAtZeroStrokeAndNoneAtTheFreeStroke) {
  PiezoSpec s = stack();
  s.bias_voltage_V = s.min_voltage_V;  // the datasheet's line from the bottom of the range
  s.validate();
  EXPECT_DOUBLE_EQ(s.force_N(150, 0), 3000);
  EXPECT_NEAR(s.force_N(150, 30e-6), 0, 1e-9);
  EXPECT_DOUBLE_EQ(s.force_N(150, 15e-6), 1500);  // linear between
  EXPECT_DOUBLE_EQ(s.force_N(60, 0), 1500);       // and in the voltage
  EXPECT_DOUBLE_EQ(s.stiffness_N_per_m(), 1e8);   // the datasheet's 100 N/um
  // a lever of 10: a tenth of the force, ten times the stroke
  s.amplification = 10;
  EXPECT_DOUBLE_EQ(s.force_N(150, 0), 300);
  EXPECT_NEAR(s.force_N(150, 300e-6), 0, 1e-9);
  EXPECT_DOUBLE_EQ(s.stiffness_N_per_m(), 1e6);
  // at rest (the default bias, the middle): no force; +-half the blocked force either way
  PiezoSpec m = stack();
  EXPECT_DOUBLE_EQ(m.bias_V(), 60);
  EXPECT_DOUBLE_EQ(m.force_N(60, 0), 0);
  EXPECT_DOUBLE_EQ(m.force_N(150, 0), 1500);
  EXPECT_DOUBLE_EQ(m.force_N(-30, 0), -1500);
}

TEST(PiezoLine, ASeriesSpringSharesTheStroke) {
  PiezoSpec s = stack();
  s.amplification = 10;
  s.mounting = control::PiezoMounting::series_spring;
  s.spring_rate_N_per_m = 3e5;
  s.validate();
  const double G = 3000 / (10 * 180.0), K = 3000 / (100 * 30e-6), k = 3e5;
  for (const double v : {-30.0, 0.0, 60.0, 100.0, 150.0})
    for (const double x : {-1e-3, -1e-4, 0.0, 2e-4, 5e-4}) {
      const double f = s.force_N(v, x);
      // the chain: the stack's output extends by y, the spring is compressed by y - x, and both
      // carry the same force
      const double y = x + f / k;
      EXPECT_NEAR(f, G * (v - 60) - K * y, 1e-9) << v << " " << x;
      EXPECT_NEAR(f, k * (y - x), 1e-9);
    }
  EXPECT_DOUBLE_EQ(s.stiffness_N_per_m(), K * k / (K + k));
}

TEST(PiezoDrive, SlewsAtTheCurrentLimitThenStopsAtTheVoltageLimit) {
  const PiezoSpec s = stack();
  PiezoDrive d(s);
  const double dt = 1e-4;
  // I / C = 60 000 V/s, times the force per volt 3000 / 180 N/V = 1e6 N/s
  EXPECT_DOUBLE_EQ(s.slew_rate_N_per_s(), 0.3 / 5e-6 * 3000 / 180.0);
  double f_prev = d.step(0, 0, dt);  // at rest
  EXPECT_EQ(f_prev, 0);
  EXPECT_FALSE(d.limited());
  int slewing = 0;
  for (int k = 0; k < 40; ++k) {
    const double f = d.step(1e6, 0, dt);  // far beyond what it can give
    EXPECT_TRUE(d.limited());
    if (d.current_A() > 0) {  // slewing: the current at its limit, the force at I/C rG
      EXPECT_NEAR(d.current_A(), 0.3, 1e-9);
      EXPECT_NEAR(f - f_prev, s.slew_rate_N_per_s() * dt, 1e-6);
      ++slewing;
    }
    f_prev = f;
  }
  EXPECT_EQ(slewing, 15);  // 90 V at 6 V per sample
  EXPECT_EQ(d.voltage_V(), 150);
  EXPECT_NEAR(f_prev, 1500, 1e-9);  // half the blocked force from the middle
  EXPECT_EQ(d.current_A(), 0);
  // within its reach it gives the demand exactly, spring included
  PiezoDrive e(s);
  e.step(0, 0, dt);
  for (int k = 0; k < 50; ++k)
    e.step(200, 2e-6, dt);
  EXPECT_NEAR(e.step(200, 2e-6, dt), 200, 1e-9);
  EXPECT_FALSE(e.limited());
}

// The stack driven by a slow sinusoidal stroke through a lever of 300, asked for no force: the
// drive holds the force at 0 while the voltage can follow (the stack's stroke within its free
// stroke about the rest, +-15 um), and beyond it the voltage sits at its limit and the stack is
// strained by k_s = Fb / d0 = 1e8 N/m per metre past it. The shares of the samples beyond the
// limits are those of a sinusoid A sin above a level b: 1/2 - asin(b / A) / pi per side.
TEST(PiezoLimits, OverstrokeAndOverloadSharesMatchASinusoidsTimeAboveTheLimits) {
  PiezoSpec s = stack();
  s.amplification = 300;
  s.validate();
  EXPECT_DOUBLE_EQ(s.preload(), 1500);  // the blocked force at the bias, 60 V
  EXPECT_DOUBLE_EQ(s.tensile_limit(), 300);
  EXPECT_DOUBLE_EQ(s.stroke_below_rest_m(), -15e-6);
  EXPECT_DOUBLE_EQ(s.stroke_above_rest_m(), 15e-6);
  const double pi = std::numbers::pi;
  const auto above = [pi](double b, double a) {
    return b >= a ? 0.0 : 0.5 - std::asin(b / a) / pi;
  };
  const auto run = [&](double amplitude_m, double& overstroke, double& overload, double& load_min,
                       double& load_max) {
    PiezoDrive d(s);
    const int n = 100000;  // one period of 1 s at 10 us
    const double dt = 1.0 / n;
    int os = 0, ol = 0;
    load_min = INFINITY;
    load_max = -INFINITY;
    for (int k = 0; k < n; ++k) {
      const double x = 300 * amplitude_m * std::sin(2 * pi * k / n);  // the output's stroke
      const double f = d.step(0, x, dt);
      EXPECT_NEAR(d.stack_stroke_m(), x / 300, 1e-18);
      EXPECT_NEAR(d.stack_load_N(), 1500 + 300 * f, 1e-6);
      os += d.overstroke();
      ol += d.overload();
      load_min = std::min(load_min, d.stack_load_N());
      load_max = std::max(load_max, d.stack_load_N());
    }
    overstroke = os / static_cast<double>(n);
    overload = ol / static_cast<double>(n);
  };
  double os, ol, lo, hi;
  // +-60 um at the stack: beyond +-15 um it is overstroked; its load leaves [-300, 3000] N past
  // +15 + (1500 + 300) / 1e8 = 33 um (tension) and -15 - (3000 - 1500) / 1e8 = -30 um
  run(60e-6, os, ol, lo, hi);
  EXPECT_NEAR(os, 2 * above(15e-6, 60e-6), 5e-5);
  EXPECT_NEAR(ol, above(33e-6, 60e-6) + above(30e-6, 60e-6), 5e-5);
  EXPECT_NEAR(lo, 1500 - 1e8 * 45e-6, 1e-3);  // -3000 N: 45 um past the limit, in tension
  EXPECT_NEAR(hi, 1500 + 1e8 * 45e-6, 1e-3);
  // +-20 um: overstroked, but its load stays within the limits
  run(20e-6, os, ol, lo, hi);
  EXPECT_NEAR(os, 2 * above(15e-6, 20e-6), 5e-5);
  EXPECT_GT(os, 0.4);
  EXPECT_EQ(ol, 0);
  // a gentle +-10 um: nothing beyond, and the load is the preload throughout
  run(10e-6, os, ol, lo, hi);
  EXPECT_EQ(os, 0);
  EXPECT_EQ(ol, 0);
  EXPECT_NEAR(lo, 1500, 1e-6);
  EXPECT_NEAR(hi, 1500, 1e-6);
  // a given preload and tensile limit move the load's window: no preload, no tension allowed
  s.preload_N = 0;
  s.tensile_limit_N = 0;
  PiezoDrive z(s);
  z.step(0, 0, 1e-3);
  EXPECT_FALSE(z.overload());  // load 0: at the limit, not beyond it
  z.step(-1, 0, 1e-3);         // a pull of 1 N at the output: 300 N of tension in the stack
  EXPECT_NEAR(z.stack_load_N(), -300, 1e-9);
  EXPECT_TRUE(z.overload());
  EXPECT_FALSE(z.overstroke());
}

// Through the series spring the stack's side moves y = x + F / k: the spring's compression.
TEST(PiezoLimits, ASeriesSpringTakesPartOfTheStroke) {
  PiezoSpec s = stack();
  s.amplification = 10;
  s.mounting = control::PiezoMounting::series_spring;
  s.spring_rate_N_per_m = 3e5;
  s.validate();
  PiezoDrive d(s);
  d.step(0, 0, 1e-3);
  const double f = d.step(0, 1e-3, 1e-3);  // 1 mm at the output: far beyond 150 um at the lever
  const double y = 1e-3 + f / 3e5;
  EXPECT_LT(f, 0);  // the stack pulls back
  EXPECT_NEAR(d.stack_stroke_m(), y / 10, 1e-15);
  EXPECT_LT(d.stack_stroke_m(), 1e-3 / 10);  // the spring took part of it
  EXPECT_TRUE(d.overstroke());
  EXPECT_NEAR(d.stack_load_N(), 1500 + 10 * f, 1e-9);
}

// dh/dt of the same Bouc-Wen law, in time
struct BoucWen {
  double alpha, beta, gamma, n, amplitude, omega;
  void operator()(const std::vector<double>& h, std::vector<double>& dh, double t) const {
    const double vdot = amplitude * omega * std::cos(omega * t);
    const double a = std::fabs(h[0]);
    dh[0] = alpha * vdot - beta * std::fabs(vdot) * h[0] * std::pow(a, n - 1) -
            gamma * vdot * std::pow(a, n);
  }
};

TEST(PiezoDrive, BoucWenLoopMatchesAnIndependentIntegration) {
  for (const double n : {1.0, 2.0}) {
    PiezoSpec s = stack();
    s.hysteresis = control::PiezoHysteresis::bouc_wen;
    s.hysteresis_alpha = 0.11;
    s.hysteresis_beta = n == 1 ? 0.0084 : 4e-4;
    s.hysteresis_gamma = n == 1 ? 0.0084 : 2e-4;
    s.hysteresis_n = n;
    s.validate();
    PiezoDrive d(s);
    const double dt = 1e-3, amplitude = 80, omega = 2 * std::numbers::pi;  // 1 Hz, +-80 V
    const double g = s.force_per_volt();
    const BoucWen law{
        s.hysteresis_alpha, s.hysteresis_beta, s.hysteresis_gamma, n, amplitude, omega};
    std::vector<double> h = {0.0};
    auto stepper = boost::numeric::odeint::make_dense_output(
        1e-12, 1e-12, boost::numeric::odeint::runge_kutta_dopri5<std::vector<double>>());
    double worst = 0, largest = 0, t_prev = 0;
    std::vector<double> up, down;  // h at the bias on the way up and down, cycle 2
    for (int k = 0; k <= 2000; ++k) {
      const double t = k * dt;
      const double v = amplitude * std::sin(omega * t);
      d.step(g * v, 0, dt);  // the drive's voltage is the bias plus v: a sinusoid
      ASSERT_FALSE(d.limited()) << t;
      ASSERT_NEAR(d.voltage_V(), 60 + v, 1e-9);
      if (k > 0) boost::numeric::odeint::integrate_adaptive(stepper, law, h, t_prev, t, dt / 10);
      t_prev = t;
      worst = std::max(worst, std::fabs(d.hysteresis_V() - h[0]));
      largest = std::max(largest, std::fabs(h[0]));
      if (k == 1000) up.push_back(d.hysteresis_V());    // at the bias rising, cycle 2
      if (k == 1500) down.push_back(d.hysteresis_V());  // and falling
    }
    // the drive's voltage is linear between samples, the reference's a sinusoid: O(dt^2)
    EXPECT_LT(worst, 2e-3 * largest) << "n = " << n << ", largest h " << largest << " V";
    EXPECT_GT(largest, 1.0);  // a loop of some volts, not nothing
    // a loop: at the same voltage, different on the way up and on the way down
    ASSERT_EQ(up.size(), 1u);
    EXPECT_GT(std::fabs(up[0] - down[0]), 0.15 * largest) << up[0] << " " << down[0];
  }
}

TEST(PiezoDrive, EnergyBookkeeping) {
  PiezoSpec s = stack();
  s.min_voltage_V = 0;  // no crossing of 0 V first
  PiezoDrive d(s);
  const double dt = 1e-3, c = 5e-6, vb = 75;
  d.step(0, 0, dt);
  // charge from the bias to the top: the amplifier supplies 1/2 C (Vmax^2 - Vb^2) and nothing
  // comes back while it holds
  for (int k = 0; k < 100; ++k)
    d.step(1e6, 0, dt);
  EXPECT_EQ(d.voltage_V(), 150);
  EXPECT_NEAR(d.energy_J(), 0.5 * c * (150 * 150 - vb * vb), 1e-12);
  EXPECT_NEAR(d.net_energy_J(), d.energy_J(), 1e-12);
  const double charged = d.energy_J();
  // discharging gives charge back: the supplied energy stays, the net falls
  for (int k = 0; k < 100; ++k)
    d.step(-1e6, 0, dt);
  EXPECT_EQ(d.voltage_V(), 0);
  EXPECT_DOUBLE_EQ(d.energy_J(), charged);
  EXPECT_NEAR(d.net_energy_J(), -0.5 * c * vb * vb, 1e-12);
  // random demands over the whole range, crossing 0 V: the net integral of v i is the change of
  // the stored energy, the sum of the per-sample powers is that integral, and the supplied
  // energy is at least the net and never falls
  PiezoSpec wide = stack();
  PiezoDrive r(wide);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> demand(-2500, 2500), stroke(-2e-5, 2e-5);
  double sum_p = 0, last_e = 0;
  r.step(0, 0, dt);
  for (int k = 0; k < 5000; ++k) {
    r.step(demand(rng), stroke(rng), dt);
    sum_p += r.power_W() * dt;
    EXPECT_GE(r.energy_J(), last_e);
    last_e = r.energy_J();
    EXPECT_NEAR(r.current_A(), 0, 0.3 + 1e-12);
  }
  const double v = r.voltage_V(), b = wide.bias_V();
  EXPECT_NEAR(r.net_energy_J(), 0.5 * c * (v * v - b * b), 1e-12);
  EXPECT_NEAR(sum_p, r.net_energy_J(), 1e-12);
  EXPECT_GE(r.energy_J(), r.net_energy_J());
}

TEST(PiezoActuator, RecordsItsColumnsAndValidates) {
  control::PiezoActuator act(stack());
  const auto cols = act.columns("front_", "front actuator");
  std::vector<std::string> names;
  for (const auto& c : cols)
    names.push_back(c.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{
                "front_demand_N", "front_at_limit", "front_voltage_V", "front_current_A",
                "front_electrical_power_W", "front_electrical_energy_J", "front_stack_stroke_m",
                "front_stack_load_N", "front_stack_overstroke", "front_stack_overload"}));
  act.apply(0, control::Motion{0, 0}, 1e-3);
  const double f = act.apply(1e6, control::Motion{1e-6, 0}, 1e-3);
  std::vector<double> rec(cols.size());
  act.record(rec.data());
  EXPECT_EQ(rec[0], 1e6);
  EXPECT_EQ(rec[1], 1);
  EXPECT_EQ(rec[2], 120);  // 60 V at 60 V per ms
  EXPECT_NEAR(rec[3], 0.3, 1e-12);
  EXPECT_LT(f, 1000);
  EXPECT_EQ(rec[6], 1e-6);             // no lever: the output's stroke is the stack's
  EXPECT_DOUBLE_EQ(rec[7], 1500 + f);  // the default preload, half the blocked force
  EXPECT_EQ(rec[8], 0);
  EXPECT_EQ(rec[9], 0);

  struct Bad {
    void (*set)(PiezoSpec&);
    const char* field;
  };
  const Bad bad[] = {
      {[](PiezoSpec& s) { s.free_stroke_m = 0; }, "free_stroke_m"},
      {[](PiezoSpec& s) { s.free_stroke_m = -1e-6; }, "free_stroke_m"},
      {[](PiezoSpec& s) { s.blocked_force_N = 0; }, "blocked_force_N"},
      {[](PiezoSpec& s) { s.capacitance_F = 0; }, "capacitance_F"},
      {[](PiezoSpec& s) { s.capacitance_F = NAN; }, "capacitance_F"},
      {[](PiezoSpec& s) { s.max_current_A = -1; }, "max_current_A"},
      {[](PiezoSpec& s) { s.max_voltage_V = 0; }, "max_voltage_V"},
      {[](PiezoSpec& s) { s.min_voltage_V = 200; }, "min_voltage_V"},
      {[](PiezoSpec& s) { s.amplification = 0; }, "amplification"},
      {[](PiezoSpec& s) { s.bias_voltage_V = 151; }, "bias_voltage_V"},
      {[](PiezoSpec& s) { s.mounting = control::PiezoMounting::series_spring; },
       "spring_rate_N_per_m"},
      {[](PiezoSpec& s) { s.spring_rate_N_per_m = 1e5; }, "spring_rate_N_per_m"},
      {[](PiezoSpec& s) { s.hysteresis = control::PiezoHysteresis::bouc_wen; }, "hysteresis_alpha"},
      {[](PiezoSpec& s) {
         s.hysteresis = control::PiezoHysteresis::bouc_wen;
         s.hysteresis_alpha = 0.1;
       },
       "hysteresis_gamma"},
      {[](PiezoSpec& s) { s.hysteresis_beta = 0.01; }, "hysteresis_beta"},
      {[](PiezoSpec& s) { s.preload_N = -1; }, "preload_N"},
      {[](PiezoSpec& s) { s.preload_N = 3000.5; }, "preload_N"},
      {[](PiezoSpec& s) { s.preload_N = INFINITY; }, "preload_N"},
      {[](PiezoSpec& s) { s.tensile_limit_N = -0.1; }, "tensile_limit_N"},
      {[](PiezoSpec& s) { s.tensile_limit_N = INFINITY; }, "tensile_limit_N"},
  };
  for (const Bad& b : bad) {
    PiezoSpec s = stack();
    b.set(s);
    try {
      s.validate();
      ADD_FAILURE() << b.field << " accepted";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), b.field) << e.what();
    }
  }
  // through the registry: the same validation, and the kind's own columns
  PiezoSpec bad_stack = stack();
  bad_stack.free_stroke_m = 0;
  EXPECT_THROW(control::make_actuator(bad_stack), FieldError);
  EXPECT_EQ(control::make_actuator(stack())->columns("", "").size(), 10u);
}

}  // namespace
