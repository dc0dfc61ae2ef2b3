#include "ridelab/codegen/measure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>

#include "ridelab/codegen/data.hpp"
#include "ridelab/interrupt.hpp"

namespace ridelab::codegen {

using detail::code_of;
using detail::io_max;
using detail::io_min;
using detail::is_fixed;
using fuzzy::DefuzzMode;
using fuzzy::Engine;
using fuzzy::EvalOptions;
using fuzzy::Fis;
using fuzzy::FisType;
using fuzzy::Op;
using fuzzy::Term;

namespace {

struct CheckSet {
  std::vector<std::vector<double>> rows;  // physical inputs, each exactly what the C code gets
  std::size_t random = 0, knots = 0, grid = 0;
};

CheckSet check_inputs(const Fis& fis, const CodegenOptions& opt, const CompiledModel& cm,
                      std::uint64_t seed, std::size_t random_count) {
  CheckSet cs;
  const std::size_t n = fis.inputs().size();
  const Scalar s = opt.scalar;
  std::mt19937_64 rng(seed);
  // what the C function receives for a physical x: the same x (double), float(x), a code
  auto representable = [&](std::size_t i, double x) {
    if (s == Scalar::double_) return x;
    if (s == Scalar::float_) return static_cast<double>(static_cast<float>(x));
    return cm.input_value(i, cm.input_code(i, x));
  };
  auto random_value = [&](std::size_t i) {
    const auto& v = fis.inputs()[i];
    if (is_fixed(s)) {
      std::uniform_int_distribution<std::int64_t> code(static_cast<std::int64_t>(io_min(s)),
                                                       static_cast<std::int64_t>(io_max(s)));
      return cm.input_value(i, code(rng));
    }
    std::uniform_real_distribution<double> u(v.min, v.max);
    return representable(i, u(rng));
  };
  for (std::size_t k = 0; k < random_count; ++k) {
    std::vector<double> row(n);
    for (std::size_t i = 0; i < n; ++i)
      row[i] = random_value(i);
    cs.rows.push_back(std::move(row));
  }
  cs.random = cs.rows.size();
  // every knot: the range's ends and each term parameter inside the range (fixed point: the
  // codes on both sides of it)
  std::vector<std::vector<double>> knots(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& v = fis.inputs()[i];
    std::vector<double>& k = knots[i];
    k = {v.min, v.max};
    for (const Term& t : v.terms)
      for (double p : t.params) {
        if (!(p > v.min && p < v.max)) continue;
        if (is_fixed(s)) {
          const double c = code_of(s, v.min, v.max, p);
          k.push_back(cm.input_value(i, static_cast<std::int64_t>(std::floor(c))));
          k.push_back(cm.input_value(i, static_cast<std::int64_t>(std::ceil(c))));
        } else {
          k.push_back(representable(i, p));
        }
      }
    std::sort(k.begin(), k.end());
    k.erase(std::unique(k.begin(), k.end()), k.end());
  }
  double product = 1;
  for (const auto& k : knots)
    product *= static_cast<double>(k.size());
  if (product <= 20000) {
    const auto total = static_cast<std::size_t>(product);
    for (std::size_t c = 0; c < total; ++c) {
      std::vector<double> row(n);
      std::size_t rest = c;
      for (std::size_t i = 0; i < n; ++i) {
        row[i] = knots[i][rest % knots[i].size()];
        rest /= knots[i].size();
      }
      cs.rows.push_back(std::move(row));
    }
  } else {
    for (std::size_t i = 0; i < n; ++i)
      for (double x : knots[i])
        for (int rep = 0; rep < 5; ++rep) {
          std::vector<double> row(n);
          for (std::size_t q = 0; q < n; ++q)
            row[q] = q == i ? x : random_value(q);
          cs.rows.push_back(std::move(row));
        }
  }
  cs.knots = cs.rows.size() - cs.random;
  // a table: a grid four times as dense as its own (at most about 10^5 points)
  if (!opt.table.empty()) {
    std::vector<std::size_t> m(n);
    double count = 1;
    for (std::size_t i = 0; i < n; ++i) {
      m[i] = 4 * (opt.table[i] - 1) + 1;
      count *= static_cast<double>(m[i]);
    }
    const double shrink = count > 1e5 ? std::pow(1e5 / count, 1.0 / static_cast<double>(n)) : 1;
    count = 1;
    for (std::size_t i = 0; i < n; ++i) {
      m[i] = std::max<std::size_t>(2, static_cast<std::size_t>(static_cast<double>(m[i]) * shrink));
      count *= static_cast<double>(m[i]);
    }
    const auto total = static_cast<std::size_t>(count);
    for (std::size_t c = 0; c < total; ++c) {
      std::vector<double> row(n);
      std::size_t rest = c;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& v = fis.inputs()[i];
        const std::size_t at = rest % m[i];
        rest /= m[i];
        row[i] = representable(
            i, v.min + (v.max - v.min) * static_cast<double>(at) / static_cast<double>(m[i] - 1));
      }
      cs.rows.push_back(std::move(row));
    }
    cs.grid = cs.rows.size() - cs.random - cs.knots;
  }
  return cs;
}

double bound_floor(const CodegenOptions& opt) {
  switch (opt.scalar) {
    case Scalar::double_:
      return 1e-15;
    case Scalar::float_:
      return std::ldexp(1.0, -20);
    default:
      return 2.0 / (io_max(opt.scalar) - io_min(opt.scalar));
  }
}

}  // namespace

Accuracy measure(const Fis& fis, const CodegenOptions& opt, const CompiledModel& cm) {
  EvalOptions eo;
  eo.mode = opt.centroid;
  eo.points = opt.points;
  const Engine engine(fis, eo);
  auto ws = engine.make_workspace();
  // 10^4 random inputs; fewer (at least 10^3) where each evaluation visits a great many
  // sampled points, so that the check stays within seconds
  std::size_t random = 10000;
  if (fis.type() == FisType::mamdani && opt.centroid == DefuzzMode::sampled && opt.table.empty()) {
    const double work = static_cast<double>(opt.points) *
                        static_cast<double>(std::max<std::size_t>(fis.rules().size(), 1));
    random = static_cast<std::size_t>(std::clamp(5e8 / work, 1000.0, 10000.0));
  }
  const CheckSet cs = check_inputs(fis, opt, cm, 20261221, random);
  Accuracy acc;
  acc.random_inputs = cs.random;
  acc.knot_inputs = cs.knots;
  acc.grid_inputs = cs.grid;
  const std::size_t m = fis.outputs().size();
  acc.outputs.resize(m);
  for (std::size_t j = 0; j < m; ++j)
    acc.outputs[j].name = fis.outputs()[j].name;
  std::vector<double> want(m), got(m);
  std::size_t checked = 0;
  for (const auto& row : cs.rows) {
    if ((checked++ & 255) == 0) throw_if_interrupted();
    engine.evaluate(row, want, ws);
    cm.evaluate(row.data(), got.data());
    acc.worst_ops = std::max(acc.worst_ops, cm.last_ops());
    for (std::size_t j = 0; j < m; ++j) {
      auto& o = acc.outputs[j];
      const auto& v = fis.outputs()[j];
      if (std::isnan(want[j]) && std::isnan(got[j])) {  // the engine's NaN: no agreement
        ++o.nan_both;
        continue;
      }
      if (want[j] == got[j]) {
        ++o.identical;
        continue;
      }
      if (std::isnan(want[j]) != std::isnan(got[j])) {  // e.g. 0/0 in a Hamacher operator
        ++o.nan_mismatch;
        continue;
      }
      double target = want[j];
      if (is_fixed(opt.scalar)) target = std::clamp(target, v.min, v.max);  // codes saturate
      const double e = std::fabs(got[j] - target);
      o.max_abs = std::max(o.max_abs, e);
      o.max_rel = o.max_abs / (v.max - v.min);
    }
  }
  // The stated bound: the measured error with a margin, for the inputs the check did not visit.
  // Where the output is discontinuous in the degrees, a rounding can move it by a whole sample
  // step (bisector, mom, som, lom pick a sample point) or anywhere (the drastic operators test
  // degrees for exactly 0 and 1): the bound says so instead of promising what it cannot.
  const double margin = opt.table.empty() ? (opt.scalar == Scalar::double_ ? 2.0 : 4.0) : 1.5;
  const auto drastic = [](Op op) { return op == Op::drastic_product || op == Op::drastic_sum; };
  const bool jumps = fis.type() == FisType::mamdani && fis.defuzz() != fuzzy::Defuzz::centroid;
  const bool anywhere = drastic(fis.and_method()) || drastic(fis.or_method()) ||
                        drastic(fis.implication()) || drastic(fis.aggregation());
  for (std::size_t j = 0; j < acc.outputs.size(); ++j) {
    auto& o = acc.outputs[j];
    const auto& v = fis.outputs()[j];
    // a floating-point answer cannot be nearer than a few ulps of its own size
    const double mag = std::max(std::fabs(v.min), std::fabs(v.max));
    const double ulps =
        4 * (opt.scalar == Scalar::float_ ? std::ldexp(mag, -23) : std::ldexp(mag, -52)) /
        (v.max - v.min);
    o.bound_rel = std::max({margin * o.max_rel, bound_floor(opt), is_fixed(opt.scalar) ? 0 : ulps});
    if (opt.scalar == Scalar::double_ && opt.table.empty()) continue;
    if (jumps && opt.centroid == DefuzzMode::sampled)
      o.bound_rel = std::max(o.bound_rel, 1.01 / static_cast<double>(opt.points - 1));
    if (anywhere) o.bound_rel = std::max(o.bound_rel, 1.0);
  }
  return acc;
}

}  // namespace ridelab::codegen
