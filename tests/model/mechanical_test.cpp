// The linear vehicle models and their modes, against oracles written independently here:
// the characteristic polynomial det(M s^2 + C s + K) spelled out by hand, the paper's Eq. 7, and
// the decoupling of a symmetric half car into two quarter cars.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "ridelab/model/half_car.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"

namespace {
using namespace ridelab::model;
using cd = std::complex<double>;
constexpr double kTwoPi = 2 * std::numbers::pi;

cd eigenvalue(const Mode& m) {
  const double w = kTwoPi * m.frequency_hz;
  return {-m.damping_ratio * w, kTwoPi * m.damped_frequency_hz};
}

// det(M s^2 + C s + K) of the paper's quarter car, from Eq. 7 (transfer_functions().delta)
TEST(Modes, QuarterCarEigenvaluesAreRootsOfEquation7) {
  const QuarterCarParams p;
  const auto ms = modes(quarter_car_model(p));
  ASSERT_EQ(ms.size(), 2u);
  const auto d = transfer_functions(p).delta;
  for (const Mode& m : ms) {
    const cd s = eigenvalue(m);
    cd v = 0;
    for (double c : d)
      v = v * s + c;
    EXPECT_LT(std::abs(v), 1e-9 * d[0] * std::pow(std::abs(s), 4)) << m.frequency_hz;
  }
  // the paper car: body bounce about 1.6 Hz, wheel hop about 5.2 Hz (notes/paper-analysis)
  EXPECT_EQ(ms[0].shape, "bounce");
  EXPECT_NEAR(ms[0].frequency_hz, 1.6, 0.15);
  EXPECT_EQ(ms[1].shape, "wheel hop");
  EXPECT_NEAR(ms[1].frequency_hz, 5.2, 0.4);
  // damped: both modes decay, the damped frequency below the natural one
  for (const Mode& m : ms) {
    EXPECT_GT(m.damping_ratio, 0.0);
    EXPECT_LT(m.damping_ratio, 1.0);
    EXPECT_LT(m.damped_frequency_hz, m.frequency_hz);
  }
}

// The roots of s^2 + 2 zeta wn s + wn^2, the oscillator a mode stands for.
std::pair<cd, cd> roots(const Mode& m) {
  const double w = kTwoPi * m.frequency_hz, z = m.damping_ratio;
  const cd d = std::sqrt(cd(z * z - 1, 0));
  return {-z * w + w * d, -z * w - w * d};
}

// An overdamped wheel has two real eigenvalues: one mode (not two with zeta = 1 and
// wn = |lambda|), wn^2 their product and zeta > 1, whose roots are those of Eq. 7.
TEST(Modes, AnOverdampedPairIsOneModeWithZetaAboveOne) {
  QuarterCarParams p;
  p.tyre_damping_N_s_per_m = 40000;  // about 3 x the wheel's critical damping
  const auto ms = modes(quarter_car_model(p));
  ASSERT_EQ(ms.size(), 2u);
  const auto d = transfer_functions(p).delta;
  for (const Mode& m : ms) {
    const auto [r1, r2] = roots(m);
    for (const cd s : {r1, r2}) {
      cd v = 0;
      for (double c : d)
        v = v * s + c;
      EXPECT_LT(std::abs(v), 1e-8 * d[0] * std::pow(std::abs(s), 4)) << m.shape << " " << s;
    }
  }
  EXPECT_EQ(ms[1].shape, "wheel hop");
  EXPECT_GT(ms[1].damping_ratio, 1.5);
  EXPECT_EQ(ms[1].damped_frequency_hz, 0.0);
  EXPECT_LT(ms[0].damping_ratio, 1.0);  // the body still oscillates
}

// Without a spring the body floats: a rigid mode (wn = 0), not a "bounce" at some frequency.
TEST(Modes, ASpringRateOfZeroGivesARigidMode) {
  QuarterCarParams p;
  p.spring_rate_N_per_m = 0;
  const auto ms = modes(quarter_car_model(p));
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[0].shape, "rigid bounce");
  EXPECT_EQ(ms[0].frequency_hz, 0.0);
  EXPECT_TRUE(std::isnan(ms[0].damping_ratio));
  EXPECT_EQ(ms[1].shape, "wheel hop");
  // the wheel on its tyre alone: wn^2 = k2 / m2 (the body's damper couples it a little)
  EXPECT_NEAR(ms[1].frequency_hz, std::sqrt(p.tyre_rate_N_per_m / p.wheel_mass_kg) / kTwoPi, 0.3);
}

TEST(Modes, UndampedQuarterCarMatchesTheClosedForm) {
  QuarterCarParams p;
  p.damping_N_s_per_m = 0;
  p.tyre_damping_N_s_per_m = 0;
  const double m1 = p.body_mass_kg, m2 = p.wheel_mass_kg, k1 = p.spring_rate_N_per_m,
               k2 = p.tyre_rate_N_per_m;
  // m1 m2 w^4 - (m1 (k1 + k2) + m2 k1) w^2 + k1 k2 = 0
  const double b = m1 * (k1 + k2) + m2 * k1, disc = std::sqrt(b * b - 4 * m1 * m2 * k1 * k2);
  const double w1 = std::sqrt((b - disc) / (2 * m1 * m2)),
               w2 = std::sqrt((b + disc) / (2 * m1 * m2));
  const auto ms = modes(quarter_car_model(p));
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_NEAR(ms[0].frequency_hz, w1 / kTwoPi, 1e-9 * w1);
  EXPECT_NEAR(ms[1].frequency_hz, w2 / kTwoPi, 1e-9 * w2);
  EXPECT_NEAR(ms[0].damped_frequency_hz, ms[0].frequency_hz, 1e-9);
  EXPECT_NEAR(ms[0].damping_ratio, 0.0, 1e-9);
}

TEST(Modes, CargoQuarterCarEigenvaluesAreRootsOfItsDeterminant) {
  const QuarterCarParams p;
  CargoParams c;
  c.mass_kg = 150;
  c.stiffness_N_per_m = 3.0e5;
  c.damping_N_s_per_m = 1500;
  const auto ms = modes(quarter_car_model(p, &c));
  ASSERT_EQ(ms.size(), 3u);
  for (const Mode& m : ms) {
    const cd s = eigenvalue(m);
    // the 3x3 dynamic stiffness written out from the equations of motion
    const cd a11 = p.body_mass_kg * s * s + (p.damping_N_s_per_m + c.damping_N_s_per_m) * s +
                   p.spring_rate_N_per_m + c.stiffness_N_per_m;
    const cd a12 = -(p.damping_N_s_per_m * s + p.spring_rate_N_per_m);
    const cd a13 = -(c.damping_N_s_per_m * s + c.stiffness_N_per_m);
    const cd a22 = p.wheel_mass_kg * s * s + (p.damping_N_s_per_m + p.tyre_damping_N_s_per_m) * s +
                   p.spring_rate_N_per_m + p.tyre_rate_N_per_m;
    const cd a33 = c.mass_kg * s * s + c.damping_N_s_per_m * s + c.stiffness_N_per_m;
    const cd det = a11 * (a22 * a33) - a12 * (a12 * a33) + a13 * (-a22 * a13);
    const double scale = std::abs(a11) * std::abs(a22) * std::abs(a33) + 1.0;
    EXPECT_LT(std::abs(det), 1e-9 * scale) << m.frequency_hz << " Hz, " << m.shape;
  }
  bool cargo_mode = false;
  for (const Mode& m : ms)
    cargo_mode |= m.shape.find("cargo") != std::string::npos;
  EXPECT_TRUE(cargo_mode);
}

// a = b, identical axles: heave is a quarter car of half the body mass, pitch one of body mass
// I / (2 a^2); the two families decouple
TEST(Modes, SymmetricHalfCarIsTwoQuarterCars) {
  HalfCarParams h;
  h.body_mass_kg = 1400;
  h.pitch_inertia_kg_m2 = 2100;
  AxleParams axle;
  axle.axle_to_cg_m = 1.3;
  axle.wheel_mass_kg = 45;
  axle.spring_rate_N_per_m = 2.8e4;
  axle.damping_N_s_per_m = 2500;
  axle.tyre_rate_N_per_m = 2.0e5;
  axle.tyre_damping_N_s_per_m = 50;
  h.front = h.rear = axle;
  QuarterCarParams heave, pitch;
  for (QuarterCarParams* q : {&heave, &pitch}) {
    q->wheel_mass_kg = axle.wheel_mass_kg;
    q->spring_rate_N_per_m = axle.spring_rate_N_per_m;
    q->damping_N_s_per_m = axle.damping_N_s_per_m;
    q->tyre_rate_N_per_m = axle.tyre_rate_N_per_m;
    q->tyre_damping_N_s_per_m = axle.tyre_damping_N_s_per_m;
  }
  heave.body_mass_kg = h.body_mass_kg / 2;
  pitch.body_mass_kg = h.pitch_inertia_kg_m2 / (2 * axle.axle_to_cg_m * axle.axle_to_cg_m);
  std::vector<double> expected;
  for (const auto& q : {heave, pitch})
    for (const Mode& m : modes(quarter_car_model(q)))
      expected.push_back(m.frequency_hz);
  std::sort(expected.begin(), expected.end());
  const auto ms = modes(half_car_model(h));
  ASSERT_EQ(ms.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(ms[i].frequency_hz, expected[i], 1e-9 * expected[i]) << i;
  // the lowest two are the body's: bounce and pitch
  EXPECT_TRUE(ms[0].shape == "bounce" || ms[0].shape == "pitch") << ms[0].shape;
  EXPECT_TRUE(ms[1].shape == "bounce" || ms[1].shape == "pitch") << ms[1].shape;
  EXPECT_NE(ms[0].shape, ms[1].shape);
}

TEST(Modes, HalfCarStateSpaceHasTheWheelbaseGeometry) {
  HalfCarParams h;
  h.front.axle_to_cg_m = 1.2;
  h.rear.axle_to_cg_m = 1.8;
  const MechanicalModel m = half_car_model(h);
  const StateSpaceModel s = state_space(m);
  ASSERT_EQ(s.A.rows(), 8);
  ASSERT_EQ(s.B.cols(), 2);
  ASSERT_EQ(s.E.cols(), 4);
  // a front actuator force F: heave acceleration F/m, pitch acceleration a F / I
  EXPECT_NEAR(s.B(4, 0), 1.0 / h.body_mass_kg, 1e-15);
  EXPECT_NEAR(s.B(5, 0), 1.2 / h.pitch_inertia_kg_m2, 1e-15);
  EXPECT_NEAR(s.B(5, 1), -1.8 / h.pitch_inertia_kg_m2, 1e-15);
  EXPECT_NEAR(s.B(6, 0), -1.0 / h.front.wheel_mass_kg, 1e-15);
  // the front road height acts on the front wheel only
  EXPECT_NEAR(s.E(6, 0), h.front.tyre_rate_N_per_m / h.front.wheel_mass_kg, 1e-9);
  EXPECT_EQ(s.E(7, 0), 0.0);
  EXPECT_EQ(s.states[1], "pitch_rad");
  EXPECT_EQ(s.states[5], "pitch_rad_rate");
}

TEST(Modes, BadParametersNameTheirField) {
  HalfCarParams h;
  h.rear.wheel_mass_kg = -3;
  try {
    (void)half_car_model(h);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rear.wheel_mass_kg"), std::string::npos) << e.what();
  }
  h = HalfCarParams{};
  h.cargo = CargoParams{};
  h.cargo->position_m = 2.0;  // the front axle is 1.5 m ahead
  try {
    (void)half_car_model(h);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("beyond the body"), std::string::npos) << e.what();
  }
}

}  // namespace
