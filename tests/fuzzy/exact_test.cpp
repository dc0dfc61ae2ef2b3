// Exact defuzzification against an independent high-accuracy integral: adaptive
// Gauss-Kronrod over many uniform panels of the aggregated membership evaluated point by point
// (no knots, no crossings: nothing shared with the analytic path but the definition of mu).
#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <filesystem>
#include <random>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "support/paths.hpp"

namespace ridelab::fuzzy {
namespace {

struct Reference {
  double area = 0, moment = 0;
  std::vector<double> edges, cum;  // cumulative area at panel edges
};

Reference reference(const Engine& e, const Workspace& ws, std::size_t j, int panels = 300) {
  using Q = boost::math::quadrature::gauss_kronrod<double, 21>;
  const auto& v = e.fis().outputs()[j];
  Reference r;
  const double h = (v.max - v.min) / panels;
  auto mu = [&](double y) { return e.aggregated_membership(ws, j, y); };
  r.edges.push_back(v.min);
  r.cum.push_back(0);
  for (int i = 0; i < panels; ++i) {
    const double a = v.min + i * h, b = i + 1 == panels ? v.max : v.min + (i + 1) * h;
    r.area += Q::integrate(mu, a, b, 18, 1e-10);
    // about v.min: a non-negative integrand keeps the relative tolerance meaningful
    r.moment += Q::integrate([&](double y) { return (y - v.min) * mu(y); }, a, b, 18, 1e-10);
    r.edges.push_back(b);
    r.cum.push_back(r.area);
  }
  return r;
}

double reference_bisector(const Engine& e, const Workspace& ws, std::size_t j, const Reference& r) {
  using Q = boost::math::quadrature::gauss_kronrod<double, 21>;
  auto mu = [&](double y) { return e.aggregated_membership(ws, j, y); };
  const double half = r.area / 2;
  std::size_t k = 1;
  while (k + 1 < r.cum.size() && r.cum[k] < half)
    ++k;
  double lo = r.edges[k - 1], hi = r.edges[k];
  const double base = r.cum[k - 1];
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double a = base + Q::integrate(mu, r.edges[k - 1], mid, 18, 1e-10);
    (a < half ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<std::vector<double>> random_inputs(const Fis& f, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < n; ++i) {
    std::vector<double> row;
    for (const auto& v : f.inputs()) {
      std::uniform_real_distribution<double> d(v.min, v.max);
      row.push_back(d(rng));
    }
    rows.push_back(row);
  }
  return rows;
}

void check_centroid_and_bisector(const Fis& f, int rows, const char* label) {
  const Engine e(f, {DefuzzMode::exact, 101, InputPolicy::clamp});
  Workspace ws = e.make_workspace();
  std::vector<double> out(f.outputs().size());
  int checked = 0;
  for (const auto& in : random_inputs(f, rows, 99)) {
    if (e.evaluate(in, out, ws) != Status::ok) continue;
    for (std::size_t j = 0; j < out.size(); ++j) {
      const Reference r = reference(e, ws, j);
      if (!(r.area > 0)) continue;
      const auto& v = f.outputs()[j];
      const double tol = 1e-9 * (v.max - v.min);
      if (f.defuzz() == Defuzz::centroid) {
        EXPECT_NEAR(out[j], v.min + r.moment / r.area, tol) << label << " output " << j;
      } else if (f.defuzz() == Defuzz::bisector) {
        EXPECT_NEAR(out[j], reference_bisector(e, ws, j, r), tol) << label << " output " << j;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 0) << label;
}

TEST(Exact, PaperCentroidMatchesIndependentIntegral) {
  const Fis f = read_fis_file(test::source_path("data/paper.fis"));
  check_centroid_and_bisector(f, 40, "paper");
  EXPECT_TRUE(Engine(f, {DefuzzMode::exact, 101, InputPolicy::clamp}).exact_is_analytic(0));
}

// Piecewise-linear variants: prod implication, sum and bounded_sum aggregation, NOT in the
// consequent, bisector; all take the analytic path.
TEST(Exact, PiecewiseLinearVariantsMatchIndependentIntegral) {
  FisSpec base = read_fis_file(test::source_path("data/paper.fis")).spec();
  base.outputs[0].terms[0] = Term{"NV", Shape::linzmf, {-5000, -3750}};
  base.outputs[0].terms[8] = Term{"PV", Shape::linsmf, {3750, 5000}};
  base.outputs[0].terms[4] = Term{"ZE", Shape::trapmf, {-2000, -500, 500, 2000}};
  base.rules[3].consequents[0].negated = true;
  int variant = 0;
  for (Op imp : {Op::min, Op::prod}) {
    for (Op agg : {Op::max, Op::sum, Op::bounded_sum}) {
      for (Defuzz d : {Defuzz::centroid, Defuzz::bisector}) {
        FisSpec s = base;
        s.implication = imp;
        s.aggregation = agg;
        s.defuzz = d;
        const Fis f(s);
        EXPECT_TRUE(Engine(f, {DefuzzMode::exact, 101, InputPolicy::clamp}).exact_is_analytic(0));
        check_centroid_and_bisector(f, 12, ("variant " + std::to_string(variant++)).c_str());
      }
    }
  }
}

// Smooth output terms (gaussmf, gbellmf, sigmf, ...), hedges and Octave's operators take the
// quadrature path; the golden random systems exercise all of them.
TEST(Exact, SmoothSystemsMatchIndependentIntegral) {
  int systems = 0;
  for (int k = 1; k <= 48; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "tests/golden/fis/random_%02d.fis", k);
    if (!std::filesystem::exists(test::source_path(name))) continue;
    const Fis f = read_fis_file(test::source_path(name));
    if (f.type() != FisType::mamdani ||
        (f.defuzz() != Defuzz::centroid && f.defuzz() != Defuzz::bisector))
      continue;
    // drastic operators make the set discontinuous; the reference needs far more panels
    if (f.implication() == Op::drastic_product || f.aggregation() == Op::drastic_sum) continue;
    check_centroid_and_bisector(f, 4, name);
    ++systems;
  }
  EXPECT_GE(systems, 8);
}

// Three lines on one stretch without knots, where the crossing of the outer two lies under the
// third: A = 1 - y/10 falls, B = (y + 5)/15 rises (they cross at y = 4, mu = 0.6), C is flat at
// 0.7 (clipped). The envelope is A to 3, C to 5.5, B after; the centroid in closed form.
TEST(Exact, EnvelopeOfThreeLinesOnOneStretch) {
  FisSpec s;
  s.inputs.push_back(Variable{"x", 0, 1, {Term{"all", Shape::trapmf, {-1, 0, 1, 2}}}});
  s.outputs.push_back(
      Variable{"y",
               0,
               10,
               {Term{"A", Shape::trimf, {-10, 0, 10}}, Term{"B", Shape::trimf, {-5, 10, 25}},
                Term{"C", Shape::trapmf, {-1, 0, 10, 11}}}});
  for (int t = 0; t < 3; ++t)
    s.rules.push_back(
        Rule{{Clause{0, false, 0}}, {Clause{t, false, 0}}, t == 2 ? 0.7 : 1.0, Connection::and_});
  const Engine e(Fis(s), {DefuzzMode::exact, 101, InputPolicy::clamp});
  Workspace ws = e.make_workspace();
  double out[1];
  const double in[1] = {0.5};
  e.evaluate(in, out, ws);
  auto b_prim = [](double y) { return (y * y / 2 + 5 * y) / 15; };             // of (y + 5)/15
  auto b_mom = [](double y) { return (y * y * y / 3 + 5 * y * y / 2) / 15; };  // of y (y + 5)/15
  const double area = (3 - 0.45) + 0.7 * 2.5 + (b_prim(10) - b_prim(5.5));
  const double moment = (4.5 - 0.9) + 0.7 * (5.5 * 5.5 - 9) / 2 + (b_mom(10) - b_mom(5.5));
  EXPECT_NEAR(out[0], moment / area, 1e-12);
  const Reference r = reference(e, ws, 0);
  EXPECT_NEAR(out[0], r.moment / r.area, 1e-9);
}

TEST(Exact, MaximumBasedMethodsOnPiecewiseLinearSets) {
  // One rule clipped at 0.5 on trapmf [2 4 6 9] within [0, 10]: the maximum set is the plateau
  // [3, 7.5] -> mom 5.25, som 3, lom 7.5. Sampled with many points converges to the same.
  FisSpec s;
  s.inputs = {Variable{"x", 0, 1, {Term{"A", Shape::trimf, {0, 1, 2}}}}};
  s.outputs = {Variable{"y", 0, 10, {Term{"B", Shape::trapmf, {2, 4, 6, 9}}}}};
  s.rules = {Rule{{Clause{0, false, 0}}, {Clause{0, false, 0}}, 1.0, Connection::and_}};
  const std::pair<Defuzz, double> expect[] = {
      {Defuzz::mom, 5.25}, {Defuzz::som, 3.0}, {Defuzz::lom, 7.5}, {Defuzz::bisector, 0}};
  for (auto [d, value] : expect) {
    s.defuzz = d;
    const Engine exact(Fis(s), {DefuzzMode::exact, 101, InputPolicy::clamp});
    const Engine fine(Fis(s), {DefuzzMode::sampled, 400001, InputPolicy::clamp});
    Workspace w1 = exact.make_workspace(), w2 = fine.make_workspace();
    double a[1], b[1];
    exact.evaluate(std::vector<double>{0.5}, a, w1);
    fine.evaluate(std::vector<double>{0.5}, b, w2);
    if (d == Defuzz::bisector) {
      // area = 0.5*(1*0.5) + 4.5*0.5 + 0.5*(1.5*0.5)... solve independently:
      // mu: 0 on [0,2], (y-2)/2 on [2,3], 0.5 on [3,7.5], (9-y)/3 on [7.5,9]
      const double area = 0.25 + 2.25 + 0.375;
      value = 3 + (area / 2 - 0.25) / 0.5;
    }
    EXPECT_NEAR(a[0], value, 1e-12) << to_string(d);
    EXPECT_NEAR(b[0], value, 1e-4) << to_string(d);
  }
}

TEST(Exact, SampledConvergesToExact) {
  const Fis f = read_fis_file(test::source_path("data/paper.fis"));
  const Engine exact(f, {DefuzzMode::exact, 101, InputPolicy::clamp});
  Workspace we = exact.make_workspace();
  double previous = INFINITY;
  for (std::size_t n : {101u, 1001u, 10001u, 100001u}) {
    const Engine sampled(f, {DefuzzMode::sampled, n, InputPolicy::clamp});
    Workspace ws = sampled.make_workspace();
    double worst = 0;
    for (const auto& in : random_inputs(f, 50, 5)) {
      double a[1], b[1];
      exact.evaluate(in, a, we);
      sampled.evaluate(in, b, ws);
      worst = std::max(worst, std::fabs(a[0] - b[0]));
    }
    EXPECT_LT(worst, previous);
    previous = worst;
  }
  EXPECT_LT(previous, 0.05);  // N at 1e5: within 0.05 N of the exact centroid
}

}  // namespace
}  // namespace ridelab::fuzzy
