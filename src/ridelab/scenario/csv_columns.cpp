#include "ridelab/scenario/csv_columns.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include "ridelab/text.hpp"

namespace ridelab::scenario {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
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
  return out;
}

}  // namespace

std::vector<std::vector<double>> read_csv_columns(const std::string& path,
                                                  const std::vector<std::string>& names) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the file");
  std::string line;
  std::size_t n = 0;
  std::vector<std::size_t> index;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    header = split(line);
    break;
  }
  if (header.empty()) throw ScenarioError(path + ": the file is empty; expected a header row");
  for (const auto& name : names) {
    std::size_t k = 0;
    while (k < header.size() && header[k] != name)
      ++k;
    if (k == header.size()) {
      std::string list;
      for (const auto& h : header)
        list += (list.empty() ? "" : ", ") + h;
      throw ScenarioError(path + ":" + std::to_string(n) + ": no column '" + name +
                          "'; the header has " + list);
    }
    index.push_back(k);
  }
  std::vector<std::vector<double>> cols(names.size());
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split(line);
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (index[c] >= fields.size())
        throw ScenarioError(path + ":" + std::to_string(n) + ": " + names[c] +
                            ": the row has only " + std::to_string(fields.size()) + " fields");
      const std::string& f = fields[index[c]];
      double v = 0;
      const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v))
        throw ScenarioError(path + ":" + std::to_string(n) + ": " + names[c] + ": '" + f +
                            "' is not a finite number");
      cols[c].push_back(v);
    }
  }
  return cols;
}

}  // namespace ridelab::scenario
