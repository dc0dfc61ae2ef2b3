#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <thread>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/fuzzy/fis_io.hpp"
#include "support/paths.hpp"

namespace ridelab::fuzzy {
namespace {

Fis paper() {
  return read_fis_file(test::source_path("data/paper.fis"));
}

// One input, one output: "if x is A then y is B" with B a symmetric triangle.
Fis single_rule(Op implication = Op::min) {
  FisSpec s;
  s.implication = implication;
  s.inputs = {Variable{"x", 0, 1, {Term{"A", Shape::trimf, {0, 1, 2}}}}};
  s.outputs = {Variable{"y", 0, 10, {Term{"B", Shape::trimf, {2, 4, 6}}}}};
  Rule r;
  r.antecedents = {Clause{0, false, 0}};
  r.consequents = {Clause{0, false, 0}};
  s.rules = {r};
  return Fis(s);
}

double eval1(const Engine& e, std::vector<double> in, Workspace& ws) {
  std::vector<double> out(e.fis().outputs().size());
  e.evaluate(in, out, ws);
  return out[0];
}

TEST(Engine, SymmetricSetHasItsCentreAsCentroid) {
  for (DefuzzMode mode : {DefuzzMode::sampled, DefuzzMode::exact}) {
    for (Op imp : {Op::min, Op::prod}) {
      const Engine e(single_rule(imp), {mode, 101, InputPolicy::clamp});
      Workspace ws = e.make_workspace();
      EXPECT_NEAR(eval1(e, {0.5}, ws), 4.0, 1e-12);
      EXPECT_EQ(ws.rule_strengths()[0], 0.5);
    }
  }
}

TEST(Engine, SampledCentroidIsMatlabsFormula) {
  // Independent evaluation of sum(mu*y)/sum(mu) over linspace(lo, hi, N) for the paper FIS.
  const Fis f = paper();
  for (std::size_t n : {101u, 37u, 1001u}) {
    const Engine e(f, {DefuzzMode::sampled, n, InputPolicy::clamp});
    Workspace ws = e.make_workspace();
    for (const auto& in : std::vector<std::vector<double>>{
             {0.05, 0.3, 0.02}, {-0.2, 0.7, -0.05}, {0.9, -0.9, 0.0}, {0.0, 0.0, 0.0}}) {
      const double got = eval1(e, in, ws);
      double num = 0, den = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double y = -5000 + (static_cast<double>(i) * 10000) / static_cast<double>(n - 1);
        double mu = 0;
        for (std::size_t r = 0; r < f.rules().size(); ++r) {
          const Term& t = f.outputs()[0].terms[f.rules()[r].consequents[0].term];
          mu = std::max(mu, std::min(ws.rule_strengths()[r], membership(t, y)));
        }
        num += mu * y;
        den += mu;
      }
      EXPECT_NEAR(got, num / den, 1e-9) << n;
    }
  }
}

// The engine's fast paths (terms by cell, rules by combination of the pivots' cells, the
// padded rule code, the max fold done while firing, strengths reset by the fired list) against
// the plain definitions, bit for bit: every rule's strength from membership(), hedge, NOT and
// the AND/OR fold in clause order, and MATLAB's sampled centroid over all rules. Variants make
// each path run: OR rules, hedges and NOT on pivot inputs, a rule that skips a pivot, smooth and
// trapezoidal input terms, two outputs (no fused fold), AND = prod (no rule code); inputs on the
// knots and a NaN input between good ones.
TEST(Engine, FastPathsGiveThePlainDefinitionBitForBit) {
  const FisSpec base = paper().spec();
  std::vector<std::pair<std::string, FisSpec>> variants{{"paper", base}};
  {
    FisSpec s = base;
    for (std::size_t r : {3u, 17u, 30u, 44u})
      s.rules[r].connection = Connection::or_;
    variants.emplace_back("or rules", s);
  }
  {
    FisSpec s = base;
    s.rules[5].antecedents[0].hedge_code = 20;  // very
    s.rules[6].antecedents[1].negated = true;
    s.rules[7].antecedents[0] = Clause{};  // no clause on the first input
    s.rules[8].antecedents[1].hedge_code = 5;
    s.rules[9].weight = 0.5;
    variants.emplace_back("hedges, NOT, skipped input", s);
  }
  {
    FisSpec s = base;
    s.inputs[0].terms[1] = Term{"NS", Shape::gaussmf, {0.2, -0.5}};
    s.inputs[1].terms[2] = Term{"ZE", Shape::trapmf, {-0.6, -0.1, 0.1, 0.6}};
    s.inputs[1].terms[3] = Term{"PS", Shape::trapmf, {0.1, 0.5, 0.5, 1.0}};
    variants.emplace_back("gaussmf and trapmf inputs", s);
  }
  {
    FisSpec s = base;
    s.outputs.push_back(s.outputs[0]);
    for (Rule& r : s.rules)
      r.consequents.push_back(r.consequents[0]);
    s.rules[2].consequents[1] = Clause{};
    variants.emplace_back("two outputs", s);
  }
  {
    FisSpec s = base;
    s.and_method = Op::prod;
    variants.emplace_back("and = prod", s);
  }
  std::vector<std::vector<double>> inputs;
  for (double a : {-1.0, -0.5, 0.0, 0.25, 0.5, 1.0})
    for (double b : {-1.0, -0.75, 0.0, 0.5, 0.9})
      for (double c : {-0.1, -0.05, 0.0, 0.03, 0.1})
        inputs.push_back({a, b, c});
  inputs.insert(inputs.begin() + 40, {0.1, std::nan(""), 0.0});
  for (const auto& [name, spec] : variants) {
    const Fis f(spec);
    const Engine e(f, {DefuzzMode::sampled, 101, InputPolicy::clamp});
    Workspace ws = e.make_workspace();
    std::vector<double> out(f.outputs().size());
    for (const auto& in : inputs) {
      const Status st = e.evaluate(in, out, ws);
      if (std::isnan(in[1])) {
        EXPECT_EQ(st, Status::invalid_input);
        continue;
      }
      std::vector<double> w(f.rules().size());
      for (std::size_t r = 0; r < f.rules().size(); ++r) {
        const Rule& rule = f.rules()[r];
        const bool and_ = rule.connection == Connection::and_;
        double v = and_ ? 1.0 : 0.0;
        for (std::size_t i = 0; i < in.size(); ++i) {
          const Clause& c = rule.antecedents[i];
          if (!c.used()) continue;
          double mu = membership(f.inputs()[i].terms[c.term], in[i]);
          if (c.hedge_code != 0) mu = std::pow(mu, c.hedge_code / 10.0);
          if (c.negated) mu = 1.0 - mu;
          v = and_ ? (f.and_method() == Op::prod ? v * mu : std::min(v, mu)) : std::max(v, mu);
        }
        w[r] = rule.weight * v;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(ws.rule_strengths()[r]),
                  std::bit_cast<std::uint64_t>(w[r]))
            << name << " rule " << r + 1 << " at " << in[0] << " " << in[1] << " " << in[2];
      }
      for (std::size_t j = 0; j < out.size(); ++j) {
        double num = 0, den = 0;
        for (std::size_t k = 0; k < 101; ++k) {
          const double y = -5000 + (static_cast<double>(k) * 10000) / 100.0;
          double mu = 0;
          for (std::size_t r = 0; r < f.rules().size(); ++r) {
            const Clause& c = f.rules()[r].consequents[j];
            if (c.used())
              mu = std::max(mu, std::min(w[r], membership(f.outputs()[j].terms[c.term], y)));
          }
          num += mu * y;
          den += mu;
        }
        EXPECT_EQ(out[j], den > 0 ? num / den : 0.0) << name << " output " << j;
      }
    }
  }
}

TEST(Engine, PaperRuleStrengths) {
  const Engine e(paper());
  Workspace ws = e.make_workspace();
  std::vector<double> out(1);
  e.evaluate(std::vector<double>{0, 0, 0}, out, ws);
  const auto w = ws.rule_strengths();
  for (std::size_t r = 0; r < 50; ++r)
    EXPECT_EQ(w[r], r == 12 ? 1.0 : 0.0) << "R" << r + 1;  // R13: ZE ZE ZE -> ZE
  EXPECT_NEAR(out[0], 0.0, 1e-9);
  // 0.25 is halfway between ZE and PS for deflection; acceleration 0.05: ZE 0.5, not ZE 0.5
  e.evaluate(std::vector<double>{0.25, 0, 0.05}, out, ws);
  EXPECT_DOUBLE_EQ(w[12], 0.5);  // R13 ZE ZE ZE
  EXPECT_DOUBLE_EQ(w[11], 0.5);  // R12 PS ZE ZE
  EXPECT_DOUBLE_EQ(w[37], 0.5);  // R38 ZE ZE not ZE
  EXPECT_DOUBLE_EQ(w[36], 0.5);  // R37 PS ZE not ZE -> PS
}

TEST(Engine, PaperSignConvention) {
  // Table 1 acts as a damper on V1-V2: a positive relative velocity asks for a negative force.
  const Engine e(paper());
  Workspace ws = e.make_workspace();
  EXPECT_LT(eval1(e, {0, 0.5, 0}, ws), 0);
  EXPECT_GT(eval1(e, {0, -0.5, 0}, ws), 0);
  EXPECT_NEAR(eval1(e, {0, 0.5, 0}, ws), -eval1(e, {0, -0.5, 0}, ws), 1e-9);
}

TEST(Engine, NoRuleFiredGivesMidpointAndStatus) {
  FisSpec s = single_rule().spec();
  s.inputs[0].terms[0].params = {0.5, 0.75, 1};
  const Fis f(s);
  for (DefuzzMode mode : {DefuzzMode::sampled, DefuzzMode::exact}) {
    const Engine e(f, {mode, 101, InputPolicy::clamp});
    Workspace ws = e.make_workspace();
    double out[1];
    EXPECT_EQ(e.evaluate(std::vector<double>{0.1}, out, ws), Status::no_rule_fired);
    EXPECT_EQ(out[0], 5.0);
    EXPECT_EQ(ws.statuses()[0], Status::no_rule_fired);
    EXPECT_EQ(e.evaluate(std::vector<double>{0.75}, out, ws), Status::ok);
  }
}

TEST(Engine, OutOfRangeInputsClampedByDefault) {
  const Fis f = paper();
  const Engine clamp(f);
  const Engine as_is(f, {DefuzzMode::sampled, 101, InputPolicy::as_is});
  Workspace w1 = clamp.make_workspace(), w2 = as_is.make_workspace();
  // A1-A2 = 30 m/s^2 against a range of +-0.1 is clamped to 0.1 (P, and "not ZE").
  EXPECT_EQ(eval1(clamp, {0.1, 0.2, 30}, w1), eval1(clamp, {0.1, 0.2, 0.1}, w1));
  EXPECT_EQ(w1.effective_inputs()[2], 0.1);
  // X1-X2 = 2 m: clamped it is PM (1 m); as is it belongs to no term, so other rules decide.
  EXPECT_EQ(eval1(clamp, {2, 0.2, 0}, w1), eval1(clamp, {1, 0.2, 0}, w1));
  const double raw = eval1(as_is, {2, 0.2, 0}, w2);
  EXPECT_EQ(w2.effective_inputs()[0], 2);
  EXPECT_NE(raw, eval1(clamp, {2, 0.2, 0}, w1));
}

TEST(Engine, NonFiniteInputIsReported) {
  const Engine e(paper());
  Workspace ws = e.make_workspace();
  double out[1];
  EXPECT_EQ(e.evaluate(std::vector<double>{NAN, 0, 0}, out, ws), Status::invalid_input);
  EXPECT_TRUE(std::isnan(out[0]));
  EXPECT_THROW(e.evaluate(std::vector<double>{0, 0}, out, ws), std::invalid_argument);
}

TEST(Engine, OptionsAreValidated) {
  EXPECT_THROW(Engine(paper(), {DefuzzMode::sampled, 1, InputPolicy::clamp}), FisError);
  FisSpec s = single_rule().spec();
  s.outputs[0].terms[0] = Term{"B", Shape::gaussmf, {1, 4}};
  s.defuzz = Defuzz::mom;
  EXPECT_NO_THROW(Engine(Fis(s), {DefuzzMode::sampled, 101, InputPolicy::clamp}));
  try {
    Engine(Fis(s), {DefuzzMode::exact, 101, InputPolicy::clamp});
    ADD_FAILURE();
  } catch (const FisError& e) {
    EXPECT_NE(std::string(e.what()).find("piecewise-linear"), std::string::npos);
  }
}

TEST(Engine, SugenoWeightedAverageAndSum) {
  FisSpec s;
  s.type = FisType::sugeno;
  s.and_method = Op::prod;
  s.or_method = Op::probor;
  s.implication = Op::prod;
  s.aggregation = Op::sum;
  s.defuzz = Defuzz::wtaver;
  s.inputs = {
      Variable{"x", 0, 1, {Term{"lo", Shape::linzmf, {0, 1}}, Term{"hi", Shape::linsmf, {0, 1}}}}};
  s.outputs = {
      Variable{"y", -10, 10, {Term{"c", Shape::constant, {2}}, Term{"l", Shape::linear, {4, 1}}}}};
  Rule r1{{Clause{0, false, 0}}, {Clause{0, false, 0}}, 1.0, Connection::and_};
  Rule r2{{Clause{1, false, 0}}, {Clause{1, false, 0}}, 0.5, Connection::and_};
  s.rules = {r1, r2};
  const Engine e{Fis(s)};
  Workspace ws = e.make_workspace();
  // x = 0.25: w1 = 0.75 (z = 2), w2 = 0.5 * 0.25 (z = 4 * 0.25 + 1 = 2)
  EXPECT_DOUBLE_EQ(eval1(e, {0.25}, ws), 2.0);
  const double w1 = 0.4, w2 = 0.5 * 0.6, z2 = 4 * 0.6 + 1;
  EXPECT_DOUBLE_EQ(eval1(e, {0.6}, ws), (w1 * 2 + w2 * z2) / (w1 + w2));
  s.defuzz = Defuzz::wtsum;
  const Engine sum{Fis(s)};
  Workspace ws2 = sum.make_workspace();
  EXPECT_DOUBLE_EQ(eval1(sum, {0.6}, ws2), w1 * 2 + w2 * z2);
}

TEST(Engine, OneEngineManyThreadsOneWorkspaceEach) {
  const Engine e(paper());
  std::vector<std::vector<double>> inputs;
  for (int i = 0; i < 2000; ++i)
    inputs.push_back({std::sin(i * 0.37), std::cos(i * 0.11), 0.1 * std::sin(i * 1.3)});
  std::vector<double> serial(inputs.size());
  {
    Workspace ws = e.make_workspace();
    for (std::size_t i = 0; i < inputs.size(); ++i)
      serial[i] = eval1(e, inputs[i], ws);
  }
  std::vector<double> par(inputs.size());
  auto work = [&](std::size_t begin) {
    Workspace ws = e.make_workspace();
    for (std::size_t i = begin; i < inputs.size(); i += 2)
      par[i] = eval1(e, inputs[i], ws);
  };
  std::thread t1(work, 0), t2(work, 1);
  t1.join();
  t2.join();
  EXPECT_EQ(par, serial);
}

TEST(Engine, AggregatedSetIsVisible) {
  const Engine e(paper());
  Workspace ws = e.make_workspace();
  double out[1];
  e.evaluate(std::vector<double>{0.05, 0.3, 0.02}, out, ws);
  const auto mu = ws.aggregated_samples(0);
  const auto x = e.sample_points(0);
  ASSERT_EQ(mu.size(), 101u);
  ASSERT_EQ(x.size(), 101u);
  EXPECT_EQ(x.front(), -5000);
  EXPECT_EQ(x.back(), 5000);
  for (std::size_t i = 0; i < 101; ++i)
    EXPECT_DOUBLE_EQ(mu[i], e.aggregated_membership(ws, 0, x[i])) << i;
}

}  // namespace
}  // namespace ridelab::fuzzy
