#include "ridelab/fuzzy/engine.hpp"

#include "ridelab/fuzzy/detail/engine_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ridelab/fuzzy/error.hpp"

namespace ridelab::fuzzy {

using detail::EngineCore;

std::string_view to_string(DefuzzMode m) noexcept {
  return m == DefuzzMode::sampled ? "sampled" : "exact";
}
std::string_view to_string(InputPolicy p) noexcept {
  return p == InputPolicy::clamp ? "clamp" : "as-is";
}
std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::no_rule_fired:
      return "no rule fired";
    case Status::invalid_input:
      return "invalid input";
  }
  return "?";
}

std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> x(n);
  const double n1 = static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = lo + (static_cast<double>(i) * (hi - lo)) / n1;
  x.front() = lo;
  x.back() = hi;
  return x;
}

std::span<const double> Workspace::aggregated_samples(std::size_t output) const noexcept {
  if (points_ == 0 || (output + 1) * points_ > samples_.size()) return {};
  return std::span<const double>(samples_).subspan(output * points_, points_);
}

namespace {

// Points where a smooth term may change curvature sharply: quadrature splits there.
void smooth_breakpoints(const Term& t, std::vector<double>& out) {
  const auto& p = t.params;
  switch (t.shape) {
    case Shape::gaussmf:
      out.insert(out.end(), {p[1] - 3 * std::fabs(p[0]), p[1], p[1] + 3 * std::fabs(p[0])});
      break;
    case Shape::gauss2mf:
      out.insert(out.end(), {p[1] - 3 * std::fabs(p[0]), p[1], p[3], p[3] + 3 * std::fabs(p[2])});
      break;
    case Shape::gbellmf:
      out.insert(out.end(), {p[2] - std::fabs(p[0]), p[2], p[2] + std::fabs(p[0])});
      break;
    case Shape::sigmf:
      out.push_back(p[1]);
      break;
    case Shape::dsigmf:
    case Shape::psigmf:
      out.insert(out.end(), {p[1], p[3]});
      break;
    case Shape::smf:
    case Shape::zmf:
      out.insert(out.end(), {p[0], (p[0] + p[1]) / 2, p[1]});
      break;
    case Shape::pimf:
      out.insert(out.end(), {p[0], (p[0] + p[1]) / 2, p[1], p[2], (p[2] + p[3]) / 2, p[3]});
      break;
    default: {
      Knot k[4];
      const std::size_t n = piecewise_linear_knots(t.shape, t.params, k);
      for (std::size_t i = 0; i < n; ++i)
        out.push_back(k[i].x);
    }
  }
}

}  // namespace

EngineCore::EngineCore(Fis fis, EvalOptions options) : fis_(std::move(fis)), options_(options) {
  if (options_.points < 2 || options_.points > kMaxPoints)
    throw FisError("the number of sample points must be between 2 and " +
                   std::to_string(kMaxPoints) + ", got " + std::to_string(options_.points));
  const auto& in = fis_.inputs();
  term_offset_.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    term_offset_[i] = total_terms_;
    total_terms_ += in[i].terms.size();
  }
  const auto& rules = fis_.rules();
  // Each distinct antecedent clause becomes a literal evaluated once per call, and only the
  // input terms some literal needs are evaluated.
  std::vector<bool> term_used(total_terms_, false);
  std::vector<std::uint32_t> rule_begin{0};  // rule r: rule_literal_[begin[r], begin[r+1])
  for (const Rule& rule : rules) {
    for (std::size_t i = 0; i < rule.antecedents.size(); ++i) {
      const Clause& c = rule.antecedents[i];
      if (!c.used()) continue;
      const auto flat =
          static_cast<std::uint32_t>(term_offset_[i] + static_cast<std::size_t>(c.term));
      term_used[flat] = true;
      if (!c.negated && c.hedge_code == 0) {  // a plain clause is its term's membership
        rule_literal_.push_back(flat);
        continue;
      }
      std::size_t l = 0;
      while (l < literals_.size() &&
             !(literals_[l].term == flat && literals_[l].negated == c.negated &&
               literals_[l].hedge_code == c.hedge_code))
        ++l;
      if (l == literals_.size()) literals_.push_back(Literal{flat, c.negated, c.hedge_code});
      rule_literal_.push_back(static_cast<std::uint32_t>(total_terms_ + l));
    }
    rule_begin.push_back(static_cast<std::uint32_t>(rule_literal_.size()));
    rule_code_.push_back(RuleCode{rule_begin[rule_begin.size() - 2], rule_begin.back(), rule.weight,
                                  rule.connection == Connection::and_});
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::vector<bool> used(
        term_used.begin() + static_cast<std::ptrdiff_t>(term_offset_[i]),
        term_used.begin() + static_cast<std::ptrdiff_t>(term_offset_[i] + in[i].terms.size()));
    cells_.emplace_back(in[i], used, static_cast<std::uint32_t>(term_offset_[i]));
  }
  min_max_ = fis_.and_method() == Op::min && fis_.or_method() == Op::max;
  for (const RuleCode& rc : rule_code_)
    rule_weight_.push_back(rc.weight);
  one_literal_ = static_cast<std::uint32_t>(total_terms_ + literals_.size());
  zero_literal_ = one_literal_ + 1;
  for (const RuleCode& rc : rule_code_)
    max_literals_ = std::max<std::size_t>(max_literals_, rc.end - rc.begin);
  for (const RuleCode& rc : rule_code_) {
    padded_literal_.insert(padded_literal_.end(), rule_literal_.begin() + rc.begin,
                           rule_literal_.begin() + rc.end);
    padded_literal_.resize(padded_literal_.size() + max_literals_ - (rc.end - rc.begin),
                           rc.and_ ? one_literal_ : zero_literal_);
  }
  plan_rule_guards();
  const bool mamdani = fis_.type() == FisType::mamdani;
  const bool pl_ops = (fis_.implication() == Op::min || fis_.implication() == Op::prod ||
                       fis_.implication() == Op::algebraic_product) &&
                      (fis_.aggregation() == Op::max || fis_.aggregation() == Op::sum ||
                       fis_.aggregation() == Op::bounded_sum);
  outputs_.resize(fis_.outputs().size());
  for (std::size_t j = 0; j < outputs_.size(); ++j) {
    auto& plan = outputs_[j];
    const auto& var = fis_.outputs()[j];
    plan.rule_slot.assign(rules.size(), -1);
    for (std::size_t r = 0; r < rules.size(); ++r) {
      const Clause& c = rules[r].consequents[j];
      if (!c.used()) continue;
      int found = -1;
      for (std::size_t s = 0; s < plan.slots.size(); ++s) {
        const Slot& sl = plan.slots[s];
        if (sl.term == c.term && sl.negated == c.negated && sl.hedge_code == c.hedge_code) {
          found = static_cast<int>(s);
          break;
        }
      }
      if (found < 0) {
        plan.slots.push_back(Slot{c.term, c.negated, c.hedge_code});
        found = static_cast<int>(plan.slots.size() - 1);
      }
      plan.rule_slot[r] = found;
    }
    if (!mamdani) continue;
    if (options_.mode == DefuzzMode::sampled) {
      const std::size_t n = options_.points;
      plan.x = linspace(var.min, var.max, n);
      plan.table.resize(plan.slots.size() * n);
      for (std::size_t s = 0; s < plan.slots.size(); ++s) {
        const Slot& sl = plan.slots[s];
        const Term& t = var.terms[sl.term];
        for (std::size_t i = 0; i < n; ++i)
          plan.table[s * n + i] =
              sampled_clause_degree(membership(t, plan.x[i]), sl.negated, sl.hedge_code);
        std::size_t i0 = 0, i1 = n;
        while (i0 < n && plan.table[s * n + i0] == 0)
          ++i0;
        while (i1 > i0 && plan.table[s * n + i1 - 1] == 0)
          --i1;
        plan.support.emplace_back(static_cast<std::uint32_t>(i0), static_cast<std::uint32_t>(i1));
      }
    } else {
      bool analytic = pl_ops;
      for (const Slot& sl : plan.slots) {
        const Term& t = var.terms[sl.term];
        if (!is_piecewise_linear(t.shape) || (sl.hedge_code != 0 && sl.hedge_code != 10))
          analytic = false;
        smooth_breakpoints(t, plan.smooth_breaks);
      }
      plan.analytic = analytic;
      if (analytic) plan_segments(j);
      std::sort(plan.smooth_breaks.begin(), plan.smooth_breaks.end());
      plan.smooth_breaks.erase(std::unique(plan.smooth_breaks.begin(), plan.smooth_breaks.end()),
                               plan.smooth_breaks.end());
      const Defuzz d = fis_.defuzz();
      if (!analytic && (d == Defuzz::mom || d == Defuzz::som || d == Defuzz::lom))
        throw FisError("output '" + var.name + "': exact " + std::string(to_string(d)) +
                       " needs piecewise-linear output sets (trimf, trapmf, linsmf, linzmf "
                       "without hedges; min or prod implication; max, sum or bounded_sum "
                       "aggregation); use the sampled mode for this FIS");
    }
    const std::size_t sets = fis_.aggregation() == Op::max ? plan.slots.size() : rules.size();
    max_sets_ = std::max(max_sets_, sets);
  }
  plan_rule_code();
}

void EngineCore::prepare(Workspace& ws) const {
  ws.inputs_.resize(fis_.inputs().size());
  ws.cell_.resize(fis_.inputs().size());
  ws.strengths_.resize(fis_.rules().size());
  ws.status_.resize(fis_.outputs().size());
  ws.literal_.resize(total_terms_ + literals_.size() + 2);
  ws.literal_[one_literal_] = 1.0;
  ws.literal_[zero_literal_] = 0.0;
  ws.fired_.resize(fis_.rules().size() + 1);
  std::size_t slots = 0;
  for (const auto& p : outputs_)
    slots = std::max(slots, p.slots.size());
  ws.slot_w_.resize(slots);
  ws.active_.resize(slots + 1);
  if (fis_.type() == FisType::mamdani && options_.mode == DefuzzMode::sampled) {
    ws.points_ = options_.points;
    ws.samples_.resize(options_.points * outputs_.size());
  }
  if (options_.mode == DefuzzMode::exact) {
    // Typical sizes, so that evaluate() rarely grows them; vectors keep their capacity, so
    // after the first evaluations of a run there is no allocation at all.
    ws.breaks_.reserve(4 * max_sets_ + 2 + 64);
    ws.cuts_.reserve(16 * max_sets_ + 256);
    ws.pieces_.reserve(16 * max_sets_ + 256);
    ws.sets_.reserve(max_sets_);
    ws.line_a_.reserve(max_sets_);
    ws.line_b_.reserve(max_sets_);
    std::size_t segments = 0;
    for (const auto& p : outputs_)
      segments = std::max(segments, p.segments.size());
    ws.implied_.reserve(2 * segments + 8);
    ws.set_begin_.reserve(max_sets_ + 1);
    ws.cursor_.reserve(max_sets_);
  }
}

std::span<const double> EngineCore::sample_points(std::size_t output) const noexcept {
  if (output >= outputs_.size()) return {};
  return outputs_[output].x;
}

inline void EngineCore::rule_strength(std::uint32_t r, const double* lit,
                                      Workspace& ws) const noexcept {
  const RuleCode& rc = rule_code_[r];
  const std::uint32_t* idx = rule_literal_.data();
  double v;
  if (min_max_) {  // the same operations as the folds of min and max below
    const std::uint32_t* l = padded_literal_.data() + r * max_literals_;
    v = lit[l[0]];  // = min(1, lit) and max(0, lit): literals are in [0, 1]
    if (rc.and_) {
      for (std::size_t k = 1; k < max_literals_; ++k)
        v = std::min(v, lit[l[k]]);
    } else {
      for (std::size_t k = 1; k < max_literals_; ++k)
        v = std::max(v, lit[l[k]]);
    }
  } else {
    const Op op = rc.and_ ? fis_.and_method() : fis_.or_method();
    Fold f = fold_start(op);
    for (std::uint32_t k = rc.begin; k < rc.end; ++k)
      fold_step(op, f, lit[idx[k]]);
    v = fold_finish(op, f);
  }
  const double w = rc.weight * v;
  ws.strengths_[r] = w;
  ws.fired_[ws.fired_n_] = r;  // kept when the rule fired: no branch on it
  ws.fired_n_ += static_cast<std::size_t>(w != 0);
}

namespace {

// The max fold of a strength v >= 0 onto slot s: w[s] = max(w[s], v), and a slot that turns
// positive is appended to active[0, n) (no branch: the entry is kept only then).
inline void fold_onto(double* w, std::uint32_t* active, std::size_t& n, std::uint32_t s,
                      double v) noexcept {
  const double before = w[s], after = std::max(before, v);
  active[n] = s;
  n += static_cast<std::size_t>(after > 0) - static_cast<std::size_t>(before > 0);
  w[s] = after;
}

// AND rules under min, from their code (rule, slot, literals): strengths, the fired list and,
// when `fuse`, the max fold onto the slots. L literals per rule (0: `stride` - 2 at run time).
template <std::size_t L, bool fuse>
void and_min_rules(const std::uint32_t* e, std::size_t n, std::size_t stride, const double* lit,
                   const double* weight, double* strength, std::uint32_t* fired, std::size_t& nf,
                   double* slot_w, std::uint32_t* active, std::size_t& na) noexcept {
  const std::size_t lits = L > 0 ? L : stride - 2;
  std::size_t f = nf, a = na;
  for (std::size_t k = 0; k < n; ++k, e += stride) {
    const std::uint32_t r = e[0];
    double v = lit[e[2]];  // = min(1, lit): literals are in [0, 1]
    for (std::size_t q = 1; q < lits; ++q)
      v = std::min(v, lit[e[2 + q]]);
    const double w = weight[r] * v;
    strength[r] = w;
    fired[f] = r;  // kept when the rule fired: no branch on it (w >= 0, so fired is w > 0)
    f += static_cast<std::size_t>(w > 0);
    if constexpr (fuse) fold_onto(slot_w, active, a, e[1], w);
  }
  nf = f;
  na = a;
}

}  // namespace

void EngineCore::firing_strengths(std::span<const double> x, Workspace& ws) const noexcept {
  // literal_ holds every term's membership, then the negated or hedged clauses
  double* mu = ws.literal_.data();
  const TermCells* cells = cells_.data();
  std::uint32_t* cell = ws.cell_.data();
  const std::size_t n_in = cells_.size();
  for (std::size_t i = 0; i < n_in; ++i) {
    const double xi = x[i];
    const std::uint32_t c = cells[i].cell(xi);
    cell[i] = c;
    cells[i].evaluate(xi, c, mu);
  }
  double* lit = mu;
  const std::size_t n_lit = literals_.size();
  for (std::size_t l = 0; l < n_lit; ++l) {
    const Literal& c = literals_[l];
    lit[total_terms_ + l] = clause_degree(mu[c.term], c.negated, c.hedge_code);
  }
  if (!guarded_) {  // every rule is written
    ws.folded_ = false;
    ws.fired_n_ = 0;
    ws.strengths_clean_ = true;
    for (std::uint32_t r = 0; r < rule_code_.size(); ++r)
      rule_strength(r, lit, ws);
    return;
  }
  // every rule not visited has strength +0.0: reset those the last call set
  if (ws.strengths_clean_) {
    for (std::size_t k = 0; k < ws.fired_n_; ++k)
      ws.strengths_[ws.fired_[k]] = 0.0;
  } else {
    std::fill(ws.strengths_.begin(), ws.strengths_.end(), 0.0);
    ws.strengths_clean_ = true;
  }
  ws.fired_n_ = 0;
  const std::uint32_t c1 = ws.cell_[pivot_[0]];
  const std::uint32_t c2 = pivot_[1] < cells_.size() ? ws.cell_[pivot_[1]] : 0;
  const std::uint32_t combo = c1 * combo_cells2_ + c2;
  ws.folded_ = fused_fold_;
  if (!code_begin_.empty()) {
    const std::uint32_t* e = code_.data() + std::size_t{code_begin_[combo]} * code_stride_;
    const std::size_t n = code_begin_[combo + 1] - code_begin_[combo];
    double* w = ws.slot_w_.data();
    std::size_t na = 0;
    if (fused_fold_) clear_slots(ws);
    auto run = [&]<std::size_t L, bool fuse>() {
      and_min_rules<L, fuse>(e, n, code_stride_, lit, rule_weight_.data(), ws.strengths_.data(),
                             ws.fired_.data(), ws.fired_n_, w, ws.active_.data(), na);
    };
    const std::size_t lits = code_stride_ - 2;
    if (fused_fold_) {
      if (lits == 3)
        run.template operator()<3, true>();
      else if (lits == 2)
        run.template operator()<2, true>();
      else
        run.template operator()<0, true>();
      ws.active_n_ = na;
    } else {
      run.template operator()<0, false>();
    }
  }
  for (std::uint32_t k = combo_begin_[combo]; k < combo_begin_[combo + 1]; ++k) {
    const std::uint32_t r = combo_rule_[k];
    const std::size_t before = ws.fired_n_;
    rule_strength(r, lit, ws);
    if (fused_fold_ && ws.fired_n_ != before)  // fold it too
      fold_onto(ws.slot_w_.data(), ws.active_.data(), ws.active_n_,
                static_cast<std::uint32_t>(outputs_[0].rule_slot[r]), ws.strengths_[r]);
  }
}

void EngineCore::plan_rule_guards() {
  const auto& rules = fis_.rules();
  const Op and_op = fis_.and_method();
  if (and_op != Op::min && and_op != Op::prod && and_op != Op::algebraic_product) return;
  // The term guarding rule r on input i: that of its clause there, when the clause is plain or
  // hedged (a hedge of 0 is 0), not negated, in an AND rule.
  auto guard = [&](std::size_t r, std::size_t i) -> int {
    const Rule& rule = rules[r];
    if (rule.connection != Connection::and_ || !rule.antecedents[i].used() ||
        rule.antecedents[i].negated)
      return -1;
    return static_cast<int>(term_offset_[i]) + rule.antecedents[i].term;
  };
  // Pivots: the inputs that guard the most rules over the most cells.
  const std::size_t n_in = fis_.inputs().size();
  auto score = [&](std::size_t i) {
    std::size_t covered = 0;
    for (std::size_t r = 0; r < rules.size(); ++r)
      covered += guard(r, i) >= 0;
    return covered * (cells_[i].cell_count() - 1);
  };
  std::size_t p1 = n_in, p2 = n_in, s1 = 0, s2 = 0;
  for (std::size_t i = 0; i < n_in; ++i) {
    const std::size_t sc = score(i);
    if (sc > s1) {
      p2 = p1;
      s2 = s1;
      p1 = i;
      s1 = sc;
    } else if (sc > s2) {
      p2 = i;
      s2 = sc;
    }
  }
  if (s1 == 0) return;
  // may rule r fire in cell c of input i? (always, when i is no pivot or does not guard it)
  auto possible = [&](std::size_t r, std::size_t i, std::uint32_t c) {
    const int g = i < n_in ? guard(r, i) : -1;
    if (g < 0) return true;
    const auto l = cells_[i].listed(c);
    return std::find(l.begin(), l.end(), static_cast<std::uint32_t>(g)) != l.end();
  };
  auto cells = [&](std::size_t i) { return i < n_in ? cells_[i].cell_count() : 1u; };
  // the lists' total length and the number of combinations kept bounded (a few MB): drop the
  // second pivot, then guarding, if too long
  constexpr std::size_t kMaxEntries = std::size_t{1} << 20;
  auto entries = [&](std::size_t second) {
    std::size_t total = 0;
    for (std::size_t r = 0; r < rules.size(); ++r) {
      std::size_t n1 = 0, n2 = 0;
      for (std::uint32_t c = 0; c < cells(p1); ++c)
        n1 += possible(r, p1, c);
      for (std::uint32_t c = 0; c < cells(second); ++c)
        n2 += possible(r, second, c);
      total += n1 * n2;
    }
    return total;
  };
  auto too_many = [&](std::size_t second) {
    return std::size_t{cells(p1)} * cells(second) > kMaxEntries || entries(second) > kMaxEntries;
  };
  if (too_many(p2)) p2 = n_in;
  if (too_many(p2)) return;
  guarded_ = true;
  pivot_[0] = static_cast<std::uint32_t>(p1);
  pivot_[1] = static_cast<std::uint32_t>(p2);
  combo_cells2_ = cells(p2);
  combo_begin_.assign(1, 0);
  for (std::uint32_t c1 = 0; c1 < cells(p1); ++c1)
    for (std::uint32_t c2 = 0; c2 < combo_cells2_; ++c2) {
      for (std::size_t r = 0; r < rules.size(); ++r)
        if (possible(r, p1, c1) && possible(r, p2, c2))
          combo_rule_.push_back(static_cast<std::uint32_t>(r));
      combo_begin_.push_back(static_cast<std::uint32_t>(combo_rule_.size()));
    }
}

void EngineCore::plan_rule_code() {
  if (!guarded_ || !min_max_) return;
  // One Mamdani output folded by max: its slot weights are folded as the rules are evaluated.
  fused_fold_ = fis_.type() == FisType::mamdani && outputs_.size() == 1 && folds() &&
                std::all_of(outputs_[0].rule_slot.begin(), outputs_[0].rule_slot.end(),
                            [](int s) { return s >= 0; });
  code_stride_ = 2 + max_literals_;
  std::vector<std::uint32_t> other;
  std::vector<std::uint32_t> other_begin{0};
  code_begin_.assign(1, 0);
  for (std::size_t c = 0; c + 1 < combo_begin_.size(); ++c) {
    for (std::uint32_t k = combo_begin_[c]; k < combo_begin_[c + 1]; ++k) {
      const std::uint32_t r = combo_rule_[k];
      if (!rule_code_[r].and_) {
        other.push_back(r);
        continue;
      }
      code_.push_back(r);
      code_.push_back(fused_fold_ ? static_cast<std::uint32_t>(outputs_[0].rule_slot[r]) : 0);
      code_.insert(code_.end(),
                   padded_literal_.begin() + static_cast<std::ptrdiff_t>(r * max_literals_),
                   padded_literal_.begin() + static_cast<std::ptrdiff_t>((r + 1) * max_literals_));
    }
    code_begin_.push_back(static_cast<std::uint32_t>(code_.size() / code_stride_));
    other_begin.push_back(static_cast<std::uint32_t>(other.size()));
  }
  combo_rule_ = std::move(other);
  combo_begin_ = std::move(other_begin);
}

Status EngineCore::evaluate(std::span<const double> inputs, std::span<double> outputs,
                            Workspace& ws) const {
  const auto& in = fis_.inputs();
  if (inputs.size() != in.size() || outputs.size() != fis_.outputs().size())
    throw std::invalid_argument("Engine::evaluate: expected " + std::to_string(in.size()) +
                                " inputs and " + std::to_string(fis_.outputs().size()) +
                                " outputs");
  for (std::size_t i = 0; i < in.size(); ++i) {
    double v = inputs[i];
    if (!std::isfinite(v)) {
      std::fill(outputs.begin(), outputs.end(), std::numeric_limits<double>::quiet_NaN());
      std::fill(ws.status_.begin(), ws.status_.end(), Status::invalid_input);
      std::fill(ws.strengths_.begin(), ws.strengths_.end(),
                std::numeric_limits<double>::quiet_NaN());
      ws.strengths_clean_ = false;
      ws.fired_n_ = 0;
      return Status::invalid_input;
    }
    if (options_.out_of_range == InputPolicy::clamp) v = std::clamp(v, in[i].min, in[i].max);
    ws.inputs_[i] = v;
  }
  firing_strengths(ws.inputs_, ws);
  Status worst = Status::ok;
  for (std::size_t j = 0; j < outputs.size(); ++j) {
    Status st = Status::ok;
    if (fis_.type() == FisType::sugeno)
      outputs[j] = sugeno(j, ws.inputs_, ws, st);
    else if (options_.mode == DefuzzMode::sampled)
      outputs[j] = mamdani_sampled(j, ws, st);
    else
      outputs[j] = mamdani_exact(j, ws, st);
    ws.status_[j] = st;
    worst = std::max(worst, st);
  }
  return worst;
}

void EngineCore::clear_slots(Workspace& ws) noexcept {
  // slot_w_ is 0 but for the slots the last fold made active (of whichever output)
  for (std::size_t a = 0; a < ws.active_n_; ++a)
    ws.slot_w_[ws.active_[a]] = 0.0;
  ws.active_n_ = 0;
}

void EngineCore::fold_onto_slots(const OutputPlan& plan, Workspace& ws) const noexcept {
  if (ws.folded_) return;  // done by firing_strengths
  // max is exact and order-free, so only the fired rules need visiting
  clear_slots(ws);
  for (std::size_t k = 0; k < ws.fired_n_; ++k) {
    const std::uint32_t r = ws.fired_[k];
    const int s = plan.rule_slot[r];
    if (s >= 0)
      fold_onto(ws.slot_w_.data(), ws.active_.data(), ws.active_n_, static_cast<std::uint32_t>(s),
                ws.strengths_[r]);
  }
}

bool EngineCore::folds() const noexcept {
  const Op imp = fis_.implication();
  return fis_.aggregation() == Op::max &&
         (imp == Op::min || imp == Op::prod || imp == Op::algebraic_product);
}

double EngineCore::slot_membership(const OutputPlan& plan, int slot, std::size_t output,
                                   double y) const noexcept {
  const Slot& sl = plan.slots[static_cast<std::size_t>(slot)];
  const Term& t = fis_.outputs()[output].terms[static_cast<std::size_t>(sl.term)];
  return clause_degree(membership(t, y), sl.negated, sl.hedge_code);
}

double EngineCore::aggregated_membership(const Workspace& ws, std::size_t j,
                                         double y) const noexcept {
  if (fis_.type() != FisType::mamdani || j >= outputs_.size()) return 0.0;
  const auto& plan = outputs_[j];
  const Op agg = fis_.aggregation();
  const Op imp = fis_.implication();
  Fold f = fold_start(agg);
  for (std::size_t r = 0; r < plan.rule_slot.size(); ++r) {
    const double w = ws.strengths_[r];
    double v = 0.0;
    if (w != 0 && plan.rule_slot[r] >= 0)
      v = apply(imp, w, slot_membership(plan, plan.rule_slot[r], j, y));
    fold_step(agg, f, v);
  }
  return fold_finish(agg, f);
}

double EngineCore::mamdani_sampled(std::size_t j, Workspace& ws, Status& st) const noexcept {
  const auto& plan = outputs_[j];
  const std::size_t n = options_.points;
  double* mu = ws.samples_.data() + j * n;
  const Op imp = fis_.implication();
  std::size_t lo = n, hi = 0;  // mu is zero outside [lo, hi)
  if (folds()) {
    // max_r T(w_r, mu_s(y)) = T(max_r w_r, mu_s(y)) for the rules sharing a consequent slot,
    // exactly for min and prod (both monotone in w, also in floating point).
    // Each slot is nonzero only on its support [i0, i1); the sums below need only the union
    // of the active supports, since adding the zeros outside it changes no bit.
    fold_onto_slots(plan, ws);
    std::fill(mu, mu + n, 0.0);
    for (std::size_t s = 0; s < plan.slots.size(); ++s) {
      const double w = ws.slot_w_[s];
      if (w == 0) continue;
      const double* row = plan.table.data() + s * n;
      const auto [i0, i1] = plan.support[s];
      lo = std::min<std::size_t>(lo, i0);
      hi = std::max<std::size_t>(hi, i1);
      if (imp == Op::min) {
        for (std::size_t i = i0; i < i1; ++i)
          mu[i] = std::max(mu[i], std::min(w, row[i]));
      } else {
        for (std::size_t i = i0; i < i1; ++i)
          mu[i] = std::max(mu[i], w * row[i]);
      }
    }
  } else {
    lo = 0;
    hi = n;
    // Octave: aggregate every rule's implied set, zero for rules that did not fire.
    const Op agg = fis_.aggregation();
    for (std::size_t i = 0; i < n; ++i) {
      Fold f = fold_start(agg);
      for (std::size_t r = 0; r < plan.rule_slot.size(); ++r) {
        const double w = ws.strengths_[r];
        const int s = plan.rule_slot[r];
        double v = 0.0;
        if (w != 0 && s >= 0) v = apply(imp, w, plan.table[static_cast<std::size_t>(s) * n + i]);
        fold_step(agg, f, v);
      }
      mu[i] = fold_finish(agg, f);
    }
  }
  const double* x = plan.x.data();
  double total = 0.0, moment = 0.0;  // in MATLAB's order: sum(mu), sum(mu .* x)
  for (std::size_t i = lo; i < hi; ++i) {
    total += mu[i];
    moment += mu[i] * x[i];
  }
  const auto& var = fis_.outputs()[j];
  if (total == 0) {
    st = Status::no_rule_fired;
    return (var.min + var.max) / 2;
  }
  switch (fis_.defuzz()) {
    case Defuzz::centroid:
      return moment / total;
    case Defuzz::bisector: {  // MATLAB defuzz.m: first point where the running sum reaches half
      double acc = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        acc += mu[i];
        if (acc >= total / 2) return x[i];
      }
      return x[n - 1];
    }
    case Defuzz::mom:
    case Defuzz::som:
    case Defuzz::lom: {
      const double top = *std::max_element(mu, mu + n);
      double sum = 0.0, count = 0.0;
      double best = 0.0;
      bool have = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (mu[i] != top) continue;
        sum += x[i];
        count += 1;
        // MATLAB: som = the maximiser smallest in absolute value, lom = largest; first wins.
        const bool better =
            !have || (fis_.defuzz() == Defuzz::som ? std::fabs(x[i]) < std::fabs(best)
                                                   : std::fabs(x[i]) > std::fabs(best));
        if (better) best = x[i];
        have = true;
      }
      if (fis_.defuzz() == Defuzz::mom) return sum / count;
      return best;
    }
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

double EngineCore::sugeno(std::size_t j, std::span<const double> x, const Workspace& ws,
                          Status& st) const noexcept {
  const auto& plan = outputs_[j];
  const auto& var = fis_.outputs()[j];
  double sw = 0.0, swz = 0.0;
  for (std::size_t r = 0; r < plan.rule_slot.size(); ++r) {
    const double w = ws.strengths_[r];
    const int s = plan.rule_slot[r];
    if (w == 0 || s < 0) continue;
    const Slot& sl = plan.slots[static_cast<std::size_t>(s)];
    // Octave's eval_rules_sugeno.m: a hedge raises the height to 1/hedge, NOT takes 1 - height.
    double h = w;
    if (sl.hedge_code != 0) h = std::pow(h, 1.0 / (sl.hedge_code / 10.0));
    if (sl.negated) h = 1.0 - h;
    const double z = sugeno_value(var.terms[static_cast<std::size_t>(sl.term)], x);
    sw += h;
    swz += h * z;
  }
  if (sw == 0) {
    st = Status::no_rule_fired;
    return (var.min + var.max) / 2;
  }
  return fis_.defuzz() == Defuzz::wtsum ? swz : swz / sw;
}

Engine::Engine(Fis fis, EvalOptions options)
    : core_(std::make_shared<const EngineCore>(std::move(fis), options)) {}

const Fis& Engine::fis() const noexcept {
  return core_->fis();
}
const EvalOptions& Engine::options() const noexcept {
  return core_->options();
}

Workspace Engine::make_workspace() const {
  Workspace ws;
  core_->prepare(ws);
  return ws;
}

Status Engine::evaluate(std::span<const double> inputs, std::span<double> outputs,
                        Workspace& ws) const {
  return core_->evaluate(inputs, outputs, ws);
}

std::span<const double> Engine::sample_points(std::size_t output) const noexcept {
  return core_->sample_points(output);
}

double Engine::aggregated_membership(const Workspace& ws, std::size_t output,
                                     double y) const noexcept {
  return core_->aggregated_membership(ws, output, y);
}

bool Engine::exact_is_analytic(std::size_t output) const noexcept {
  return core_->exact_is_analytic(output);
}

}  // namespace ridelab::fuzzy
