// The actuators per controller sample (control/actuator.hpp), each against the exact ideal
// force source measured in the same run: one apply() along a 2.5 Hz, 15 mm sinusoidal motion at
// 1 kHz with a demand of a 6000 N s/m damper. And one whole 5 s run of the paper's car on its
// step with a skyhook controller, on the ideal actuator and through the MR damper, to show what
// the damper's integration costs in a run. Compare ratios, not absolute times.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "ridelab/control/actuator_spec.hpp"
#include "ridelab/control/skyhook.hpp"
#include "ridelab/road/profile.hpp"
#include "ridelab/sim/simulate.hpp"

namespace {

using namespace ridelab;

constexpr std::size_t kSamples = 400;  // one period of the motion at 1 kHz

struct Sample {
  control::Motion motion;
  double demand;
};

const std::vector<Sample>& samples() {
  static const auto v = [] {
    std::vector<Sample> s(kSamples);
    const double w = 2 * std::numbers::pi * 2.5;
    for (std::size_t k = 0; k < kSamples; ++k) {
      const double t = static_cast<double>(k) * 1e-3;
      const double v = 0.015 * w * std::cos(w * t);
      s[k] = {{0.015 * std::sin(w * t), v}, -6000 * v};
    }
    return s;
  }();
  return v;
}

control::ActuatorSpec spec(int kind) {
  switch (kind) {
    case 1:
      return control::ActuatorSpec::semi_active(300, 4000);
    case 2:
    case 3: {  // the stack of data/paper-piezo.toml, without and with its Bouc-Wen hysteresis
      control::PiezoSpec p;
      p.blocked_force_N = 3000;
      p.free_stroke_m = 30e-6;
      p.capacitance_F = 5e-6;
      p.max_voltage_V = 150;
      p.min_voltage_V = -30;
      p.max_current_A = 0.3;
      p.amplification = 300;
      if (kind == 3) {
        p.hysteresis = control::PiezoHysteresis::bouc_wen;
        p.hysteresis_alpha = 0.11;
        p.hysteresis_beta = 0.0084;
        p.hysteresis_gamma = 0.0084;
      }
      return p;
    }
    case 4:
      return control::MrDamperSpec{};
    default:
      return {};
  }
}

// Arg: 0 ideal, 1 semi_active, 2 piezo, 3 piezo with Bouc-Wen, 4 mr_damper
void BM_ActuatorApply(benchmark::State& state) {
  const auto a = control::make_actuator(spec(static_cast<int>(state.range(0))));
  const auto& s = samples();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(a->apply(s[k].demand, s[k].motion, 1e-3));
    if (++k == kSamples) k = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ActuatorApply)->ArgName("kind")->DenseRange(0, 4);

// Arg: 0 ideal, 4 mr_damper
void BM_PaperStepSkyhookRun(benchmark::State& state) {
  const model::QuarterCarParams car;
  const road::Profile step = road::Step{-0.1, 0.0};
  control::Skyhook sky(control::SkyhookGains{2500, 0, 0});
  const control::ActuatorSpec a = spec(static_cast<int>(state.range(0)));
  sim::SimConfig cfg;
  sim::Trace trace;
  for (auto _ : state) {
    sim::simulate_into(trace, car, step, sky, a, cfg);
    benchmark::DoNotOptimize(trace.column(1).data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperStepSkyhookRun)->ArgName("kind")->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
