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
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/fis.hpp"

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

namespace detail {
class EngineCore;
}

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
  friend class detail::EngineCore;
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

/// A FIS made ready to evaluate: what it computes is the FIS's definition (MATLAB's evalfis
/// for DefuzzMode::sampled, the continuous integrals for DefuzzMode::exact); how it computes it
/// fast (the rule program, the sampled and the exact defuzzifiers) is detail::EngineCore's
/// (fuzzy/detail/engine_core.hpp), built once here and shared by copies of the Engine.
class Engine {
 public:
  /// Throws FisError when the options don't suit the FIS (points < 2, exact mom/som/lom on
  /// smooth output terms, ...).
  explicit Engine(Fis fis, EvalOptions options = {});

  const Fis& fis() const noexcept;
  const EvalOptions& options() const noexcept;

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
  bool exact_is_analytic(std::size_t output) const noexcept;

 private:
  std::shared_ptr<const detail::EngineCore> core_;  // immutable: copies share it
};

}  // namespace ridelab::fuzzy
