// Objectives and constraints: metric names (the catalog's, its aliases and old names) and the
// expression parser.
#include "ridelab/tune/objective.hpp"
#include "ridelab/tune/tune.hpp"

#include "ridelab/model/quarter_car_cargo.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/text.hpp"

#include "ridelab/tune/detail.hpp"

namespace ridelab::tune {
namespace fs = std::filesystem;
using namespace detail;
namespace {

// Every metric some vehicle has (the catalog's: the quarter car's, and a half car's with cargo,
// its axles, pitch and cargo); a name the scenario's vehicle lacks evaluates to NaN (an
// infeasible point).
std::vector<std::string> every_metric_name() {
  std::vector<std::string> n;
  for (const auto& m : evaluation::full_catalog())
    n.push_back(m.name);
  for (const char* name : kFrontierMetrics)
    n.emplace_back(name);
  return n;
}

bool known_metric(const std::string& name) {
  static const auto names = every_metric_name();
  return std::find(names.begin(), names.end(), evaluation::resolve_name(name)) != names.end();
}

std::string names_list() {
  std::string s;
  for (const auto& n : every_metric_name())
    s += (s.empty() ? "" : ", ") + n;
  for (const evaluation::Alias& a : evaluation::aliases())
    s += ", " + std::string(a.alias);
  return s;
}

}  // namespace

std::vector<std::string> metric_names() {
  return evaluation::metric_names(*model::quarter_car_plant({}));
}

Expression::Expression(const std::string& text) : text_(text) {
  // evaluation recurses once per operator: a bound keeps a pasted blob from the stack's end
  if (text_.size() > kMaxExpressionLength)
    throw std::invalid_argument("objective " + excerpt(text_) + ": longer than " +
                                std::to_string(kMaxExpressionLength) + " characters");
  root_ = parse_sum();
  while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
    ++pos_;
  if (pos_ != text_.size())
    throw std::invalid_argument("objective '" + text_ + "': unexpected '" + text_.substr(pos_) +
                                "' at position " + std::to_string(pos_ + 1));
}

int Expression::parse_sum() {
  int a = parse_product();
  for (;;) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ >= text_.size() || (text_[pos_] != '+' && text_[pos_] != '-')) return a;
    const char op = text_[pos_++];
    const int b = parse_product();
    nodes_.push_back({op, 0, "", a, b});
    a = static_cast<int>(nodes_.size()) - 1;
  }
}

int Expression::parse_product() {
  int a = parse_factor();
  for (;;) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/')) return a;
    const char op = text_[pos_++];
    const int b = parse_factor();
    nodes_.push_back({op, 0, "", a, b});
    a = static_cast<int>(nodes_.size()) - 1;
  }
}

int Expression::parse_factor() {
  while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
    ++pos_;
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("objective '" + text_ + "': " + what + " at position " +
                                std::to_string(pos_ + 1));
  };
  if (pos_ >= text_.size()) fail("expected a metric, a number or '('");
  const char c = text_[pos_];
  if (c == '(') {
    ++pos_;
    const int a = parse_sum();
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
    if (pos_ >= text_.size() || text_[pos_] != ')') fail("expected ')'");
    ++pos_;
    return a;
  }
  if (c == '-') {
    ++pos_;
    const int a = parse_factor();
    nodes_.push_back({'u', 0, "", a, -1});
    return static_cast<int>(nodes_.size()) - 1;
  }
  if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
    double v = 0;
    const auto r = std::from_chars(text_.data() + pos_, text_.data() + text_.size(), v);
    if (r.ec != std::errc()) fail("bad number");
    pos_ = static_cast<std::size_t>(r.ptr - text_.data());
    nodes_.push_back({'n', v, "", -1, -1});
    return static_cast<int>(nodes_.size()) - 1;
  }
  if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
    const std::size_t b = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    const std::string name = text_.substr(b, pos_ - b);
    if (!known_metric(name))
      throw std::invalid_argument("objective '" + text_ + "': unknown metric '" + name +
                                  "'; expected one of " + names_list());
    nodes_.push_back({'v', 0, evaluation::resolve_name(name), -1, -1});
    return static_cast<int>(nodes_.size()) - 1;
  }
  fail(std::string("unexpected '") + c + "'");
  return -1;
}

double Expression::eval(int i, const std::map<std::string, double>& m) const {
  const Node& n = nodes_[static_cast<std::size_t>(i)];
  switch (n.op) {
    case 'n':
      return n.value;
    case 'v': {
      const auto it = m.find(n.name);
      return it == m.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
    }
    case 'u':
      return -eval(n.a, m);
    case '+':
      return eval(n.a, m) + eval(n.b, m);
    case '-':
      return eval(n.a, m) - eval(n.b, m);
    case '*':
      return eval(n.a, m) * eval(n.b, m);
    case '/':
      return eval(n.a, m) / eval(n.b, m);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double Expression::evaluate(const std::map<std::string, double>& m) const {
  return eval(root_, m);
}

Constraint parse_constraint(const std::string& text, const Spelling& spelling) {
  const auto flag = [&](const char* name) { return spell(spelling, name); };
  Constraint c;
  c.text = text;
  auto at = text.find(">=");
  c.at_least = true;
  if (at == std::string::npos) {
    at = text.find("<=");
    c.at_least = false;
  }
  if (at == std::string::npos)
    throw std::invalid_argument(flag("constraint") + " '" + text +
                                "': expected NAME>=VALUE or NAME<=VALUE");
  c.metric = evaluation::resolve_name(trim_blanks(text.substr(0, at)));
  if (!known_metric(c.metric))
    throw std::invalid_argument(flag("constraint") + " '" + text + "': unknown metric '" +
                                c.metric + "'; expected one of " + names_list());
  c.bound = parse_number(trim_blanks(text.substr(at + 2)), flag("constraint") + " " + c.metric);
  return c;
}

}  // namespace ridelab::tune
