// The H2 design model and its exact covariances, held to:
// - the ISO 2631-1 Wk magnitude (the state space against wk_gain, the standard's formula);
// - an independent calculation on the paper's car (class C, 72 km/h; the figures of
//   shared/notes/baselines-and-frontier.md: passive, best passive, ideal skyhook);
// - the closed form of one mass on an ideal actuator with a white road velocity: the optimal
//   trade-off sigma_a sigma_x^3 = (3 sqrt 3 / 8) W^2, reached by a spring and a skyhook damper
//   at zeta = 0.707 (Hrovat, Automatica 33(10), 1997);
// - the bad inputs the scenario keys can carry.
#include "ridelab/control/h2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "ridelab/field_error.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"

namespace {
using namespace ridelab;
using namespace ridelab::control::h2;
using Eigen::MatrixXd;

const model::MechanicalPlant& as_mechanical(const model::Plant& p) {
  return dynamic_cast<const model::MechanicalPlant&>(p);
}

double class_c_72() {
  return iso8608_velocity_intensity(256e-6, 20.0);
}

TEST(H2, RoadIntensityOfClassCAt72KmhIsTheIndependentValue) {
  EXPECT_NEAR(class_c_72(), 1.0106e-3, 1e-7);
}

TEST(H2, WkStateSpaceHasTheStandardsMagnitude) {
  const StateSpace wk = wk_filter();
  ASSERT_EQ(wk.A.rows(), 8);
  for (double f : {0.1, 0.5, 1.0, 2.0, 4.0, 5.0, 8.0, 12.5, 20.0, 50.0, 100.0, 400.0}) {
    const std::complex<double> s(0, 2 * std::numbers::pi * f);
    const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(8, 8);
    const std::complex<double> h =
        (wk.C.cast<std::complex<double>>() * (s * I - wk.A.cast<std::complex<double>>()).inverse() *
         wk.B.cast<std::complex<double>>())(0, 0) +
        wk.D(0, 0);
    EXPECT_NEAR(std::abs(h), metrics::wk_gain(f), 1e-9 * metrics::wk_gain(f)) << f << " Hz";
  }
  // stable: the filter's own covariance exists
  Eigen::EigenSolver<MatrixXd> es(wk.A);
  for (auto l : es.eigenvalues())
    EXPECT_LT(l.real(), 0);
}

struct PaperCase {
  double damping_N_s_per_m, sky_N_s_per_m;
  double aw, accel, travel_mm, tyre_mm, force_N;
};

// shared/notes/baselines-and-frontier.md, "Independent figures" (printed to 3-4 digits).
class PaperCar : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperCar, MatchesTheIndependentCovariances) {
  const PaperCase c = GetParam();
  model::QuarterCarParams p;
  p.damping_N_s_per_m = c.damping_N_s_per_m;
  const auto plant = model::quarter_car_plant(p);
  const DesignModel d = design_model(as_mechanical(*plant));
  // relative coordinates: the plant's 4 states and Wk's 8, no road height
  ASSERT_EQ(d.states.size(), 4u + 8u);
  ASSERT_TRUE(d.relative);
  ASSERT_EQ(d.road_states, 0u);
  MatrixXd K;
  if (c.sky_N_s_per_m > 0) {
    // u = -c_sky * body velocity (state 2: body_velocity_m_s)
    ASSERT_EQ(d.states[2], "body_velocity_m_s");
    K = MatrixXd::Zero(1, static_cast<Eigen::Index>(d.states.size()));
    K(0, 2) = c.sky_N_s_per_m;
  }
  const Rms r = closed_loop_rms(d, K, class_c_72());
  EXPECT_NEAR(r.aw_m_s2, c.aw, 0.002 + 0.002 * c.aw);
  EXPECT_NEAR(r.accel_m_s2, c.accel, 0.003 + 0.002 * c.accel);
  EXPECT_NEAR(r.travel_m[0] * 1e3, c.travel_mm, 0.01 + 0.002 * c.travel_mm);
  const double kt = p.tyre_rate_N_per_m, load = (p.body_mass_kg + p.wheel_mass_kg) * 9.80665;
  EXPECT_NEAR(r.tyre_load_fraction[0] * load / kt * 1e3, c.tyre_mm, 0.01 + 0.002 * c.tyre_mm);
  EXPECT_NEAR(r.force_N[0], c.force_N, 1.0 + 0.003 * c.force_N);
}

INSTANTIATE_TEST_SUITE_P(Independent, PaperCar,
                         ::testing::Values(PaperCase{370, 0, 1.043, 1.778, 12.56, 5.85, 0},
                                           PaperCase{1630, 0, 0.937, 1.47, 9.58, 4.87, 0},
                                           PaperCase{370, 1000, 0.872, 1.386, 9.96, 4.73, 133},
                                           PaperCase{370, 3000, 0.712, 1.032, 8.39, 3.86, 296},
                                           PaperCase{370, 8000, 0.530, 0.688, 8.93, 3.33, 531}));

// One mass m on an ideal actuator, the actuator's other end on the road: m q'' = u, travel
// q - w. No spring, no damper, no tyre: everything comes from the controller.
std::unique_ptr<model::MechanicalPlant> one_mass(double m) {
  model::MechanicalPlantSpec s;
  s.kind = "one_mass";
  auto& mm = s.model;
  mm.dofs = {"body_m"};
  mm.labels = {"bounce"};
  mm.shape_scale_m = {1};
  mm.actuators = {"suspension"};
  mm.contacts = {""};
  mm.M = MatrixXd::Constant(1, 1, m);
  mm.C = mm.K = MatrixXd::Zero(1, 1);
  mm.Bu = MatrixXd::Ones(1, 1);
  mm.Kw = mm.Cw = MatrixXd::Zero(1, 1);
  s.contacts = {{"", 0.0}};
  const auto sig = [](std::string name, std::string unit) {
    model::LinearSignal l;
    l.info = {std::move(name), std::move(unit), ""};
    l.q = l.qd = l.qdd = l.u = l.w = l.wd = Eigen::VectorXd::Zero(1);
    return l;
  };
  auto body = sig("body_m", "m");
  body.q(0) = 1;
  auto vel = sig("body_velocity_m_s", "m/s");
  vel.qd(0) = 1;
  auto acc = sig("body_accel_m_s2", "m/s^2");
  acc.qdd(0) = 1;
  auto defl = sig("deflection_m", "m");
  defl.q(0) = 1;
  defl.w(0) = -1;
  auto rate = sig("velocity_m_s", "m/s");
  rate.qd(0) = 1;
  rate.wd(0) = -1;
  auto force = sig("force_N", "N");
  force.u(0) = 1;
  auto tyre = sig("tyre_force_N", "N");  // no tyre: always 0
  s.signals = {body, vel, acc, defl, rate, force, tyre};
  model::Corner c;
  c.actuator = "suspension";
  c.deflection = 3;
  c.velocity = 4;
  c.acceleration = 2;
  c.body_velocity = 1;
  c.body_acceleration = 2;
  c.wheel_velocity = 1;
  c.wheel_acceleration = 2;
  c.tyre_force = 6;
  c.force = 5;
  c.static_load_N = m * 9.80665;
  s.corners = {c};
  s.floor_signal = "body_accel_m_s2";
  return std::make_unique<model::MechanicalPlant>(std::move(s));
}

TEST(H2, OneMassLqrLiesOnTheClosedFormTradeOff) {
  const auto plant = one_mass(400);
  DesignOptions o;
  o.wk_states = false;
  o.road_leak_hz = 1e-5;
  const DesignModel d = design_model(*plant, o);
  const double W = class_c_72();
  for (double q_travel : {1e2, 1e3, 1e4, 1e5}) {
    Weights w;
    w.q_accel = 1;
    w.q_travel = q_travel;
    w.r_force = 1e-14;  // a vanishing force penalty: the trade-off of accel against travel
    const MatrixXd K = lqr_gain(d, w);
    const Rms r = closed_loop_rms(d, K, W);
    const double product = r.accel_m_s2 * std::pow(r.travel_m[0], 3);
    EXPECT_NEAR(product / (3 * std::sqrt(3.0) / 8 * W * W), 1.0, 2e-3) << "q_travel " << q_travel;
    // the optimum is a spring and a skyhook damper at zeta 0.707: u/m = -k x - c v
    const double k = K(0, 0) / 400, c = K(0, 1) / 400;
    EXPECT_NEAR(c / (2 * std::sqrt(k)), 1 / std::sqrt(2.0), 2e-3) << "q_travel " << q_travel;
  }
}

TEST(H2, LqrOnThePaperCarBeatsPassiveWithinItsTravelAndTyreLoad) {
  const auto plant = model::quarter_car_plant(model::QuarterCarParams{});
  const DesignModel d = design_model(as_mechanical(*plant));
  const double W = class_c_72();
  const Rms passive = closed_loop_rms(d, {}, W);
  Weights w;
  w.q_accel = 1;
  w.q_travel = 2e3;
  w.q_tyre = 2e4;
  w.r_force = 1e-7;
  w.wk = true;
  const Rms r = closed_loop_rms(d, lqr_gain(d, w), W);
  EXPECT_LT(r.aw_m_s2, 0.5 * passive.aw_m_s2);
  EXPECT_GT(r.aw_m_s2, 0.1);  // not below the independent H2 figures (0.14 at 1.15x travel)
  EXPECT_GT(r.force_N[0], 100);
}

TEST(H2, BadWeightsNameTheirKey) {
  const auto plant = model::quarter_car_plant(model::QuarterCarParams{});
  const DesignModel d = design_model(as_mechanical(*plant));
  const auto field_of = [&](Weights w) {
    try {
      (void)lqr_gain(d, w);
    } catch (const FieldError& e) {
      return std::string(e.field());
    }
    return std::string("no error");
  };
  Weights w;
  w.q_travel = -1;
  EXPECT_EQ(field_of(w), "q_travel");
  w = {};
  w.r_force = 0;
  EXPECT_EQ(field_of(w), "r_force");
  w = {};
  w.q_accel = 0;
  EXPECT_EQ(field_of(w), "q_accel");
  w = {};
  w.q_tyre = std::nan("");
  EXPECT_EQ(field_of(w), "q_tyre");
}

TEST(H2, ACargoAccelerationCanBeTheComfortSignalButNotAWheelAcceleration) {
  model::CargoParams cargo;
  const auto plant = model::quarter_car_plant(model::QuarterCarParams{}, &cargo);
  DesignOptions o;
  o.comfort_signal = "cargo_accel_m_s2";
  const DesignModel d = design_model(as_mechanical(*plant), o);
  const Rms r = closed_loop_rms(d, {}, class_c_72());
  EXPECT_GT(r.aw_m_s2, 0);
  o.comfort_signal = "wheel_accel_m_s2";  // holds the tyre damping's c_t w': white
  EXPECT_THROW((void)design_model(as_mechanical(*plant), o), std::invalid_argument);
  o.comfort_signal = "no_such_signal";
  EXPECT_THROW((void)design_model(as_mechanical(*plant), o), std::invalid_argument);
}

}  // namespace
