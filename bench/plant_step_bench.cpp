// One 1 ms controller period of the paper's quarter car: the exact ZOH map (ExactZoh, one
// 4 x 9 multiply) against ten 0.1 ms steps of the matrix RK4 (LinearRk4, and HeldRk4 that the
// simulator uses: the ten composed), measured in the same run; compare the ratio, not the absolute
// times. Both read the road and the force from the same precomputed tables (a 2 Hz sine, 0.01 m),
// so that only the plant step is timed.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "ridelab/model/quarter_car_cargo.hpp"
#include "ridelab/sim/exact_zoh.hpp"
#include "ridelab/sim/linear_rk4.hpp"

namespace {

using namespace ridelab;

constexpr double kPeriod_s = 1e-3;
constexpr int kSubsteps = 10;
constexpr std::size_t kPeriods = 1000;  // the tables cycle after 1 s

// The road at t = k kPeriod_s / (2 kSubsteps): every RK4 stage time, and every period's ends.
const std::vector<model::RoadInput>& road_table() {
  static const auto v = [] {
    std::vector<model::RoadInput> r(kPeriods * 2 * kSubsteps + 1);
    const double w = 2 * std::numbers::pi * 2.0, dt = kPeriod_s / (2 * kSubsteps);
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double t = static_cast<double>(k) * dt;
      r[k] = {0.01 * std::sin(w * t), 0.01 * w * std::cos(w * t)};
    }
    return r;
  }();
  return v;
}

// The force held over each period.
const std::vector<double>& force_table() {
  static const auto v = [] {
    std::vector<double> f(kPeriods);
    for (std::size_t p = 0; p < kPeriods; ++p)
      f[p] = 200.0 * std::sin(0.01 * static_cast<double>(p));
    return f;
  }();
  return v;
}

void BM_ExactZohStep(benchmark::State& state) {
  const auto s = model::state_space(model::quarter_car_model(model::QuarterCarParams{}));
  const sim::ExactZoh zoh(s.A, s.B, s.E, kPeriod_s);
  const auto& road = road_table();
  const auto& force = force_table();
  std::array<double, 4> x{0.01, 0.0, 0.0, 0.0};
  std::size_t p = 0;
  for (auto _ : state) {
    const std::size_t k = p * 2 * kSubsteps;
    zoh.step(x, std::span(&force[p], 1), std::span(&road[k], 1),
             std::span(&road[k + 2 * kSubsteps], 1));
    benchmark::DoNotOptimize(x);
    if (++p == kPeriods) p = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExactZohStep);

void BM_LinearRk4Step10(benchmark::State& state) {
  const auto plant = model::quarter_car_plant(model::QuarterCarParams{});
  const sim::LinearRk4 rk4(*plant, kPeriod_s / kSubsteps);
  const auto& road = road_table();
  const auto& force = force_table();
  double x[4] = {0.01, 0.0, 0.0, 0.0};  // the plant's order: x1, x2, x1', x2'
  std::size_t p = 0;
  for (auto _ : state) {
    const double u[1] = {force[p]};
    for (int q = 0; q < kSubsteps; ++q) {
      const std::size_t k = p * 2 * kSubsteps + 2 * static_cast<std::size_t>(q);
      rk4.step(x, u, {&road[k], &road[k + 1], &road[k + 2]});
    }
    benchmark::DoNotOptimize(x);
    if (++p == kPeriods) p = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LinearRk4Step10);

// The same ten steps in one call (LinearRk4::steps, what the simulator calls per period): the
// state kept in registers between the steps. `rates:0` takes the road's heights only (rates
// all 0, as on the paper's step), whose columns steps() skips.
void BM_LinearRk4Period(benchmark::State& state) {
  const auto plant = model::quarter_car_plant(model::QuarterCarParams{});
  const sim::LinearRk4 rk4(*plant, kPeriod_s / kSubsteps);
  auto road = road_table();
  if (state.range(0) == 0)
    for (auto& r : road)
      r.rate_m_per_s = 0;
  const auto& force = force_table();
  double x[4] = {0.01, 0.0, 0.0, 0.0};
  std::size_t p = 0;
  for (auto _ : state) {
    const double u[1] = {force[p]};
    rk4.steps(x, u, &road[p * 2 * kSubsteps], kSubsteps);
    benchmark::DoNotOptimize(x);
    if (++p == kPeriods) p = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LinearRk4Period)->ArgName("rates")->Arg(1)->Arg(0);

// The same ten steps composed into one map (HeldRk4, what the simulator applies per period
// since 2026-12-25): one product over the force, the 21 road points and the state.
void BM_HeldRk4Period(benchmark::State& state) {
  const auto plant = model::quarter_car_plant(model::QuarterCarParams{});
  const sim::LinearRk4 rk4(*plant, kPeriod_s / kSubsteps);
  const sim::HeldRk4 held(rk4, kSubsteps);
  auto road = road_table();
  if (state.range(0) == 0)
    for (auto& r : road)
      r.rate_m_per_s = 0;
  const auto& force = force_table();
  double x[4] = {0.01, 0.0, 0.0, 0.0};
  std::size_t p = 0;
  for (auto _ : state) {
    const double u[1] = {force[p]};
    held.apply(x, u, &road[p * 2 * kSubsteps]);
    benchmark::DoNotOptimize(x);
    if (++p == kPeriods) p = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeldRk4Period)->ArgName("rates")->Arg(1)->Arg(0);

}  // namespace
