#pragma once
// Fuzzy operators of MATLAB and GNU Octave's fuzzy-logic-toolkit, by the name a .fis file
// uses. Aliases (prod / algebraic_product, probor / algebraic_sum) are kept distinct so that a
// file written back says what it said when read.
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace ridelab::fuzzy {

enum class Op {
  min,
  max,
  prod,
  probor,
  sum,
  algebraic_product,
  algebraic_sum,
  bounded_difference,
  bounded_sum,
  einstein_product,
  einstein_sum,
  hamacher_product,
  hamacher_sum,
  drastic_product,
  drastic_sum,
};

/// Where an operator is used in a FIS; each role accepts a published list of operators.
enum class OpRole { and_method, or_method, implication, aggregation };

std::string_view to_string(Op op) noexcept;
std::optional<Op> op_from_string(std::string_view name) noexcept;
bool op_allowed(OpRole role, Op op) noexcept;
/// The valid names for a role, "min, prod, ..." (for error messages).
std::string op_names(OpRole role);
std::string_view to_string(OpRole role) noexcept;  // "AndMethod", ...

/// Two-argument form, as Octave's scalar_args: used for implication T(w, mu).
double apply(Op op, double a, double b) noexcept;

/// n-ary form over a list of values, as Octave's vector_arg / MATLAB's column reduction: a left
/// fold from the identity (1 for t-norms, 0 for s-norms), except the drastic operators which
/// follow Octave (drastic_product = min if any value is 1, else 0; drastic_sum = max if any
/// value is 0, else 1). Empty input gives the identity.
double reduce(Op op, std::span<const double> values) noexcept;

/// Incremental form of reduce(): start from identity(op) and fold values with
/// fold_step(); finish with fold_finish() (needed by the drastic operators).
struct Fold {
  double acc;
  double min_seen;
  double max_seen;
  bool any;
};
Fold fold_start(Op op) noexcept;
void fold_step(Op op, Fold& f, double v) noexcept;
double fold_finish(Op op, const Fold& f) noexcept;

}  // namespace ridelab::fuzzy
