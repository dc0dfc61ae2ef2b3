#include "ridelab/codegen/data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/interrupt.hpp"

namespace ridelab::codegen::detail {

using fuzzy::Clause;
using fuzzy::DefuzzMode;
using fuzzy::Engine;
using fuzzy::EvalOptions;
using fuzzy::Fis;
using fuzzy::FisError;
using fuzzy::FisType;
using fuzzy::Op;
using fuzzy::Shape;
using fuzzy::Term;
using fuzzy::Variable;

[[noreturn]] void unsupported(const std::string& what, std::string_view source) {
  throw FisError("codegen: " + what, std::string(source));
}

std::string number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string setting(const Spelling& spelling, const std::string& name, const std::string& value) {
  return spell(spelling, name) + " " + value;
}

std::string scalar_flag(Scalar s, const Spelling& spelling) {
  return setting(spelling, "scalar", std::string(to_string(s)));
}

namespace {

struct Slot {
  int term;
  bool negated;
  int hedge;
};

void check_ops(const Fis& fis, Scalar s, const Spelling& sp, std::string_view source) {
  if (!is_fixed(s)) return;
  // sum as an AND/OR/implication would leave [0, 1]; fixed point keeps degrees in it
  const std::pair<const char*, Op> roles[] = {{"AndMethod", fis.and_method()},
                                              {"OrMethod", fis.or_method()},
                                              {"ImpMethod", fis.implication()}};
  for (const auto& [role, op] : roles)
    if (op == Op::sum)
      unsupported(scalar_flag(s, sp) + " does not support " + role +
                      " 'sum' (unbounded: fixed point keeps degrees in [0, 1]); use " +
                      setting(sp, "scalar", "float or double"),
                  source);
  const Op agg = fis.aggregation();
  if (agg == Op::sum && s == Scalar::q15 && fis.rules().size() > 65535)
    unsupported(scalar_flag(s, sp) + " with AggMethod 'sum' takes at most 65535 rules", source);
}

// Fixed point evaluates these hedges in closed form: antecedents mu^0.5 (isqrt), mu^2, mu^3,
// mu^4; a Sugeno consequent's h^(1/e) for e = 0.5 (h^2) and 2 (isqrt). 0 and 10 are no hedge.
bool has_closed_form(int hedge, bool antecedent) {
  if (hedge == 0 || hedge == 10) return true;
  return antecedent ? (hedge == 5 || hedge == 20 || hedge == 30 || hedge == 40)
                    : (hedge == 5 || hedge == 20);
}

// The curve of k^e at even degrees k (kernel.h rl_power), once per key.
void add_power_curve(Data& d, int key, double exponent) {
  if (std::find(d.hedge_key.begin(), d.hedge_key.end(), key) != d.hedge_key.end()) return;
  const double one = std::ldexp(1.0, frac_bits(d.scalar));
  d.hedge_points = d.scalar == Scalar::q15 ? 257 : 1025;
  d.hedge_key.push_back(static_cast<short>(key));
  for (int k = 0; k < d.hedge_points; ++k)
    d.hedge_curve_q.push_back(
        std::llround(std::pow(static_cast<double>(k) / (d.hedge_points - 1), exponent) * one));
  d.use_power_curve = true;
}

void build_rules(const Fis& fis, Data& d, const Spelling& sp, std::string_view source) {
  const auto& rules = fis.rules();
  const std::size_t n_in = fis.inputs().size(), n_out = fis.outputs().size();
  d.num_rules = static_cast<int>(rules.size());
  std::vector<int> offset(n_in + 1, 0);
  for (std::size_t i = 0; i < n_in; ++i)
    offset[i + 1] = offset[i] + static_cast<int>(fis.inputs()[i].terms.size());
  if (offset[n_in] > std::numeric_limits<short>::max())
    unsupported("more than 32767 input terms in all", source);
  std::vector<std::vector<Slot>> slots(n_out);
  for (std::size_t r = 0; r < rules.size(); ++r) {
    const auto& rule = rules[r];
    d.rule_or.push_back(rule.connection == fuzzy::Connection::or_ ? 1 : 0);
    d.weight_r.push_back(rule.weight);
    for (std::size_t i = 0; i < n_in; ++i) {
      const Clause& c = rule.antecedents[i];
      d.ante_term.push_back(c.used() ? static_cast<short>(offset[i] + c.term) : short{-1});
      d.ante_not.push_back(c.negated ? 1 : 0);
      d.ante_hedge.push_back(static_cast<unsigned char>(c.used() ? c.hedge_code : 0));
      d.ante_power.push_back(0);
      if (c.used()) {
        if (c.hedge_code > 255)
          unsupported("a hedge code above 255 (rule " + std::to_string(r + 1) + ")", source);
        if (is_fixed(d.scalar) && !has_closed_form(c.hedge_code, true)) {
          d.ante_hedge.back() = 255;  // the power as a curve (kernel.h rl_power)
          d.ante_power.back() = static_cast<short>(c.hedge_code);
          add_power_curve(d, c.hedge_code, c.hedge_code / 10.0);
        }
        if (c.hedge_code != 0 && c.hedge_code != 10 && !is_fixed(d.scalar)) d.use_pow = true;
        if (c.hedge_code == 5 && is_fixed(d.scalar)) d.use_sqrt = true;
      }
    }
    for (std::size_t j = 0; j < n_out; ++j) {
      const Clause& c = rule.consequents[j];
      if (!c.used()) {
        d.cons_slot.push_back(-1);
        continue;
      }
      if (c.hedge_code > 255)
        unsupported("a hedge code above 255 (rule " + std::to_string(r + 1) + ")", source);
      auto& sl = slots[j];
      int found = -1;
      for (std::size_t s = 0; s < sl.size(); ++s)
        if (sl[s].term == c.term && sl[s].negated == c.negated && sl[s].hedge == c.hedge_code)
          found = static_cast<int>(s);
      if (found < 0) {
        sl.push_back(Slot{c.term, c.negated, c.hedge_code});
        found = static_cast<int>(sl.size() - 1);
      }
      d.cons_slot.push_back(static_cast<short>(found));
    }
  }
  d.slot_begin.push_back(0);
  for (std::size_t j = 0; j < n_out; ++j) {
    const auto& var = fis.outputs()[j];
    for (const Slot& s : slots[j]) {
      d.slot_not.push_back(s.negated ? 1 : 0);
      d.slot_hedge.push_back(static_cast<unsigned char>(s.hedge));
      d.slot_linear.push_back(var.terms[static_cast<std::size_t>(s.term)].shape == Shape::linear);
      d.slot_term.push_back(s.term);
    }
    d.slot_begin.push_back(d.slot_begin.back() + static_cast<int>(slots[j].size()));
    d.max_slots = std::max(d.max_slots, slots[j].size());
    d.max_sets = std::max(d.max_sets, std::max(slots[j].size(), rules.size()));
  }
  // the per-output slot details, by kind of FIS
  for (std::size_t j = 0; j < n_out; ++j) {
    const auto& var = fis.outputs()[j];
    for (const Slot& s : slots[j]) {
      const Term& t = var.terms[static_cast<std::size_t>(s.term)];
      if (fis.type() == FisType::sugeno) {
        if (is_fixed(d.scalar) && !has_closed_form(s.hedge, false))
          add_power_curve(d, 256 + s.hedge, 10.0 / s.hedge);  // Octave: h^(1/e)
        if (s.hedge != 0 && !is_fixed(d.scalar)) d.use_pow = true;
        if (s.hedge == 20 && is_fixed(d.scalar)) d.use_sqrt = true;
        d.slot_param.push_back(
            static_cast<int>(is_fixed(d.scalar) ? d.sparams_q.size() : d.sparams_r.size()));
        if (!is_fixed(d.scalar)) {
          d.sparams_r.insert(d.sparams_r.end(), t.params.begin(), t.params.end());
          continue;
        }
        // z as a code: zq * 2^shift = k0 + sum ki qi (see kernel.h)
        const Scalar sc = d.scalar;
        const double ho = (var.max - var.min) / (io_max(sc) - io_min(sc));
        std::vector<double> k(n_in + 1, 0.0);
        double c0 = t.shape == Shape::constant ? t.params[0] : t.params[n_in];
        if (t.shape == Shape::linear) {
          for (std::size_t i = 0; i < n_in; ++i) {
            const auto& in = fis.inputs()[i];
            const double hi = (in.max - in.min) / (io_max(sc) - io_min(sc));
            c0 += t.params[i] * (in.min - io_min(sc) * hi);
            k[i] = t.params[i] * hi / ho;
          }
        }
        k[n_in] = io_min(sc) + (c0 - var.min) / ho;
        double reach = std::fabs(k[n_in]);
        for (std::size_t i = 0; i < n_in; ++i)
          reach += std::fabs(k[i]) * std::ldexp(1.0, io_bits(sc) - 1);
        if (!(reach < std::ldexp(1.0, 39)))
          unsupported(scalar_flag(sc, sp) + ": output '" + var.name + "' term '" + t.name +
                          "' reaches " + number(reach) +
                          " codes, beyond 2^39: its coefficients are too large for fixed "
                          "point; use " +
                          setting(sp, "scalar", "float or double"),
                      source);
        if (t.shape == Shape::constant) {  // the code itself
          d.sparams_q.push_back(std::llround(k[n_in]));
          continue;
        }
        int shift = 0;
        while (shift < 40 && reach * std::ldexp(1.0, shift + 1) * static_cast<double>(n_in + 2) <
                                 std::ldexp(1.0, 61))
          ++shift;
        for (std::size_t i = 0; i <= n_in; ++i)
          d.sparams_q.push_back(std::llround(std::ldexp(k[i], shift)));
        d.sparams_q.push_back(shift);
      }
    }
  }
  (void)source;
}

// The trapezoid of a piecewise-linear input term in codes << SUB: a b c d k_rise k_fall.
void add_trap(const Term& t, const Variable& v, Scalar s, Data& d) {
  const auto& p = t.params;
  double a, b, c, e;
  const double inf = std::numeric_limits<double>::infinity();
  switch (t.shape) {
    case Shape::trimf:
      a = p[0], b = p[1], c = p[1], e = p[2];
      break;
    case Shape::trapmf:
      a = p[0], b = p[1], c = p[2], e = p[3];
      break;
    case Shape::linsmf:
      a = p[0], b = p[1], c = inf, e = inf;
      break;
    case Shape::linzmf:
      a = -inf, b = -inf, c = p[0], e = p[1];
      break;
    default: {  // smooth: its degrees at even codes, interpolated linearly (kernel.h rl_curve)
      const int n = d.curve_points;
      d.term_curve.push_back(static_cast<int>(d.curve_q.size()));
      const double one = std::ldexp(1.0, frac_bits(s));
      for (int k = 0; k < n; ++k) {
        const double x =
            k + 1 == n
                ? v.max
                : v.min + (v.max - v.min) * (static_cast<double>(k) / static_cast<double>(n - 1));
        d.curve_q.push_back(std::llround(fuzzy::membership(t, x) * one));
      }
      d.trap.insert(d.trap.end(), {0, 0, 0, 0, 0, 0});
      d.use_curve = true;
      return;
    }
  }
  d.term_curve.push_back(-1);
  const double big = std::ldexp(1.0, 61), sentinel = std::ldexp(1.0, 62);
  auto knot = [&](double x) -> std::int64_t {
    if (std::isinf(x)) return static_cast<std::int64_t>(x > 0 ? sentinel : -sentinel);
    const double q = std::ldexp(code_of(s, v.min, v.max, x), sub_bits(s));
    return std::llround(std::clamp(q, -big, big));
  };
  const std::int64_t ka = knot(a), kb = knot(b), kc = knot(c), kd = knot(e);
  auto slope = [&](std::int64_t lo, std::int64_t hi) -> std::int64_t {
    if (hi <= lo || hi - lo >= static_cast<std::int64_t>(sentinel)) return 0;
    return std::llround(std::ldexp(1.0, 62 - frac_bits(s)) * std::ldexp(1.0, frac_bits(s)) /
                        static_cast<double>(hi - lo));
  };
  d.trap.insert(d.trap.end(), {ka, kb, kc, kd, slope(ka, kb), slope(kc, kd)});
}

void build_inputs(const Fis& fis, Data& d) {
  d.term_begin.push_back(0);
  d.curve_points = d.scalar == Scalar::q15 ? 257 : 1025;
  for (const auto& v : fis.inputs()) {
    d.in_min.push_back(v.min);
    d.in_max.push_back(v.max);
    for (const Term& t : v.terms) {
      if (is_fixed(d.scalar)) {
        add_trap(t, v, d.scalar, d);
      } else {
        d.term_shape.push_back(static_cast<unsigned char>(t.shape));
        d.param_begin.push_back(static_cast<int>(d.params.size()));
        d.params.insert(d.params.end(), t.params.begin(), t.params.end());
        if (!fuzzy::is_piecewise_linear(t.shape)) d.use_smooth = true;
      }
    }
    d.term_begin.push_back(d.term_begin.back() + static_cast<int>(v.terms.size()));
  }
  d.num_terms = static_cast<std::size_t>(d.term_begin.back());
}

void build_outputs(const Fis& fis, const CodegenOptions& opt, Data& d, std::string_view source) {
  const Spelling& sp = opt.spelling;
  const Scalar s = d.scalar;
  for (const auto& v : fis.outputs()) {
    d.out_min.push_back(v.min);
    d.out_max.push_back(v.max);
    d.out_mid_r.push_back((v.min + v.max) / 2);
    d.out_mid_q.push_back(std::llround(code_of(s, v.min, v.max, (v.min + v.max) / 2)));
  }
  if (fis.type() == FisType::sugeno) {
    d.sugeno = 1;
    d.use_sugeno = true;
    return;
  }
  if (opt.centroid == DefuzzMode::exact) {
    if (is_fixed(s))
      unsupported(setting(sp, "centroid", "exact") + " needs floating point (" +
                      scalar_flag(s, sp) + " is integer-only); use " +
                      setting(sp, "scalar", "double or float") + ", or " +
                      setting(sp, "centroid", "sampled"),
                  source);
    if (fis.defuzz() != fuzzy::Defuzz::centroid)
      unsupported(setting(sp, "centroid", "exact") +
                      " supports DefuzzMethod 'centroid' only (this FIS has '" +
                      std::string(fuzzy::to_string(fis.defuzz())) + "'); use " +
                      setting(sp, "centroid", "sampled"),
                  source);
    const Op imp = fis.implication(), agg = fis.aggregation();
    if (!(imp == Op::min || imp == Op::prod || imp == Op::algebraic_product) ||
        !(agg == Op::max || agg == Op::sum || agg == Op::bounded_sum))
      unsupported(setting(sp, "centroid", "exact") +
                      " needs min or prod implication and max, sum or bounded_sum aggregation (the "
                      "cases the engine integrates in closed form); use " +
                      setting(sp, "centroid", "sampled"),
                  source);
    d.exact = 1;
    d.use_exact = true;
    d.knot_begin.push_back(0);
    for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
      const auto& v = fis.outputs()[j];
      for (int g = d.slot_begin[j]; g < d.slot_begin[j + 1]; ++g) {
        const Term& t = v.terms[static_cast<std::size_t>(d.slot_term[static_cast<std::size_t>(g)])];
        const int hedge = d.slot_hedge[static_cast<std::size_t>(g)];
        if (!fuzzy::is_piecewise_linear(t.shape) || (hedge != 0 && hedge != 10))
          unsupported(
              setting(sp, "centroid", "exact") +
                  " needs piecewise-linear output sets (trimf, trapmf, linsmf, linzmf without "
                  "hedges): output '" +
                  v.name + "' term '" + t.name + "' is not; use " +
                  setting(sp, "centroid", "sampled"),
              source);
        fuzzy::Knot k[4];
        const std::size_t n = fuzzy::piecewise_linear_knots(t.shape, t.params, k);
        for (std::size_t i = 0; i < n; ++i) {
          d.knot_x.push_back(k[i].x - v.min);  // from the range's lower end (kernel.h)
          d.knot_y.push_back(d.slot_not[static_cast<std::size_t>(g)] ? 1.0 - k[i].y : k[i].y);
        }
        d.knot_begin.push_back(static_cast<int>(d.knot_x.size()));
      }
    }
    // breakpoints: 2 ends + per set its knots and a clip point per segment
    std::size_t most = 0;
    for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
      std::size_t n = 2;
      if (fis.aggregation() == Op::max) {
        for (int g = d.slot_begin[j]; g < d.slot_begin[j + 1]; ++g)
          n += 2 * static_cast<std::size_t>(d.knot_begin[static_cast<std::size_t>(g) + 1] -
                                            d.knot_begin[static_cast<std::size_t>(g)]);
      } else {
        for (int r = 0; r < d.num_rules; ++r) {
          const int sl = d.cons_slot[static_cast<std::size_t>(r * d.num_outputs) + j];
          if (sl < 0) continue;
          const auto g = static_cast<std::size_t>(d.slot_begin[j] + sl);
          n += 2 * static_cast<std::size_t>(d.knot_begin[g + 1] - d.knot_begin[g]);
        }
      }
      most = std::max(most, n);
    }
    d.max_breaks = most;
    return;
  }
  // sampled
  if (opt.points > kMaxCodegenPoints)
    unsupported("codegen takes at most " + std::to_string(kMaxCodegenPoints) + " " +
                    spell(sp, "points") + " (got " + std::to_string(opt.points) +
                    "): the generated tables hold every point of every consequent set",
                source);
  {
    const double bytes = static_cast<double>(opt.points) *
                         static_cast<double>(std::max(d.slot_begin.back(), 1)) *
                         (s == Scalar::double_ || s == Scalar::q31 ? 8.0 : 4.0);
    if (bytes > static_cast<double>(kMaxTableBytes))
      unsupported(setting(sp, "points", std::to_string(opt.points)) + " needs " +
                      std::to_string(static_cast<long long>(bytes)) +
                      " bytes of sampled sets (estimated), over the cap of " +
                      std::to_string(kMaxTableBytes) + " bytes",
                  source);
  }
  d.use_sampled = true;
  d.points = static_cast<int>(opt.points);
  const fuzzy::Defuzz df = fis.defuzz();
  d.use_bisector = df == fuzzy::Defuzz::bisector;
  d.use_maxima = df == fuzzy::Defuzz::mom || df == fuzzy::Defuzz::som || df == fuzzy::Defuzz::lom;
  const double one = std::ldexp(1.0, frac_bits(s));
  for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
    const auto& v = fis.outputs()[j];
    const std::vector<double> x = fuzzy::linspace(v.min, v.max, opt.points);
    for (double xi : x) {
      d.xs_r.push_back(xi);
      d.xs_q.push_back(std::llround(code_of(s, v.min, v.max, xi)));
    }
    if (d.use_maxima && is_fixed(s)) {  // rank of |x|, ties equal
      std::vector<double> a(x.size());
      for (std::size_t i = 0; i < x.size(); ++i)
        a[i] = std::fabs(x[i]);
      std::vector<double> sorted = a;
      std::sort(sorted.begin(), sorted.end());
      sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
      for (double ai : a)
        d.xs_abs_rank.push_back(static_cast<unsigned>(
            std::lower_bound(sorted.begin(), sorted.end(), ai) - sorted.begin()));
    }
    for (int g = d.slot_begin[j]; g < d.slot_begin[j + 1]; ++g) {
      const Term& t = v.terms[static_cast<std::size_t>(d.slot_term[static_cast<std::size_t>(g)])];
      const std::size_t first_r = d.table_r.size();
      for (double xi : x) {
        const double mu = fuzzy::sampled_clause_degree(fuzzy::membership(t, xi),
                                                       d.slot_not[static_cast<std::size_t>(g)] != 0,
                                                       d.slot_hedge[static_cast<std::size_t>(g)]);
        d.table_r.push_back(mu);
        d.table_q.push_back(std::llround(mu * one));
      }
      // the points outside which the slot's degree is 0 (the engine's support)
      auto support = [&](const auto& table, std::vector<int>& out) {
        std::size_t i0 = 0, i1 = x.size();
        while (i0 < x.size() && table[first_r + i0] == 0)
          ++i0;
        while (i1 > i0 && table[first_r + i1 - 1] == 0)
          --i1;
        out.push_back(static_cast<int>(i0));
        out.push_back(static_cast<int>(i1));
      };
      support(d.table_r, d.support_r);
      support(d.table_q, d.support_q);
    }
  }
}

void build_table(const Fis& fis, const CodegenOptions& opt, Data& d, std::string_view source) {
  const Spelling& sp = opt.spelling;
  const std::size_t n_in = fis.inputs().size(), n_out = fis.outputs().size();
  if (opt.table.size() != n_in)
    unsupported(spell(sp, "table") + " needs one grid size per input (" + std::to_string(n_in) +
                    "), got " + std::to_string(opt.table.size()),
                source);
  if (n_in > kMaxTableInputs)
    unsupported(
        spell(sp, "table") + " takes at most " + std::to_string(kMaxTableInputs) + " inputs",
        source);
  double entries = static_cast<double>(n_out);
  for (std::size_t i = 0; i < n_in; ++i) {
    if (opt.table[i] < 2)
      unsupported(spell(sp, "table") + ": input '" + fis.inputs()[i].name +
                      "' needs at least 2 grid points",
                  source);
    entries *= static_cast<double>(opt.table[i]);
  }
  const double bytes = entries * (opt.scalar == Scalar::double_ ? 8
                                  : opt.scalar == Scalar::q15   ? 2
                                                                : 4);
  if (bytes > static_cast<double>(kMaxTableBytes))
    unsupported(spell(sp, "table") +
                    " grid too large: " + std::to_string(static_cast<long long>(bytes)) +
                    " bytes estimated (" + std::to_string(static_cast<long long>(entries)) +
                    " values), over the cap of " + std::to_string(kMaxTableBytes) + " bytes",
                source);
  d.table_mode = true;
  for (std::size_t g : opt.table)
    d.grid.push_back(static_cast<int>(g));
  for (const auto& v : fis.inputs()) {
    d.in_min.push_back(v.min);
    d.in_max.push_back(v.max);
  }
  for (const auto& v : fis.outputs()) {
    d.out_min.push_back(v.min);
    d.out_max.push_back(v.max);
  }
  EvalOptions eo;
  eo.mode = opt.centroid;
  eo.points = opt.points;
  const Engine engine(fis, eo);
  auto ws = engine.make_workspace();
  const auto total = static_cast<std::size_t>(entries) / n_out;
  std::vector<double> in(n_in), out(n_out);
  std::vector<std::vector<double>> values(n_out, std::vector<double>(total));
  for (std::size_t k = 0; k < total; ++k) {
    if ((k & 1023) == 0) throw_if_interrupted();  // a large table takes seconds
    std::size_t rest = k;
    for (std::size_t i = 0; i < n_in; ++i) {
      const std::size_t g = opt.table[i], at = rest % g;
      rest /= g;
      const auto& v = fis.inputs()[i];
      in[i] = at + 1 == g ? v.max
                          : v.min + (v.max - v.min) *
                                        (static_cast<double>(at) / static_cast<double>(g - 1));
    }
    engine.evaluate(in, out, ws);
    for (std::size_t j = 0; j < n_out; ++j)
      values[j][k] = out[j];
  }
  for (std::size_t j = 0; j < n_out; ++j) {
    const auto& v = fis.outputs()[j];
    for (double y : values[j]) {
      d.grid_r.push_back(y);
      d.grid_q.push_back(std::llround(
          std::clamp(code_of(d.scalar, v.min, v.max, y), io_min(d.scalar), io_max(d.scalar))));
    }
  }
}

// Every number the files hold must be a literal of the scalar type: finite, within float's
// range for float; and each variable's range must be resolvable in it.
void check_numbers(const Fis& fis, const Data& d, const Spelling& sp, std::string_view source) {
  const Scalar s = d.scalar;
  const double flt_max = static_cast<double>(std::numeric_limits<float>::max());
  auto range = [&](const Variable& v, const char* what) {
    const double w = v.max - v.min;
    const std::string name = std::string(what) + " '" + v.name + "'";
    if (!std::isfinite(w))
      unsupported("the range of " + name + " is wider than a double holds (" + number(v.min) +
                      " to " + number(v.max) + ")",
                  source);
    if (s == Scalar::float_) {
      const double mag = std::max(std::fabs(v.min), std::fabs(v.max));
      if (mag > flt_max)
        unsupported(scalar_flag(s, sp) + ": the range of " + name + " (" + number(v.min) + " to " +
                        number(v.max) + ") is beyond float's; use " +
                        setting(sp, "scalar", "double"),
                    source);
      if (w < std::ldexp(mag, -12))
        unsupported(scalar_flag(s, sp) + " cannot resolve the range of " + name + " (" +
                        number(v.min) + " to " + number(v.max) +
                        "): its width is below 1/4096 of its magnitude; use " +
                        setting(sp, "scalar", "double"),
                    source);
    }
  };
  for (const auto& v : fis.inputs())
    range(v, "input");
  for (const auto& v : fis.outputs())
    range(v, "output");
  if (is_fixed(s)) return;
  const std::pair<const char*, const std::vector<double>*> arrays[] = {
      {"a term parameter", &d.params},
      {"a rule weight", &d.weight_r},
      {"a sampled degree", &d.table_r},
      {"a sample point", &d.xs_r},
      {"a knot", &d.knot_x},
      {"a Sugeno coefficient", &d.sparams_r},
      {"a table value", &d.grid_r}};
  for (const auto& [what, values] : arrays)
    for (double v : *values)
      if (!std::isfinite(v) || (s == Scalar::float_ && std::fabs(v) > flt_max))
        unsupported(scalar_flag(s, sp) + ": " + what + " (" + number(v) + ") is not a finite " +
                        std::string(to_string(s)) +
                        (s == Scalar::float_ ? "; use " + setting(sp, "scalar", "double") : ""),
                    source);
}

}  // namespace

Data build(const Fis& fis, const CodegenOptions& opt, std::string_view source) {
  Data d;
  d.scalar = opt.scalar;
  d.num_inputs = static_cast<int>(fis.inputs().size());
  d.num_outputs = static_cast<int>(fis.outputs().size());
  if (fis.rules().size() > 32767) unsupported("more than 32767 rules", source);
  if (!opt.table.empty()) {
    build_table(fis, opt, d, source);
    return d;
  }
  check_ops(fis, opt.scalar, opt.spelling, source);
  d.and_op = op_code(fis.and_method());
  d.or_op = op_code(fis.or_method());
  d.imp_op = op_code(fis.implication());
  d.agg_op = op_code(fis.aggregation());
  d.defuzz = static_cast<int>(fis.defuzz());
  build_inputs(fis, d);
  build_rules(fis, d, opt.spelling, source);
  if (is_fixed(d.scalar)) {
    const double one = std::ldexp(1.0, frac_bits(d.scalar));
    for (double w : d.weight_r)
      d.weight_q.push_back(std::llround(w * one));
  }
  build_outputs(fis, opt, d, source);
  check_numbers(fis, d, opt.spelling, source);
  return d;
}

}  // namespace ridelab::codegen::detail
