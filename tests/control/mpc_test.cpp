// The MPC reference (kind = "mpc", control/mpc.hpp), held to the fuzzy-control issue: a
// constrained reference, with box constraints on the force and its rate and the semi-active
// damper's range, solved at the controller rate.
// - Without a limit to meet it is the LQR of the same weights, to the horizon's truncation.
// - It asks only for what the actuator can give: within a saturation at every sample, within a
//   damper's range at the sample's relative velocity.
// - The scenario reads horizon and refuses a bad one at its key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/scenario.hpp"

namespace ridelab {
namespace {

namespace fs = std::filesystem;

std::string write_scenario(const std::string& file, const std::string& actuator,
                           const std::string& more = "", double duration_s = 10) {
  const auto d = fs::temp_directory_path() / ("ridelab-mpc-" + std::to_string(::getpid()));
  fs::create_directories(d);
  const auto path = d / file;
  std::ofstream(path) << "name = \"mpc\"\n[simulation]\nduration_s = " << duration_s
                      << "\nstep_s = 1e-4\ncontroller_rate_hz = 1000\n"
                         "[road]\nkind = \"iso8608\"\nclass = \"C\"\nspeed_km_h = 72\nseed = 3\n"
                         "[actuator]\n"
                      << actuator
                      << "[[controllers]]\nname = \"lqr-wk\"\nkind = \"lqr\"\nweighting = \"wk\"\n"
                         "[[controllers]]\nname = \"mpc-wk\"\nkind = \"mpc\"\nweighting = \"wk\"\n"
                      << more;
  return path.string();
}

double metric(const evaluation::Evaluation& e, const std::string& name) {
  for (const auto& [n, v] : e.values())
    if (n == name) return v;
  ADD_FAILURE() << "no metric " << name;
  return std::nan("");
}

TEST(Mpc, UnconstrainedIsTheLqr) {
  const scenario::Scenario s =
      scenario::read_scenario(write_scenario("ideal.toml", "kind = \"ideal\"\n"));
  const auto lqr = evaluation::evaluate(s, *scenario::find_controller(s, "lqr-wk"));
  const auto mpc = evaluation::evaluate(s, *scenario::find_controller(s, "mpc-wk"));
  const double aw_lqr = metric(lqr, "iso2631_aw_m_s2"), aw_mpc = metric(mpc, "iso2631_aw_m_s2");
  EXPECT_NEAR(aw_mpc / aw_lqr, 1, 0.02) << aw_mpc << " against " << aw_lqr;
  EXPECT_NEAR(metric(mpc, "travel_rms_m") / metric(lqr, "travel_rms_m"), 1, 0.02);
  EXPECT_NEAR(metric(mpc, "force_rms_N") / metric(lqr, "force_rms_N"), 1, 0.03);
}

TEST(Mpc, AsksOnlyForWhatTheActuatorGives) {
  {
    const scenario::Scenario s = scenario::read_scenario(
        write_scenario("sat.toml", "kind = \"ideal\"\nmax_force_N = 300\n", "", 4));
    const auto mpc = evaluation::evaluate(s, *scenario::find_controller(s, "mpc-wk"));
    const auto& demand = mpc.trace["demand_N"];
    double peak = 0;
    for (double d : demand)
      peak = std::max(peak, std::fabs(d));
    EXPECT_LE(peak, 300 * (1 + 1e-12));
    EXPECT_GT(peak, 299);  // the limit is met: the unconstrained law asks for more
  }
  {
    const scenario::Scenario s = scenario::read_scenario(write_scenario(
        "semi.toml",
        "kind = \"semi_active\"\ndamping_min_N_s_per_m = 300\ndamping_max_N_s_per_m = 4000\n", "",
        4));
    const auto mpc = evaluation::evaluate(s, *scenario::find_controller(s, "mpc-wk"));
    const auto& demand = mpc.trace["demand_N"];
    const auto& v = mpc.trace["velocity_m_s"];
    std::size_t within = 0;
    for (std::size_t k = 0; k < demand.size(); ++k) {
      const double lo = std::min(-300 * v[k], -4000 * v[k]),
                   hi = std::max(-300 * v[k], -4000 * v[k]);
      within += demand[k] >= lo - 1e-9 * (1 + std::fabs(lo)) &&
                demand[k] <= hi + 1e-9 * (1 + std::fabs(hi));
    }
    EXPECT_EQ(within, demand.size());
  }
}

// An actuator whose limits it does not plan with (an MR damper, a piezo stack) is refused at
// the controller's kind, not planned for as if it had none.
TEST(Mpc, AnActuatorItDoesNotModelIsRefused) {
  try {
    (void)scenario::read_scenario(write_scenario("mr.toml", "kind = \"mr_damper\"\n"));
    ADD_FAILURE() << "accepted";
  } catch (const scenario::ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("controllers[1].kind: controller 'mpc-wk': an mpc controller plans with"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("[actuator] is a mr_damper"), std::string::npos) << m;
  }
}

TEST(Mpc, HorizonIsReadAndABadOneRefusedAtItsKey) {
  for (const char* bad : {"0", "201", "2.5"}) {
    try {
      (void)scenario::read_scenario(
          write_scenario("bad.toml", "kind = \"ideal\"\n", std::string("horizon = ") + bad + "\n"));
      ADD_FAILURE() << bad << " accepted";
    } catch (const scenario::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("controllers[1].horizon: "), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace ridelab
