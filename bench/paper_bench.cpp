// Benchmarks on the paper's FIS and simulation. Peers are measured in the same run; compare
// ratios, not absolute times (bench/compare prints them).
#include <benchmark/benchmark.h>

#include "paper_inputs.hpp"

#include <filesystem>
#include <random>

#include "ridelab/control/controller.hpp"
#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/report/paper.hpp"
#include "ridelab/report/study.hpp"
#include "ridelab/scenario/physical_fis.hpp"
#include "ridelab/scenario/run.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/sweep/sweep.hpp"

namespace {

using namespace ridelab;

const std::vector<std::array<double, 3>>& inputs() {
  return bench::paper_inputs();
}

std::string paper_fis() {
  return std::string(RIDELAB_SOURCE_DIR) + "/data/paper.fis";
}

void run_engine(benchmark::State& state, fuzzy::DefuzzMode mode) {
  const fuzzy::Engine engine(fuzzy::read_fis_file(paper_fis()),
                             {mode, 101, fuzzy::InputPolicy::clamp});
  fuzzy::Workspace ws = engine.make_workspace();
  const auto& in = inputs();
  double out[1];
  std::size_t i = 0;
  for (auto _ : state) {
    engine.evaluate(in[i], out, ws);
    benchmark::DoNotOptimize(out[0]);
    if (++i == in.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PaperFis_Sampled101(benchmark::State& s) {
  run_engine(s, fuzzy::DefuzzMode::sampled);
}
void BM_PaperFis_Exact(benchmark::State& s) {
  run_engine(s, fuzzy::DefuzzMode::exact);
}
BENCHMARK(BM_PaperFis_Sampled101);
BENCHMARK(BM_PaperFis_Exact);

// One whole 5 s simulation of the paper (RK4 0.1 ms, 1 kHz, sampled centroid) with the
// controller of the given kind.
void run_paper_sim(benchmark::State& state, scenario::ControllerKind kind,
                   sim::Solver solver = sim::Solver::rk4) {
  auto sc = scenario::read_scenario(std::string(RIDELAB_SOURCE_DIR) + "/data/paper.toml");
  sc.sim.solver = solver;
  const auto plant = model::make_plant(sc.vehicle);
  const scenario::ControllerSpec* spec = nullptr;
  for (const auto& c : sc.controllers)
    if (c.kind() == kind) spec = &c;
  auto controller = scenario::make_controller(*spec);
  control::Controller* one[] = {controller.get()};
  sim::Trace tr;  // reused, as a sweep or a tuner does
  for (auto _ : state) {
    sim::simulate_into(tr, *plant, {&sc.road, sc.road_speed_m_per_s}, one, sc.actuator, sc.sim);
    benchmark::DoNotOptimize(tr["deflection_m"].back());
  }
}
void BM_PaperFuzzySim5s(benchmark::State& s) {
  run_paper_sim(s, scenario::ControllerKind::fuzzy);
}
// The same run without a controller: the cost of the plant, road and recording alone.
void BM_PaperPassiveSim5s(benchmark::State& s) {
  run_paper_sim(s, scenario::ControllerKind::passive);
}
// The same with the exact discretisation (solver = "exact"): one matrix-vector product per
// controller period instead of ten RK4 steps.
void BM_PaperFuzzySim5s_Exact(benchmark::State& s) {
  run_paper_sim(s, scenario::ControllerKind::fuzzy, sim::Solver::exact);
}
BENCHMARK(BM_PaperFuzzySim5s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperFuzzySim5s_Exact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperPassiveSim5s)->Unit(benchmark::kMillisecond);

// One second (1000 control steps) of data/control/mpc-saturated.toml (1500 N, 10 ms lag) with
// the named controller: the MPC's QP at every step against the clipped LQR's product, in the
// same run (bench/compare prints the MPC's cost per step against the 1 ms period).
void run_control_1s(benchmark::State& state, const char* name) {
  auto sc =
      scenario::read_scenario(std::string(RIDELAB_SOURCE_DIR) + "/data/control/mpc-saturated.toml");
  sc.sim.duration_s = 1.0;
  scenario::SystemRun run = scenario::prepare_run(sc, *scenario::find_controller(sc, name));
  sim::Trace tr;
  for (auto _ : state) {
    for (auto& c : run.controllers)
      c->reset();
    run.simulate_into(tr, sc);
    benchmark::DoNotOptimize(tr["force_N"].back());
  }
  state.SetItemsProcessed(state.iterations() * 1000);  // control steps
}
void BM_ControlSaturated1s_Lqr(benchmark::State& s) {
  run_control_1s(s, "lqr-wk");
}
void BM_ControlSaturated1s_Mpc(benchmark::State& s) {
  run_control_1s(s, "mpc-wk");
}
BENCHMARK(BM_ControlSaturated1s_Lqr)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ControlSaturated1s_Mpc)->Unit(benchmark::kMillisecond);

// `ridelab reproduce --no-figures` without the process: the three paper runs, the tables,
// the comparison with the paper and the result files (traces included), written atomically.
void BM_PaperReproduceNoFigures(benchmark::State& state) {
  const std::string dir = std::filesystem::temp_directory_path() / "ridelab-bench-reproduce";
  for (auto _ : state) {
    const auto sc = scenario::read_scenario(std::string(RIDELAB_SOURCE_DIR) + "/data/paper.toml");
    const auto r = report::run_study(sc);
    const auto rows = report::compare_with_paper(r);
    report::write_results(r, &rows, dir, false);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_PaperReproduceNoFigures)->Unit(benchmark::kMillisecond);

// A sweep of the paper's scenario: 24 cases (PID gain x body mass), three controllers each,
// on 1 and 2 threads (real time: bench/compare prints the speed-up).
void BM_PaperSweep(benchmark::State& state) {
  const std::vector<sweep::Axis> axes = {
      sweep::parse_axis("controllers.pid.kp=600,900,1200,1800,2400,3600"),
      sweep::parse_axis("vehicle.body_mass_kg=400,450,500,550")};
  const auto cases = sweep::expand(std::string(RIDELAB_SOURCE_DIR) + "/data/paper.toml", axes);
  for (auto _ : state) {
    auto r = sweep::run(cases, axes, static_cast<std::size_t>(state.range(0)));
    benchmark::DoNotOptimize(r.rows.size());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cases.size()));
}
BENCHMARK(BM_PaperSweep)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

#ifdef RIDELAB_HAVE_FUZZYLITE
double fuzzylite_paper_eval(const std::string& fis, const std::array<double, 3>& in);
void BM_PaperFis_Fuzzylite(benchmark::State& state) {
  const auto& in = inputs();
  std::size_t i = 0;
  fuzzylite_paper_eval(paper_fis(), in[0]);  // load once
  for (auto _ : state) {
    benchmark::DoNotOptimize(fuzzylite_paper_eval(paper_fis(), in[i]));
    if (++i == in.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperFis_Fuzzylite);
#endif

BENCHMARK_MAIN();
