#include "ridelab/fuzzy/fis_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "ridelab/field_error.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/text.hpp"

namespace ridelab::fuzzy {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front())))
    s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

struct Located {
  std::string value;
  std::size_t line = 0;
};

struct MfLine {
  std::size_t index;  // 1-based, from the key
  std::string name;
  std::string type;
  std::vector<double> params;
  std::size_t line;
};

struct VarSection {
  std::size_t header_line = 0;
  std::map<std::string, Located> keys;  // lower-case key -> raw value
  std::vector<MfLine> mfs;
};

struct RuleLine {
  std::vector<double> in, out;
  double weight;
  double connection;
  std::size_t line;
};

class Parser {
 public:
  Parser(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  Fis parse();

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
    throw FisError(msg, source_, line);
  }

  // Parses one number; the whole of `s` (trimmed) must be the number.
  std::optional<double> number(std::string_view s) const {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return std::nullopt;
    double v = 0;
    const auto r = from_chars_double(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
    return v;
  }

  std::vector<double> numbers(std::string_view s, std::size_t line, const std::string& what) const {
    std::vector<double> out;
    std::string_view bad;
    if (s.size() > 4 * kMaxFisFileBytes) fail(line, what + ": too long");
    if (!split_numbers(s, out, bad)) fail(line, what + ": " + excerpt(bad) + " is not a number");
    return out;
  }

  std::vector<double> vector_value(std::string_view v, std::size_t line,
                                   const std::string& what) const {
    v = trim(v);
    if (v.size() < 2 || v.front() != '[' || v.back() != ']')
      fail(line, what + ": expected a vector in brackets like [0 1], got " + excerpt(v));
    return numbers(v.substr(1, v.size() - 2), line, what);
  }

  // 'text' (or "text"); returns the text and advances `v` past the closing quote.
  std::string quoted(std::string_view& v, std::size_t line, const std::string& what) const {
    v = trim(v);
    if (v.empty() || (v.front() != '\'' && v.front() != '"'))
      fail(line, what + ": expected a quoted string like 'name', got " + excerpt(v));
    const char q = v.front();
    const auto end = v.find(q, 1);
    if (end == std::string_view::npos) fail(line, what + ": missing closing quote");
    std::string s(v.substr(1, end - 1));
    v.remove_prefix(end + 1);
    return s;
  }

  std::string string_value(std::string_view v, std::size_t line, const std::string& what) const {
    v = trim(v);
    if (!v.empty() && (v.front() == '\'' || v.front() == '"')) {
      std::string s = quoted(v, line, what);
      if (!trim(v).empty()) fail(line, what + ": unexpected text after the closing quote");
      return s;
    }
    if (v.empty()) fail(line, what + ": value is empty");
    return std::string(v);
  }

  std::size_t count_value(const Located& v, const std::string& what) const {
    const auto n = number(v.value);
    if (!n || *n < 0 || *n != std::floor(*n))
      fail(v.line, what + ": expected a whole number >= 0, got " + excerpt(v.value));
    if (*n > 1e9) fail(v.line, what + "=" + excerpt(v.value) + " is absurdly large");
    return static_cast<std::size_t>(*n);
  }

  MfLine mf_line(std::size_t index, std::string_view v, std::size_t line) const {
    MfLine m{index, {}, {}, {}, line};
    const std::string what = "MF" + std::to_string(index);
    m.name = quoted(v, line, what + " name");
    v = trim(v);
    if (v.empty() || v.front() != ':')
      fail(line, what + ": expected ':' after the name, as in MF1='low':'trimf',[0 0 1]");
    v.remove_prefix(1);
    m.type = quoted(v, line, what + " type");
    v = trim(v);
    if (v.empty() || v.front() != ',')
      fail(line, what + ": expected ',' and the parameters after the type");
    v.remove_prefix(1);
    m.params = vector_value(v, line, what + " parameters");
    return m;
  }

  RuleLine rule_line(std::string_view s, std::size_t line) const {
    RuleLine r{{}, {}, 1.0, 1.0, line};
    const auto colon = s.rfind(':');
    const auto open = s.find('(');
    const auto close = s.find(')');
    const auto comma = s.find(',');
    if (colon == std::string_view::npos || open == std::string_view::npos ||
        close == std::string_view::npos || comma == std::string_view::npos || comma > open ||
        open > close || close > colon)
      fail(line, "rule: expected 'inputs, outputs (weight) : connection', as in '1 2, 3 (1) : 1'");
    r.in = numbers(s.substr(0, comma), line, "rule inputs");
    r.out = numbers(s.substr(comma + 1, open - comma - 1), line, "rule outputs");
    const auto w = number(s.substr(open + 1, close - open - 1));
    if (!w)
      fail(line,
           "rule weight: " + excerpt(s.substr(open + 1, close - open - 1)) + " is not a number");
    r.weight = *w;
    if (!trim(s.substr(close + 1, colon - close - 1)).empty())
      fail(line, "rule: unexpected text between ')' and ':'");
    const auto c = number(s.substr(colon + 1));
    if (!c)
      fail(line, "rule connection: expected 1 (AND) or 2 (OR), got " +
                     excerpt(trim(s.substr(colon + 1))));
    r.connection = *c;
    return r;
  }

  std::string_view text_;
  std::string source_;
};

constexpr std::string_view kSystemKeys[] = {"name",       "type",      "version",     "numinputs",
                                            "numoutputs", "numrules",  "andmethod",   "ormethod",
                                            "impmethod",  "aggmethod", "defuzzmethod"};

Fis Parser::parse() {
  if (text_.size() > kMaxFisFileBytes)
    fail(0, "file is too large for a .fis file (" + std::to_string(text_.size()) + " bytes)");
  enum class Kind { none, system, input, output, rules };
  Kind kind = Kind::none;
  bool seen_system = false, seen_rules = false;
  std::size_t system_line = 0;
  std::map<std::string, Located> system;
  std::map<std::size_t, VarSection> inputs, outputs;
  VarSection* current = nullptr;
  std::vector<RuleLine> rules;

  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos <= text_.size()) {
    auto nl = text_.find('\n', pos);
    if (nl == std::string_view::npos) nl = text_.size();
    std::string_view raw = text_.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    for (char c : raw) {
      const auto u = static_cast<unsigned char>(c);
      if (u == 0 || (u < 32 && c != '\t' && c != '\r'))
        fail(line_no, "unexpected control character: this does not look like a .fis text file");
    }
    std::string_view line = trim(raw);
    if (line.empty() || line.front() == '%' || line.front() == '#') {
      if (nl == text_.size()) break;
      continue;
    }
    if (line.front() == '[') {
      if (line.back() != ']') fail(line_no, "section header: missing ']'");
      const std::string name = lower(trim(line.substr(1, line.size() - 2)));
      auto section_index = [&](std::string_view prefix) -> std::size_t {
        const auto v = number(std::string_view(name).substr(prefix.size()));
        if (!v || *v < 1 || *v != std::floor(*v) || *v > static_cast<double>(kMaxVariables))
          fail(line_no, "section " + excerpt("[" + name + "]") + ": expected a number from 1 to " +
                            std::to_string(kMaxVariables) + " after '" + std::string(prefix) + "'");
        return static_cast<std::size_t>(*v);
      };
      if (name == "system") {
        if (seen_system) fail(line_no, "duplicate [System] section");
        seen_system = true;
        system_line = line_no;
        kind = Kind::system;
      } else if (name == "rules") {
        if (seen_rules) fail(line_no, "duplicate [Rules] section");
        seen_rules = true;
        kind = Kind::rules;
      } else if (name.rfind("input", 0) == 0 || name.rfind("output", 0) == 0) {
        const bool is_in = name.rfind("input", 0) == 0;
        const std::size_t idx = section_index(is_in ? "input" : "output");
        auto& map = is_in ? inputs : outputs;
        if (map.count(idx))
          fail(line_no, std::string("duplicate [") + (is_in ? "Input" : "Output") +
                            std::to_string(idx) + "] section");
        current = &map[idx];
        current->header_line = line_no;
        kind = is_in ? Kind::input : Kind::output;
      } else {
        fail(line_no, "unknown section " + excerpt("[" + name + "]") +
                          "; expected [System], [InputN], [OutputN] or [Rules]");
      }
    } else if (kind == Kind::none) {
      fail(line_no, "expected a section header such as [System], got " + excerpt(line));
    } else if (kind == Kind::rules) {
      if (rules.size() >= kMaxRules) fail(line_no, "too many rules");
      rules.push_back(rule_line(line, line_no));
    } else {
      const auto eq = line.find('=');
      if (eq == std::string_view::npos) fail(line_no, "expected 'Key=Value', got " + excerpt(line));
      const std::string key = lower(trim(line.substr(0, eq)));
      const std::string_view value = trim(line.substr(eq + 1));
      if (kind == Kind::system) {
        if (std::find(std::begin(kSystemKeys), std::end(kSystemKeys), key) == std::end(kSystemKeys))
          fail(line_no, "unknown key " + excerpt(trim(line.substr(0, eq))) +
                            " in [System]; expected Name, Type, Version, NumInputs, "
                            "NumOutputs, NumRules, AndMethod, OrMethod, ImpMethod, AggMethod, "
                            "DefuzzMethod");
        if (system.count(key)) fail(line_no, "duplicate key '" + key + "' in [System]");
        system[key] = Located{std::string(value), line_no};
      } else if (key.size() > 2 && key.rfind("mf", 0) == 0 &&
                 std::isdigit(static_cast<unsigned char>(key[2]))) {
        const auto idx = number(std::string_view(key).substr(2));
        if (!idx || *idx < 1 || *idx != std::floor(*idx) ||
            *idx > static_cast<double>(kMaxTermsPerVariable))
          fail(line_no, "bad membership function key " + excerpt(key));
        const auto i = static_cast<std::size_t>(*idx);
        for (const auto& m : current->mfs)
          if (m.index == i) fail(line_no, "duplicate MF" + std::to_string(i));
        if (current->mfs.size() >= kMaxTermsPerVariable) fail(line_no, "too many MF lines");
        current->mfs.push_back(mf_line(i, value, line_no));
      } else if (key == "name" || key == "range" || key == "nummfs") {
        if (current->keys.count(key)) fail(line_no, "duplicate key '" + key + "'");
        current->keys[key] = Located{std::string(value), line_no};
      } else {
        fail(line_no, "unknown key " + excerpt(trim(line.substr(0, eq))) +
                          " in a variable section; expected Name, Range, NumMFs or MF1, MF2, ...");
      }
    }
    if (nl == text_.size()) break;
  }

  if (!seen_system) fail(0, "missing [System] section");
  const auto need = [&](const char* key, const char* shown_key) -> const Located& {
    auto it = system.find(key);
    if (it == system.end()) fail(system_line, std::string("[System] is missing ") + shown_key);
    return it->second;
  };
  FisSpec spec;
  if (auto it = system.find("name"); it != system.end())
    spec.name = string_value(it->second.value, it->second.line, "Name");
  {
    const Located& t = need("type", "Type");
    const std::string type = lower(string_value(t.value, t.line, "Type"));
    const auto ft = fis_type_from_string(type);
    if (!ft) fail(t.line, "Type " + excerpt(type) + " is not valid; expected mamdani or sugeno");
    spec.type = *ft;
  }
  if (spec.type == FisType::sugeno) {  // MATLAB's defaults for a Sugeno FIS
    spec.and_method = Op::prod;
    spec.or_method = Op::probor;
    spec.implication = Op::prod;
    spec.aggregation = Op::sum;
    spec.defuzz = Defuzz::wtaver;
  }
  if (auto it = system.find("version"); it != system.end())
    spec.version = string_value(it->second.value, it->second.line, "Version");
  const std::pair<const char*, OpRole> op_keys[] = {{"andmethod", OpRole::and_method},
                                                    {"ormethod", OpRole::or_method},
                                                    {"impmethod", OpRole::implication},
                                                    {"aggmethod", OpRole::aggregation}};
  for (auto [key, role] : op_keys) {
    auto it = system.find(key);
    if (it == system.end()) continue;
    const std::string name =
        lower(string_value(it->second.value, it->second.line, std::string(to_string(role))));
    const auto op = op_from_string(name);
    if (!op || !op_allowed(role, *op))
      fail(it->second.line, std::string(to_string(role)) + " " + excerpt(name) +
                                " is not valid; expected one of " + op_names(role));
    switch (role) {
      case OpRole::and_method:
        spec.and_method = *op;
        break;
      case OpRole::or_method:
        spec.or_method = *op;
        break;
      case OpRole::implication:
        spec.implication = *op;
        break;
      case OpRole::aggregation:
        spec.aggregation = *op;
        break;
    }
  }
  if (auto it = system.find("defuzzmethod"); it != system.end()) {
    const std::string name = lower(string_value(it->second.value, it->second.line, "DefuzzMethod"));
    const auto d = defuzz_from_string(name);
    if (!d || !defuzz_allowed(spec.type, *d))
      fail(it->second.line, "DefuzzMethod " + excerpt(name) + " is not valid for a " +
                                std::string(to_string(spec.type)) + " FIS; expected one of " +
                                defuzz_names(spec.type));
    spec.defuzz = *d;
  }

  const std::size_t n_in = count_value(need("numinputs", "NumInputs"), "NumInputs");
  const std::size_t n_out = count_value(need("numoutputs", "NumOutputs"), "NumOutputs");
  const auto check_sections = [&](const std::map<std::size_t, VarSection>& m, std::size_t n,
                                  const char* what, const char* key) {
    if (m.size() != n)
      fail(system.find(lower(key))->second.line,
           std::string(key) + "=" + std::to_string(n) + " but the file has " +
               std::to_string(m.size()) + " [" + what + "N] section" + (m.size() == 1 ? "" : "s"));
    std::size_t expect = 1;
    for (const auto& [idx, sec] : m) {
      if (idx != expect)
        fail(sec.header_line, std::string("[") + what + std::to_string(idx) + "] but no [" + what +
                                  std::to_string(expect) + "]");
      ++expect;
    }
  };
  check_sections(inputs, n_in, "Input", "NumInputs");
  check_sections(outputs, n_out, "Output", "NumOutputs");
  if (n_in == 0) fail(system_line, "NumInputs must be at least 1");
  if (n_out == 0) fail(system_line, "NumOutputs must be at least 1");

  const auto build_var = [&](const VarSection& sec, const std::string& what, bool is_output) {
    Variable v;
    const auto get = [&](const char* key, const char* shown_key) -> const Located& {
      auto it = sec.keys.find(key);
      if (it == sec.keys.end()) fail(sec.header_line, what + " is missing " + shown_key);
      return it->second;
    };
    const Located& name = get("name", "Name");
    v.name = string_value(name.value, name.line, what + " Name");
    const Located& range = get("range", "Range");
    const auto r = vector_value(range.value, range.line, what + " Range");
    if (r.size() != 2)
      fail(range.line,
           what + " Range: expected 2 numbers [min max], got " + std::to_string(r.size()));
    if (!std::isfinite(r[0]) || !std::isfinite(r[1]))
      fail(range.line, what + " Range: must be finite numbers");
    if (!(r[0] < r[1]))
      fail(range.line, what + " Range [" + shown_number(r[0]) + " " + shown_number(r[1]) +
                           "] is empty or inverted: expected min < max");
    v.min = r[0];
    v.max = r[1];
    const Located& nm = get("nummfs", "NumMFs");
    const std::size_t n = count_value(nm, what + " NumMFs");
    if (n != sec.mfs.size())
      fail(nm.line, what + " NumMFs=" + std::to_string(n) + " but the section has " +
                        std::to_string(sec.mfs.size()) + " MF line" +
                        (sec.mfs.size() == 1 ? "" : "s"));
    std::vector<const MfLine*> order(n, nullptr);
    for (const auto& m : sec.mfs) {
      if (m.index > n)
        fail(m.line, "MF" + std::to_string(m.index) + " but NumMFs=" + std::to_string(n));
      order[m.index - 1] = &m;
    }
    for (const MfLine* m : order) {
      // rules name terms by number, but people and `fis show` by name: one name, one term
      for (const MfLine* earlier : order) {
        if (earlier == m) break;
        if (earlier->name == m->name)
          fail(m->line, what + " MF" + std::to_string(m->index) + ": the term name " +
                            excerpt(m->name) + " is MF" + std::to_string(earlier->index) +
                            "'s already; term names must differ within a variable");
      }
      Term t;
      t.name = m->name;
      const auto shape = shape_from_string(lower(m->type));
      const bool sugeno_out = is_output && spec.type == FisType::sugeno;
      if (!shape || is_sugeno_shape(*shape) != sugeno_out)
        fail(m->line, what + " MF" + std::to_string(m->index) + ": unknown membership function " +
                          excerpt(m->type) + "; expected one of " + shape_names(sugeno_out));
      t.shape = *shape;
      t.params = m->params;
      try {
        if (t.name.empty()) throw FisError("the term name is empty");
        check_name(t.name, "the term name");
        validate_term(t, n_in, "");
      } catch (const FisError& e) {
        fail(m->line, what + " MF" + std::to_string(m->index) + ": " + e.message());
      }
      v.terms.push_back(std::move(t));
    }
    try {
      validate_variable(v, is_output, spec.type, n_in, "");
    } catch (const FisError& e) {
      fail(sec.header_line, what + ": " + e.message());
    }
    return v;
  };
  const auto build_all = [&](const std::map<std::size_t, VarSection>& sections, const char* section,
                             bool is_output, std::vector<Variable>& into) {
    for (const auto& [idx, sec] : sections) {
      Variable v = build_var(sec, section + std::to_string(idx), is_output);
      for (std::size_t k = 0; k < into.size(); ++k)
        if (into[k].name == v.name)
          fail(sec.keys.at("name").line,
               std::string(section) + std::to_string(idx) + " Name " + excerpt(v.name) + " is " +
                   section + std::to_string(k + 1) + "'s already; variable names must differ");
      into.push_back(std::move(v));
    }
  };
  build_all(inputs, "Input", false, spec.inputs);
  build_all(outputs, "Output", true, spec.outputs);

  if (auto it = system.find("numrules"); it != system.end()) {
    const std::size_t n = count_value(it->second, "NumRules");
    if (n != rules.size())
      fail(it->second.line, "NumRules=" + std::to_string(n) + " but the file has " +
                                std::to_string(rules.size()) + " rule" +
                                (rules.size() == 1 ? "" : "s"));
  }
  for (std::size_t k = 0; k < rules.size(); ++k) {
    const RuleLine& rl = rules[k];
    if (rl.in.size() != n_in || rl.out.size() != n_out)
      fail(rl.line, "rule " + std::to_string(k + 1) + ": expected " + std::to_string(n_in) +
                        " input and " + std::to_string(n_out) + " output columns, got " +
                        std::to_string(rl.in.size()) + " and " + std::to_string(rl.out.size()));
    Rule r;
    const auto clause = [&](double v, const char* side, std::size_t col) {
      const auto c = Clause::from_fis_number(v);
      if (!c)
        fail(rl.line, "rule " + std::to_string(k + 1) + ", " + side + " " +
                          std::to_string(col + 1) + ": " + shown_number(v) +
                          " is not a term index (0 = unused, k = term k, -k = NOT term k)");
      return *c;
    };
    for (std::size_t i = 0; i < rl.in.size(); ++i)
      r.antecedents.push_back(clause(rl.in[i], "input", i));
    for (std::size_t i = 0; i < rl.out.size(); ++i)
      r.consequents.push_back(clause(rl.out[i], "output", i));
    r.weight = rl.weight;
    if (rl.connection != 1 && rl.connection != 2)
      fail(rl.line, "rule " + std::to_string(k + 1) +
                        ": connection must be 1 (AND) or 2 (OR), got " +
                        shown_number(rl.connection));
    r.connection = rl.connection == 1 ? Connection::and_ : Connection::or_;
    try {
      validate_rule(spec, r, k + 1);
    } catch (const FisError& e) {
      fail(rl.line, e.message());
    }
    spec.rules.push_back(std::move(r));
  }
  try {
    return Fis(std::move(spec));
  } catch (const FisError& e) {
    fail(0, e.message());
  }
}

std::string clause_text(const Clause& c) {
  if (!c.used()) return "0";
  std::string s = c.negated ? "-" : "";
  s += std::to_string(c.term + 1);
  if (c.hedge_code != 0) {
    char buf[8];
    std::snprintf(buf, sizeof buf, ".%02d", c.hedge_code);
    s += buf;
  }
  return s;
}

}  // namespace

bool split_numbers(std::string_view s, std::vector<double>& out, std::string_view& bad) {
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == ','))
      ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j])) && s[j] != ',')
      ++j;
    std::string_view field = s.substr(i, j - i);
    const std::string_view token = field;
    if (field.front() == '+') field.remove_prefix(1);
    double v = 0;
    const auto r = from_chars_double(field.data(), field.data() + field.size(), v);
    if (field.empty() || r.ec != std::errc() || r.ptr != field.data() + field.size()) {
      bad = token;
      return false;
    }
    out.push_back(v);
    i = j;
  }
  return true;
}

Fis parse_fis(std::string_view text, const std::string& source) {
  return Parser(text, source).parse();
}

Fis read_fis_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw FisError("is a directory, not a .fis file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FisError("cannot open the file", path);
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFisFileBytes)
    throw FisError("file is too large for a .fis file (" + std::to_string(size) + " bytes)", path);
  // at most one byte more than a .fis file may hold, whatever the file (a device, a FIFO and
  // /dev/zero have no size to check first)
  const std::string text = read_at_most(in, kMaxFisFileBytes);
  if (in.bad()) throw FisError("read error", path);
  if (text.size() > kMaxFisFileBytes)
    throw FisError("file is too large for a .fis file (more than " +
                       std::to_string(kMaxFisFileBytes) + " bytes)",
                   path);
  return parse_fis(text, path);
}

std::string write_fis(const Fis& fis) {
  const FisSpec& s = fis.spec();
  std::ostringstream o;
  o << "[System]\n"
    << "Name='" << s.name << "'\n"
    << "Type='" << to_string(s.type) << "'\n"
    << "Version=" << s.version << "\n"
    << "NumInputs=" << s.inputs.size() << "\n"
    << "NumOutputs=" << s.outputs.size() << "\n"
    << "NumRules=" << s.rules.size() << "\n"
    << "AndMethod='" << to_string(s.and_method) << "'\n"
    << "OrMethod='" << to_string(s.or_method) << "'\n"
    << "ImpMethod='" << to_string(s.implication) << "'\n"
    << "AggMethod='" << to_string(s.aggregation) << "'\n"
    << "DefuzzMethod='" << to_string(s.defuzz) << "'\n";
  const auto var = [&](const Variable& v, const char* kind, std::size_t i) {
    o << "\n[" << kind << i + 1 << "]\n"
      << "Name='" << v.name << "'\n"
      << "Range=[" << shortest_number(v.min) << " " << shortest_number(v.max) << "]\n"
      << "NumMFs=" << v.terms.size() << "\n";
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const Term& t = v.terms[k];
      o << "MF" << k + 1 << "='" << t.name << "':'" << to_string(t.shape) << "',[";
      for (std::size_t p = 0; p < t.params.size(); ++p)
        o << (p ? " " : "") << shortest_number(t.params[p]);
      o << "]\n";
    }
  };
  for (std::size_t i = 0; i < s.inputs.size(); ++i)
    var(s.inputs[i], "Input", i);
  for (std::size_t i = 0; i < s.outputs.size(); ++i)
    var(s.outputs[i], "Output", i);
  o << "\n[Rules]\n";
  for (const Rule& r : s.rules) {
    for (std::size_t i = 0; i < r.antecedents.size(); ++i)
      o << (i ? " " : "") << clause_text(r.antecedents[i]);
    o << ",";
    for (const Clause& c : r.consequents)
      o << " " << clause_text(c);
    o << " (" << shortest_number(r.weight) << ") : " << (r.connection == Connection::and_ ? 1 : 2)
      << "\n";
  }
  return o.str();
}

void write_fis_file(const Fis& fis, const std::string& path) {
  const std::string text = write_fis(fis);
  if (path.empty()) throw std::invalid_argument("cannot write a .fis file: the path is empty");
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw std::invalid_argument("cannot write " + path + ": " +
                                (std::filesystem::is_directory(st) ? "it is a directory"
                                 : std::filesystem::is_symlink(st) ? "it is a symbolic link"
                                                                   : "it is not a regular file") +
                                ", not a .fis file");
  // a temporary file of a name of its own beside the target (O_EXCL: never one that exists,
  // never through a link), renamed over it when complete
  std::string tmp = path + ".XXXXXX";
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ::ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + path + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  ::fchmod(fd, 0644);  // mkstemp's 0600 would hide the file from its group
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + ec.message());
  }
}

}  // namespace ridelab::fuzzy
