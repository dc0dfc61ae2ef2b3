#include "ridelab/report/terminal.hpp"

#include <algorithm>
#include <sstream>

namespace ridelab::report {
namespace {

std::string wrap_one(const std::string& line, std::size_t width) {
  if (line.size() <= width) return line;
  const std::size_t indent = std::min(line.find_first_not_of(' '), width / 2);
  const std::string more(indent + 4, ' ');
  std::string out, rest = line;
  bool first = true;
  while (rest.size() > width) {
    // the last space that keeps the piece within the width, past the indent
    std::size_t cut = rest.rfind(' ', width);
    const std::size_t lead = first ? indent : more.size();
    if (cut == std::string::npos || cut <= lead) cut = rest.find(' ', width);  // a long word
    if (cut == std::string::npos) break;
    out += rest.substr(0, cut) + "\n";
    const std::size_t next = rest.find_first_not_of(' ', cut);
    if (next == std::string::npos) {
      rest.clear();
      break;
    }
    rest = more + rest.substr(next);
    first = false;
  }
  return out + rest;
}

}  // namespace

std::string wrap_lines(const std::string& text, std::size_t width) {
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    out += wrap_one(text.substr(start, end - start), width);
    if (nl == std::string::npos) break;
    out += '\n';
    start = nl + 1;
  }
  return out;
}

std::string column_blocks(const std::string& label_header, const std::vector<std::string>& headers,
                          const std::vector<std::pair<std::string, std::vector<std::string>>>& rows,
                          std::size_t width) {
  std::size_t label_w = label_header.size();
  for (const auto& r : rows)
    label_w = std::max(label_w, r.first.size());
  std::vector<std::size_t> col_w(headers.size());
  for (std::size_t j = 0; j < headers.size(); ++j) {
    col_w[j] = headers[j].size();
    for (const auto& r : rows)
      if (j < r.second.size()) col_w[j] = std::max(col_w[j], r.second[j].size());
  }
  const auto pad_left = [](const std::string& s, std::size_t w) {
    return std::string(w > s.size() ? w - s.size() : 0, ' ') + s;
  };
  const auto pad_right = [](const std::string& s, std::size_t w) {
    return s + std::string(w > s.size() ? w - s.size() : 0, ' ');
  };
  std::ostringstream o;
  std::size_t first = 0;
  while (first < headers.size() || (headers.empty() && first == 0)) {
    // as many columns as fit, at least one
    std::size_t used = 2 + label_w, last = first;
    while (last < headers.size() && (last == first || used + 2 + col_w[last] <= width))
      used += 2 + col_w[last++];
    if (first > 0 || last < headers.size())
      o << (first > 0 ? "\n" : "") << "  (columns " << first + 1 << "-" << last << " of "
        << headers.size() << ")\n";
    o << "  " << pad_right(label_header, label_w);
    for (std::size_t j = first; j < last; ++j)
      o << "  " << pad_left(headers[j], col_w[j]);
    o << "\n";
    for (const auto& r : rows) {
      std::string line = "  " + pad_right(r.first, label_w);
      for (std::size_t j = first; j < last; ++j)
        line += "  " + pad_left(j < r.second.size() ? r.second[j] : "", col_w[j]);
      o << line << "\n";
    }
    if (headers.empty()) break;
    first = last;
  }
  return o.str();
}

}  // namespace ridelab::report
