// The quarter car and the simulator against independent solutions: the paper's transfer
// function G2 (Eq. 11) through its own state-space realisation, and matrix exponentials.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "ridelab/control/controller.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/model/half_car.hpp"
#include "ridelab/model/quarter_car.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/evaluate_many.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/sim/linear_rk4.hpp"
#include "ridelab/sim/simulate.hpp"
#include "support/paths.hpp"

namespace ridelab {
namespace {

using model::QuarterCarParams;

TEST(QuarterCar, StateSpaceMatchesEquations) {
  const QuarterCarParams p;
  const auto ss = model::state_space(p);
  const model::State x = {0.01, -0.3, -0.02, 0.7};
  const model::RoadInput r{-0.05, 0.4};
  model::State dx;
  model::derivatives(p, x, 123.0, r, dx);
  const Eigen::Vector4d xv(x[0], x[1], x[2], x[3]);
  const Eigen::Vector4d expect =
      ss.A * xv + ss.B * Eigen::Vector3d(123.0, r.height_m, r.rate_m_per_s);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(dx[i], expect[i], 1e-9 * (1 + std::fabs(expect[i])));
  // modes of the passive system: body about 1.6 Hz, wheel about 5.2 Hz (paper-analysis.md)
  const Eigen::VectorXcd ev = ss.A.eigenvalues();
  std::vector<double> hz;
  for (int i = 0; i < 4; ++i)
    hz.push_back(std::abs(ev[i]) / (2 * M_PI));
  std::sort(hz.begin(), hz.end());
  EXPECT_NEAR(hz[0], 1.6, 0.15);
  EXPECT_NEAR(hz[3], 5.2, 0.3);
}

// Step response of N(s)/D(s) (deg N < deg D) through the controllable canonical form.
double step_response(const std::vector<double>& num, const std::vector<double>& den, double t) {
  const int n = static_cast<int>(den.size()) - 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i)
    A(i, i + 1) = 1;
  for (int j = 0; j < n; ++j)
    A(n - 1, j) = -den[n - j] / den[0];
  Eigen::VectorXd B = Eigen::VectorXd::Zero(n);
  B(n - 1) = 1 / den[0];
  Eigen::RowVectorXd C = Eigen::RowVectorXd::Zero(n);
  const int m = static_cast<int>(num.size()) - 1;  // degree of num
  for (int j = 0; j <= m; ++j)
    C(j) = num[m - j];
  // y = C A^-1 (e^{At} - I) B
  const Eigen::MatrixXd E = (A * t).exp();
  return C * A.fullPivLu().solve((E - Eigen::MatrixXd::Identity(n, n)) * B);
}

TEST(QuarterCar, PassiveDeflectionIsTheStepResponseOfG2) {
  const QuarterCarParams p;
  const auto tf = model::transfer_functions(p);
  const double W = -0.1;
  // A true step in W drives the tyre damper with the impulse b2 W: the wheel starts at
  // x2' = b2 W / m2, and the rest of the step acts through the tyre spring.
  sim::SimConfig cfg;
  cfg.duration_s = 3;
  control::Passive passive;
  const sim::Trace tr = sim::simulate(p, road::Step{W, 0}, passive, {}, cfg,
                                      {0, 0, 0, p.tyre_damping_N_s_per_m * W / p.wheel_mass_kg});
  const std::vector<double> num(tf.g2_num.begin(), tf.g2_num.end());
  const std::vector<double> den(tf.delta.begin(), tf.delta.end());
  double worst = 0;
  for (std::size_t i = 1; i < tr.size(); i += 37)
    worst = std::max(worst,
                     std::fabs(tr["deflection_m"][i] - W * step_response(num, den, tr.t_s()[i])));
  EXPECT_LT(worst, 1e-8);
  // that input gives the ~86 mm peak deflection the notes mention, far from Table 2
  const auto pk = metrics::peaks(tr["deflection_m"]);
  EXPECT_NEAR(std::max(pk.max, -pk.min), 0.086, 0.004);
}

TEST(QuarterCar, DeflectionUnderAForceStepIsTheStepResponseOfG1) {
  const QuarterCarParams p;
  const auto tf = model::transfer_functions(p);
  class Constant final : public control::Controller {
   public:
    void reset() override {}
    double force_N(const control::Measurement&, double) override { return 1000.0; }
  } force;
  sim::SimConfig cfg;
  cfg.duration_s = 2;
  const sim::Trace tr = sim::simulate(p, road::Step{0.0, 0}, force, {}, cfg);
  const std::vector<double> num(tf.g1_num.begin(), tf.g1_num.end());
  const std::vector<double> den(tf.delta.begin(), tf.delta.end());
  double worst = 0;
  for (std::size_t i = 1; i < tr.size(); i += 41)
    worst = std::max(
        worst, std::fabs(tr["deflection_m"][i] - 1000 * step_response(num, den, tr.t_s()[i])));
  EXPECT_LT(worst, 1e-9);
  // static deflection under 1 kN: G1(0) = K2 / (K1 K2) = 1 / K1
  EXPECT_NEAR(1000 * step_response(num, den, 50.0), 1000 / p.spring_rate_N_per_m, 1e-9);
}

TEST(FuzzyController, PaperSignConvention) {
  // Table 1 damps V1-V2 (positive relative velocity gives a negative force) and acts as a
  // negative stiffness on X1-X2 (R11: PM, ZE, ZE -> PS). Kept as published.
  auto engine = std::make_shared<const fuzzy::Engine>(
      fuzzy::read_fis_file(test::source_path("data/paper.fis")));
  control::Fuzzy f(engine, {});
  control::Measurement m;
  m.velocity_m_per_s = 0.5;
  EXPECT_LT(f.force_N(m, 1e-3), -100);
  m.velocity_m_per_s = -0.5;
  EXPECT_GT(f.force_N(m, 1e-3), 100);
  m = {};
  m.deflection_m = 1.0;
  EXPECT_GT(f.force_N(m, 1e-3), 100);
  // the mapping scales inputs and the output
  control::FuzzyMapping scaled;
  scaled.input_scale = {1, 2, 1};
  scaled.output_scale = -2;
  control::Fuzzy g(engine, scaled);
  m = {};
  m.velocity_m_per_s = 0.25;
  control::Measurement m2;
  m2.velocity_m_per_s = 0.5;
  EXPECT_DOUBLE_EQ(g.force_N(m, 1e-3), -2 * f.force_N(m2, 1e-3));
}

// x(t) for x' = A x + b (constant b) from x0, by the matrix exponential of the augmented system.
Eigen::VectorXd affine_solution(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                const Eigen::VectorXd& x0, double t) {
  const long n = A.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = A;
  M.topRightCorner(n, 1) = b;
  Eigen::VectorXd z(n + 1);
  z << x0, 1.0;
  return ((M * t).exp() * z).head(n);
}

TEST(Simulator, Rk4IsFourthOrder) {
  const QuarterCarParams p;
  const auto ss = model::state_space(p);
  const Eigen::Vector4d b = ss.B.col(1) * -0.1;
  const Eigen::Vector4d exact = affine_solution(ss.A, b, Eigen::Vector4d::Zero(), 0.5);
  double err[2];
  for (int k = 0; k < 2; ++k) {
    sim::SimConfig cfg;
    cfg.duration_s = 0.5;
    cfg.controller_rate_hz = 100;
    cfg.step_s = k == 0 ? 2e-3 : 1e-3;
    control::Passive passive;
    const sim::Trace tr = sim::simulate(p, road::Step{-0.1, 0}, passive, {}, cfg);
    err[k] = std::fabs(tr["body_m"].back() - exact[0]) + std::fabs(tr["wheel_m"].back() - exact[2]);
  }
  const double ratio = err[0] / err[1];
  EXPECT_GT(ratio, 13.0) << err[0] << " " << err[1];
  EXPECT_LT(ratio, 19.0) << err[0] << " " << err[1];
}

TEST(Simulator, PassiveTraceMatchesTheAnalyticSolution) {
  const QuarterCarParams p;
  const auto ss = model::state_space(p);
  const Eigen::Vector4d b = ss.B.col(1) * -0.1;
  for (sim::Solver solver : {sim::Solver::rk4, sim::Solver::rk4_odeint, sim::Solver::dopri5}) {
    sim::SimConfig cfg;
    cfg.solver = solver;
    control::Passive passive;
    const sim::Trace tr = sim::simulate(p, road::Step{-0.1, 0}, passive, {}, cfg);
    ASSERT_EQ(tr.size(), 5001u);
    EXPECT_DOUBLE_EQ(tr.t_s()[4321], 4.321);  // t0 + n dt, not accumulated
    double worst = 0;
    for (std::size_t i = 0; i < tr.size(); i += 97) {
      const Eigen::Vector4d x = affine_solution(ss.A, b, Eigen::Vector4d::Zero(), tr.t_s()[i]);
      worst = std::max(worst, std::fabs(tr["deflection_m"][i] - (x[0] - x[2])));
    }
    EXPECT_LT(worst, 1e-8) << sim::to_string(solver);
  }
}

// The matrix form of RK4 is the same method as odeint's stepping: on a road whose height and
// rate change within every step (bump, then sine) and with a PID changing the force each sample,
// every recorded signal agrees to 1e-12 of its range.
TEST(Simulator, MatrixRk4AgreesWithOdeintStepping) {
  const QuarterCarParams p;
  // step_s 1e-5: 100 steps per period, taken in chunks of 64 and 36 (simulate.cpp)
  for (const double step_s : {1e-4, 1e-5})
    for (const road::Profile& rd : {road::Profile{road::Bump{0.1, 1.0, 0.5, 8.0}},
                                    road::Profile{road::Sine{0.02, 7.0, 0.3}}}) {
      sim::SimConfig cfg;
      cfg.duration_s = step_s < 1e-4 ? 0.3 : 1.5;
      cfg.step_s = step_s;
      control::Pid pid(control::PidGains{});
      cfg.solver = sim::Solver::rk4;
      const sim::Trace a = sim::simulate(p, rd, pid, {}, cfg);
      cfg.solver = sim::Solver::rk4_odeint;
      const sim::Trace b = sim::simulate(p, rd, pid, {}, cfg);
      ASSERT_EQ(a.size(), b.size());
      const auto check = [&](const std::vector<double>& u, const std::vector<double>& v,
                             const char* name) {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        const double range = std::max(*hi - *lo, 1e-300);
        double worst = 0;
        for (std::size_t i = 0; i < u.size(); ++i)
          worst = std::max(worst, std::fabs(u[i] - v[i]) / range);
        EXPECT_LT(worst, 1e-12) << name << " on " << road::kind_name(rd);
      };
      check(a["body_m"], b["body_m"], "body");
      check(a["wheel_velocity_m_s"], b["wheel_velocity_m_s"], "wheel velocity");
      check(a["body_accel_m_s2"], b["body_accel_m_s2"], "body acceleration");
      check(a["force_N"], b["force_N"], "force");
    }
}

// LinearRk4::steps, what the simulator calls per controller period, against as many step()
// calls, bit for bit: every vehicle shape (and the run-time sizes of none), road rates
// nonzero, all +0 or -0 (their columns skipped), heights 0.
TEST(LinearRk4, StepsGiveTheSameBitsAsSteppingOneByOne) {
  std::vector<std::unique_ptr<const model::Plant>> plants;
  plants.push_back(model::quarter_car_plant(QuarterCarParams{}));
  plants.push_back(model::half_car_plant(model::HalfCarParams{}));
  plants.push_back(model::make_plant(model::QuarterCarCargoParams{}));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-1, 1);
  for (const auto& plant : plants) {
    const std::size_t n = plant->state_size(), m = plant->actuators().size(),
                      c = plant->contacts().size();
    const sim::LinearRk4 rk4(*plant, 1e-4);
    for (int variant = 0; variant < 4; ++variant)
      for (const std::size_t q : {1, 3, 10}) {
        std::vector<double> x(n), u(m);
        for (auto& v : x)
          v = 0.01 * d(rng);
        for (auto& v : u)
          v = 300 * d(rng);
        std::vector<model::RoadInput> road((2 * q + 1) * c);
        for (auto& r : road) {
          r = {0.05 * d(rng), 0.5 * d(rng)};
          if (variant == 1) r.rate_m_per_s = 0.0;
          if (variant == 2) r.rate_m_per_s = -0.0;
          if (variant == 3) r = {0.0, 0.0};
        }
        std::vector<double> a = x, b = x;
        rk4.steps(a.data(), u.data(), road.data(), q);
        for (std::size_t k = 0; k < q; ++k)
          rk4.step(b.data(), u.data(),
                   {&road[2 * k * c], &road[(2 * k + 1) * c], &road[(2 * k + 2) * c]});
        EXPECT_EQ(std::memcmp(a.data(), b.data(), n * sizeof(double)), 0)
            << plant->kind() << ", variant " << variant << ", " << q << " steps";
      }
  }
}

// HeldRk4, what the simulator applies per controller period: q steps composed into one map are
// the stepped recurrence to rounding (within 1e-13 of the state's size), for every vehicle
// shape, with road rates and with all of them +0 or -0 (their columns skipped).
TEST(HeldRk4, IsTheSteppedRecurrenceToRounding) {
  std::vector<std::unique_ptr<const model::Plant>> plants;
  plants.push_back(model::quarter_car_plant(QuarterCarParams{}));
  plants.push_back(model::half_car_plant(model::HalfCarParams{}));
  plants.push_back(model::make_plant(model::QuarterCarCargoParams{}));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> d(-1, 1);
  for (const auto& plant : plants) {
    const std::size_t n = plant->state_size(), m = plant->actuators().size(),
                      c = plant->contacts().size();
    const sim::LinearRk4 rk4(*plant, 1e-4);
    for (const std::size_t q : {1, 7, 10, 64}) {
      const sim::HeldRk4 held(rk4, q);
      for (int variant = 0; variant < 3; ++variant) {
        std::vector<double> x(n), u(m);
        for (auto& v : x)
          v = 0.01 * d(rng);
        for (auto& v : u)
          v = 300 * d(rng);
        std::vector<model::RoadInput> road((2 * q + 1) * c);
        for (auto& r : road) {
          r = {0.05 * d(rng), 0.5 * d(rng)};
          if (variant == 1) r.rate_m_per_s = 0.0;
          if (variant == 2) r.rate_m_per_s = -0.0;
        }
        std::vector<double> a = x, b = x;
        held.apply(a.data(), u.data(), road.data());
        rk4.steps(b.data(), u.data(), road.data(), q);
        double scale = 0;
        for (const double v : b)
          scale = std::max(scale, std::fabs(v));
        for (std::size_t i = 0; i < n; ++i)
          EXPECT_NEAR(a[i], b[i], 1e-13 * scale)
              << plant->kind() << ", " << q << " steps, variant " << variant << ", state " << i;
      }
    }
  }
}

TEST(Road, EvaluateManyGivesEvaluatesBits) {
  const road::Profile profiles[] = {road::Step{-0.1, 0.01},
                                    road::Ramp{0.05, 0.01, 0.02},
                                    road::Bump{0.1, 1.0, 0.5, 8.0},
                                    road::Sine{0.02, 7.0, 0.3},
                                    road::Pothole{},
                                    road::SpeedBump{}};
  std::vector<double> times;
  for (int i = -3; i < 400; ++i)
    times.push_back(i * 2.5e-4);
  for (const auto& p : profiles) {
    std::vector<model::RoadInput> out(2 * times.size());
    road::evaluate_many(p, times, out.data(), 2);
    for (std::size_t i = 0; i < times.size(); ++i) {
      const model::RoadInput one = road::evaluate(p, times[i]);
      EXPECT_EQ(std::memcmp(&out[2 * i], &one, sizeof one), 0)
          << road::kind_name(p) << " at " << times[i];
    }
  }
}

TEST(Simulator, PidClosedLoopMatchesTheAugmentedLinearSystem) {
  // z = [x1 x1' x2 x2' I], I' = e = -(x1 - x2), u = Kp e + Ki I - Kd (x1' - x2')
  const QuarterCarParams p;
  const control::PidGains g;
  const auto ss = model::state_space(p);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 5);
  A.topLeftCorner(4, 4) = ss.A;
  Eigen::RowVectorXd K(5);
  K << -g.kp, -g.kd, g.kp, g.kd, g.ki;
  A.topLeftCorner(4, 5) += ss.B.col(0) * K;
  A(4, 0) = -1;
  A(4, 2) = 1;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(5);
  b.head(4) = ss.B.col(1) * -0.1;
  sim::SimConfig cfg;
  cfg.duration_s = 3;
  cfg.controller_rate_hz = 20000;  // near-continuous, as the ideal PID of Simulink
  cfg.step_s = 5e-5;
  control::Pid pid(g);
  const sim::Trace tr = sim::simulate(p, road::Step{-0.1, 0}, pid, {}, cfg);
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < tr.size(); i += 211) {
    const Eigen::VectorXd z = affine_solution(A, b, Eigen::VectorXd::Zero(5), tr.t_s()[i]);
    worst = std::max(worst, std::fabs(tr["deflection_m"][i] - (z[0] - z[2])));
    peak = std::max(peak, std::fabs(z[0] - z[2]));
  }
  EXPECT_LT(worst, 2e-3 * peak);
  // the stated gains barely change the passive response (paper-analysis.md: about 6 %)
  control::Passive passive;
  const double wp =
      metrics::peaks(sim::simulate(p, road::Step{-0.1, 0}, passive, {}, cfg)["deflection_m"]).width;
  const double wc = metrics::peaks(tr["deflection_m"]).width;
  EXPECT_GT(metrics::reduction_percent(wp, wc), 2.0);
  EXPECT_LT(metrics::reduction_percent(wp, wc), 12.0);
}

// Records what the controller saw.
class Recorder final : public control::Controller {
 public:
  std::vector<control::Measurement> seen;
  double force = 1000;
  void reset() override { seen.clear(); }
  double force_N(const control::Measurement& m, double) override {
    seen.push_back(m);
    return force;
  }
};

TEST(Simulator, ControllerSeesTheAccelerationOfThePreviousSample) {
  const QuarterCarParams p;
  Recorder rec;
  sim::SimConfig cfg;
  cfg.duration_s = 0.01;
  const sim::Trace tr = sim::simulate(p, road::Step{-0.1, 0}, rec, {}, cfg);
  ASSERT_EQ(rec.seen.size(), 11u);
  // t = 0: only the tyre spring acts: A1 - A2 = k2 |W| / m2 = 75 m/s^2, no force yet
  EXPECT_NEAR(rec.seen[0].acceleration_m_per_s2, 75.0, 1e-12);
  // the trace records the acceleration with the force decided at that sample
  EXPECT_NEAR(tr["acceleration_m_s2"][0], 75.0 + 1000 / p.body_mass_kg + 1000 / p.wheel_mass_kg,
              1e-9);
  EXPECT_EQ(tr["force_N"][0], 1000);
  // later samples: the measurement includes the force held since the previous sample
  EXPECT_NEAR(rec.seen[5].acceleration_m_per_s2, tr["acceleration_m_s2"][5], 1e-9);
}

TEST(Simulator, DivergenceIsReportedWithTimeAndSignal) {
  const QuarterCarParams p;
  control::PidGains g;
  g.kp = -5e7;  // positive feedback: runaway
  g.ki = 0;
  g.kd = 0;
  control::Pid pid(g);
  sim::SimConfig cfg;
  try {
    sim::simulate(p, road::Step{-0.1, 0}, pid, {}, cfg);
    ADD_FAILURE();
  } catch (const sim::SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("diverged at t = "), std::string::npos) << e.what();
  }
}

TEST(Simulator, ConfigValidation) {
  sim::SimConfig c;
  c.step_s = 3e-4;  // 1 ms is not a whole multiple of 0.3 ms
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.step_s = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.duration_s = -1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(Road, RatesAreTheDerivativesOfTheHeights) {
  const road::Profile profiles[] = {road::Ramp{-0.1, 0.1, 0.05}, road::Bump{0.1, 2, 1, 10},
                                    road::Pothole{0.05, 0.5, 0.1, 1, 10}, road::Sine{0.02, 3, 0.3}};
  for (const auto& pr : profiles) {
    road::validate(pr);
    for (double t = 0.003; t < 0.4; t += 0.0071) {
      const double h = 1e-7;
      const double num =
          (road::evaluate(pr, t + h).height_m - road::evaluate(pr, t - h).height_m) / (2 * h);
      EXPECT_NEAR(road::evaluate(pr, t).rate_m_per_s, num, 1e-4)
          << road::kind_name(pr) << " t=" << t;
    }
  }
  const auto s = road::evaluate(road::Step{-0.1, 0}, 0.0);
  EXPECT_EQ(s.height_m, -0.1);
  EXPECT_EQ(s.rate_m_per_s, 0.0);
  EXPECT_NEAR(road::evaluate(road::Bump{0.1, 2, 1, 10}, 0.2).height_m, 0.1, 1e-12);  // crest
}

TEST(Actuator, LagRateLimitAndSaturation) {
  control::IdealActuator sat({.max_force_N = 100});
  EXPECT_EQ(sat.apply(500, {}, 1e-3), 100);
  EXPECT_EQ(sat.apply(-500, {}, 1e-3), -100);
  EXPECT_TRUE(sat.limited());
  control::IdealActuator rate({.rate_limit_N_per_s = 1000});
  EXPECT_DOUBLE_EQ(rate.apply(500, {}, 1e-3), 1.0);
  control::IdealActuator lag({.time_constant_s = 0.01});
  EXPECT_NEAR(lag.apply(100, {}, 0.01), 100 * (1 - std::exp(-1.0)), 1e-12);
  EXPECT_FALSE(lag.limited());
}

}  // namespace
}  // namespace ridelab
