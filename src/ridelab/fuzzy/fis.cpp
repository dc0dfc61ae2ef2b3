#include "ridelab/fuzzy/fis.hpp"

#include <cmath>

#include "ridelab/field_error.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/text.hpp"

namespace ridelab::fuzzy {
namespace {

constexpr std::string_view kDefuzzNames[] = {"centroid", "bisector", "mom",  "som",
                                             "lom",      "wtaver",   "wtsum"};

std::string clause_context(const char* side, std::size_t rule_number, std::size_t column) {
  return "rule " + std::to_string(rule_number) + ", " + side + " " + std::to_string(column + 1);
}

}  // namespace

void check_name(std::string_view name, const std::string& what) {
  for (const char ch : name)
    if (ch == '\'' || ch == '"' || ch == '\n' || ch == '\r' || ch == '\0')
      throw FisError(what + " must not contain quotes, line breaks or NUL characters");
}

std::string_view to_string(FisType t) noexcept {
  return t == FisType::mamdani ? "mamdani" : "sugeno";
}

std::optional<FisType> fis_type_from_string(std::string_view s) noexcept {
  if (s == "mamdani") return FisType::mamdani;
  if (s == "sugeno") return FisType::sugeno;
  return std::nullopt;
}

std::string_view to_string(Defuzz d) noexcept {
  return kDefuzzNames[static_cast<int>(d)];
}

std::optional<Defuzz> defuzz_from_string(std::string_view s) noexcept {
  for (int i = 0; i < 7; ++i)
    if (kDefuzzNames[i] == s) return static_cast<Defuzz>(i);
  return std::nullopt;
}

bool defuzz_allowed(FisType t, Defuzz d) noexcept {
  const bool sugeno_method = d == Defuzz::wtaver || d == Defuzz::wtsum;
  return (t == FisType::sugeno) == sugeno_method;
}

std::string defuzz_names(FisType t) {
  std::string s;
  for (int i = 0; i < 7; ++i) {
    if (!defuzz_allowed(t, static_cast<Defuzz>(i))) continue;
    if (!s.empty()) s += ", ";
    s += kDefuzzNames[i];
  }
  return s;
}

double Clause::to_fis_number() const noexcept {
  if (!used()) return 0.0;
  const double v = (term + 1) + hedge_code / 100.0;
  return negated ? -v : v;
}

std::optional<Clause> Clause::from_fis_number(double v) noexcept {
  if (!std::isfinite(v) || std::fabs(v) > 1e9) return std::nullopt;
  Clause c;
  c.negated = v < 0;
  const double a = std::fabs(v);
  const double index = std::trunc(a);
  if (index == 0) {
    // Octave ignores a hedge on an unused variable; so do we, but only an exact 0 is "unused".
    if (a != 0) return std::nullopt;
    c.negated = false;
    return c;
  }
  c.term = static_cast<int>(index) - 1;
  // Octave: hedge = round(100 * frac) / 10
  c.hedge_code = static_cast<int>(std::round(100 * (a - index)));
  if (c.hedge_code >= 100) return std::nullopt;
  return c;
}

void validate_variable(const Variable& v, bool is_output, FisType type, std::size_t num_inputs,
                       std::string_view context) {
  const std::string ctx(context);
  if (v.name.empty()) throw FisError(ctx + "name is empty");
  check_name(v.name, ctx + "name");
  if (!std::isfinite(v.min) || !std::isfinite(v.max))
    throw FisError(ctx + "range must be finite numbers");
  if (!(v.min < v.max))
    throw FisError(ctx + "range [" + shown_number(v.min) + " " + shown_number(v.max) +
                   "] is empty or inverted: expected min < max");
  if (v.terms.size() > kMaxTermsPerVariable)
    throw FisError(ctx + "too many terms (" + std::to_string(v.terms.size()) + ", at most " +
                   std::to_string(kMaxTermsPerVariable) + ")");
  const bool sugeno_output = is_output && type == FisType::sugeno;
  for (const auto& t : v.terms) {
    if (is_sugeno_shape(t.shape) != sugeno_output) {
      throw FisError(ctx + "term " + excerpt(t.name) + ": " + std::string(to_string(t.shape)) +
                     " is not allowed here; expected one of " + shape_names(sugeno_output));
    }
    if (t.name.empty()) throw FisError(ctx + "a term has an empty name");
    check_name(t.name, ctx + "term name " + excerpt(t.name));
    validate_term(t, num_inputs, ctx);
  }
}

void validate_rule(const FisSpec& spec, const Rule& rule, std::size_t rule_number) {
  const std::string where = "rule " + std::to_string(rule_number) + ": ";
  if (rule.antecedents.size() != spec.inputs.size() ||
      rule.consequents.size() != spec.outputs.size())
    throw FisError(where + "expected " + std::to_string(spec.inputs.size()) + " input and " +
                   std::to_string(spec.outputs.size()) + " output columns, got " +
                   std::to_string(rule.antecedents.size()) + " and " +
                   std::to_string(rule.consequents.size()));
  if (!std::isfinite(rule.weight) || rule.weight < 0 || rule.weight > 1)
    throw FisError(where + "weight must be a number in [0, 1]");
  if (rule.connection != Connection::and_ && rule.connection != Connection::or_)
    throw FisError(where + "connection must be 1 (AND) or 2 (OR)");
  bool any_antecedent = false;
  const auto check = [&](const Clause& c, const Variable& v, const char* side, std::size_t col) {
    if (!c.used()) return;
    if (c.term >= static_cast<int>(v.terms.size()))
      throw FisError(clause_context(side, rule_number, col) + " ('" + v.name + "'): term " +
                     std::to_string(c.term + 1) + " does not exist (the variable has " +
                     std::to_string(v.terms.size()) + " term" + (v.terms.size() == 1 ? "" : "s") +
                     ")");
    if (c.hedge_code < 0 || c.hedge_code > 99)
      throw FisError(clause_context(side, rule_number, col) + ": invalid hedge");
  };
  for (std::size_t i = 0; i < rule.antecedents.size(); ++i) {
    check(rule.antecedents[i], spec.inputs[i], "input", i);
    any_antecedent = any_antecedent || rule.antecedents[i].used();
  }
  for (std::size_t j = 0; j < rule.consequents.size(); ++j)
    check(rule.consequents[j], spec.outputs[j], "output", j);
  if (!any_antecedent) throw FisError(where + "uses no input (every antecedent is 0)");
}

Fis::Fis(FisSpec spec) : spec_(std::move(spec)) {
  const auto& s = spec_;
  check_name(s.name, "the FIS name");
  if (s.inputs.empty()) throw FisError("the FIS has no inputs");
  if (s.outputs.empty()) throw FisError("the FIS has no outputs");
  if (s.inputs.size() > kMaxVariables || s.outputs.size() > kMaxVariables)
    throw FisError("too many variables (at most " + std::to_string(kMaxVariables) + ")");
  if (s.rules.size() > kMaxRules)
    throw FisError("too many rules (at most " + std::to_string(kMaxRules) + ")");
  const std::pair<OpRole, Op> ops[] = {{OpRole::and_method, s.and_method},
                                       {OpRole::or_method, s.or_method},
                                       {OpRole::implication, s.implication},
                                       {OpRole::aggregation, s.aggregation}};
  for (auto [role, op] : ops)
    if (!op_allowed(role, op))
      throw FisError(std::string(to_string(role)) + " '" + std::string(to_string(op)) +
                     "' is not valid; expected one of " + op_names(role));
  if (!defuzz_allowed(s.type, s.defuzz))
    throw FisError("DefuzzMethod '" + std::string(to_string(s.defuzz)) + "' is not valid for a " +
                   std::string(to_string(s.type)) + " FIS; expected one of " +
                   defuzz_names(s.type));
  for (std::size_t i = 0; i < s.inputs.size(); ++i)
    validate_variable(s.inputs[i], false, s.type, s.inputs.size(),
                      "input " + std::to_string(i + 1) + " (" + excerpt(s.inputs[i].name) + "): ");
  for (std::size_t i = 0; i < s.outputs.size(); ++i)
    validate_variable(
        s.outputs[i], true, s.type, s.inputs.size(),
        "output " + std::to_string(i + 1) + " (" + excerpt(s.outputs[i].name) + "): ");
  for (std::size_t r = 0; r < s.rules.size(); ++r)
    validate_rule(s, s.rules[r], r + 1);
}

}  // namespace ridelab::fuzzy
