#include "ridelab/road/table.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string_view>
#include <system_error>

#include "ridelab/field_error.hpp"
#include "ridelab/road/detail/checks.hpp"
#include "ridelab/text.hpp"

namespace ridelab::road {

void validate(const Table& r) {
  if (r.abscissa.size() < 2 || r.abscissa.size() != r.height_m.size())
    throw FieldError(
        "file", "a road table needs at least two rows, got " + std::to_string(r.abscissa.size()));
  if (r.spatial) detail::require_positive("speed_m_per_s", r.speed_m_per_s);
}

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t b = 0;
  for (;;) {
    const std::size_t e = line.find(',', b);
    out.push_back(
        trim_blanks(std::string_view(line).substr(b, e == std::string::npos ? e : e - b)));
    if (e == std::string::npos) return out;
    b = e + 1;
  }
}

using detail::num;

}  // namespace

Table read_table_csv(const std::string& path, double speed_m_per_s) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw TableError(path + ": is a directory, not a road profile (CSV file)");
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw TableError(path + ": is not a regular file; expected a road profile (CSV file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TableError(path + ": cannot open the road profile");
  return read_table_csv(in, path, speed_m_per_s);
}

Table read_table_csv(std::istream& in, const std::string& path, double speed_m_per_s) {
  Table t;
  t.speed_m_per_s = speed_m_per_s;
  std::string line;
  std::size_t n = 0;
  bool header = false;
  std::string names[2];
  const auto at = [&](std::size_t line_no) { return path + ":" + std::to_string(line_no) + ": "; };
  for (LineStatus st; (st = read_text_line(in, line, kMaxTableLineBytes)) != LineStatus::end;) {
    ++n;
    if (st == LineStatus::too_long)
      throw TableError(at(n) + "the line is longer than " + std::to_string(kMaxTableLineBytes) +
                       " bytes: not a road profile (CSV text)");
    if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string trimmed = trim_blanks(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> f = split_fields(line);
    if (!header) {
      header = true;
      for (auto& name : f)
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
          name = trim_blanks(std::string_view(name).substr(1, name.size() - 2));
      if (f.size() != 2 || (f[0] != "t_s" && f[0] != "x_m") || f[1] != "height_m")
        throw TableError(at(n) + "expected the header 't_s,height_m' or 'x_m,height_m', got " +
                         excerpt(line));
      t.spatial = f[0] == "x_m";
      names[0] = f[0];
      names[1] = f[1];
      continue;
    }
    if (f.size() != 2)
      throw TableError(at(n) + "expected 2 fields (" + names[0] + "," + names[1] + "), got " +
                       std::to_string(f.size()) + ": " + excerpt(line));
    double v[2];
    for (int c = 0; c < 2; ++c)
      if (!parse_finite(f[c], v[c]))
        throw TableError(at(n) + names[c] + ": " + excerpt(f[c]) + " is not a finite number");
    if (!(std::fabs(v[1]) <= kMaxTableHeight_m))
      throw TableError(at(n) + "height_m: " + num(v[1]) + " is beyond +-" + num(kMaxTableHeight_m) +
                       " m: not a road height (not in metres?)");
    if (!t.abscissa.empty() && !(v[0] > t.abscissa.back()))
      throw TableError(at(n) + names[0] + ": " + num(v[0]) + " after " + num(t.abscissa.back()) +
                       " on the row before; the first column must be strictly increasing");
    if (!t.abscissa.empty() &&
        !std::isfinite((v[1] - t.height_m.back()) / (v[0] - t.abscissa.back())))
      throw TableError(at(n) + names[0] + ": " + num(v[0]) + " is too close to " +
                       num(t.abscissa.back()) + " on the row before: the slope is beyond the " +
                       "range of a double");
    t.abscissa.push_back(v[0]);
    t.height_m.push_back(v[1]);
    if (t.first_line == 0) t.first_line = n;
    t.last_line = n;
  }
  if (in.bad()) throw TableError(path + ": read error");
  if (!header)
    throw TableError(path + ": the file is empty; expected the header 't_s,height_m' or " +
                     "'x_m,height_m' and at least two rows");
  if (t.abscissa.size() < 2)
    throw TableError(path + ": " + (t.abscissa.empty() ? "no rows" : "one row") +
                     " after the header; a road profile needs at least two");
  return t;
}

}  // namespace ridelab::road
