// How the engine's cost grows with the number of rules, inputs and sample points: generated
// Mamdani systems (5 evenly spaced triangles per input on [-1, 1], 9 on the output, min/max,
// centroid), rules drawn at random (seeded) with distinct antecedent combinations.
// docs/performance.md tabulates BM_GrowthSampled and BM_GrowthExact.
#include <benchmark/benchmark.h>

#include <random>
#include <set>
#include <utility>

#include "ridelab/fuzzy/engine.hpp"

namespace {

using namespace ridelab::fuzzy;

Variable evenly_spaced(const std::string& name, std::size_t n) {
  Variable v{name, -1.0, 1.0, {}};
  const double step = 2.0 / static_cast<double>(n - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double c = -1.0 + step * static_cast<double>(k);
    v.terms.push_back(Term{"T" + std::to_string(k), Shape::trimf, {c - step, c, c + step}});
  }
  return v;
}

Fis generated(std::size_t inputs, std::size_t rules) {
  FisSpec s;
  s.name = "growth";
  for (std::size_t i = 0; i < inputs; ++i)
    s.inputs.push_back(evenly_spaced("in" + std::to_string(i), 5));
  s.outputs.push_back(evenly_spaced("out", 9));
  std::mt19937 rng(static_cast<unsigned>(1000 * inputs + rules));
  std::uniform_int_distribution<int> term(0, 4), out(0, 8);
  std::set<std::vector<int>> seen;
  while (s.rules.size() < rules) {
    std::vector<int> key;
    Rule r;
    for (std::size_t i = 0; i < inputs; ++i) {
      key.push_back(term(rng));
      r.antecedents.push_back(Clause{key.back(), false, 0});
    }
    if (!seen.insert(key).second) continue;
    r.consequents.push_back(Clause{out(rng), false, 0});
    s.rules.push_back(r);
  }
  return Fis(std::move(s));
}

void run(benchmark::State& state, DefuzzMode mode) {
  const auto inputs = static_cast<std::size_t>(state.range(0));
  const auto rules = static_cast<std::size_t>(state.range(1));
  const auto points = static_cast<std::size_t>(state.range(2));
  const Engine engine(generated(inputs, rules), {mode, points, InputPolicy::clamp});
  Workspace ws = engine.make_workspace();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> in(1000 * inputs);
  for (double& v : in)
    v = u(rng);
  double out[1];
  std::size_t i = 0;
  for (auto _ : state) {
    engine.evaluate(std::span<const double>(in).subspan(i * inputs, inputs), out, ws);
    benchmark::DoNotOptimize(out[0]);
    if (++i == 1000) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_GrowthSampled(benchmark::State& s) {
  run(s, DefuzzMode::sampled);
}
void BM_GrowthExact(benchmark::State& s) {
  run(s, DefuzzMode::exact);
}
// 5^2 = 25 distinct rules at most for 2 inputs, 125 for 3, 625 for 4
void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"inputs", "rules", "points"});
  for (const auto& [inputs, rules] :
       {std::pair{2, 25}, {3, 25}, {3, 50}, {3, 125}, {4, 50}, {4, 200}, {4, 625}})
    b->Args({inputs, rules, 101});
}
BENCHMARK(BM_GrowthSampled)->Apply(sizes)->Args({3, 50, 1001})->Args({3, 50, 10001});
BENCHMARK(BM_GrowthExact)->Apply(sizes);

}  // namespace
