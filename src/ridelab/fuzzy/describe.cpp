#include "ridelab/fuzzy/describe.hpp"

#include <sstream>

#include "ridelab/fuzzy/fis_io.hpp"
#include "ridelab/text.hpp"

namespace ridelab::fuzzy {
namespace {

std::string hedge_words(int code) {
  switch (code) {
    case 0:
    case 10:
      return "";
    case 5:
      return "somewhat ";
    case 20:
      return "very ";
    case 30:
      return "extremely ";
    case 40:
      return "very very ";
    default:
      return "(^" + shortest_number(code / 10.0) + ") ";
  }
}

std::string clause_words(const Variable& v, const Clause& c) {
  return v.name + " is " + (c.negated ? "not " : "") + hedge_words(c.hedge_code) +
         v.terms[static_cast<std::size_t>(c.term)].name;
}

}  // namespace

std::string rule_text(const Fis& fis, std::size_t rule_index) {
  const Rule& r = fis.rules()[rule_index];
  std::string s = "if ";
  bool first = true;
  const char* conn = r.connection == Connection::and_ ? " and " : " or ";
  for (std::size_t i = 0; i < r.antecedents.size(); ++i) {
    if (!r.antecedents[i].used()) continue;
    if (!first) s += conn;
    s += clause_words(fis.inputs()[i], r.antecedents[i]);
    first = false;
  }
  s += " then ";
  first = true;
  for (std::size_t j = 0; j < r.consequents.size(); ++j) {
    if (!r.consequents[j].used()) continue;
    if (!first) s += " and ";
    s += clause_words(fis.outputs()[j], r.consequents[j]);
    first = false;
  }
  if (first) s += "nothing";
  if (r.weight != 1) s += " (weight " + shortest_number(r.weight) + ")";
  return s;
}

std::string describe(const Fis& fis) {
  std::ostringstream o;
  const auto plural = [](std::size_t n, const char* word) {
    return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
  };
  o << "FIS '" << fis.name() << "': " << to_string(fis.type()) << ", "
    << plural(fis.inputs().size(), "input") << ", " << plural(fis.outputs().size(), "output")
    << ", " << plural(fis.rules().size(), "rule") << "\n";
  o << "  and=" << to_string(fis.and_method()) << " or=" << to_string(fis.or_method())
    << " implication=" << to_string(fis.implication())
    << " aggregation=" << to_string(fis.aggregation())
    << " defuzzification=" << to_string(fis.defuzz()) << "\n";
  const auto vars = [&](const std::vector<Variable>& vs, const char* title) {
    o << "\n" << title << "\n";
    for (std::size_t i = 0; i < vs.size(); ++i) {
      const Variable& v = vs[i];
      o << "  " << i + 1 << ". " << v.name << "  range [" << shortest_number(v.min) << ", "
        << shortest_number(v.max) << "], " << plural(v.terms.size(), "term") << "\n";
      for (const Term& t : v.terms) {
        o << "       " << t.name << "  " << to_string(t.shape) << " [";
        for (std::size_t p = 0; p < t.params.size(); ++p)
          o << (p ? " " : "") << shortest_number(t.params[p]);
        o << "]\n";
      }
    }
  };
  vars(fis.inputs(), "Inputs");
  vars(fis.outputs(), "Outputs");
  o << "\nRules\n";
  for (std::size_t r = 0; r < fis.rules().size(); ++r)
    o << "  R" << r + 1 << ": " << rule_text(fis, r) << "\n";
  return o.str();
}

}  // namespace ridelab::fuzzy
