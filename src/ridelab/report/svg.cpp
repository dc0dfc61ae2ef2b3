#include "ridelab/report/svg.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ridelab::report {

const char* const kSvgGroupCss =
    R"(svg g.g1, svg g.g2, svg g.g3, svg g.g4 { fill: none; stroke-linecap: butt; stroke-linejoin: miter; }
svg g.g1 { color: black; stroke: currentColor; stroke-width: 1; }
svg g.g2 { color: black; stroke: black; stroke-width: 0.5; }
svg g.g3 { color: gray; stroke: currentColor; stroke-width: 0.5; }
svg g.g4 { color: gray; stroke: gray; stroke-width: 1; }
)";

namespace detail {
// n tenths as the shortest SVG number: 9 -> ".9", -352 -> "-35.2", 10 -> "1"
namespace {
void put_tenths(std::string& o, long n) {
  if (n < 0) o += '-';
  const unsigned long a = static_cast<unsigned long>(n < 0 ? -n : n);
  if (a >= 10) o += std::to_string(a / 10);
  if (a % 10 != 0) {
    o += '.';
    o += static_cast<char>('0' + a % 10);
  } else if (a < 10) {
    o += '0';
  }
}
}  // namespace

// html.hpp states the contract; the differences are taken between rounded points, so that
// nothing drifts along a curve.
std::string compact_path(const std::string& d) {
  if (d.find_first_not_of("ML0123456789.,- \t\n\r") != std::string::npos) return d;
  // the subpaths, each a run of points in tenths of a pixel
  std::vector<std::vector<std::pair<long, long>>> subpaths;
  std::size_t i = 0;
  while (i < d.size()) {
    while (i < d.size() && std::isspace(static_cast<unsigned char>(d[i])))
      ++i;
    if (i == d.size()) break;
    const char cmd = d[i];
    if (cmd != 'M' && cmd != 'L') return d;
    ++i;
    char* end = nullptr;
    const double x = std::strtod(d.c_str() + i, &end);
    if (end == d.c_str() + i || *end != ',') return d;
    i = static_cast<std::size_t>(end - d.c_str()) + 1;
    const double y = std::strtod(d.c_str() + i, &end);
    if (end == d.c_str() + i) return d;
    i = static_cast<std::size_t>(end - d.c_str());
    if (cmd == 'M' || subpaths.empty()) subpaths.emplace_back();
    subpaths.back().emplace_back(std::lround(x * 10), std::lround(y * 10));
  }
  for (auto& p : subpaths) {
    // within one pixel column, the first point, the lowest and the highest in their order,
    // and the last draw what all of them draw (the min/max envelope of envelope.hpp)
    std::vector<std::pair<long, long>> q;
    q.reserve(p.size());
    for (std::size_t a = 0; a < p.size();) {
      const auto column = [](long x) { return x >= 0 ? x / 10 : (x - 9) / 10; };
      std::size_t b = a + 1;
      while (b < p.size() && column(p[b].first) == column(p[a].first))
        ++b;
      if (b - a <= 4) {
        q.insert(q.end(), p.begin() + static_cast<std::ptrdiff_t>(a),
                 p.begin() + static_cast<std::ptrdiff_t>(b));
      } else {
        std::size_t lo = a, hi = a;
        for (std::size_t k = a; k < b; ++k) {
          if (p[k].second < p[lo].second) lo = k;
          if (p[k].second > p[hi].second) hi = k;
        }
        q.push_back(p[a]);
        for (std::size_t k : {std::min(lo, hi), std::max(lo, hi)})
          if (k != a && k != b - 1) q.push_back(p[k]);
        q.push_back(p[b - 1]);
      }
      a = b;
    }
    // a point on the straight line from the one before it through it, further along, makes it
    // redundant: the same drawing without it
    p.clear();
    for (const auto& r : q) {
      if (p.size() >= 2) {
        const auto& a = p[p.size() - 2];
        const auto& b = p.back();
        const long ux = b.first - a.first, uy = b.second - a.second;
        const long vx = r.first - b.first, vy = r.second - b.second;
        if (ux * vy - uy * vx == 0 && ux * vx + uy * vy > 0) p.pop_back();
      }
      p.push_back(r);
    }
  }
  std::string o;
  o.reserve(d.size() / 2);
  for (const auto& p : subpaths) {
    o += 'M';
    put_tenths(o, p.front().first);
    o += ',';
    put_tenths(o, p.front().second);
    for (std::size_t k = 1; k < p.size(); ++k) {
      const long dx = p[k].first - p[k - 1].first, dy = p[k].second - p[k - 1].second;
      if (k == 1)
        o += 'l';
      else if (dx >= 0)
        o += ' ';
      put_tenths(o, dx);
      if (dy >= 0) o += ',';
      put_tenths(o, dy);
    }
  }
  return o;
}

// gnuplot's filled cell of a surface map, <polygon fill = 'rgb(133, 255, 177)' points = '98.50,
// 413.86 113.96,413.86 ...'/>, as <path fill='#85ffb1' d='M98.5,413.9l15.5,0 ...z'/>: half
// the size. "" when `e` is not exactly that.
std::string compact_polygon(const std::string& e) {
  const std::string head = "<polygon fill = 'rgb(", mid = ")' points = '", tail = "'/>";
  if (e.rfind(head, 0) != 0 || e.size() < head.size() + tail.size() ||
      e.compare(e.size() - tail.size(), tail.size(), tail) != 0)
    return "";
  const auto m = e.find(mid);
  if (m == std::string::npos) return "";
  int rgb[3];
  if (std::sscanf(e.c_str() + head.size(), "%d, %d, %d", &rgb[0], &rgb[1], &rgb[2]) != 3) return "";
  char colour[8];
  std::snprintf(colour, sizeof colour, "#%02x%02x%02x", rgb[0] & 255, rgb[1] & 255, rgb[2] & 255);
  std::string points = e.substr(m + mid.size(), e.size() - tail.size() - m - mid.size());
  std::string d;
  std::size_t k = 0;
  bool first = true;
  while (k < points.size()) {
    while (k < points.size() && points[k] == ' ')
      ++k;
    if (k == points.size()) break;
    d += first ? "M" : " L";
    first = false;
    const auto sp = points.find(' ', k);
    d += points.substr(k, sp == std::string::npos ? std::string::npos : sp - k);
    k = sp == std::string::npos ? points.size() : sp;
  }
  const std::string path = compact_path(d);
  if (path == d || path.empty()) return "";
  return "<path fill='" + std::string(colour) + "' d='" + path + "z'/>";
}

}  // namespace detail

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// `svg` without its empty groups (<g ...> and </g> with only blanks between: gnuplot writes
// thousands, a fifth of a report's bytes).
std::string drop_empty_groups(const std::string& svg) {
  std::string o;
  o.reserve(svg.size());
  std::size_t i = 0;
  while (i < svg.size()) {
    const auto g = svg.find("<g ", i);
    if (g == std::string::npos) break;
    const auto close = svg.find('>', g);
    if (close == std::string::npos) break;
    std::size_t k = close + 1;
    while (k < svg.size() && std::isspace(static_cast<unsigned char>(svg[k])))
      ++k;
    if (svg[close - 1] != '/' && svg.compare(k, 4, "</g>") == 0) {  // empty: drop it
      o.append(svg, i, g - i);
      i = k + 4;
      if (i < svg.size() && svg[i] == '\n') ++i;
    } else {
      o.append(svg, i, close + 1 - i);
      i = close + 1;
    }
  }
  o.append(svg, i, std::string::npos);
  return o;
}

// gnuplot's most frequent group styles, each as a class of the page's style sheet (kSvgGroupCss
// says the same in CSS)
const char* const kGroupStyles[][2] = {
    {" fill=\"none\" color=\"black\" stroke=\"currentColor\" stroke-width=\"1.00\" "
     "stroke-linecap=\"butt\" stroke-linejoin=\"miter\">",
     " class=g1>"},
    {" fill=\"none\" color=\"black\" stroke=\"black\" stroke-width=\"0.50\" "
     "stroke-linecap=\"butt\" stroke-linejoin=\"miter\">",
     " class=g2>"},
    {" fill=\"none\" color=\"gray\" stroke=\"currentColor\" stroke-width=\"0.50\" "
     "stroke-linecap=\"butt\" stroke-linejoin=\"miter\">",
     " class=g3>"},
    {" fill=\"none\" color=\"gray\" stroke=\"gray\" stroke-width=\"1.00\" "
     "stroke-linecap=\"butt\" stroke-linejoin=\"miter\">",
     " class=g4>"},
};

std::string short_group_styles(const std::string& svg) {
  std::string o;
  o.reserve(svg.size());
  std::size_t i = 0;
  for (;;) {
    const auto g = svg.find("<g", i);
    if (g == std::string::npos) break;
    o.append(svg, i, g + 2 - i);
    i = g + 2;
    for (const auto& style : kGroupStyles)
      if (svg.compare(i, std::strlen(style[0]), style[0]) == 0) {
        o += style[1];
        i += std::strlen(style[0]);
        break;
      }
  }
  o.append(svg, i, std::string::npos);
  return o;
}

// The <svg ...>...</svg> element of a gnuplot SVG file (without the XML prolog and doctype),
// its curves' paths and its surface cells compacted (compact_path, compact_polygon).
}  // namespace

std::string inline_svg(const std::filesystem::path& p) {
  const std::string s = read(p);
  const auto start = s.find("<svg");
  const auto end = s.rfind("</svg>");
  if (start == std::string::npos || end == std::string::npos) return "";
  std::string o;
  o.reserve(end + 6 - start);
  std::size_t i = start;
  const std::string attr = " d='", polygon = "<polygon ";
  while (i < end) {
    const auto a = s.find(attr, i), g = s.find(polygon, i);
    if (g < end && g < a) {  // a surface cell
      const auto close = s.find("/>", g);
      if (close == std::string::npos || close >= end) break;
      const std::string element = s.substr(g, close + 2 - g);
      const std::string compact = detail::compact_polygon(element);
      o.append(s, i, g - i);
      o += compact.empty() ? element : compact;
      i = close + 2;
      continue;
    }
    if (a == std::string::npos || a >= end) break;
    const auto b = s.find('\'', a + attr.size());
    if (b == std::string::npos || b >= end) break;
    o.append(s, i, a + attr.size() - i);
    o += detail::compact_path(s.substr(a + attr.size(), b - a - attr.size()));
    i = b;
  }
  o.append(s, i, end + 6 - i);
  return short_group_styles(drop_empty_groups(o));
}

}  // namespace ridelab::report
