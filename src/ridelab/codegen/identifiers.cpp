#include "ridelab/codegen/identifiers.hpp"

#include "ridelab/codegen/options.hpp"

namespace ridelab::codegen {

bool is_c_identifier(std::string_view s) noexcept {
  static constexpr std::string_view keywords[] = {
      "auto",     "break",  "case",   "char",     "const",     "continue", "default",  "do",
      "double",   "else",   "enum",   "extern",   "float",     "for",      "goto",     "if",
      "inline",   "int",    "long",   "register", "restrict",  "return",   "short",    "signed",
      "sizeof",   "static", "struct", "switch",   "typedef",   "union",    "unsigned", "void",
      "volatile", "while",  "_Bool",  "_Complex", "_Imaginary"};
  if (s.empty() || s.size() > kMaxPrefix) return false;
  // reserved for the implementation (C99 7.1.3): __x and _X
  if (s[0] == '_' && s.size() > 1 && (s[1] == '_' || (s[1] >= 'A' && s[1] <= 'Z'))) return false;
  const auto alpha = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  for (auto k : keywords)
    if (s == k) return false;
  // the generated file's own names
  if (s.substr(0, 3) == "rl_" || s.substr(0, 3) == "RL_") return false;
  return true;
}

std::string c_identifier(std::string_view name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    s += ok ? c : '_';
  }
  while (s.size() > 1 && s.back() == '_')
    s.pop_back();
  if (s.empty() || s == "_") s = "fis";
  if (s[0] >= '0' && s[0] <= '9') s = "fis_" + s;
  if (s.size() > kMaxPrefix - 4) s.resize(kMaxPrefix - 4);
  if (!is_c_identifier(s)) s = "fis_" + s;
  return s;
}

}  // namespace ridelab::codegen
