#include "ridelab/codegen/codegen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <regex>
#include <type_traits>
#include <utility>

#include "ridelab/codegen/kernel_text.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/version.hpp"

// The kernel's types, once per scalar type, each in its own namespace.
#define RL_DOUBLE 0
#define RL_FLOAT 1
#define RL_Q15 2
#define RL_Q31 3
namespace ridelab::codegen::k_double {
#define RL_KIND RL_DOUBLE
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_double
namespace ridelab::codegen::k_float {
#define RL_KIND RL_FLOAT
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_float
namespace ridelab::codegen::k_q15 {
#define RL_KIND RL_Q15
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_q15
namespace ridelab::codegen::k_q31 {
#define RL_KIND RL_Q31
#define RL_NS(x) x
#include "ridelab/codegen/kernel_types.h"
#undef RL_KIND
#undef RL_NS
}  // namespace ridelab::codegen::k_q31

// ridelab's own compilations of the kernel (kernel_tu.c.in)
extern "C" {
int ridelab_cg_eval_double(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_float(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q15(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q31(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_double_table(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_float_table(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q15_table(const void* m, const void* in, void* out, void* s);
int ridelab_cg_eval_q31_table(const void* m, const void* in, void* out, void* s);
}

namespace ridelab::codegen {
namespace {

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

bool is_fixed(Scalar s) noexcept {
  return s == Scalar::q15 || s == Scalar::q31;
}
int io_bits(Scalar s) noexcept {
  return s == Scalar::q15 ? 16 : 32;
}
int frac_bits(Scalar s) noexcept {
  return s == Scalar::q15 ? 15 : 30;
}
int sub_bits(Scalar s) noexcept {
  return s == Scalar::q15 ? 16 : 0;
}
double io_min(Scalar s) noexcept {
  return -std::ldexp(1.0, io_bits(s) - 1);
}
double io_max(Scalar s) noexcept {
  return std::ldexp(1.0, io_bits(s) - 1) - 1;
}

// The code of x on [lo, hi] (fractional): QMIN at lo, QMAX at hi.
double code_of(Scalar s, double lo, double hi, double x) {
  return io_min(s) + (x - lo) / (hi - lo) * (io_max(s) - io_min(s));
}
double value_of(Scalar s, double lo, double hi, double code) {
  return lo + (code - io_min(s)) * ((hi - lo) / (io_max(s) - io_min(s)));
}

int op_code(Op op) {
  return static_cast<int>(op);
}

struct Slot {
  int term;
  bool negated;
  int hedge;
};

// Everything the C model holds, before it is typed for one scalar.
struct Data {
  Scalar scalar = Scalar::double_;
  bool table_mode = false;
  int num_inputs = 0, num_outputs = 0, num_rules = 0, sugeno = 0;
  int and_op = 0, or_op = 0, imp_op = 0, agg_op = 0, defuzz = 0, exact = 0, points = 0;
  std::vector<int> term_begin, param_begin, slot_begin, knot_begin, slot_param, grid;
  std::vector<int> support_r, support_q;  // sampled: per slot its nonzero points [i0, i1)
  std::vector<int> slot_term;             // per slot: its output term
  std::vector<unsigned char> term_shape, ante_not, ante_hedge, rule_or, slot_not, slot_hedge,
      slot_linear;
  std::vector<short> ante_term, cons_slot;
  std::vector<short> ante_power, hedge_key;  // fixed point: hedges as curves
  std::vector<std::int64_t> hedge_curve_q;
  int hedge_points = 0;
  // floating point
  std::vector<double> in_min, in_max, params, weight_r, out_min, out_max, out_mid_r, table_r, xs_r,
      knot_x, knot_y, sparams_r, grid_r;
  // fixed point
  std::vector<int> term_curve;  // fixed point: smooth terms as curves
  std::vector<std::int64_t> curve_q;
  int curve_points = 0;
  std::vector<std::int64_t> trap, weight_q, out_mid_q, table_q, xs_q, sparams_q, grid_q;
  std::vector<unsigned> xs_abs_rank;
  // the kernel's switches
  bool use_curve = false, use_power_curve = false;
  bool use_smooth = false, use_pow = false, use_sqrt = false, use_sampled = false,
       use_exact = false, use_sugeno = false, use_bisector = false, use_maxima = false;
  // scratch sizes
  std::size_t num_terms = 0, max_sets = 1, max_breaks = 2, max_slots = 1;
};

[[noreturn]] void unsupported(const std::string& what, std::string_view source) {
  throw FisError("codegen: " + what, std::string(source));
}

std::string number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Text for a C comment: no "*/" or "/*" (which would end it or nest one), printable ASCII only.
std::string comment_safe(std::string_view t) {
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += c;
    } else if (u < 0x20 || u >= 0x7f) {
      out += '?';
    } else if ((c == '*' || c == '/') && i + 1 < t.size() && t[i + 1] == (c == '*' ? '/' : '*')) {
      out += c;
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

std::string scalar_flag(Scalar s) {
  return "--scalar " + std::string(to_string(s));
}

// ---- building the data ---------------------------------------------------------------------

void check_ops(const Fis& fis, Scalar s, std::string_view source) {
  if (!is_fixed(s)) return;
  // sum as an AND/OR/implication would leave [0, 1]; fixed point keeps degrees in it
  const std::pair<const char*, Op> roles[] = {{"AndMethod", fis.and_method()},
                                              {"OrMethod", fis.or_method()},
                                              {"ImpMethod", fis.implication()}};
  for (const auto& [role, op] : roles)
    if (op == Op::sum)
      unsupported(scalar_flag(s) + " does not support " + role +
                      " 'sum' (unbounded: fixed point keeps degrees in [0, 1]); use --scalar "
                      "float or double",
                  source);
  const Op agg = fis.aggregation();
  if (agg == Op::sum && s == Scalar::q15 && fis.rules().size() > 65535)
    unsupported("--scalar q15 with AggMethod 'sum' takes at most 65535 rules", source);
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

void build_rules(const Fis& fis, Data& d, std::string_view source) {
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
          unsupported(scalar_flag(sc) + ": output '" + var.name + "' term '" + t.name +
                          "' reaches " + number(reach) +
                          " codes, beyond 2^39: its coefficients are too large for fixed "
                          "point; use --scalar float or double",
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
      unsupported("--centroid exact needs floating point (" + scalar_flag(s) +
                      " is integer-only); use --scalar double or float, or --centroid sampled",
                  source);
    if (fis.defuzz() != fuzzy::Defuzz::centroid)
      unsupported("--centroid exact supports DefuzzMethod 'centroid' only (this FIS has '" +
                      std::string(fuzzy::to_string(fis.defuzz())) + "'); use --centroid sampled",
                  source);
    const Op imp = fis.implication(), agg = fis.aggregation();
    if (!(imp == Op::min || imp == Op::prod || imp == Op::algebraic_product) ||
        !(agg == Op::max || agg == Op::sum || agg == Op::bounded_sum))
      unsupported(
          "--centroid exact needs min or prod implication and max, sum or bounded_sum "
          "aggregation (the cases the engine integrates in closed form); use "
          "--centroid sampled",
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
              "--centroid exact needs piecewise-linear output sets (trimf, trapmf, "
              "linsmf, linzmf without hedges): output '" +
                  v.name + "' term '" + t.name + "' is not; use --centroid sampled",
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
    unsupported("codegen takes at most " + std::to_string(kMaxCodegenPoints) + " --points (got " +
                    std::to_string(opt.points) +
                    "): the generated tables hold every point of every consequent set",
                source);
  {
    const double bytes = static_cast<double>(opt.points) *
                         static_cast<double>(std::max(d.slot_begin.back(), 1)) *
                         (s == Scalar::double_ || s == Scalar::q31 ? 8.0 : 4.0);
    if (bytes > static_cast<double>(kMaxTableBytes))
      unsupported("--points " + std::to_string(opt.points) + " needs " +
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
  const std::size_t n_in = fis.inputs().size(), n_out = fis.outputs().size();
  if (opt.table.size() != n_in)
    unsupported("--table needs one grid size per input (" + std::to_string(n_in) + "), got " +
                    std::to_string(opt.table.size()),
                source);
  if (n_in > kMaxTableInputs)
    unsupported("--table takes at most " + std::to_string(kMaxTableInputs) + " inputs", source);
  double entries = static_cast<double>(n_out);
  for (std::size_t i = 0; i < n_in; ++i) {
    if (opt.table[i] < 2)
      unsupported("--table: input '" + fis.inputs()[i].name + "' needs at least 2 grid points",
                  source);
    entries *= static_cast<double>(opt.table[i]);
  }
  const double bytes = entries * (opt.scalar == Scalar::double_ ? 8
                                  : opt.scalar == Scalar::q15   ? 2
                                                                : 4);
  if (bytes > static_cast<double>(kMaxTableBytes))
    unsupported("--table grid too large: " + std::to_string(static_cast<long long>(bytes)) +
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
void check_numbers(const Fis& fis, const Data& d, std::string_view source) {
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
        unsupported("--scalar float: the range of " + name + " (" + number(v.min) + " to " +
                        number(v.max) + ") is beyond float's; use --scalar double",
                    source);
      if (w < std::ldexp(mag, -12))
        unsupported("--scalar float cannot resolve the range of " + name + " (" + number(v.min) +
                        " to " + number(v.max) +
                        "): its width is below 1/4096 of its magnitude; use --scalar double",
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
        unsupported(scalar_flag(s) + ": " + what + " (" + number(v) + ") is not a finite " +
                        std::string(to_string(s)) +
                        (s == Scalar::float_ ? "; use --scalar double" : ""),
                    source);
}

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
  check_ops(fis, opt.scalar, source);
  d.and_op = op_code(fis.and_method());
  d.or_op = op_code(fis.or_method());
  d.imp_op = op_code(fis.implication());
  d.agg_op = op_code(fis.aggregation());
  d.defuzz = static_cast<int>(fis.defuzz());
  build_inputs(fis, d);
  build_rules(fis, d, source);
  if (is_fixed(d.scalar)) {
    const double one = std::ldexp(1.0, frac_bits(d.scalar));
    for (double w : d.weight_r)
      d.weight_q.push_back(std::llround(w * one));
  }
  build_outputs(fis, opt, d, source);
  check_numbers(fis, d, source);
  return d;
}

}  // namespace

// ---- the model typed for one scalar, evaluated by ridelab's compilation of the kernel -------

namespace {
struct KDouble {
  using rl_real = k_double::rl_real;
  using rl_model = k_double::rl_model;
  using rl_scratch = k_double::rl_scratch;
};
struct KFloat {
  using rl_real = k_float::rl_real;
  using rl_model = k_float::rl_model;
  using rl_scratch = k_float::rl_scratch;
};
struct KQ15 {
  using rl_io = k_q15::rl_io;
  using rl_deg = k_q15::rl_deg;
  using rl_wide = k_q15::rl_wide;
  using rl_model = k_q15::rl_model;
  using rl_scratch = k_q15::rl_scratch;
};
struct KQ31 {
  using rl_io = k_q31::rl_io;
  using rl_deg = k_q31::rl_deg;
  using rl_wide = k_q31::rl_wide;
  using rl_model = k_q31::rl_model;
  using rl_scratch = k_q31::rl_scratch;
};
}  // namespace

struct CompiledModel::Impl {
  Data data;
  struct Buffers {  // evaluate(): the inputs and outputs in the C function's types
    std::vector<float> f_in, f_out;
    std::vector<std::int16_t> q15_in, q15_out;
    std::vector<std::int32_t> q31_in, q31_out;
  } buffers;
  std::vector<std::shared_ptr<void>> pool;
  std::shared_ptr<void> model;
  std::shared_ptr<void> scratch;
  int (*eval)(const void*, const void*, void*, void*) = nullptr;
  unsigned long* ops = nullptr;

  template <class T, class S>
  const T* keep(const std::vector<S>& v) {
    if (v.empty()) return nullptr;
    auto buf = std::make_shared<std::vector<T>>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      (*buf)[i] = static_cast<T>(v[i]);
    pool.push_back(buf);
    return buf->data();
  }
  template <class T>
  T* scratch_array(std::size_t n) {
    auto buf = std::make_shared<std::vector<T>>(std::max<std::size_t>(n, 1));
    pool.push_back(buf);
    return buf->data();
  }

  template <class M>
  void fill_common(M& m) {
    const Data& d = data;
    m.num_inputs = d.num_inputs;
    m.num_outputs = d.num_outputs;
    m.num_rules = d.num_rules;
    m.sugeno = d.sugeno;
    m.and_op = d.and_op;
    m.or_op = d.or_op;
    m.imp_op = d.imp_op;
    m.agg_op = d.agg_op;
    m.defuzz = d.defuzz;
    m.exact = d.exact;
    m.points = d.points;
    m.term_begin = keep<int>(d.term_begin);
    m.ante_term = keep<short>(d.ante_term);
    m.ante_not = keep<unsigned char>(d.ante_not);
    m.ante_hedge = keep<unsigned char>(d.ante_hedge);
    m.rule_or = keep<unsigned char>(d.rule_or);
    m.cons_slot = keep<short>(d.cons_slot);
    m.slot_begin = keep<int>(d.slot_begin);
    m.slot_not = keep<unsigned char>(d.slot_not);
    m.slot_hedge = keep<unsigned char>(d.slot_hedge);
    m.slot_linear = keep<unsigned char>(d.slot_linear);
    m.slot_param = keep<int>(d.slot_param);
    m.grid = keep<int>(d.grid);
  }

  template <class K>
  void make_floating() {
    using real = typename K::rl_real;
    auto m = std::make_shared<typename K::rl_model>();
    fill_common(*m);
    const Data& d = data;
    m->in_min = keep<real>(d.in_min);
    m->in_max = keep<real>(d.in_max);
    m->term_shape = keep<unsigned char>(d.term_shape);
    m->param_begin = keep<int>(d.param_begin);
    m->params = keep<real>(d.params);
    m->weight = keep<real>(d.weight_r);
    m->out_mid = keep<real>(d.out_mid_r);
    m->out_min = keep<real>(d.out_min);
    m->out_max = keep<real>(d.out_max);
    m->table = keep<real>(d.table_r);
    m->support = keep<int>(d.support_r);
    m->xs = keep<real>(d.xs_r);
    m->knot_begin = keep<int>(d.knot_begin);
    m->knot_x = keep<real>(d.knot_x);
    m->knot_y = keep<real>(d.knot_y);
    m->sparams = keep<real>(d.sparams_r);
    m->grid_values = keep<real>(d.grid_r);
    auto s = std::make_shared<typename K::rl_scratch>();
    s->mu = scratch_array<real>(d.num_terms);
    s->w = scratch_array<real>(static_cast<std::size_t>(d.num_rules));
    s->agg = scratch_array<real>(static_cast<std::size_t>(d.points));
    s->slot_w = scratch_array<real>(d.max_slots);
    s->fired = scratch_array<int>(static_cast<std::size_t>(d.num_rules));
    s->brk = scratch_array<real>(d.max_breaks);
    s->set_w = scratch_array<real>(d.max_sets);
    s->set_slot = scratch_array<int>(d.max_sets);
    s->ga = scratch_array<real>(d.max_sets);
    s->gb = scratch_array<real>(d.max_sets);
    s->ops = 0;
    ops = &s->ops;
    model = m;
    scratch = s;
  }

  template <class K>
  void make_fixed() {
    using io = typename K::rl_io;
    using deg = typename K::rl_deg;
    using wide = typename K::rl_wide;
    auto m = std::make_shared<typename K::rl_model>();
    fill_common(*m);
    const Data& d = data;
    m->trap = keep<wide>(d.trap);
    m->term_curve = keep<int>(d.term_curve);
    m->ante_power = keep<short>(d.ante_power);
    m->hedge_key = keep<short>(d.hedge_key);
    m->hedge_curve = keep<deg>(d.hedge_curve_q);
    m->hedge_n = static_cast<int>(d.hedge_key.size());
    m->hedge_points = d.hedge_points;
    m->curve = keep<deg>(d.curve_q);
    m->curve_points = d.curve_points;
    m->weight = keep<deg>(d.weight_q);
    m->out_mid = keep<io>(d.out_mid_q);
    m->table = keep<deg>(d.table_q);
    m->support = keep<int>(d.support_q);
    m->xs = keep<wide>(d.xs_q);
    m->xs_abs_rank = keep<unsigned>(d.xs_abs_rank);
    m->sparams = keep<wide>(d.sparams_q);
    m->grid_values = keep<io>(d.grid_q);
    auto s = std::make_shared<typename K::rl_scratch>();
    s->mu = scratch_array<deg>(d.num_terms);
    s->w = scratch_array<deg>(static_cast<std::size_t>(d.num_rules));
    s->agg = scratch_array<deg>(static_cast<std::size_t>(d.points));
    s->slot_w = scratch_array<deg>(d.max_slots);
    s->fired = scratch_array<int>(static_cast<std::size_t>(d.num_rules));
    s->ops = 0;
    ops = &s->ops;
    model = m;
    scratch = s;
  }
};

CompiledModel::CompiledModel(const Fis& fis, const CodegenOptions& options, std::string_view source)
    : impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  impl_->data = build(fis, options, source);
  const bool table = impl_->data.table_mode;
  switch (options.scalar) {
    case Scalar::double_:
      impl_->make_floating<KDouble>();
      impl_->eval = table ? ridelab_cg_eval_double_table : ridelab_cg_eval_double;
      break;
    case Scalar::float_:
      impl_->make_floating<KFloat>();
      impl_->eval = table ? ridelab_cg_eval_float_table : ridelab_cg_eval_float;
      break;
    case Scalar::q15:
      impl_->make_fixed<KQ15>();
      impl_->eval = table ? ridelab_cg_eval_q15_table : ridelab_cg_eval_q15;
      break;
    case Scalar::q31:
      impl_->make_fixed<KQ31>();
      impl_->eval = table ? ridelab_cg_eval_q31_table : ridelab_cg_eval_q31;
      break;
  }
  auto& b = impl_->buffers;
  const auto n = static_cast<std::size_t>(impl_->data.num_inputs);
  const auto m = static_cast<std::size_t>(impl_->data.num_outputs);
  if (options.scalar == Scalar::float_) b.f_in.resize(n), b.f_out.resize(m);
  if (options.scalar == Scalar::q15) b.q15_in.resize(n), b.q15_out.resize(m);
  if (options.scalar == Scalar::q31) b.q31_in.resize(n), b.q31_out.resize(m);
  guard.release();
}

CompiledModel::~CompiledModel() {
  delete impl_;
}
CompiledModel::CompiledModel(CompiledModel&& o) noexcept : impl_(std::exchange(o.impl_, nullptr)) {}
CompiledModel& CompiledModel::operator=(CompiledModel&& o) noexcept {
  if (this != &o) {
    delete impl_;
    impl_ = std::exchange(o.impl_, nullptr);
  }
  return *this;
}

Scalar CompiledModel::scalar() const noexcept {
  return impl_->data.scalar;
}
std::size_t CompiledModel::num_inputs() const noexcept {
  return static_cast<std::size_t>(impl_->data.num_inputs);
}
std::size_t CompiledModel::num_outputs() const noexcept {
  return static_cast<std::size_t>(impl_->data.num_outputs);
}
unsigned long CompiledModel::last_ops() const noexcept {
  return *impl_->ops;
}

std::int64_t CompiledModel::input_code(std::size_t i, double x) const {
  const Data& d = impl_->data;
  const double c = code_of(d.scalar, d.in_min[i], d.in_max[i], x);
  if (std::isnan(c)) return 0;
  return std::llround(std::clamp(c, io_min(d.scalar), io_max(d.scalar)));
}
double CompiledModel::input_value(std::size_t i, std::int64_t code) const {
  const Data& d = impl_->data;
  if (code == static_cast<std::int64_t>(io_max(d.scalar))) return d.in_max[i];
  if (code == static_cast<std::int64_t>(io_min(d.scalar))) return d.in_min[i];
  return value_of(d.scalar, d.in_min[i], d.in_max[i], static_cast<double>(code));
}
double CompiledModel::output_value(std::size_t j, std::int64_t code) const {
  const Data& d = impl_->data;
  return value_of(d.scalar, d.out_min[j], d.out_max[j], static_cast<double>(code));
}

int CompiledModel::evaluate_raw(const void* in, void* out) const {
  *impl_->ops = 0;
  return impl_->eval(impl_->model.get(), in, out, impl_->scratch.get());
}

int CompiledModel::evaluate(const double* in, double* out) const {
  // the C function's own types, through buffers kept for the purpose (no allocation per call):
  // float(x) or the code of x in, the value or the code's value out
  const auto as = [&](auto& ti, auto& to) {
    using T = typename std::decay_t<decltype(ti)>::value_type;
    const bool fixed = is_fixed(scalar());
    for (std::size_t i = 0; i < ti.size(); ++i)
      ti[i] = fixed ? static_cast<T>(input_code(i, in[i])) : static_cast<T>(in[i]);
    const int st = evaluate_raw(ti.data(), to.data());
    for (std::size_t j = 0; j < to.size(); ++j)
      out[j] =
          fixed ? output_value(j, static_cast<std::int64_t>(to[j])) : static_cast<double>(to[j]);
    return st;
  };
  auto& b = impl_->buffers;
  switch (scalar()) {
    case Scalar::double_:
      return evaluate_raw(in, out);
    case Scalar::float_:
      return as(b.f_in, b.f_out);
    case Scalar::q15:
      return as(b.q15_in, b.q15_out);
    case Scalar::q31:
      return as(b.q31_in, b.q31_out);
  }
  return 2;
}

// ---- names ---------------------------------------------------------------------------------

std::string_view to_string(Scalar s) noexcept {
  switch (s) {
    case Scalar::double_:
      return "double";
    case Scalar::float_:
      return "float";
    case Scalar::q15:
      return "q15";
    case Scalar::q31:
      return "q31";
  }
  return "?";
}

Scalar scalar_from_string(std::string_view s) {
  for (Scalar k : {Scalar::double_, Scalar::float_, Scalar::q15, Scalar::q31})
    if (s == to_string(k)) return k;
  throw FisError("codegen: unknown --scalar '" + std::string(s) +
                 "'; expected double, float, q15 or q31");
}

bool is_c_identifier(std::string_view s) noexcept {
  static constexpr std::string_view keywords[] = {
      "auto",     "break",  "case",   "char",     "const",     "continue", "default",  "do",
      "double",   "else",   "enum",   "extern",   "float",     "for",      "goto",     "if",
      "inline",   "int",    "long",   "register", "restrict",  "return",   "short",    "signed",
      "sizeof",   "static", "struct", "switch",   "typedef",   "union",    "unsigned", "void",
      "volatile", "while",  "_Bool",  "_Complex", "_Imaginary"};
  if (s.empty() || s.size() > kMaxPrefix) return false;
  // reserved for the implementation (C99 7.1.3): __x and _X
  if (s[0] == '_' && s.size() > 1 && (s[1] == '_' || (s[1] >= 'A' && s[1] <= 'Z'))) return false;
  const auto alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  for (auto k : keywords)
    if (s == k) return false;
  // the generated file's own names
  if (s.substr(0, 3) == "rl_" || s.substr(0, 3) == "RL_") return false;
  return true;
}

std::string c_identifier(std::string_view name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    s += ok ? c : '_';
  }
  while (s.size() > 1 && s.back() == '_')
    s.pop_back();
  if (s.empty() || s == "_") s = "fis";
  if (s[0] >= '0' && s[0] <= '9') s = "fis_" + s;
  if (s.size() > kMaxPrefix - 4) s.resize(kMaxPrefix - 4);
  if (!is_c_identifier(s)) s = "fis_" + s;
  return s;
}

// ---- measuring -----------------------------------------------------------------------------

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

// ---- writing the files ---------------------------------------------------------------------

namespace ridelab::codegen {
namespace {

// The shortest decimal that reads back as the same double (or float): 0.1, not
// 0.10000000000000001.
std::string real_literal(double v, bool as_float) {
  char buf[48];
  if (as_float) {
    const float f = static_cast<float>(v);
    for (int digits = 6; digits <= 9; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(f));
      if (std::strtof(buf, nullptr) == f) break;
    }
  } else {
    for (int digits = 15; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
  }
  std::string s = buf;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  if (as_float) s += 'f';
  return s;
}

// The kernel as written into PREFIX.c: RL_NS(x) is x, the operation counters are gone.
std::string kernel_for_file(std::string_view text) {
  static const std::regex ns(R"(RL_NS\((\w+)\))");
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(at, end - at));
    at = end + 1;
    const auto first = line.find_first_not_of(' ');
    if (first != std::string::npos && (line.compare(first, 7, "RL_OPS(") == 0 ||
                                       line.find("unsigned long ops;") != std::string::npos))
      continue;
    out += std::regex_replace(line, ns, "$1");
    out += '\n';
  }
  return out;
}

struct Emitter {
  std::string text;
  std::size_t bytes = 0;
  std::vector<std::pair<std::string, std::string>> fields;  // model field = array

  template <class T, class F>
  void array(const std::string& field, const char* ctype, std::size_t elem_bytes,
             const std::vector<T>& v, F format) {
    if (v.empty()) return;
    const std::string name = "rl_tab_" + field;
    text += "static const " + std::string(ctype) + " " + name + "[" + std::to_string(v.size()) +
            "] = {";
    std::size_t col = 1000;
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::string item = format(v[i]);
      if (i + 1 < v.size()) item += ',';
      if (col + item.size() + 1 > 96) {
        text += "\n   ";
        col = 3;
      }
      text += ' ' + item;
      col += item.size() + 1;
    }
    text += "};\n";
    bytes += v.size() * elem_bytes;
    fields.emplace_back(field, name);
  }
};

std::string options_text(const CodegenOptions& opt, const std::string& prefix) {
  std::string s = "--name " + prefix + " --scalar " + std::string(to_string(opt.scalar)) +
                  " --centroid " + std::string(fuzzy::to_string(opt.centroid));
  if (opt.centroid == DefuzzMode::sampled) s += " --points " + std::to_string(opt.points);
  if (!opt.table.empty()) {
    s += " --table ";
    for (std::size_t i = 0; i < opt.table.size(); ++i)
      s += (i ? "," : "") + std::to_string(opt.table[i]);
  }
  return s;
}

std::string io_ctype(Scalar s) {
  switch (s) {
    case Scalar::double_:
      return "double";
    case Scalar::float_:
      return "float";
    case Scalar::q15:
      return "int16_t";
    case Scalar::q31:
      return "int32_t";
  }
  return "double";
}

}  // namespace

Generated generate(const Fis& fis, const CodegenOptions& options, std::string_view source) {
  Generated g;
  g.prefix = options.name.empty() ? c_identifier(fis.name()) : options.name;
  if (!is_c_identifier(g.prefix))
    throw FisError("codegen: --name '" + g.prefix +
                       "' is not a valid C identifier for the prefix (letters, digits and '_', "
                       "not starting with a digit, not a C keyword, not reserved (__x, _X), not "
                       "starting with rl_, at most " +
                       std::to_string(kMaxPrefix) +
                       " characters: PREFIX_evaluate must stay within C99's 31 significant "
                       "characters of an external name)",
                   std::string(source));
  if (options.centroid == DefuzzMode::sampled && options.points < 2)
    throw FisError("codegen: --points must be at least 2", std::string(source));
  const CompiledModel cm(fis, options, source);
  g.accuracy = measure(fis, options, cm);
  for (const auto& o : g.accuracy.outputs)
    if (!std::isfinite(o.bound_rel) || !std::isfinite(o.max_abs))
      throw FisError("codegen: output '" + o.name +
                         "': the error against the engine is not "
                         "finite (" +
                         number(o.max_abs) + "): " + std::string(to_string(options.scalar)) +
                         " cannot represent this FIS; try --scalar double",
                     std::string(source));
  const Data& d = cm.impl_->data;
  const Scalar s = options.scalar;
  const bool fixed = is_fixed(s), as_float = s == Scalar::float_;
  const std::string P = g.prefix;
  std::string PU = P;
  for (char& c : PU)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));

  // the constant tables
  Emitter e;
  auto ints = [](auto v) { return std::to_string(v); };
  auto reals = [as_float](double v) { return real_literal(v, as_float); };
  const std::size_t real_bytes = as_float ? 4 : 8;
  const std::size_t deg_bytes = s == Scalar::q15 ? 4 : 8, io_bytes = s == Scalar::q15 ? 2 : 4;
  e.array("term_begin", "int", 4, d.term_begin, ints);
  e.array("ante_term", "short", 2, d.ante_term, ints);
  e.array("ante_not", "unsigned char", 1, d.ante_not, ints);
  e.array("ante_hedge", "unsigned char", 1, d.ante_hedge, ints);
  e.array("rule_or", "unsigned char", 1, d.rule_or, ints);
  e.array("cons_slot", "short", 2, d.cons_slot, ints);
  e.array("slot_begin", "int", 4, d.slot_begin, ints);
  if (d.use_sugeno) {
    e.array("slot_not", "unsigned char", 1, d.slot_not, ints);
    e.array("slot_hedge", "unsigned char", 1, d.slot_hedge, ints);
    e.array("slot_linear", "unsigned char", 1, d.slot_linear, ints);
    e.array("slot_param", "int", 4, d.slot_param, ints);
  }
  e.array("grid", "int", 4, d.grid, ints);
  if (!fixed) {
    e.array("in_min", "rl_real", real_bytes, d.in_min, reals);
    e.array("in_max", "rl_real", real_bytes, d.in_max, reals);
    if (!d.table_mode) {
      e.array("term_shape", "unsigned char", 1, d.term_shape, ints);
      e.array("param_begin", "int", 4, d.param_begin, ints);
      // padded: gcc 12 -O2 -Warray-bounds reads the switch's other shapes' p[3] into a
      // one-term FIS's three parameters
      std::vector<double> padded = d.params;
      padded.insert(padded.end(), 4, 0.0);
      e.array("params", "rl_real", real_bytes, padded, reals);
      e.array("weight", "rl_real", real_bytes, d.weight_r, reals);
      e.array("out_mid", "rl_real", real_bytes, d.out_mid_r, reals);
      e.array("out_min", "rl_real", real_bytes, d.out_min, reals);
      e.array("out_max", "rl_real", real_bytes, d.out_max, reals);
      e.array("table", "rl_real", real_bytes, d.table_r, reals);
      e.array("support", "int", 4, d.support_r, ints);
      e.array("xs", "rl_real", real_bytes, d.xs_r, reals);
      e.array("knot_begin", "int", 4, d.knot_begin, ints);
      e.array("knot_x", "rl_real", real_bytes, d.knot_x, reals);
      e.array("knot_y", "rl_real", real_bytes, d.knot_y, reals);
      e.array("sparams", "rl_real", real_bytes, d.sparams_r, reals);
    }
    e.array("grid_values", "rl_real", real_bytes, d.grid_r, reals);
  } else {
    if (!d.table_mode) {
      e.array("trap", "rl_wide", 8, d.trap, ints);
      if (d.use_power_curve) {
        e.array("ante_power", "short", 2, d.ante_power, ints);
        e.array("hedge_key", "short", 2, d.hedge_key, ints);
        e.array("hedge_curve", "rl_deg", deg_bytes, d.hedge_curve_q, ints);
      }
      if (d.use_curve) {
        e.array("term_curve", "int", 4, d.term_curve, ints);
        e.array("curve", "rl_deg", deg_bytes, d.curve_q, ints);
      }
      e.array("weight", "rl_deg", deg_bytes, d.weight_q, ints);
      e.array("out_mid", "rl_io", io_bytes, d.out_mid_q, ints);
      e.array("table", "rl_deg", deg_bytes, d.table_q, ints);
      e.array("support", "int", 4, d.support_q, ints);
      e.array("xs", "rl_wide", 8, d.xs_q, ints);
      e.array("xs_abs_rank", "unsigned int", 4, d.xs_abs_rank, ints);
      e.array("sparams", "rl_wide", 8, d.sparams_q, ints);
    }
    e.array("grid_values", "rl_io", io_bytes, d.grid_q, ints);
  }
  g.table_bytes = e.bytes;

  // the comment both files start with
  const auto& acc = g.accuracy;
  std::string about;
  about += " * Generated by ridelab " + std::string(kVersion) +
           " (`ridelab fis codegen`); do not edit.\n";
  about += " * Source: " + std::string(source) + " (FIS '" + fis.name() + "', " +
           std::string(fuzzy::to_string(fis.type())) + ", " + std::to_string(fis.inputs().size()) +
           (fis.inputs().size() == 1 ? " input, " : " inputs, ") +
           std::to_string(fis.outputs().size()) +
           (fis.outputs().size() == 1 ? " output, " : " outputs, ") +
           std::to_string(fis.rules().size()) + " rules)\n";
  about += " * Options: " + options_text(options, P) + "\n";
  about += " * Method: " +
           std::string(d.table_mode ? "a lookup table of the engine's outputs on an even grid, "
                                      "multilinear interpolation between its points"
                       : d.sugeno   ? "Sugeno inference"
                       : d.exact    ? "Mamdani inference, exact centroid (closed-form "
                                      "integrals of the piecewise-linear sets)"
                                    : "Mamdani inference, sampled defuzzification (MATLAB's)") +
           "; inputs are clamped to their ranges.\n";
  if (fixed) {
    const int bits = io_bits(s);
    about += " * Scalar: " + std::string(to_string(s)) +
             ", integer-only arithmetic. Every input and output is\n" + " *   an int" +
             std::to_string(bits) + "_t code q scaled to its variable's range:\n" +
             " *   x = MIN + (q - CODE_MIN) * (MAX - MIN) / (CODE_MAX - CODE_MIN), CODE_MIN = -2^" +
             std::to_string(bits - 1) + ", CODE_MAX = 2^" + std::to_string(bits - 1) +
             " - 1,\n *   so CODE_MIN is MIN and CODE_MAX is MAX. Degrees are Q" +
             std::to_string(frac_bits(s)) + " internally; outputs saturate at the range ends.\n";
  } else {
    about += " * Scalar: " + std::string(to_string(s)) +
             ", inputs and outputs in the variables' units.\n";
  }
  about += " * Accuracy against ridelab's engine with the same options, measured on " +
           std::to_string(acc.checked()) + " check inputs\n *   (" +
           std::to_string(acc.random_inputs) + " random, " + std::to_string(acc.knot_inputs) +
           " at the knots" +
           (acc.grid_inputs ? ", " + std::to_string(acc.grid_inputs) + " on a denser grid" : "") +
           "), as the input the C function receives:\n";
  for (std::size_t j = 0; j < acc.outputs.size(); ++j) {
    const auto& o = acc.outputs[j];
    about += " *   output '" + o.name + "': max error " + number(o.max_abs) + " (" +
             number(o.max_rel) + " of its range); bit-identical on " + std::to_string(o.identical) +
             "; bound stated: " + number(o.bound_rel) + " of the range\n";
    if (o.nan_both)
      about += " *     (on " + std::to_string(o.nan_both) +
               " of them the engine gives NaN, and so does the code: left out)\n";
    if (o.nan_mismatch)
      about += " *     (on " + std::to_string(o.nan_mismatch) +
               " of them one side was NaN and the other not, e.g. a 0/0 in an operator: left "
               "out)\n";
  }
  about += " * Worst path: " + std::to_string(acc.worst_ops) +
           " arithmetic operations (+ - * / and compares of values, the most over the check "
           "inputs).\n";
  about += " * Constant tables: " + std::to_string(g.table_bytes) + " bytes.\n";
  about = comment_safe(about);
  double bound = 0;
  for (const auto& o : acc.outputs)
    bound = std::max(bound, o.bound_rel);

  // PREFIX.h
  std::string& h = g.header;
  h += "/* " + P + ".h: a fuzzy inference system as dependency-free C99.\n" + about + " */\n";
  h += "#ifndef " + PU + "_H\n#define " + PU + "_H\n\n#include <stdint.h>\n\n";
  h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  h += "#define " + PU + "_NUM_INPUTS " + std::to_string(fis.inputs().size()) + "\n";
  h += "#define " + PU + "_NUM_OUTPUTS " + std::to_string(fis.outputs().size()) + "\n";
  if (P != PU)  // the counts under the prefix as given too: PREFIX_evaluate(in[PREFIX_NUM_INPUTS])
    h += "#define " + P + "_NUM_INPUTS " + PU + "_NUM_INPUTS\n#define " + P + "_NUM_OUTPUTS " + PU +
         "_NUM_OUTPUTS\n";
  for (std::size_t i = 0; i < fis.inputs().size(); ++i) {
    const auto& v = fis.inputs()[i];
    h += "/* input " + std::to_string(i) + ": '" + comment_safe(v.name) + "' */\n";
    h += "#define " + PU + "_INPUT" + std::to_string(i) + "_MIN (" + real_literal(v.min, false) +
         ")\n";
    h += "#define " + PU + "_INPUT" + std::to_string(i) + "_MAX (" + real_literal(v.max, false) +
         ")\n";
  }
  for (std::size_t j = 0; j < fis.outputs().size(); ++j) {
    const auto& v = fis.outputs()[j];
    h += "/* output " + std::to_string(j) + ": '" + comment_safe(v.name) + "' */\n";
    h += "#define " + PU + "_OUTPUT" + std::to_string(j) + "_MIN (" + real_literal(v.min, false) +
         ")\n";
    h += "#define " + PU + "_OUTPUT" + std::to_string(j) + "_MAX (" + real_literal(v.max, false) +
         ")\n";
  }
  if (fixed) {
    h += "#define " + PU + "_CODE_MIN (" + std::to_string(static_cast<long long>(io_min(s))) +
         (s == Scalar::q31 ? "L" : "") + ")\n";
    h += "#define " + PU + "_CODE_MAX (" + std::to_string(static_cast<long long>(io_max(s))) +
         (s == Scalar::q31 ? "L" : "") + ")\n";
  }
  h += "/* the largest error against the engine, over each output's range (see above) */\n";
  h += "#define " + PU + "_ERROR_BOUND " + real_literal(bound, false) + "\n";
  h += "#define " + PU + "_OK 0\n";
  h += "#define " + PU + "_NO_RULE_FIRED 1 /* an output is its range's midpoint, as in MATLAB */\n";
  if (!fixed)
    h += "#define " + PU +
         "_INVALID_INPUT 2 /* an input was NaN or infinite: the outputs are NaN */\n";
  h += "\n/* Evaluates the FIS: returns " + PU +
       "_OK or the flag above (the worst over the outputs). */\n";
  const std::string io = io_ctype(s);
  const std::string signature = "int " + P + "_evaluate(const " + io + " in[" + PU +
                                "_NUM_INPUTS], " + io + " out[" + PU + "_NUM_OUTPUTS])";
  h += signature + ";\n\n#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + PU + "_H */\n";

  // PREFIX.c
  std::string& c = g.source;
  c += "/* " + P + ".c: a fuzzy inference system as dependency-free C99 (" + P + ".h).\n" + about +
       " * No allocation, no recursion, no global mutable state: the scratch is on the stack.\n "
       "*/\n";
  c += "#include \"" + P + ".h\"\n\n#include <stddef.h>\n#include <stdint.h>\n";
  const bool math = !fixed && !d.table_mode && (d.use_smooth || d.use_pow);
  if (math) c += "#include <math.h>\n";
  c += "\n#define RL_DOUBLE 0\n#define RL_FLOAT 1\n#define RL_Q15 2\n#define RL_Q31 3\n";
  c += std::string("#define RL_KIND ") +
       (s == Scalar::double_  ? "RL_DOUBLE"
        : s == Scalar::float_ ? "RL_FLOAT"
        : s == Scalar::q15    ? "RL_Q15"
                              : "RL_Q31") +
       "\n";
  auto flag = [&](const char* name, bool on) {
    c += std::string("#define ") + name + (on ? " 1\n" : " 0\n");
  };
  flag("RL_USE_TABLE", d.table_mode);
  flag("RL_USE_SMOOTH", d.use_smooth);
  flag("RL_USE_POW", d.use_pow);
  flag("RL_USE_SQRT", d.use_sqrt);
  flag("RL_USE_CURVE", d.use_curve);
  flag("RL_USE_POWER_CURVE", d.use_power_curve);
  flag("RL_USE_SAMPLED", d.use_sampled);
  flag("RL_USE_EXACT", d.use_exact);
  flag("RL_USE_SUGENO", d.use_sugeno);
  flag("RL_USE_BISECTOR", d.use_bisector);
  flag("RL_USE_MAXIMA", d.use_maxima);
  c += "#define RL_MAX_INPUTS " + std::to_string(std::max(1, d.num_inputs)) + "\n\n";
  c += kernel_for_file(kernel_types_text);
  c += "\n";
  c += kernel_for_file(kernel_code_text);
  c += "\n/* ---- the FIS "
       "---------------------------------------------------------------------------- */\n";
  c += e.text;
  c += "\nstatic const rl_model rl_the_model = {\n";
  c += "    .num_inputs = " + std::to_string(d.num_inputs) + ",\n";
  c += "    .num_outputs = " + std::to_string(d.num_outputs) + ",\n";
  c += "    .num_rules = " + std::to_string(d.num_rules) + ",\n";
  c += "    .sugeno = " + std::to_string(d.sugeno) + ",\n";
  c += "    .and_op = " + std::to_string(d.and_op) + ",\n";
  c += "    .or_op = " + std::to_string(d.or_op) + ",\n";
  c += "    .imp_op = " + std::to_string(d.imp_op) + ",\n";
  c += "    .agg_op = " + std::to_string(d.agg_op) + ",\n";
  c += "    .defuzz = " + std::to_string(d.defuzz) + ",\n";
  c += "    .exact = " + std::to_string(d.exact) + ",\n";
  c += "    .points = " + std::to_string(d.points) + ",\n";
  if (d.use_curve) c += "    .curve_points = " + std::to_string(d.curve_points) + ",\n";
  if (d.use_power_curve)
    c += "    .hedge_n = " + std::to_string(d.hedge_key.size()) +
         ",\n    .hedge_points = " + std::to_string(d.hedge_points) + ",\n";
  for (const auto& [field, name] : e.fields)
    c += "    ." + field + " = " + name + ",\n";
  c += "};\n\n";
  // at least 2: gcc 12 -O2 -Warray-bounds misreads loops from 1 over one-element arrays
  auto size = [](std::size_t n) { return std::to_string(std::max<std::size_t>(n, 2)); };
  c += signature + " {\n";
  if (d.table_mode) {
    c += "  rl_scratch s;\n  s.mu = NULL;\n  s.w = NULL;\n  s.agg = NULL;\n  s.slot_w = NULL;\n"
         "  s.fired = NULL;\n";
    if (!fixed)
      c += "  s.brk = NULL;\n  s.set_w = NULL;\n  s.set_slot = NULL;\n  s.ga = NULL;\n  s.gb = "
           "NULL;\n";
  } else {
    c += "  rl_deg mu[" + size(d.num_terms) + "];\n";
    c += "  rl_deg w[" + size(static_cast<std::size_t>(d.num_rules)) + "];\n";
    if (d.use_sampled) {
      c += "  rl_deg agg[" + size(static_cast<std::size_t>(d.points)) + "], slot_w[" +
           size(d.max_slots) + "];\n";
      c += "  int fired[" + size(static_cast<std::size_t>(d.num_rules)) + "];\n";
    }
    if (d.use_exact) {
      c += "  rl_real brk[" + size(d.max_breaks) + "], set_w[" + size(d.max_sets) + "], ga[" +
           size(d.max_sets) + "], gb[" + size(d.max_sets) + "];\n";
      c += "  int set_slot[" + size(d.max_sets) + "];\n";
    }
    c += "  rl_scratch s;\n  s.mu = mu;\n  s.w = w;\n";
    c += d.use_sampled ? "  s.agg = agg;\n  s.slot_w = slot_w;\n  s.fired = fired;\n"
                       : "  s.agg = NULL;\n  s.slot_w = NULL;\n  s.fired = NULL;\n";
    if (!fixed) {
      if (d.use_exact)
        c += "  s.brk = brk;\n  s.set_w = set_w;\n  s.set_slot = set_slot;\n  s.ga = ga;\n  s.gb = "
             "gb;\n";
      else
        c += "  s.brk = NULL;\n  s.set_w = NULL;\n  s.set_slot = NULL;\n  s.ga = NULL;\n  s.gb = "
             "NULL;\n";
    }
  }
  c += "  return rl_eval(&rl_the_model, in, out, &s);\n}\n";
  return g;
}

}  // namespace ridelab::codegen
