#pragma once
// The paper FIS's benchmark inputs: 2500 random in-range rows, the same for every benchmark
// (paper_bench.cpp, codegen_bench.cpp), so that their timings compare.
#include <array>
#include <random>
#include <vector>

namespace ridelab::bench {

inline const std::vector<std::array<double, 3>>& paper_inputs() {
  static const auto v = [] {
    std::mt19937 rng(2500);
    std::uniform_real_distribution<double> x(-1, 1), a(-0.1, 0.1);
    std::vector<std::array<double, 3>> r(2500);
    for (auto& row : r)
      row = {x(rng), x(rng), a(rng)};
    return r;
  }();
  return v;
}

}  // namespace ridelab::bench
