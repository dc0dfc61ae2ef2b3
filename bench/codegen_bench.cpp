// The generated C (`ridelab fis codegen`, built into this benchmark by bench/CMakeLists.txt) on
// the paper's FIS, beside the engine it was generated from (exact and sampled) and fuzzylite:
// the same 2500 inputs as paper_bench.cpp, in the same run. Compare ratios (docs/codegen.md).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "paper_double.h"
#include "paper_double_exact.h"
#include "paper_float.h"
#include "paper_inputs.hpp"
#include "paper_q15.h"
#include "paper_q31.h"
#include "paper_table_float.h"
#include "paper_table_q15.h"

namespace {

const std::vector<std::array<double, 3>>& inputs() {
  return ridelab::bench::paper_inputs();
}

// the inputs as float
const std::vector<std::array<float, 3>>& float_inputs() {
  static const auto f = [] {
    std::vector<std::array<float, 3>> r;
    for (const auto& row : inputs())
      r.push_back(
          {static_cast<float>(row[0]), static_cast<float>(row[1]), static_cast<float>(row[2])});
    return r;
  }();
  return f;
}

// the code of x on [lo, hi]: CODE_MIN at lo, CODE_MAX at hi (the header's format)
template <class T>
T code(double x, double lo, double hi, double cmin, double cmax) {
  return static_cast<T>(std::llround(cmin + (x - lo) / (hi - lo) * (cmax - cmin)));
}

template <class T>
std::vector<std::array<T, 3>> coded(double cmin, double cmax) {
  std::vector<std::array<T, 3>> c;
  for (const auto& row : inputs())
    c.push_back({code<T>(row[0], -1, 1, cmin, cmax), code<T>(row[1], -1, 1, cmin, cmax),
                 code<T>(row[2], -0.1, 0.1, cmin, cmax)});
  return c;
}

template <class T, class F>
void run(benchmark::State& state, const std::vector<std::array<T, 3>>& in, F eval) {
  T out[1];
  std::size_t i = 0;
  for (auto _ : state) {
    eval(in[i].data(), out);
    benchmark::DoNotOptimize(out[0]);
    if (++i == in.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_PaperC_Double(benchmark::State& s) {
  run(s, inputs(), paper_double_evaluate);
}
void BM_PaperC_DoubleExact(benchmark::State& s) {
  run(s, inputs(), paper_double_exact_evaluate);
}
void BM_PaperC_Float(benchmark::State& s) {
  run(s, float_inputs(), paper_float_evaluate);
}
void BM_PaperC_Q15(benchmark::State& s) {
  run(s, coded<std::int16_t>(-32768, 32767), paper_q15_evaluate);
}
void BM_PaperC_Q31(benchmark::State& s) {
  run(s, coded<std::int32_t>(-2147483648.0, 2147483647.0), paper_q31_evaluate);
}
void BM_PaperC_TableQ15(benchmark::State& s) {
  run(s, coded<std::int16_t>(-32768, 32767), paper_table_q15_evaluate);
}
void BM_PaperC_TableFloat(benchmark::State& s) {
  run(s, float_inputs(), paper_table_float_evaluate);
}
BENCHMARK(BM_PaperC_Double);
BENCHMARK(BM_PaperC_DoubleExact);
BENCHMARK(BM_PaperC_Float);
BENCHMARK(BM_PaperC_Q15);
BENCHMARK(BM_PaperC_Q31);
BENCHMARK(BM_PaperC_TableQ15);
BENCHMARK(BM_PaperC_TableFloat);

}  // namespace
