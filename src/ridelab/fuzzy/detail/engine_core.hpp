#pragma once
// How an Engine (fuzzy/engine.hpp) is fast: the state it plans once from a Fis and the hot
// paths that use it. Not an interface: only engine.cpp and exact.cpp include it.
//
// - The rule program: each input's terms by cell (term_cells.hpp), each distinct antecedent
//   clause as a literal evaluated once, the rules that may fire in each combination of two
//   pivot inputs' cells, AND rules under min as straight code folded onto their consequent
//   slots while they fire (firing_strengths).
// - The sampled defuzzifier: per output, each consequent slot's row over the sample points and
//   its nonzero support (mamdani_sampled).
// - The exact defuzzifier: per output, each slot's linear segments, the pairwise closed form's
//   ClipTerms, the quadrature's breakpoints (mamdani_exact, exact.cpp).
// Every path gives the plain definition's bits (Engine.FastPathsGiveThePlainDefinitionBitForBit).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ridelab/fuzzy/engine.hpp"
#include "ridelab/fuzzy/fis.hpp"
#include "ridelab/fuzzy/term_cells.hpp"

namespace ridelab::fuzzy::detail {

class EngineCore {
 public:
  /// Engine's constructor: the same checks (FisError).
  EngineCore(Fis fis, EvalOptions options);

  const Fis& fis() const noexcept { return fis_; }
  const EvalOptions& options() const noexcept { return options_; }
  /// Sizes a new Workspace for this engine.
  void prepare(Workspace& ws) const;
  Status evaluate(std::span<const double> inputs, std::span<double> outputs, Workspace& ws) const;
  std::span<const double> sample_points(std::size_t output) const noexcept;
  double aggregated_membership(const Workspace& ws, std::size_t output, double y) const noexcept;
  bool exact_is_analytic(std::size_t output) const noexcept { return outputs_[output].analytic; }

 private:
  struct Slot {  // a distinct consequent clause (term, NOT, hedge) of one output
    int term;
    bool negated;
    int hedge_code;
  };
  // For a fixed piecewise-linear f >= 0, A(w) = int min(w, f) and M(w) = int (y - ref) min(w, f)
  // are polynomials in w between consecutive knot heights h_k of f (degree 2 and 3: dA/dw is the
  // length of {f > w}, whose ends move linearly in w). So A(w) is the sum over the height
  // intervals of P_k(u_k), u_k = clamp(w, h_k, h_k+1) - h_k, with P_k(0) = 0; likewise M. A
  // ClipTerm is one such P_k, in s = u * inv_d, scaled by `sign`, for the clipping height
  // w = min(slot_w[i], slot_w[j]). A and M share s, so they are evaluated as one pair.
  struct ClipTerm {
    std::uint32_t i, j;
    double h0, width, inv_d;
    double c[3][2];  // {A, M}: P(s) = ((c[2] s + c[1]) s + c[0]) s
  };
  struct OutputPlan {
    std::vector<Slot> slots;
    std::vector<int> rule_slot;  // per rule: slot index, or -1 when the rule skips this output
    std::vector<double> table;   // sampled mode: slots x points, hedge and NOT applied
    std::vector<double> x;       // sampled mode: the points
    std::vector<std::pair<std::uint32_t, std::uint32_t>> support;  // per slot: nonzero [i0, i1)
    bool analytic = false;              // exact mode: piecewise-linear path
    std::vector<double> smooth_breaks;  // exact quadrature: where the integrand may bend
    // exact analytic: each slot's membership (NOT applied) as linear segments covering the
    // output range: segments[segment_begin[s], segment_begin[s+1])
    std::vector<Piece> segments;
    std::vector<std::uint32_t> segment_begin;
    // exact centroid when no point lies in more than two slots' supports (min implication, max
    // aggregation): int max = sum of int f_s - sum over overlapping pairs of int min(f_s, f_t),
    // in closed form, without building the envelope
    bool pairwise = false;
    // as ClipTerms: +int min(w_s, f_s) for each slot, -int min(w_s, w_t, min(f_s, f_t))
    // for each pair; moments about moment_ref
    std::vector<ClipTerm> clip_terms;  // slot s's, then its pairs' (s, t): from clip_begin[s]
    std::vector<std::uint32_t> clip_begin;
    bool clip_from_zero = false;  // every ClipTerm has h0 = 0: u = min(w, width)
    double moment_ref = 0;
  };

  double slot_membership(const OutputPlan& plan, int slot, std::size_t output,
                         double y) const noexcept;
  void firing_strengths(std::span<const double> x, Workspace& ws) const noexcept;
  double mamdani_sampled(std::size_t j, Workspace& ws, Status& st) const noexcept;
  double mamdani_exact(std::size_t j, Workspace& ws, Status& st) const;
  double exact_analytic(std::size_t j, Workspace& ws, Status& st) const;
  /// Max aggregation: the upper envelope of the implied sets by one sweep over their segments;
  /// fills Workspace::pieces_ and returns false when no set is active.
  bool max_envelope(std::size_t j, Workspace& ws, double& area, double& moment) const;
  /// The pairwise closed form (OutputPlan::pairwise); false when no set is active.
  bool pairwise_centroid(std::size_t j, Workspace& ws, double& area, double& moment) const;
  void plan_segments(std::size_t j);
  /// Appends the ClipTerms of f (sign +1 or -1) for the clipping height min(w_i, w_j).
  static void add_clip_terms(std::span<const Piece> f, double ref, double sign, std::uint32_t i,
                             std::uint32_t j, std::vector<ClipTerm>& out);
  /// Sum and bounded-sum aggregation: the pieces of the aggregated set; ws.sets_ empty when
  /// no set is active.
  void sum_of_sets(std::size_t j, Workspace& ws, double& area, double& moment) const;
  double defuzz_pieces(Workspace& ws, double lo, double hi, double area, double moment,
                       Status& st) const;
  double exact_quadrature(std::size_t j, Workspace& ws, Status& st) const;
  double sugeno(std::size_t j, std::span<const double> x, const Workspace& ws,
                Status& st) const noexcept;
  bool folds() const noexcept;  // max aggregation with min/prod implication
  /// slot_w_[s] = max strength of the rules whose consequent is slot s (max aggregation).
  void fold_onto_slots(const OutputPlan& plan, Workspace& ws) const noexcept;
  static void clear_slots(Workspace& ws) noexcept;  // slot_w_ all 0, no slot active

  struct Literal {       // a distinct antecedent clause (input term, NOT, hedge)
    std::uint32_t term;  // flattened input term
    bool negated;
    int hedge_code;
  };
  Fis fis_;
  EvalOptions options_;
  std::vector<std::size_t> term_offset_;  // per input: offset into Workspace::literal_
  std::size_t total_terms_ = 0;
  std::vector<TermCells> cells_;  // per input: its terms by cell
  std::vector<Literal> literals_;
  std::vector<std::uint32_t> rule_literal_;
  struct RuleCode {  // what the hot loop needs of a rule, without touching the Fis
    std::uint32_t begin, end;
    double weight;
    bool and_;
  };
  std::vector<RuleCode> rule_code_;
  bool min_max_ = false;  // AND is min and OR is max: rules fold without the generic operators
  // With min_max_: rule r's literals at padded_literal_[r * max_literals_ ...], padded with a
  // literal that is constantly 1 (AND) or 0 (OR), which change no min or max (literals are in
  // [0, 1]): one loop of the same length for every rule.
  std::size_t max_literals_ = 1;
  std::vector<std::uint32_t> padded_literal_;
  std::uint32_t one_literal_ = 0, zero_literal_ = 0;
  // Rules skipped when a clause is zero: an AND rule under min or prod with a plain (or hedged)
  // clause on an input has strength exactly 0 when that clause's term is 0, which it is in every
  // cell of the input where TermCells does not list the term. For two pivot inputs, each
  // combination of their cells (c1, c2) lists the rules that may fire there:
  // combo_rule_[combo_begin_[c1 * combo_cells2_ + c2] ...), in rule order.
  std::uint32_t pivot_[2] = {0, 0};  // the second is fis_.inputs().size() when there is none
  std::uint32_t combo_cells2_ = 1;
  std::vector<std::uint32_t> combo_begin_, combo_rule_;
  // With min_max_, the AND rules of each combination as code: per rule code_stride_ words
  // (rule, its slot on the only output when fused_fold_, its padded literals), combination c's
  // at code_[code_begin_[c] * code_stride_ ...); combo_rule_ then keeps the OR rules.
  std::vector<std::uint32_t> code_begin_, code_;
  std::size_t code_stride_ = 0;
  std::vector<double> rule_weight_;
  bool fused_fold_ = false;  // firing_strengths also folds the only output onto its slots
  void plan_rule_code();
  bool guarded_ = false;
  inline void rule_strength(std::uint32_t r, const double* lit, Workspace& ws) const noexcept;
  void plan_rule_guards();
  std::vector<OutputPlan> outputs_;
  std::size_t max_sets_ = 0;
};

}  // namespace ridelab::fuzzy::detail
