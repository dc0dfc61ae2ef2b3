#pragma once
// An objective or a constraint of a tune: arithmetic over a run's metrics by catalog name.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "ridelab/spelling.hpp"

namespace ridelab::tune {

/// The quarter car's metric names (evaluation/catalog.hpp: Table 2's peaks as [metrics]
/// table2_* reads them, the ride metrics, the diagnostics). An objective or a constraint may use
/// these, every other vehicle's (evaluation::full_catalog), the frontier's, the old names of
/// evaluation::renames() (with a warning) and short aliases: aw, vdv, rms_accel, peak_accel,
/// travel_peak, travel_rms, tyre_rms, force_peak, force_rms.
std::vector<std::string> metric_names();

/// An arithmetic expression over metric names: + - * / ( ), numbers; at most
/// kMaxExpressionLength characters.
inline constexpr std::size_t kMaxExpressionLength = 1000;
class Expression {
 public:
  /// Throws std::invalid_argument naming the position and what was expected.
  explicit Expression(const std::string& text);
  double evaluate(const std::map<std::string, double>& metrics) const;
  const std::string& text() const noexcept { return text_; }

 private:
  struct Node {
    char op;  // 'n' number, 'v' variable, '+', '-', '*', '/', 'u' unary minus
    double value = 0;
    std::string name;
    int a = -1, b = -1;
  };
  int parse_sum();
  int parse_product();
  int parse_factor();
  double eval(int i, const std::map<std::string, double>& m) const;
  std::string text_;
  std::size_t pos_ = 0;
  std::vector<Node> nodes_;
  int root_ = -1;
};

/// "NAME>=VALUE" or "NAME<=VALUE".
struct Constraint {
  std::string metric;
  bool at_least = true;
  double bound = 0;
  std::string text;
};
/// Throws std::invalid_argument, the setting spelled "constraint" by `spelling`.
Constraint parse_constraint(const std::string& text, const Spelling& spelling = {});

}  // namespace ridelab::tune
