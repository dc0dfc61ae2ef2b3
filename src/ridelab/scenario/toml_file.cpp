#include "ridelab/scenario/toml_file.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

#include "ridelab/scenario/scenario.hpp"
#include "ridelab/text.hpp"

namespace ridelab::scenario::detail {

std::string toml_file_text(const std::string& path, const std::string& kind,
                           std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError(path, 0, "", "is a directory, not a " + kind + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, 0, "", "cannot open the " + kind + " file");
  const std::string text = read_at_most(in, max_bytes);
  if (in.bad()) throw ScenarioError(path, 0, "", "read error");
  // Control characters first: a large binary file is "not a text file" rather than too large.
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
    } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) {
      throw ScenarioError(
          path, line, "",
          "not a text file (a control character in " +
              excerpt(std::string_view(text).substr(line_start, i - line_start + 8), 24) +
              "): expected a TOML " + kind);
    }
  }
  if (text.size() > max_bytes) {
    const std::string limit = max_bytes >= (1u << 20) ? std::to_string(max_bytes >> 20) + " MiB"
                                                      : std::to_string(max_bytes) + " bytes";
    throw ScenarioError(path, 0, "",
                        "is too large for a " + kind + " file (more than " + limit + ")");
  }
  return text;
}

std::string shortest_floats(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  const std::size_t n = text.size();
  std::size_t i = 0;
  char before = '\n';  // the last character outside blanks: a value follows '=', '[', ',' or '{'
  while (i < n) {
    const char c = text[i];
    if (c == '"' || c == '\'') {  // a string (basic, literal, or either's multi-line form)
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const std::size_t open = multi ? 3 : 1;
      std::size_t j = i + open;
      while (j < n) {
        if (c == '"' && text[j] == '\\') {
          j += 2;
          continue;
        }
        if (multi ? text.compare(j, 3, std::string(3, c)) == 0 : text[j] == c) break;
        if (!multi && text[j] == '\n') break;  // not TOML; keep the rest as it is
        ++j;
      }
      j = std::min(n, j + open);
      out.append(text, i, j - i);
      before = c;
      i = j;
      continue;
    }
    if (c == '#') {  // a comment, to the end of its line
      const std::size_t j = std::min(n, text.find('\n', i));
      out.append(text, i, j - i);
      i = j;
      continue;
    }
    const bool starts_value = before == '=' || before == '[' || before == ',' || before == '{';
    if (starts_value && (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+')) {
      std::size_t j = i;
      while (j < n && std::string_view(" \t\r\n,]}#").find(text[j]) == std::string_view::npos)
        ++j;
      const std::string_view token(text.data() + i, j - i);
      double v = 0;
      const char* first = token.data() + (token.front() == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(first, token.data() + token.size(), v);
      const bool is_float = token.find_first_of(".eE") != std::string_view::npos &&
                            token.find('_') == std::string_view::npos && ec == std::errc() &&
                            end == token.data() + token.size() && std::isfinite(v);
      if (is_float) {
        char buf[64];
        const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general);
        std::string shortest(buf, r.ptr);
        if (shortest.find_first_of(".e") == std::string::npos) shortest += ".0";
        out += shortest;
      } else {
        out.append(token);
      }
      before = 'x';
      i = j;
      continue;
    }
    out += c;
    if (c != ' ' && c != '\t') before = c;
    ++i;
  }
  return out;
}

}  // namespace ridelab::scenario::detail
