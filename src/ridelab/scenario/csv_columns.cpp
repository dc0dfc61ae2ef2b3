#include "ridelab/scenario/csv_columns.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <istream>
#include <string_view>

#include "ridelab/text.hpp"

namespace ridelab::scenario {
namespace {

// The fields of a line, blanks trimmed, "quotes" removed; false for an unclosed quote.
bool split(const std::string& line, std::vector<std::string>& out) {
  out.assign(1, std::string());
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  for (auto& f : out)
    f = trim_blanks(f);
  return !quoted;
}

// The header's names for a message: each through excerpt(), at most 20 of them.
std::string header_list(const std::vector<std::string>& header) {
  std::string list;
  for (std::size_t k = 0; k < header.size() && k < 20; ++k)
    list += (k ? ", " : "") + excerpt(header[k]);
  if (header.size() > 20) list += ", ... (" + std::to_string(header.size()) + " columns)";
  return list;
}

}  // namespace

CsvColumns read_columns(const std::string& path, const std::vector<std::string>& names) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ScenarioError(path + ": is a directory, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the file");
  return read_columns(in, path, names);
}

CsvColumns read_columns(std::istream& in, const std::string& path,
                        const std::vector<std::string>& names) {
  std::string line;
  std::size_t n = 0;
  const auto at = [&](std::size_t line_no) { return path + ":" + std::to_string(line_no) + ": "; };
  // the next line that is neither blank nor a comment; false at the end
  const auto next = [&]() {
    for (;;) {
      const LineStatus st = read_text_line(in, line);
      if (st == LineStatus::end) return false;
      ++n;
      if (st == LineStatus::too_long)
        throw ScenarioError(at(n) + "the line is longer than " + std::to_string(kMaxCsvLineBytes) +
                            " bytes: not a CSV text file");
      if (n == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
      const std::string t = trim_blanks(line);
      if (!t.empty() && t[0] != '#') return true;
    }
  };
  std::vector<std::string> header, fields;
  if (!next()) {
    if (in.bad()) throw ScenarioError(path + ": read error");
    throw ScenarioError(path + ": the file is empty; expected a header row");
  }
  const std::size_t header_line = n;
  if (!split(line, header)) throw ScenarioError(at(n) + "the header has an unclosed quote");
  std::vector<std::size_t> index;
  for (const auto& name : names) {
    std::size_t k = 0;
    while (k < header.size() && header[k] != name)
      ++k;
    if (k == header.size())
      throw ScenarioError(at(n) + "no column " + excerpt(name) + "; the header has " +
                          header_list(header));
    for (std::size_t j = k + 1; j < header.size(); ++j)
      if (header[j] == name)
        throw ScenarioError(at(n) + "the header names column " + excerpt(name) + " twice (fields " +
                            std::to_string(k + 1) + " and " + std::to_string(j + 1) + ")");
    index.push_back(k);
  }
  CsvColumns out;
  out.header = header;
  out.values.resize(names.size());
  while (next()) {
    if (!split(line, fields)) throw ScenarioError(at(n) + "unclosed quote: " + excerpt(line));
    if (fields.size() != header.size())
      throw ScenarioError(at(n) + "expected " + std::to_string(header.size()) +
                          " fields as in the header (line " + std::to_string(header_line) +
                          "), got " + std::to_string(fields.size()) + ": " + excerpt(line));
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string& f = fields[index[c]];
      double v = 0;
      if (!parse_finite(f, v))
        throw ScenarioError(at(n) + names[c] + ": " + excerpt(f) + " is not a finite number");
      out.values[c].push_back(v);
    }
    out.lines.push_back(n);
  }
  if (in.bad()) throw ScenarioError(path + ": read error");
  return out;
}

std::vector<std::vector<double>> read_csv_columns(const std::string& path,
                                                  const std::vector<std::string>& names) {
  return read_columns(path, names).values;
}

}  // namespace ridelab::scenario
