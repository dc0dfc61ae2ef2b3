#include "ridelab/sweep/table.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "ridelab/text.hpp"

namespace ridelab::sweep {
namespace fs = std::filesystem;
namespace detail {

void append_rows(std::string& out, const std::vector<std::string>& values,
                 const std::vector<Row>& rows, std::size_t n_metrics) {
  for (const Row& row : rows) {
    out += std::to_string(row.case_index);
    for (const auto& v : values)
      out += "," + csv_field(v);
    out += "," + csv_field(row.controller) + "," + csv_field(row.status);
    for (std::size_t m = 0; m < n_metrics; ++m)
      out += "," + (m < row.values.size() ? shortest_number(row.values[m]) : std::string());
    out += "\n";
  }
}

bool next_record(std::istream& in, std::string& rec, bool* whole) {
  if (!std::getline(in, rec)) return false;
  bool ended = !in.eof();
  rec += '\n';
  const auto odd = [](const std::string& s) { return std::count(s.begin(), s.end(), '"') % 2; };
  bool quoted = odd(rec) != 0;
  for (std::string line; quoted && std::getline(in, line);) {
    ended = !in.eof();
    rec += line;
    rec += '\n';
    quoted = quoted != (odd(line) != 0);
  }
  if (whole) *whole = ended && !quoted;
  return true;
}

std::vector<std::string> fields(const std::string& rec) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const char ch = rec[i];
    if (quoted) {
      if (ch == '"' && i + 1 < rec.size() && rec[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        out.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      out.emplace_back();
    } else if (ch == '\n') {
      return out;
    } else {
      out.back() += ch;
    }
  }
  return out;
}

std::string field(const std::string& rec, std::size_t k) {
  std::vector<std::string> f = fields(rec);
  return k < f.size() ? std::move(f[k]) : std::string();
}

std::size_t case_of(const std::string& rec) {
  std::size_t c = 0, i = 0;
  for (; i < rec.size() && rec[i] >= '0' && rec[i] <= '9' && i < 19; ++i)
    c = c * 10 + static_cast<std::size_t>(rec[i] - '0');
  return i > 0 && i < rec.size() && rec[i] == ',' ? c : std::string::npos;
}

}  // namespace detail

std::string csv_header(const std::vector<Axis>& axes, const std::vector<std::string>& metrics) {
  std::string out = "case";
  for (const Axis& a : axes)
    out += "," + csv_field(a.key);
  out += ",controller,status";
  for (const auto& m : metrics)
    out += "," + m;
  return out + "\n";
}

void write_csv(const Result& r, const std::string& path) {
  std::string out = csv_header(r.axes, r.metric_names);
  for (std::size_t i = 0; i < r.rows.size();) {  // the rows of one case at a time
    std::size_t j = i;
    while (j < r.rows.size() && r.rows[j].case_index == r.rows[i].case_index)
      ++j;
    const std::vector<Row> rows(r.rows.begin() + static_cast<std::ptrdiff_t>(i),
                                r.rows.begin() + static_cast<std::ptrdiff_t>(j));
    detail::append_rows(out, r.cases[r.rows[i].case_index].values, rows, r.metric_names.size());
    i = j;
  }
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const fs::path tmp = target.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << out;
    if (!f.flush()) throw std::runtime_error(path + ": cannot write the sweep table");
  }
  fs::rename(tmp, target);
}

}  // namespace ridelab::sweep
