#pragma once
// Small text helpers shared by the readers of command-line values and CSV fields.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <string>
#include <string_view>
#include <system_error>

namespace ridelab {

/// std::from_chars for a double. The libc++ of Debian 12's emscripten (the FIS viewer's
/// WebAssembly build, docs/fuzzy.md) has no floating-point from_chars: there the same contract
/// (no leading blank or '+', no "0x" prefix, the C locale) is met with strtod on a copy.
inline std::from_chars_result from_chars_double(const char* first, const char* last, double& v) {
#if defined(__EMSCRIPTEN__)
  if (first == last || *first == '+' || *first == ' ' || *first == '\t' || *first == '\n' ||
      *first == '\r' || *first == '\f' || *first == '\v')
    return {first, std::errc::invalid_argument};
  const char* digits = first + (*first == '-' ? 1 : 0);
  if (last - digits >= 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    v = *first == '-' ? -0.0 : 0.0;  // from_chars reads the "0" and stops at the 'x'
    return {digits + 1, std::errc()};
  }
  const std::string copy(first, last);
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(copy.c_str(), &end);
  if (end == copy.c_str()) return {first, std::errc::invalid_argument};
  const char* ptr = first + (end - copy.c_str());
  if (errno == ERANGE) return {ptr, std::errc::result_out_of_range};
  v = d;
  return {ptr, std::errc()};
#else
  return std::from_chars(first, last, v);
#endif
}

/// `s` without leading and trailing spaces and tabs.
inline std::string trim_blanks(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

/// The rest of `in`, read in chunks, but at most `max_bytes + 1` bytes: a caller refuses a
/// result longer than max_bytes, and a device without a size (/dev/zero, a FIFO) cannot exhaust
/// the memory. Check in.bad() after.
inline std::string read_at_most(std::istream& in, std::size_t max_bytes) {
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= max_bytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes + 1) text.resize(max_bytes + 1);
  return text;
}

enum class LineStatus { ok, end, too_long };
/// The next line of `in` into `line`, without its '\n' (and a '\r' before it). `too_long` when
/// it has more than `max_bytes` (then `line` holds the first `max_bytes`; the stream is left
/// inside the line); `end` when nothing is left. Every text reader (road profiles, traces,
/// `fis eval` rows) reads through it, so that a binary file cannot exhaust the memory.
inline LineStatus read_text_line(std::istream& in, std::string& line, std::size_t max_bytes) {
  line.clear();
  std::streambuf* sb = in.rdbuf();
  bool any = false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      break;
    }
    any = true;
    if (c == '\n') break;
    if (line.size() == max_bytes) return LineStatus::too_long;
    line += static_cast<char>(c);
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return any ? LineStatus::ok : LineStatus::end;
}

/// A finite number, all of `s` (a leading '+' allowed; underflow to zero is fine), into `v`;
/// false for anything else (text, an infinity, NaN, an overflow). The CSV readers share it.
inline bool parse_finite(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return false;
  }
  if (s.empty()) return false;
  const auto r = from_chars_double(s.data(), s.data() + s.size(), v);
  if (r.ptr != s.data() + s.size()) return false;
  if (r.ec == std::errc::result_out_of_range) {
    v = std::strtod(std::string(s).c_str(), nullptr);  // 0 or a subnormal, or +-HUGE_VAL
    return std::isfinite(v);
  }
  return r.ec == std::errc() && std::isfinite(v);
}

/// A CSV field: quoted (with its quotes doubled) when it holds a comma, a quote or a line break.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// At most `max` characters of `s` for an error message, quoted, with control characters and
/// bytes that are not printable ASCII escaped (\xNN), and "..." when cut: a binary file never
/// reaches the terminal raw.
inline std::string excerpt(std::string_view s, std::size_t max = 40) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  std::size_t shown = 0;
  for (const char ch : s) {
    if (shown >= max) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\' || c == '\'') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
    ++shown;
  }
  return out + "'";
}

/// The shortest decimal text that reads back as exactly `v` ("0.1", "1e-05", "3", "nan",
/// "inf"): every number a result table, a checkpoint or a FIS file holds, so that a value
/// read back is the value computed, bit for bit. The one formatter of its kind.
inline std::string shortest_number(double v) {
  char buf[64];
#if defined(__EMSCRIPTEN__)
  // (the viewer's WebAssembly build: its libc++ has no floating-point to_chars) the shortest
  // %.Ng that reads back exactly
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v || !std::isfinite(v)) break;
  }
  return buf;
#else
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
#endif
}

}  // namespace ridelab
