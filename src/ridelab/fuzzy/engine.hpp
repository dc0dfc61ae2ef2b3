#pragma once
// Fuzzy inference: evaluates a Fis for crisp inputs, as MATLAB's evalfis does ("sampled"), or
// with the true ratio of integrals ("exact").
//
//   Engine engine(read_fis_file("data/paper.fis"));          // default: sampled, 101 points
//   Workspace ws = engine.make_workspace();                  // one per thread
//   double in[3] = {0.05, 0.3, 0.02}, out[1];
//   Status s = engine.evaluate(in, out, ws);                 // no allocation
//
// Engine is immutable after construction; evaluate() is const, so one Engine can serve many
// threads as long as each thread has its own Workspace.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/fis.hpp"
#include "ridelab/fuzzy/term_cells.hpp"

namespace ridelab::fuzzy {

/// How Mamdani defuzzification integrates the aggregated output set.
enum class DefuzzMode {
  /// MATLAB's formula over `points` evenly spaced points of the output range, ends included:
  /// centroid = sum(mu*y)/sum(mu); bisector, mom, som, lom as MATLAB's defuzz.m.
  sampled,
  /// The continuous definition: centroid = int(mu*y)/int(mu) over the output range, bisector
  /// splits the area in two, mom/som/lom use the set where mu is maximal. Analytic for
  /// piecewise-linear sets (trimf, trapmf, linsmf, linzmf; min or prod implication; max, sum or
  /// bounded_sum aggregation), adaptive Gauss-Kronrod quadrature (relative error < 1e-9)
  /// otherwise. mom/som/lom are exact only for piecewise-linear sets.
  exact,
};

/// What to do with an input outside its variable's range.
enum class InputPolicy {
  clamp,  ///< evaluate with the value at the nearest end of the range (default)
  as_is,  ///< evaluate the membership functions at the value itself (MATLAB's behaviour)
};

std::string_view to_string(DefuzzMode m) noexcept;
std::string_view to_string(InputPolicy p) noexcept;

/// A clause on a degree: the hedge (Octave's mu^(dd/10)), then NOT: Octave's evalmf_private.m.
inline double clause_degree(double mu, bool negated, int hedge_code) noexcept {
  if (hedge_code != 0) mu = std::pow(mu, hedge_code / 10.0);
  return negated ? 1.0 - mu : mu;
}
/// The same on a sampled output set. Octave's element-wise power computes x.^3 as x*x*x (and
/// x.^2 as x*x, which pow gives too); the last bit matters to mom/som/lom, which test equality.
inline double sampled_clause_degree(double mu, bool negated, int hedge_code) noexcept {
  if (hedge_code == 30) return negated ? 1.0 - mu * mu * mu : mu * mu * mu;
  return clause_degree(mu, negated, hedge_code);
}
/// MATLAB's linspace, the sample points of DefuzzMode::sampled: lo + (i*(hi-lo))/(n-1), with
/// both ends exact.
std::vector<double> linspace(double lo, double hi, std::size_t n);

struct EvalOptions {
  DefuzzMode mode = DefuzzMode::sampled;
  std::size_t points = 101;  ///< sample points for DefuzzMode::sampled, >= 2
  InputPolicy out_of_range = InputPolicy::clamp;
};

inline constexpr std::size_t kMaxPoints = 10'000'000;

/// Outcome of one output's evaluation; the worst over the outputs is returned by evaluate().
enum class Status : std::uint8_t {
  ok = 0,
  /// No rule fired for this output (or its aggregated set is empty): the output is the
  /// midpoint of its range, as in MATLAB.
  no_rule_fired = 1,
  /// An input was NaN or infinite: the outputs are NaN.
  invalid_input = 2,
};
std::string_view to_string(Status s) noexcept;

/// One linear piece of an aggregated output set: mu goes linearly from ya at a to yb at b.
struct Piece {
  double a, b, ya, yb;
};

/// Caller-owned scratch memory for Engine::evaluate; made by Engine::make_workspace().
class Workspace {
 public:
  /// Firing strength of each rule (weight included) from the last evaluate().
  std::span<const double> rule_strengths() const noexcept { return strengths_; }
  /// Status of each output from the last evaluate().
  std::span<const Status> statuses() const noexcept { return status_; }
  /// The inputs as evaluated (after the out-of-range policy).
  std::span<const double> effective_inputs() const noexcept { return inputs_; }
  /// Sampled mode: the aggregated set of a Mamdani output at Engine::sample_points(output).
  std::span<const double> aggregated_samples(std::size_t output) const noexcept;

 private:
  friend class Engine;
  std::vector<double> inputs_;
  std::vector<std::uint32_t> cell_;  // per input: its TermCells cell
  std::vector<double> strengths_;
  std::vector<Status> status_;
  std::vector<double> literal_;       // every input term's membership, then each distinct
                                      // negated or hedged antecedent clause
  std::vector<std::uint32_t> fired_;  // the rules with a nonzero strength: fired_[0, fired_n_)
  std::size_t fired_n_ = 0;
  bool strengths_clean_ = true;        // strengths_ is 0 but for the rules in fired_
  bool folded_ = false;                // slot_w_ already folded by the last firing_strengths
  std::vector<double> slot_w_;         // folded strength per consequent slot (max aggregation),
                                       // 0 but for the active slots of the last fold
  std::vector<std::uint32_t> active_;  // the slots with slot_w_ > 0: active_[0, active_n_)
  std::size_t active_n_ = 0;
  std::vector<double> samples_;  // sampled aggregated sets, `points` per Mamdani output
  std::size_t points_ = 0;
  // exact-mode scratch, sized once
  std::vector<double> breaks_;
  std::vector<double> cuts_;
  std::vector<Piece> pieces_;
  std::vector<std::pair<int, double>> sets_;  // (slot, strength) contributing to one output
  std::vector<double> line_a_, line_b_;       // per set: line on the current interval
  std::vector<Piece> implied_;                // max aggregation: each set's implied segments
  std::vector<std::uint32_t> set_begin_, cursor_;
};

class Engine {
 public:
  /// Throws FisError when the options don't suit the FIS (points < 2, exact mom/som/lom on
  /// smooth output terms, ...).
  explicit Engine(Fis fis, EvalOptions options = {});

  const Fis& fis() const noexcept { return fis_; }
  const EvalOptions& options() const noexcept { return options_; }

  Workspace make_workspace() const;

  /// Evaluates the FIS. `inputs.size()` must equal the number of FIS inputs and
  /// `outputs.size()` the number of outputs (checked; a mismatch throws std::invalid_argument).
  /// Returns the worst Status over the outputs; Workspace::statuses() has each.
  Status evaluate(std::span<const double> inputs, std::span<double> outputs, Workspace& ws) const;

  /// The sample points of a Mamdani output in sampled mode (MATLAB's linspace).
  std::span<const double> sample_points(std::size_t output) const noexcept;

  /// The aggregated membership of a Mamdani output at y, from the rule strengths of the last
  /// evaluate() with `ws` (Octave's definition: aggregation over every rule's implied set).
  double aggregated_membership(const Workspace& ws, std::size_t output, double y) const noexcept;

  /// Exact mode, after evaluate(): the aggregated set of a piecewise-linear Mamdani output as
  /// linear pieces (empty for other outputs).
  std::span<const Piece> aggregated_pieces(const Workspace& ws) const noexcept {
    return ws.pieces_;
  }

  /// True when exact mode integrates this output analytically (piecewise linear).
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

}  // namespace ridelab::fuzzy
