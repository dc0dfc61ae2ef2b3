#include "ridelab/report/envelope.hpp"

#include <algorithm>

namespace ridelab::report {

PlotRows plot_rows(const std::vector<double>& t, const std::vector<const std::vector<double>*>& y,
                   std::size_t first, std::size_t last, std::size_t columns) {
  PlotRows r;
  last = std::min(last, t.size());
  first = std::min(first, last);
  for (const auto* s : y)
    last = std::min(last, s->size());
  const std::size_t n = last - first;
  r.y.resize(y.size());
  if (columns == 0 || n <= 2 * columns) {
    r.t.assign(t.begin() + static_cast<std::ptrdiff_t>(first),
               t.begin() + static_cast<std::ptrdiff_t>(last));
    for (std::size_t k = 0; k < y.size(); ++k)
      r.y[k].assign(y[k]->begin() + static_cast<std::ptrdiff_t>(first),
                    y[k]->begin() + static_cast<std::ptrdiff_t>(last));
    return r;
  }
  r.envelope = true;
  r.t.reserve(2 * columns);
  for (auto& v : r.y)
    v.reserve(2 * columns);
  for (std::size_t c = 0; c < columns; ++c) {
    // column c holds samples [a, b): every sample in exactly one column
    const std::size_t a = first + n * c / columns, b = first + n * (c + 1) / columns;
    r.t.push_back(t[a]);
    r.t.push_back(t[b - 1]);
    for (std::size_t k = 0; k < y.size(); ++k) {
      const auto& s = *y[k];
      const auto [lo, hi] = std::minmax_element(s.begin() + static_cast<std::ptrdiff_t>(a),
                                                s.begin() + static_cast<std::ptrdiff_t>(b));
      const bool low_first = lo <= hi;
      r.y[k].push_back(low_first ? *lo : *hi);
      r.y[k].push_back(low_first ? *hi : *lo);
    }
  }
  return r;
}

}  // namespace ridelab::report
