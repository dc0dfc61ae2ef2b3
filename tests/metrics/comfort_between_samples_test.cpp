// Comfort from what the body does between the controller's samples (metrics/ride.hpp,
// signal_acceleration_metrics): the frontier issue asks that a simulated a_w not depend on the
// controller rate. The body acceleration jumps at each sample, when the held force changes; one
// reading just after the jump is not the period. The test runs the same loop twice:
// - a skyhook at 200 Hz;
// - the same skyhook held for 10 samples of a 2 kHz loop: the same forces at the same times on
//   the same road, recorded ten times as often.
// Both integrate with the same RK4 step. From each period's mean (the velocity's change), the
// 200 Hz run's a_w is the 2 kHz run's; one reading per period is what the issue measured, low.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "ridelab/control/skyhook.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/simulate.hpp"
#include "support/paths.hpp"

namespace ridelab {
namespace {

// `inner` at one sample in `hold`, its force held between.
class Held final : public control::Controller {
 public:
  Held(control::Controller& inner, int hold) : inner_(inner), hold_(hold) {}
  void reset() override {
    inner_.reset();
    count_ = 0;
  }
  double force_N(const control::Measurement& m, double dt_s) override {
    if (count_++ % hold_ == 0) force_ = inner_.force_N(m, dt_s * hold_);
    return force_;
  }

 private:
  control::Controller& inner_;
  int hold_, count_ = 0;
  double force_ = 0;
};

struct Recorded {
  sim::Trace trace;
  metrics::RideMetrics ride;
  double aw_of_samples = 0;  // Wk of one reading per period
};

Recorded run(double rate_hz, int hold, sim::Solver solver = sim::Solver::rk4) {
  road::Iso8608Spec spec;  // class C
  spec.seed = 11;
  spec.length_m = 20 * 45.0;
  const road::Iso8608Road road{20, std::make_shared<const road::Iso8608Profile>(spec)};
  control::Skyhook sky({3000, 0, 0});
  Held held(sky, hold);
  sim::SimConfig cfg;
  cfg.duration_s = 40;
  cfg.step_s = 1e-4;
  cfg.controller_rate_hz = rate_hz;
  cfg.solver = solver;
  Recorded r;
  r.trace = sim::simulate(model::QuarterCarParams{}, road, held, control::IdealActuatorSpec{}, cfg);
  r.ride = metrics::ride_metrics(r.trace, model::QuarterCarParams{}, {});
  r.aw_of_samples = metrics::acceleration_metrics(r.trace["body_accel_m_s2"], rate_hz).aw;
  return r;
}

TEST(ComfortBetweenSamples, TheSimulatedAwDoesNotDependOnTheRecordingRate) {
  const Recorded slow = run(200, 1), fine = run(2000, 10);
  const double aw = fine.ride.body.aw;
  const auto off = [aw](double v) { return 100 * (v / aw - 1); };
  std::printf(
      "[ measured ] skyhook 3000 at 200 Hz: a_w %.5f from the period means (%+.3f%% of the "
      "2 kHz record's %.5f), %.5f from one reading per period (%+.2f%%); at 2 kHz one "
      "reading per period %+.3f%%\n",
      slow.ride.body.aw, off(slow.ride.body.aw), aw, slow.aw_of_samples, off(slow.aw_of_samples),
      off(fine.aw_of_samples));
  EXPECT_NEAR(off(slow.ride.body.aw), 0, 0.3);
  EXPECT_NEAR(100 * (slow.ride.body.rms / fine.ride.body.rms - 1), 0, 0.5);
  EXPECT_NEAR(100 * (slow.ride.body.vdv / fine.ride.body.vdv - 1), 0, 0.5);
  // what the issue measured: one reading per period, low, and further off than the means
  EXPECT_LT(off(slow.aw_of_samples), -1.0);
  // the peak is the samples' own
  double peak = 0;
  for (double a : slow.trace["body_accel_m_s2"])
    peak = std::max(peak, std::fabs(a));
  EXPECT_EQ(slow.ride.body.peak, peak);
}

TEST(ComfortBetweenSamples, TheExactSolverGivesTheSameMeans) {
  const Recorded rk4 = run(200, 1), exact = run(200, 1, sim::Solver::exact);
  // (the exact solver takes the road between samples as the cubic through their heights and
  // rates, RK4 the road itself at its stages: 3e-6 apart at 200 Hz on this road)
  EXPECT_NEAR(exact.ride.body.aw / rk4.ride.body.aw, 1, 2e-5);
}

// The comfort metrics need the floor's (and the cargo's) velocity beside its acceleration:
// without it they would read the samples, quietly. Every shipped scenario's vehicle has them.
TEST(ComfortBetweenSamples, EveryShippedVehicleRecordsTheVelocityOfItsComfortSignals) {
  std::set<std::string> kinds;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_path("data"))) {
    if (e.path().extension() != ".toml") continue;
    scenario::Scenario s;
    try {
      s = scenario::read_scenario(e.path().string());
    } catch (const std::exception&) {
      continue;  // not a scenario (a profile, a tune file)
    }
    const auto plant = model::make_plant(s.vehicle);
    const std::size_t none = plant->signals().size();
    kinds.insert(plant->kind() + (plant->cargo().present ? "+cargo" : ""));
    const std::size_t floor = plant->floor_acceleration();
    EXPECT_LT(plant->velocity_signal(floor), none) << e.path();
    if (plant->cargo().present) {
      EXPECT_EQ(plant->velocity_signal(plant->cargo().acceleration), plant->cargo().velocity)
          << e.path();
    }
    // and only for accelerations: a velocity or a displacement has none
    EXPECT_EQ(plant->velocity_signal(plant->velocity_signal(floor)), none) << e.path();
  }
  EXPECT_GE(kinds.size(), 4u);  // quarter car, with cargo, half car, with cargo
}

}  // namespace
}  // namespace ridelab
