// A FIS that reproduces an LQR (ridelab fis from-lqr, scenario key states_from), held to the
// fuzzy-control issue: "a FIS that reproduces a given LQR gain exactly (one rule, tested bit
// for bit against kind = "lqr")".
// - On a random road and on a bump far beyond the variables' ranges, the fuzzy controller on the
//   LQR's design states gives the LQR's trace bit for bit, with the full state and its Wk filter
//   and with the LQG's Kalman estimate.
// - The FIS is the law: one rule, -K's row as its consequent, each input's range from the exact
//   closed loop's RMS.
// - The scenario refuses a states_from that names no lqr controller above, and a FIS whose inputs
//   do not match, at their keys; from-lqr refuses a vehicle with two actuators.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "ridelab/control/lqr.hpp"
#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/scenario/lqr_fis.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"
#include "support/run.hpp"

namespace ridelab {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  const auto d = fs::temp_directory_path() / ("ridelab-lqr-fis-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

const char* kLqrs =
    "[[controllers]]\nname = \"lqr-wk\"\nkind = \"lqr\"\nweighting = \"wk\"\nq_accel = 1\n"
    "q_travel = 500\nr_force = 2e-8\n"
    "[[controllers]]\nname = \"lqg-wk\"\nkind = \"lqr\"\nweighting = \"wk\"\n"
    "measure = \"estimated\"\nq_accel = 1\nq_travel = 500\nr_force = 2e-8\n";

std::string write_scenario(const std::string& file, const std::string& road,
                           const std::string& more) {
  const auto path = dir() / file;
  std::ofstream(path) << "name = \"lqr-fis\"\n[simulation]\nduration_s = 3\nstep_s = 1e-4\n"
                         "controller_rate_hz = 1000\n[road]\n"
                      << road << "[actuator]\nkind = \"ideal\"\n"
                      << kLqrs << more;
  return path.string();
}

const char* kRandom = "kind = \"iso8608\"\nclass = \"C\"\nspeed_km_h = 72\nseed = 5\n";
// 0.1 m over 1 m at 10 m/s: travel and states far beyond a class C road's +-6 RMS
const char* kBump = "kind = \"bump\"\nheight_m = 0.1\nlength_m = 1\nstart_m = 1\n";

std::string fuzzy_on(const std::string& name, const std::string& lqr, const std::string& fis) {
  return "[[controllers]]\nname = \"" + name + "\"\nkind = \"fuzzy\"\nfis = \"" + fis +
         "\"\nstates_from = \"" + lqr + "\"\nout_of_range = \"as-is\"\n";
}

// Every column of two traces, bit for bit.
void expect_same_bits(const sim::Trace& a, const sim::Trace& b, const std::string& what) {
  ASSERT_EQ(a.column_count(), b.column_count()) << what;
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t c = 0; c < a.column_count(); ++c) {
    const auto& u = a.column(c);
    const auto& v = b.column(c);
    EXPECT_EQ(std::memcmp(u.data(), v.data(), u.size() * sizeof(double)), 0)
        << what << ": column " << a.info(c).name;
  }
}

TEST(LqrFis, TheFuzzyControllerOnTheDesignStatesIsTheLqrBitForBit) {
  for (const char* road : {kRandom, kBump}) {
    SCOPED_TRACE(road);
    const scenario::Scenario base = scenario::read_scenario(write_scenario("base.toml", road, ""));
    for (const char* lqr : {"lqr-wk", "lqg-wk"}) {
      const std::string fis = std::string(lqr) + ".fis";
      fuzzy::write_fis_file(scenario::lqr_as_fis(base, lqr, 6), (dir() / fis).string());
      const scenario::Scenario s =
          scenario::read_scenario(write_scenario("both.toml", road, fuzzy_on("twin", lqr, fis)));
      const evaluation::Evaluation of_lqr =
          evaluation::evaluate(s, *scenario::find_controller(s, lqr));
      const evaluation::Evaluation of_fis =
          evaluation::evaluate(s, *scenario::find_controller(s, "twin"));
      expect_same_bits(of_lqr.trace, of_fis.trace, lqr);
      // the force acted: not a trivially equal pair of zeros
      double peak = 0;
      for (double u : of_fis.trace["force_N"])
        peak = std::max(peak, std::fabs(u));
      EXPECT_GT(peak, 100) << lqr;
    }
  }
}

TEST(LqrFis, TheFisIsOneRuleWithTheGainAsItsConsequent) {
  const scenario::Scenario s = scenario::read_scenario(write_scenario("base.toml", kRandom, ""));
  const fuzzy::Fis f = scenario::lqr_as_fis(s, "lqr-wk", 6);
  ASSERT_EQ(f.rules().size(), 1u);
  ASSERT_EQ(f.outputs().size(), 1u);
  // the quarter car's 4 states (relative to the road) and the Wk filter's 8
  ASSERT_EQ(f.inputs().size(), 12u);
  EXPECT_EQ(f.inputs()[4].name, "wk_1");
  const scenario::ControllerSpec& c = *scenario::find_controller(s, "lqr-wk");
  const auto plant = model::make_plant(s.vehicle);
  const auto law =
      control::design_lqr(dynamic_cast<const model::MechanicalPlant&>(*plant),
                          std::get<scenario::LqrSpec>(c.params).design, 1000,
                          scenario::design_road_intensity(s.road, s.road_speed_m_per_s));
  const auto& k = f.outputs()[0].terms[0].params;
  ASSERT_EQ(k.size(), 13u);
  for (std::size_t j = 0; j < 12; ++j)
    EXPECT_EQ(k[j], -law->K(0, static_cast<Eigen::Index>(j))) << j;
  EXPECT_EQ(k[12], 0.0);
  // the ranges: 6 RMS of each state in the exact closed loop
  const auto rms = control::h2::closed_loop_rms(
      law->design, law->K, scenario::design_road_intensity(s.road, s.road_speed_m_per_s));
  for (std::size_t j = 0; j < 12; ++j)
    EXPECT_DOUBLE_EQ(f.inputs()[j].max, 6 * rms.state[j]) << j;
  EXPECT_DOUBLE_EQ(f.outputs()[0].max, 6 * rms.force_N[0]);
}

TEST(LqrFis, RefusalsNameTheirKey) {
  fuzzy::write_fis_file(
      scenario::lqr_as_fis(scenario::read_scenario(write_scenario("base.toml", kRandom, "")),
                           "lqr-wk", 6),
      (dir() / "twin.fis").string());
  const struct {
    std::string more, key, message;
  } cases[] = {
      {fuzzy_on("t", "nope", "twin.fis"), "controllers[2].states_from",
       "'nope' is not a controller above this one (the lqr controllers above: lqr-wk, lqg-wk)"},
      {"[[controllers]]\nname = \"p\"\nkind = \"passive\"\n" + fuzzy_on("t", "p", "twin.fis"),
       "controllers[3].states_from", "'p' is not an lqr controller"},
      {fuzzy_on("t", "lqr-wk", "twin.fis") + "inputs = [\"deflection\"]\n", "controllers[2].fis",
       "the FIS has 12 inputs but 1 signal (inputs) and 12 design states"},
      {fuzzy_on("t", "", "twin.fis"), "controllers[2].states_from",
       "expected the name of an lqr controller above this one, got \"\""},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.more);
    try {
      (void)scenario::read_scenario(write_scenario("bad.toml", kRandom, c.more));
      ADD_FAILURE() << "accepted";
    } catch (const scenario::ScenarioError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(c.key + ": "), std::string::npos) << m;
      EXPECT_NE(m.find(c.message), std::string::npos) << m;
    }
  }
  // a half car: two actuators, one FIS for both
  const auto half = test::source_path("data/baselines/halfcar-tied-iso-c-ideal.toml");
  const auto r = test::run("fis from-lqr " + half + " --controller lqr-q500");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the vehicle has 2 actuators"), std::string::npos) << r.err;
}

// The command as a user runs it: the FIS on stdout or into --out, never over a file it did not
// write without --force, and never over the scenario.
TEST(LqrFis, TheCommandWritesTheFisAndKeepsTheUsersFiles) {
  const std::string sc = write_scenario("cli.toml", kRandom, "");
  const auto out = test::run("fis from-lqr " + sc + " --controller lqr-wk");
  ASSERT_EQ(out.code, 0) << out.err;
  EXPECT_EQ(out.out.rfind("[System]\nName='lqr-wk'\nType='sugeno'", 0), 0u) << out.out;
  const fs::path file = dir() / "cli.fis";
  fs::remove(file);
  const auto w = test::run("fis from-lqr " + sc + " --controller lqr-wk --out " + file.string());
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_NE(w.err.find("states_from = \"lqr-wk\""), std::string::npos) << w.err;
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, out.out);
  const auto again =
      test::run("fis from-lqr " + sc + " --controller lqr-wk --out " + file.string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("exists"), std::string::npos) << again.err;
  const auto onto =
      test::run("fis from-lqr " + sc + " --controller lqr-wk --out " + sc + " --force");
  EXPECT_EQ(onto.code, 2);
  EXPECT_NE(onto.err.find("never replaces an input"), std::string::npos) << onto.err;
  const auto bad = test::run("fis from-lqr " + sc + " --controller nope");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--controller 'nope': no controller 'nope'"), std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace ridelab
