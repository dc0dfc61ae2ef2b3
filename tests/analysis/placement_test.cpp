// Placing controllers on the frontier (analysis/frontier.hpp, Placement), held to what the
// frontier issue asks of it:
// - a linear controller on an ideal actuator is placed exactly: the same bits whatever the
//   scenario's road seed or length;
// - a nonlinear one comes with a 95% interval that covers the long-run value in a seed study:
//   20 placements, each on its own road samples (the scenario's road seed varied), against one
//   placement on 300 samples; at least 18 of the 20 excess intervals hold it (docs/frontier.md
//   gives the study on the paper's fuzzy controller: 20 of 20);
// - the control variate narrows the interval.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "ridelab/analysis/frontier.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace {
using namespace ridelab;

std::string write_scenario(const std::string& name, int seed, double duration_s,
                           const std::string& controllers,
                           const std::string& actuator = "kind = \"ideal\"\n") {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ridelab-placement-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / (name + ".toml");
  std::ofstream(path) << "name = \"" << name << "\"\n[simulation]\nduration_s = " << duration_s
                      << "\nstep_s = 1e-3\ncontroller_rate_hz = 1000\nsolver = \"rk4\"\n"
                      << "[road]\nkind = \"iso8608\"\nclass = \"C\"\nspeed_km_h = 72\nseed = "
                      << seed
                      << "\n[vehicle]\nbody_mass_kg = 500\nwheel_mass_kg = 200\n"
                         "spring_rate_N_per_m = 70500\ntyre_rate_N_per_m = 150000\n"
                         "damping_N_s_per_m = 370\ntyre_damping_N_s_per_m = 8620\n"
                         "[actuator]\n"
                      << actuator << controllers;
  return path.string();
}

const char* kLinear =
    "[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n"
    "[[controllers]]\nname = \"pid\"\nkind = \"pid\"\nkp = 1200\nki = 500\nkd = 450\n"
    "[[controllers]]\nname = \"sky\"\nkind = \"skyhook\"\nsky_damping_N_s_per_m = 3000\n"
    "[[controllers]]\nname = \"lqr\"\nkind = \"lqr\"\nweighting = \"wk\"\nq_travel = 500\n"
    "r_force = 2.0408163265306123e-08\n";

// A PID whose force saturates at 150 N (its unlimited RMS force is 89 N): not a linear law.
const char* kLimited =
    "[[controllers]]\nname = \"pid-150N\"\nkind = \"pid\"\nkp = 1200\nki = 500\nkd = 450\n"
    "output_limit_N = 150\n";

const analysis::Frontier& paper_frontier() {
  static const analysis::Frontier f = analysis::frontier(
      model::QuarterCarParams{}, control::h2::iso8608_velocity_intensity(256e-6, 20));
  return f;
}

TEST(Placement, LinearControllersAreExactWhateverTheRoadSeedOrLength) {
  const scenario::Scenario a = scenario::read_scenario(write_scenario("a", 1, 30, kLinear));
  const scenario::Scenario b = scenario::read_scenario(write_scenario("b", 977, 90, kLinear));
  const analysis::Placement pa(a, paper_frontier()), pb(b, paper_frontier());
  for (std::size_t i = 0; i < a.controllers.size(); ++i) {
    const auto x = pa.place(a.controllers[i]), y = pb.place(b.controllers[i]);
    EXPECT_EQ(x.method, "exact") << x.name;
    EXPECT_EQ(x.aw_excess_percent, y.aw_excess_percent) << x.name;
    EXPECT_EQ(x.rms.aw_m_s2, y.rms.aw_m_s2) << x.name;
    EXPECT_EQ(x.rms.travel_rms_m, y.rms.travel_rms_m) << x.name;
    EXPECT_EQ(x.excess_percent.ci95, 0) << x.name;
  }
  // the passive car is the frontier's own exact passive point
  const auto p = pa.place(a.controllers[0]);
  EXPECT_NEAR(p.rms.aw_m_s2, paper_frontier().passive.aw_m_s2, 1e-9);
  EXPECT_NEAR(p.rms.travel_rms_m, paper_frontier().passive.travel_rms_m, 1e-12);
}

TEST(Placement, TheSimulatedEstimateOfALinearLoopAgreesWithItsExactValue) {
  // skyhook 3000 behind a 0.1 ms first-order lag: a linear loop, but not an exact ideal
  // actuator, so it is simulated; the lag is 1/10 of the period and moves the exact value little
  const std::string sky =
      "[[controllers]]\nname = \"sky\"\nkind = \"skyhook\"\n"
      "sky_damping_N_s_per_m = 3000\n";
  const scenario::Scenario lagged = scenario::read_scenario(
      write_scenario("lag", 11, 20, sky, "kind = \"ideal\"\ntime_constant_s = 1e-4\n"));
  const scenario::Scenario ideal = scenario::read_scenario(write_scenario("nolag", 11, 20, sky));
  const auto sim = analysis::Placement(lagged, paper_frontier()).place(lagged.controllers[0]);
  const auto exact = analysis::Placement(ideal, paper_frontier()).place(ideal.controllers[0]);
  ASSERT_EQ(sim.method, "simulated");
  ASSERT_EQ(exact.method, "exact");
  // the travel: the exact value inside the interval (with the lag's own small effect)
  EXPECT_NEAR(sim.travel.mean, exact.travel.mean, sim.travel.ci95 + 0.002 * exact.travel.mean);
  // a_w: from each period's mean acceleration, as the exact placement averages the continuous
  // signal over the period (docs/frontier.md), so the exact value is inside the interval too,
  // with the lag's own small effect (one reading per period, as before, read 0.35-0.6% low)
  EXPECT_NEAR(sim.aw.mean, exact.aw.mean, sim.aw.ci95 + 0.004 * exact.aw.mean);
  std::printf(
      "skyhook 3000: simulated a_w %.4f +/- %.4f, travel %.3f +/- %.3f mm; exact %.4f, "
      "%.3f mm\n",
      sim.aw.mean, sim.aw.ci95, sim.travel.mean * 1e3, sim.travel.ci95 * 1e3, exact.aw.mean,
      exact.travel.mean * 1e3);
}

TEST(Placement, SimulatedIntervalsCoverTheLongRunValueInASeedStudy) {
  const scenario::Scenario ref_s = scenario::read_scenario(write_scenario("ref", 5, 20, kLimited));
  analysis::PlacementOptions many;
  many.min_seeds = many.max_seeds = 300;
  const auto ref = analysis::Placement(ref_s, paper_frontier(), many).place(ref_s.controllers[0]);
  ASSERT_EQ(ref.method, "simulated");
  ASSERT_TRUE(std::isfinite(ref.aw_excess_percent));
  std::size_t covered_excess = 0, covered_aw = 0, covered_travel = 0, narrower = 0;
  for (int i = 0; i < 20; ++i) {
    const scenario::Scenario s =
        scenario::read_scenario(write_scenario("s" + std::to_string(i), 100 + i, 20, kLimited));
    analysis::PlacementOptions o;
    o.precision_pp = 5;  // fewer samples than the default 3 points: a quicker test
    const auto p = analysis::Placement(s, paper_frontier(), o).place(s.controllers[0]);
    ASSERT_EQ(p.method, "simulated");
    EXPECT_GE(p.seeds, 8u);
    EXPECT_LE(p.excess_percent.ci95, 5.0) << i;  // the precision asked, met
    covered_excess +=
        std::abs(p.aw_excess_percent - ref.aw_excess_percent) <= p.excess_percent.ci95;
    covered_aw += std::abs(p.aw.mean - ref.aw.mean) <= p.aw.ci95;
    covered_travel += std::abs(p.travel.mean - ref.travel.mean) <= p.travel.ci95;
    narrower += p.excess_percent.ci95 < p.excess_ci95_plain;
    std::printf(
        "seed study %2d: excess %.2f +/- %.2f (plain +/- %.2f), %zu samples; long run %.2f\n", i,
        p.aw_excess_percent, p.excess_percent.ci95, p.excess_ci95_plain, p.seeds,
        ref.aw_excess_percent);
  }
  // the bar for the excess: 90% of 20; a_w's and travel's own intervals at 85% (with a
  // true coverage of 95%, 16 or fewer of 20 happen 1.6% of the time; 17, 7.5%)
  EXPECT_GE(covered_excess, 18u);
  EXPECT_GE(covered_aw, 17u);
  EXPECT_GE(covered_travel, 17u);
  EXPECT_GE(narrower, 18u);  // the control variate pays
}

}  // namespace
