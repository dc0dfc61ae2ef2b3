// What a fuzzy controller can read (control/controller.hpp, Signal and InputReader), held to the
// fuzzy-control issue: inputs a car has, and estimates built from its accelerometers.
// - A first-order Sugeno FIS of one rule, u = -3000 v1, on the input body_velocity is skyhook
//   3000 N s/m bit for bit over a whole run: a FIS can hold a linear state-feedback law exactly.
// - The velocity estimate is a / (s + w) discretised by Tustin: on a sine its amplitude and phase
//   are the analogue filter's (to the discretisation's warping), and on a road it tracks the
//   body's velocity above its high pass.
// - The scenario reads every signal's name and refuses a high pass that is not a positive
//   frequency, at its key.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include <unistd.h>

#include "ridelab/control/controller.hpp"
#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/metrics/iso2631.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "support/paths.hpp"

namespace ridelab {
namespace {

std::filesystem::path dir() {
  const auto d = std::filesystem::temp_directory_path() /
                 ("ridelab-fuzzy-inputs-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// u = gain * input, one rule whose premise holds everywhere on the input's range
std::string linear_fis(double gain) {
  char text[900];
  std::snprintf(text, sizeof text,
                "[System]\nName='linear'\nType='sugeno'\nVersion=2.0\nNumInputs=1\nNumOutputs=1\n"
                "NumRules=1\nAndMethod='prod'\nOrMethod='probor'\nImpMethod='prod'\n"
                "AggMethod='sum'\nDefuzzMethod='wtaver'\n\n[Input1]\nName='v'\nRange=[-10 10]\n"
                "NumMFs=1\nMF1='all':'trapmf',[-11 -10 10 11]\n\n[Output1]\nName='u'\n"
                "Range=[-100000 100000]\nNumMFs=1\nMF1='law':'linear',[%.17g 0]\n\n[Rules]\n"
                "1, 1 (1) : 1\n",
                gain);
  return text;
}

std::string scenario(const std::string& controllers, double duration_s = 20) {
  std::ofstream(dir() / "linear.fis") << linear_fis(-3000);
  const auto path = dir() / "s.toml";
  std::ofstream(path) << "name = \"inputs\"\n[simulation]\nduration_s = " << duration_s
                      << "\nstep_s = 1e-4\ncontroller_rate_hz = 1000\n"
                         "[road]\nkind = \"iso8608\"\nclass = \"C\"\nspeed_km_h = 72\nseed = 3\n"
                         "[actuator]\nkind = \"ideal\"\n"
                      << controllers;
  return path.string();
}

TEST(FuzzyInputs, AOneRuleSugenoFisIsSkyhookBitForBit) {
  // the shipped example, as a user runs it: skyhook-3000 and fis-body-velocity
  const scenario::Scenario s =
      scenario::read_scenario(test::source_path("data/control/skyhook-as-fis.toml"));
  ASSERT_EQ(s.controllers[0].name, "skyhook-3000");
  ASSERT_EQ(s.controllers[1].name, "fis-body-velocity");
  const auto sky = evaluation::evaluate(s, s.controllers[0]);
  const auto fis = evaluation::evaluate(s, s.controllers[1]);
  ASSERT_GT(sky.trace.size(), 10000u);
  EXPECT_EQ(sky.trace["force_N"], fis.trace["force_N"]);
  EXPECT_EQ(sky.ride.body.aw, fis.ride.body.aw);
  // and the FIS written here, to the same bits
  const scenario::Scenario t = scenario::read_scenario(
      scenario("[[controllers]]\nname = \"fis\"\nkind = \"fuzzy\"\nfis = \"linear.fis\"\n"
               "inputs = [\"body_velocity\"]\n",
               30));
  EXPECT_EQ(evaluation::evaluate(t, t.controllers[0]).trace["force_N"], fis.trace["force_N"]);
}

TEST(FuzzyInputs, TheVelocityEstimateIsItsAnalogueFilterOnASine) {
  control::FuzzyMapping map;
  map.inputs = {control::Signal::body_velocity_estimate, control::Signal::wheel_velocity_estimate};
  map.input_scale = {1, 2};
  map.velocity_highpass_hz = 0.2;
  control::InputReader reader(map);
  const double dt = 1e-3, f = 2, w = 2 * std::numbers::pi * f, wc = 2 * std::numbers::pi * 0.2;
  double out[2];
  // a = cos(w t): v^ -> Re[H(jw) e^{jwt}] with H = 1 / (jw + wc), after the transient
  const std::complex<double> H = 1.0 / std::complex<double>(wc, w);
  double worst = 0;
  for (int k = 0; k <= 60000; ++k) {
    const double t = k * dt;
    control::Measurement m;
    m.body_acceleration_m_per_s2 = std::cos(w * t);
    m.wheel_acceleration_m_per_s2 = std::cos(w * t);
    reader.read(m, dt, out);
    if (k == 0) {
      EXPECT_EQ(out[0], 0);  // from rest
      EXPECT_EQ(out[1], 0);
    }
    EXPECT_EQ(out[1], 2 * out[0]);  // the scale, and one filter per accelerometer
    if (t > 40) {
      const double exact = std::real(H * std::exp(std::complex<double>(0, w * t)));
      worst = std::max(worst, std::fabs(out[0] - exact) / std::abs(H));
    }
  }
  std::printf("[ measured ] Tustin v^ of a 2 Hz sine at 1 kHz: worst %.2e of the amplitude\n",
              worst);
  EXPECT_LT(worst, 1e-4);
  reader.reset();
  control::Measurement m;
  m.body_acceleration_m_per_s2 = 5;
  reader.read(m, dt, out);
  EXPECT_EQ(out[0], 0);  // reset: from rest again
}

TEST(FuzzyInputs, TheEstimateTracksTheBodyVelocityOnARoad) {
  // a fuzzy controller that asks nothing (a FIS of gain 0) reads both, on the passive car
  const scenario::Scenario s = scenario::read_scenario(
      scenario("[[controllers]]\nname = \"passive\"\nkind = \"passive\"\n", 60));
  const auto run = evaluation::evaluate(s, s.controllers[0]);
  control::FuzzyMapping map;
  map.inputs = {control::Signal::body_velocity_estimate, control::Signal::body_velocity};
  map.input_scale = {1, 1};
  control::InputReader reader(map);
  const auto& a = run.trace["body_accel_m_s2"];
  const auto& v = run.trace["body_velocity_m_s"];
  std::vector<double> err, truth;
  double out[2];
  for (std::size_t k = 0; k < a.size(); ++k) {
    control::Measurement m;
    m.body_acceleration_m_per_s2 = a[k];
    m.body_velocity_m_per_s = v[k];
    reader.read(m, 1e-3, out);
    if (k >= 20000) {  // after the estimate's own transient (1 / wc = 0.8 s) and the car's
      err.push_back(out[0] - out[1]);
      truth.push_back(out[1]);
    }
  }
  const double share = metrics::rms(err) / metrics::rms(truth);
  std::printf(
      "[ measured ] body velocity estimate (0.2 Hz high pass), ISO C 72 km/h: RMS error "
      "%.3f of the RMS velocity %.4f m/s\n",
      share, metrics::rms(truth));
  // the road's own content below a few tenths of a hertz is what the high pass takes out
  EXPECT_LT(share, 0.25);
}

TEST(FuzzyInputs, TheScenarioNamesEverySignalAndChecksTheHighPass) {
  std::ifstream doc(test::source_path("docs/fuzzy-control.md"));
  const std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
  for (const control::SignalDescription& d : control::fuzzy_signals()) {
    EXPECT_EQ(control::signal_from_string(d.name), d.signal);
    EXPECT_EQ(&control::describe(d.signal), &d);
    EXPECT_NE(text.find("| `" + std::string(d.name) + "` |"), std::string::npos)
        << d.name << " is not in docs/fuzzy-control.md's table of inputs";
  }
  const std::string fuzzy =
      "[[controllers]]\nname = \"fis\"\nkind = \"fuzzy\"\nfis = \"linear.fis\"\n"
      "inputs = [\"wheel_velocity_estimate\"]\n";
  const scenario::Scenario s = scenario::read_scenario(scenario(fuzzy));
  const auto* f = std::get_if<scenario::FuzzySpec>(&s.controllers[0].params);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->mapping.velocity_highpass_hz, 0.2);
  for (const char* bad : {"0", "-1", "1e9", "150"}) {  // 150: above a tenth of 1 kHz
    try {
      (void)scenario::read_scenario(scenario(fuzzy + "velocity_highpass_hz = " + bad + "\n"));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const scenario::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("velocity_highpass_hz"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ridelab
