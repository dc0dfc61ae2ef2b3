#include "ridelab/fuzzy/operators.hpp"

#include <algorithm>

namespace ridelab::fuzzy {
namespace {

struct OpInfo {
  Op op;
  std::string_view name;
  bool is_tnorm;  // identity 1, used for AND and implication
};

constexpr OpInfo kOps[] = {
    {Op::min, "min", true},
    {Op::max, "max", false},
    {Op::prod, "prod", true},
    {Op::probor, "probor", false},
    {Op::sum, "sum", false},
    {Op::algebraic_product, "algebraic_product", true},
    {Op::algebraic_sum, "algebraic_sum", false},
    {Op::bounded_difference, "bounded_difference", true},
    {Op::bounded_sum, "bounded_sum", false},
    {Op::einstein_product, "einstein_product", true},
    {Op::einstein_sum, "einstein_sum", false},
    {Op::hamacher_product, "hamacher_product", true},
    {Op::hamacher_sum, "hamacher_sum", false},
    {Op::drastic_product, "drastic_product", true},
    {Op::drastic_sum, "drastic_sum", false},
};

const OpInfo& info(Op op) noexcept {
  return kOps[static_cast<int>(op)];
}

}  // namespace

std::string_view to_string(Op op) noexcept {
  return info(op).name;
}

std::optional<Op> op_from_string(std::string_view name) noexcept {
  for (const auto& i : kOps)
    if (i.name == name) return i.op;
  return std::nullopt;
}

bool op_allowed(OpRole role, Op op) noexcept {
  switch (role) {
    case OpRole::and_method:
    case OpRole::implication:
      return info(op).is_tnorm;
    case OpRole::or_method:
    case OpRole::aggregation:
      return !info(op).is_tnorm;
  }
  return false;
}

std::string op_names(OpRole role) {
  std::string s;
  for (const auto& i : kOps) {
    if (!op_allowed(role, i.op)) continue;
    if (!s.empty()) s += ", ";
    s += i.name;
  }
  return s;
}

std::string_view to_string(OpRole role) noexcept {
  switch (role) {
    case OpRole::and_method:
      return "AndMethod";
    case OpRole::or_method:
      return "OrMethod";
    case OpRole::implication:
      return "ImpMethod";
    case OpRole::aggregation:
      return "AggMethod";
  }
  return "?";
}

double apply(Op op, double a, double b) noexcept {
  switch (op) {
    case Op::min:
      return a < b ? a : b;
    case Op::max:
      return a > b ? a : b;
    case Op::prod:
    case Op::algebraic_product:
      return a * b;
    case Op::probor:
    case Op::algebraic_sum:
      return a + b - a * b;
    case Op::sum:
      return a + b;
    case Op::bounded_difference:
      return std::max(0.0, a + b - 1);
    case Op::bounded_sum:
      return std::min(1.0, a + b);
    case Op::einstein_product:
      return (a * b) / (2 - (a + b - a * b));
    case Op::einstein_sum:
      return (a + b) / (1 + a * b);
    case Op::hamacher_product:
      return (a == 0 && b == 0) ? 0.0 : (a * b) / (a + b - a * b);
    case Op::hamacher_sum:
      return (a == 1 && b == 1) ? 1.0 : (a + b - 2 * a * b) / (1 - a * b);
    case Op::drastic_product:
      return std::max(a, b) == 1 ? std::min(a, b) : 0.0;
    case Op::drastic_sum:
      return std::min(a, b) == 0 ? std::max(a, b) : 1.0;
  }
  return 0.0;
}

Fold fold_start(Op op) noexcept {
  const double id = info(op).is_tnorm ? 1.0 : 0.0;
  return Fold{id, 0.0, 0.0, false};
}

void fold_step(Op op, Fold& f, double v) noexcept {
  if (!f.any) {
    f.min_seen = f.max_seen = v;
    f.any = true;
  } else {
    f.min_seen = std::min(f.min_seen, v);
    f.max_seen = std::max(f.max_seen, v);
  }
  switch (op) {
    case Op::drastic_product:
    case Op::drastic_sum:
      return;  // decided by fold_finish from min and max
    case Op::min:
      f.acc = std::min(f.acc, v);
      return;
    case Op::max:
      f.acc = std::max(f.acc, v);
      return;
    default:
      f.acc = apply(op, f.acc, v);
      return;
  }
}

double fold_finish(Op op, const Fold& f) noexcept {
  if (op == Op::drastic_product) {
    if (!f.any) return 1.0;
    return f.max_seen == 1 ? f.min_seen : 0.0;
  }
  if (op == Op::drastic_sum) {
    if (!f.any) return 0.0;
    return f.min_seen == 0 ? f.max_seen : 1.0;
  }
  return f.acc;
}

double reduce(Op op, std::span<const double> values) noexcept {
  Fold f = fold_start(op);
  for (double v : values)
    fold_step(op, f, v);
  return fold_finish(op, f);
}

}  // namespace ridelab::fuzzy
