#pragma once
// A fuzzy inference system as an immutable, validated value (MATLAB's FIS structure).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ridelab/fuzzy/operators.hpp"
#include "ridelab/fuzzy/term.hpp"

namespace ridelab::fuzzy {

enum class FisType { mamdani, sugeno };

enum class Defuzz { centroid, bisector, mom, som, lom, wtaver, wtsum };

std::string_view to_string(FisType t) noexcept;
std::optional<FisType> fis_type_from_string(std::string_view s) noexcept;
std::string_view to_string(Defuzz d) noexcept;
std::optional<Defuzz> defuzz_from_string(std::string_view s) noexcept;
bool defuzz_allowed(FisType t, Defuzz d) noexcept;
std::string defuzz_names(FisType t);

struct Variable {
  std::string name;
  double min = 0.0;
  double max = 1.0;
  std::vector<Term> terms;

  friend bool operator==(const Variable&, const Variable&) = default;
};

/// One clause of a rule: which term of the variable, negated or not, with an optional hedge.
/// In a .fis file a clause is one number: 0 = variable not used, k = term k, -k = NOT term k,
/// and a fractional part is Octave's hedge: k.05 somewhat (mu^0.5), k.2 very (mu^2),
/// k.3 extremely (mu^3), k.4 very very (mu^4), in general k.dd = mu^(dd/10).
struct Clause {
  int term = -1;         // 0-based term index; -1 = variable not used
  bool negated = false;  // NOT: 1 - mu
  int hedge_code = 0;    // dd of k.dd: 0 = no hedge; exponent = hedge_code / 10
  bool used() const noexcept { return term >= 0; }
  double hedge_exponent() const noexcept { return hedge_code / 10.0; }

  /// The .fis number for this clause (e.g. -3.2 for NOT very term 3).
  double to_fis_number() const noexcept;
  /// Decodes a .fis number with Octave's rule (get_mf_index_and_hedge.m). Returns nullopt
  /// when it isn't a valid code (NaN, too large).
  static std::optional<Clause> from_fis_number(double v) noexcept;

  friend bool operator==(const Clause&, const Clause&) = default;
};

enum class Connection { and_ = 1, or_ = 2 };

struct Rule {
  std::vector<Clause> antecedents;  // one per input
  std::vector<Clause> consequents;  // one per output
  double weight = 1.0;              // multiplies the firing strength, in [0, 1]
  Connection connection = Connection::and_;

  friend bool operator==(const Rule&, const Rule&) = default;
};

/// Everything needed to build a Fis: a plain struct, filled in by readers or code.
struct FisSpec {
  std::string name = "fis";
  FisType type = FisType::mamdani;
  std::string version = "2.0";
  Op and_method = Op::min;
  Op or_method = Op::max;
  Op implication = Op::min;
  Op aggregation = Op::max;
  Defuzz defuzz = Defuzz::centroid;
  std::vector<Variable> inputs;
  std::vector<Variable> outputs;
  std::vector<Rule> rules;

  friend bool operator==(const FisSpec&, const FisSpec&) = default;
};

/// Validation limits: generous for real systems, small enough that a hostile file cannot make
/// ridelab allocate without bound.
inline constexpr std::size_t kMaxVariables = 1000;
inline constexpr std::size_t kMaxTermsPerVariable = 10000;
inline constexpr std::size_t kMaxRules = 1000000;

/// A validated FIS. Construction checks everything that evaluation relies on and throws
/// FisError naming the part at fault; once built it never changes.
class Fis {
 public:
  explicit Fis(FisSpec spec);

  const FisSpec& spec() const noexcept { return spec_; }
  const std::string& name() const noexcept { return spec_.name; }
  FisType type() const noexcept { return spec_.type; }
  Op and_method() const noexcept { return spec_.and_method; }
  Op or_method() const noexcept { return spec_.or_method; }
  Op implication() const noexcept { return spec_.implication; }
  Op aggregation() const noexcept { return spec_.aggregation; }
  Defuzz defuzz() const noexcept { return spec_.defuzz; }
  const std::vector<Variable>& inputs() const noexcept { return spec_.inputs; }
  const std::vector<Variable>& outputs() const noexcept { return spec_.outputs; }
  const std::vector<Rule>& rules() const noexcept { return spec_.rules; }

  friend bool operator==(const Fis& a, const Fis& b) { return a.spec_ == b.spec_; }

 private:
  FisSpec spec_;
};

/// Checks one rule against the variables; throws FisError (no file/line) on a bad index,
/// weight or column count. Shared by the Fis constructor and the .fis reader (which adds lines).
void validate_rule(const FisSpec& spec, const Rule& rule, std::size_t rule_number);
/// Throws FisError when a name can't be written to a .fis file (quotes, line breaks, NUL).
void check_name(std::string_view name, const std::string& what);
/// Checks one variable's range and terms.
void validate_variable(const Variable& v, bool is_output, FisType type, std::size_t num_inputs,
                       std::string_view context);

}  // namespace ridelab::fuzzy
