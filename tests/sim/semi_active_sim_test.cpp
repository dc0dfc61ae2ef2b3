// The skyhook family, ADD and the semi-active damper in the simulation loop (sim/simulate.cpp):
// the Measurement carries each corner's wheel; free oscillations of the quarter car decay at
// the rate of the continuous closed loop's eigenvalues (Eigen, written here from Eqs. 1-2), so
// that sky damping speeds up the body mode and ground damping the wheel hop; the damper gets
// its corner's relative velocity at every sample and gives the demand clipped into what it can;
// ADD, always dissipative, runs bit for bit alike on an ideal actuator and on its damper.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "ridelab/control/add.hpp"
#include "ridelab/control/skyhook.hpp"
#include "ridelab/model/half_car.hpp"
#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/run.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/simulate.hpp"
#include "support/paths.hpp"

namespace {
using namespace ridelab;

// A skyhook law (-sky V1) that keeps every Measurement it was given.
class Recorder final : public control::Controller {
 public:
  explicit Recorder(double sky) : sky_(sky) {}
  void reset() override { seen.clear(); }
  double force_N(const control::Measurement& m, double) override {
    seen.push_back(m);
    return -sky_ * m.body_velocity_m_per_s;
  }
  std::vector<control::Measurement> seen;

 private:
  double sky_;
};

// `wheel_mass_kg` > 0: a quarter car, whose wheel acceleration is checked too.
void expect_wheel_measured(const Recorder& r, const sim::Trace& tr, const std::string& prefix,
                           double wheel_mass_kg = 0) {
  const auto& vw = tr[prefix + "wheel_velocity_m_s"];
  const auto& aw = tr[prefix + "wheel_accel_m_s2"];
  const auto& vb = tr[prefix + "body_velocity_m_s"];
  const auto& v = tr[prefix + "velocity_m_s"];
  ASSERT_EQ(r.seen.size(), tr.size());
  double largest = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const control::Measurement& m = r.seen[k];
    EXPECT_DOUBLE_EQ(m.wheel_velocity_m_per_s, vw[k]) << prefix << k;
    EXPECT_DOUBLE_EQ(m.body_velocity_m_per_s, vb[k]) << prefix << k;
    EXPECT_NEAR(m.body_velocity_m_per_s - m.wheel_velocity_m_per_s, v[k], 1e-12) << prefix << k;
    largest = std::max(largest, std::fabs(m.wheel_velocity_m_per_s));
    // measured with the force held since the previous sample (the trace records the new one):
    // on the quarter car's wheel the change of force acts through -1/m2 (Eq. 2)
    if (wheel_mass_kg > 0) {
      const auto& u = tr["force_N"];
      const double before = aw[k] + (k > 0 ? u[k] - u[k - 1] : u[k]) / wheel_mass_kg;
      EXPECT_NEAR(m.wheel_acceleration_m_per_s2, before, 1e-9 * (1 + std::fabs(before))) << k;
    }
  }
  EXPECT_GT(largest, 1e-3) << "the road moves the " << prefix << "wheel";
}

TEST(SemiActiveSim, TheMeasurementCarriesEachCornersWheel) {
  sim::SimConfig cfg;
  cfg.duration_s = 0.5;
  const road::Profile sine = road::Sine{0.02, 3, 0};
  {
    Recorder r(1000);
    const sim::Trace tr =
        sim::simulate(model::QuarterCarParams{}, sine, r, control::ActuatorSpec{}, cfg);
    expect_wheel_measured(r, tr, "", model::QuarterCarParams{}.wheel_mass_kg);
  }
  {
    const auto plant = model::half_car_plant(model::HalfCarParams{});
    Recorder front(1000), rear(2000);
    control::Controller* per_axle[] = {&front, &rear};
    const sim::Trace tr =
        sim::simulate(*plant, {&sine, 15.0}, per_axle, control::ActuatorSpec{}, cfg);
    expect_wheel_measured(front, tr, "front_");
    expect_wheel_measured(rear, tr, "rear_");
  }
}

// The continuous closed loop of the quarter car (Eqs. 1-2, flat road) under u = -c_sky V1 +
// c_ground V2 - c_passive (V1 - V2), in the simulator's state order x1, x1', x2, x2'.
Eigen::Matrix4d closed_loop(const model::QuarterCarParams& p, const control::SkyhookGains& g) {
  const double m1 = p.body_mass_kg, m2 = p.wheel_mass_kg, k1 = p.spring_rate_N_per_m,
               b1 = p.damping_N_s_per_m, k2 = p.tyre_rate_N_per_m, b2 = p.tyre_damping_N_s_per_m;
  const double cs = g.sky_damping_N_s_per_m, cg = g.ground_damping_N_s_per_m,
               cp = g.passive_damping_N_s_per_m;
  // u = fu1 x1' + fu2 x2'
  const double fu1 = -cs - cp, fu2 = cg + cp;
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = 1;
  a(1, 0) = -k1 / m1;
  a(1, 1) = (-b1 + fu1) / m1;
  a(1, 2) = k1 / m1;
  a(1, 3) = (b1 + fu2) / m1;
  a(2, 3) = 1;
  a(3, 0) = k1 / m2;
  a(3, 1) = (b1 - fu1) / m2;
  a(3, 2) = (-k1 - k2) / m2;
  a(3, 3) = (-b1 - b2 - fu2) / m2;
  return a;
}

struct Mode {
  std::complex<double> lambda;
  model::State initial;  // the real part of its eigenvector, scaled to `amplitude` on `dof`
};

// The body mode (`wheel` false: the lower frequency) or the wheel hop (the higher).
Mode mode_of(const Eigen::Matrix4d& a, bool wheel, double amplitude) {
  Eigen::EigenSolver<Eigen::Matrix4d> es(a);
  int best = -1;
  for (int i = 0; i < 4; ++i) {
    if (es.eigenvalues()[i].imag() <= 0) continue;
    if (best < 0 || (wheel ? es.eigenvalues()[i].imag() > es.eigenvalues()[best].imag()
                           : es.eigenvalues()[i].imag() < es.eigenvalues()[best].imag()))
      best = i;
  }
  EXPECT_GE(best, 0) << "an oscillating mode";
  const int dof = wheel ? 2 : 0;
  const Eigen::Vector4cd v = es.eigenvectors().col(best) / es.eigenvectors()(dof, best);
  Mode m{es.eigenvalues()[best], {}};
  for (int i = 0; i < 4; ++i)
    m.initial[static_cast<std::size_t>(i)] = amplitude * v[i].real();
  return m;
}

// The decay rate [1/s] of a free oscillation from its successive positive peaks: the least
// squares slope of ln(peak) against time.
double decay_rate(const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<double> tp, lp;
  for (std::size_t k = 1; k + 1 < x.size(); ++k)
    if (x[k] > 0 && x[k] > x[k - 1] && x[k] >= x[k + 1]) {
      tp.push_back(t[k]);
      lp.push_back(std::log(x[k]));
    }
  EXPECT_GE(tp.size(), 4u) << "enough cycles to measure";
  const double n = static_cast<double>(tp.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t i = 0; i < tp.size(); ++i) {
    st += tp[i];
    sl += lp[i];
    stt += tp[i] * tp[i];
    stl += tp[i] * lp[i];
  }
  return (n * stl - st * sl) / (n * stt - st * st);
}

// The free oscillation of one mode under a skyhook law on an ideal actuator: its measured decay
// rate, checked against the continuous closed loop's Re(lambda).
double measured_decay(const model::QuarterCarParams& p, const control::SkyhookGains& g, bool wheel,
                      double duration_s) {
  const Mode m = mode_of(closed_loop(p, g), wheel, wheel ? 0.01 : 0.05);
  control::Skyhook law(g);
  sim::SimConfig cfg;
  cfg.duration_s = duration_s;
  const sim::Trace tr =
      sim::simulate(p, road::Step{0.0, 0.0}, law, control::ActuatorSpec{}, cfg, m.initial);
  const double rate = decay_rate(tr.t_s(), tr[wheel ? "wheel_m" : "body_m"]);
  // sampled at 1 kHz with a zero-order hold: within 2% of the continuous loop's
  EXPECT_NEAR(rate, m.lambda.real(), 0.02 * std::fabs(m.lambda.real()))
      << (wheel ? "wheel hop" : "body mode") << ", sky " << g.sky_damping_N_s_per_m << " ground "
      << g.ground_damping_N_s_per_m;
  return rate;
}

TEST(SemiActiveSim, SkyDampingSpeedsUpTheBodysFreeOscillation) {
  const model::QuarterCarParams paper;  // the paper's car, its 370 N s/m damper
  const double passive = measured_decay(paper, {0, 0, 0}, false, 6.0);
  const double sky = measured_decay(paper, {1000, 0, 0}, false, 3.0);
  EXPECT_LT(passive, 0);
  EXPECT_LT(sky, 1.5 * passive) << "sky 1000 N s/m: at least 1.5 times the passive decay rate";
  // the wheel hop barely changes under sky damping alone
  model::QuarterCarParams undamped_tyre;
  undamped_tyre.tyre_damping_N_s_per_m = 0;
  const double hop = measured_decay(undamped_tyre, {0, 0, 0}, true, 2.0);
  const double hop_sky = measured_decay(undamped_tyre, {1000, 0, 0}, true, 2.0);
  EXPECT_NEAR(hop_sky, hop, 0.35 * std::fabs(hop));
}

TEST(SemiActiveSim, GroundDampingSpeedsUpTheWheelHop) {
  // without tyre damping (the paper's 8620 N s/m leaves too few cycles of wheel hop to measure)
  model::QuarterCarParams p;
  p.tyre_damping_N_s_per_m = 0;
  const double passive = measured_decay(p, {0, 0, 0}, true, 2.0);
  const double ground = measured_decay(p, {0, 1000, 0}, true, 1.0);
  EXPECT_LT(passive, 0);
  EXPECT_LT(ground, 3 * passive) << "ground 1000 N s/m: at least three times the passive rate";
  // and the hybrid damps both
  const double body = measured_decay(p, {0, 0, 0}, false, 6.0);
  const double body_hybrid = measured_decay(p, {1000, 1000, 0}, false, 3.0);
  const double hop_hybrid = measured_decay(p, {1000, 1000, 0}, true, 1.0);
  EXPECT_LT(body_hybrid, 2 * body);
  EXPECT_LT(hop_hybrid, 2 * passive);
  // ground damping alone pushes the body by reaction (u = +c_ground V2 on it): on this car,
  // whose body mode has little damping of its own, the body's oscillation grows
  const double body_ground = measured_decay(p, {0, 1000, 0}, false, 10.0);
  EXPECT_GT(body_ground, 0);
}

scenario::Scenario semi_active_scenario(double duration_s) {
  return scenario::read_scenario(test::source_path("data/baselines-semi-active.toml"),
                                 {{"simulation.duration_s", std::to_string(duration_s)}});
}
const scenario::ControllerSpec& named(const scenario::Scenario& s, const std::string& name) {
  for (const auto& c : s.controllers)
    if (c.name == name) return c;
  throw std::runtime_error("no controller " + name);
}

// At every sample of `tr`: the force at `prefix` is -sky V1 clipped into [-c_max v, -c_min v].
void expect_clipped_skyhook(const sim::Trace& tr, const std::string& prefix, double sky,
                            double c_min, double c_max) {
  const auto& u = tr[prefix + "force_N"];
  const auto& v = tr[prefix + "velocity_m_s"];
  const auto& vb = tr[prefix + "body_velocity_m_s"];
  std::size_t clipped = 0;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const double demand = -sky * vb[k];
    const double a = -c_max * v[k], b = -c_min * v[k];
    const double want = v[k] == 0 ? 0.0 : std::clamp(demand, std::min(a, b), std::max(a, b));
    // the trace's velocities are the recorded ones, equal to the measured to rounding
    EXPECT_NEAR(u[k], want, 1e-12 * (1 + std::fabs(want))) << prefix << "sample " << k;
    EXPECT_LE(u[k] * v[k], 0) << prefix << "sample " << k << ": dissipative";
    if (u[k] != demand) ++clipped;
  }
  // both: the damper gives the demand at some samples and clips it at others
  EXPECT_GT(clipped, tr.size() / 10) << prefix;
  EXPECT_LT(clipped, tr.size() * 9 / 10) << prefix;
}

TEST(SemiActiveSim, TheDamperClipsTheDemandWithItsCornersVelocity) {
  const scenario::Scenario s = semi_active_scenario(3.0);
  ASSERT_NE(s.actuator.get_if<control::SemiActiveSpec>(), nullptr);
  auto run = scenario::prepare_run(s, named(s, "skyhook-2500"));
  sim::Trace tr;
  run.simulate_into(tr, s);
  expect_clipped_skyhook(tr, "", 2500, 300, 4000);

  // a half car: each axle's damper with its own velocity
  model::HalfCarParams hc;
  hc.front.axle_to_cg_m = 1.2;
  hc.rear.axle_to_cg_m = 1.6;
  const auto plant = model::half_car_plant(hc);
  control::Skyhook front({2500, 0, 0}), rear({2500, 0, 0});
  control::Controller* per_axle[] = {&front, &rear};
  sim::SimConfig cfg;
  cfg.duration_s = 2.0;
  const sim::Trace h = sim::simulate(*plant, {&s.road, s.road_speed_m_per_s}, per_axle,
                                     control::ActuatorSpec::semi_active(1000, 6000), cfg);
  expect_clipped_skyhook(h, "front_", 2500, 1000, 6000);
  expect_clipped_skyhook(h, "rear_", 2500, 1000, 6000);
}

TEST(SemiActiveSim, AddRunsAlikeOnAnIdealActuatorAndOnItsDamper) {
  const scenario::Scenario s = semi_active_scenario(3.0);
  const auto& add = named(s, "add");
  ASSERT_EQ(add.kind(), scenario::ControllerKind::add);
  sim::Trace on_damper, on_ideal;
  auto a = scenario::prepare_run(s, add);
  a.simulate_into(on_damper, s);
  scenario::Scenario ideal = s;
  ideal.actuator = {};
  auto b = scenario::prepare_run(ideal, add);
  b.simulate_into(on_ideal, ideal);
  // the damper's run has the plant's columns and then its own (the demand, at_limit)
  ASSERT_EQ(on_damper.column_count(), on_ideal.column_count() + 2);
  for (std::size_t i = 0; i < on_ideal.column_count(); ++i)
    EXPECT_EQ(on_damper.column(i), on_ideal.column(i)) << on_damper.info(i).name;
  EXPECT_EQ(on_damper.info(on_ideal.column_count()).name, "demand_N");
  EXPECT_EQ(on_damper.info(on_ideal.column_count() + 1).name, "at_limit");
  // and it switches: both states are used
  const auto& u = on_damper["force_N"];
  const auto& v = on_damper["velocity_m_s"];
  std::size_t hard = 0, soft = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (v[k] == 0) continue;
    const double c = -u[k] / v[k];
    if (std::fabs(c - 4000) < 1e-6) ++hard;
    if (std::fabs(c - 300) < 1e-6) ++soft;
  }
  EXPECT_EQ(hard + soft, u.size() - static_cast<std::size_t>(std::count(v.begin(), v.end(), 0.0)));
  EXPECT_GT(hard, u.size() / 10);
  EXPECT_GT(soft, u.size() / 10);
}

double rms(const std::vector<double>& x) {
  double s = 0;
  for (double v : x)
    s += v * v;
  return std::sqrt(s / static_cast<double>(x.size()));
}

TEST(SemiActiveSim, NothingAskedOfTheDamperIsTheCarWithItsSoftSetting) {
  // u = 0 demanded: the damper gives -c_min v, so the car runs as with c_min added to its own
  // damper (held over each 1 ms period instead of continuous: close, not equal)
  const scenario::Scenario s = semi_active_scenario(10.0);
  auto soft = scenario::prepare_run(s, named(s, "soft"));
  sim::Trace tr;
  soft.simulate_into(tr, s);
  model::QuarterCarParams p = std::get<model::QuarterCarParams>(s.vehicle);
  p.damping_N_s_per_m += 300;
  control::Passive passive;
  const sim::Trace ref = sim::simulate(p, s.road, passive, control::ActuatorSpec{}, s.sim);
  for (const char* col : {"body_accel_m_s2", "deflection_m", "tyre_force_N"})
    EXPECT_NEAR(rms(tr[col]), rms(ref[col]), 0.01 * rms(ref[col])) << col;
}

}  // namespace
