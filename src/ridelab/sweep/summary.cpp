#include "ridelab/sweep/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "ridelab/report/distribution.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/sweep/table.hpp"
#include "ridelab/text.hpp"

namespace ridelab::sweep {
namespace fs = std::filesystem;

using detail::fields;
using detail::next_record;

double percentile(const std::vector<double>& x, double p) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = p / 100.0 * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, x.size() - 1);
  const double f = rank - static_cast<double>(lo);
  // numpy's linear method: x[lo] + f (x[hi] - x[lo])
  return x[lo] + f * (x[hi] - x[lo]);
}

Statistics statistics(std::vector<double> v) {
  Statistics st;
  const auto nan_end = std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); });
  st.missing = static_cast<std::size_t>(v.end() - nan_end);
  v.erase(nan_end, v.end());
  st.n = v.size();
  if (v.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    st.mean = st.std = st.p5 = st.p50 = st.p95 = st.p99 = st.min = st.max = nan;
    return st;
  }
  double sum = 0;
  for (double x : v)
    sum += x;
  st.mean = sum / static_cast<double>(v.size());
  double ss = 0;  // two-pass: the deviations from the mean
  for (double x : v)
    ss += (x - st.mean) * (x - st.mean);
  st.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  st.p5 = percentile(v, 5);
  st.p50 = percentile(v, 50);
  st.p95 = percentile(v, 95);
  st.p99 = percentile(v, 99);
  st.min = v.front();
  st.max = v.back();
  return st;
}

std::vector<SummaryRow> summarize(const std::string& path, std::size_t value_columns,
                                  std::size_t max_bytes) {
  const std::size_t f_controller = 1 + value_columns, f_status = 2 + value_columns,
                    f_metric = 3 + value_columns;
  std::string header;
  const auto open = [&] {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read the sweep table");
    std::getline(in, header);
    return in;
  };
  // the metrics are the header's columns after the status, whichever the table's vehicle has
  // (and a table written before a metric was added or renamed is summarised all the same)
  std::vector<std::string> metrics;
  std::vector<std::size_t> column;
  {
    open();
    if (!header.empty() && header.back() == '\r') header.pop_back();
    const std::vector<std::string> names = fields(header);
    for (std::size_t i = f_metric; i < names.size(); ++i) {
      metrics.push_back(names[i]);
      column.push_back(i);
    }
  }
  // pass 0: the controllers, in order, and their rows
  std::vector<std::string> controllers;
  std::map<std::string, std::size_t> index;
  std::size_t ok_rows = 0;
  {
    std::ifstream in = open();
    std::string rec;
    while (next_record(in, rec)) {
      const std::vector<std::string> f = fields(rec);
      const std::string name = f_controller < f.size() ? f[f_controller] : std::string();
      if (index.emplace(name, controllers.size()).second) controllers.push_back(name);
      ok_rows += f_status < f.size() && f[f_status] == "ok";
    }
  }
  // then as many metrics per pass as fit
  const std::size_t per_metric = std::max<std::size_t>(1, ok_rows) * sizeof(double);
  const std::size_t chunk =
      std::clamp<std::size_t>(max_bytes / per_metric, 1, std::max<std::size_t>(1, metrics.size()));
  std::vector<std::vector<Statistics>> stats(controllers.size(),
                                             std::vector<Statistics>(metrics.size()));
  for (std::size_t m0 = 0; m0 < metrics.size(); m0 += chunk) {
    const std::size_t m1 = std::min(metrics.size(), m0 + chunk);
    std::vector<std::vector<std::vector<double>>> values(controllers.size(),
                                                         std::vector<std::vector<double>>(m1 - m0));
    std::ifstream in = open();
    std::string rec;
    while (next_record(in, rec)) {
      const std::vector<std::string> f = fields(rec);  // split once, not once per metric
      const auto at = [&f](std::size_t k) { return k < f.size() ? f[k] : std::string(); };
      if (at(f_status) != "ok") continue;
      auto& mine = values[index.at(at(f_controller))];
      for (std::size_t m = m0; m < m1; ++m) {
        const std::string t = at(column[m]);
        double v = std::numeric_limits<double>::quiet_NaN();
        if (!t.empty() && t != "nan") {
          const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
          if (ec != std::errc() || p != t.data() + t.size())
            throw std::runtime_error(path + ": '" + t + "' in column " + metrics[m] +
                                     " is not a number");
        }
        mine[m - m0].push_back(v);
      }
    }
    for (std::size_t k = 0; k < controllers.size(); ++k)
      for (std::size_t m = m0; m < m1; ++m)
        stats[k][m] = statistics(std::move(values[k][m - m0]));
  }
  std::vector<SummaryRow> rows;
  for (std::size_t k = 0; k < controllers.size(); ++k)
    for (std::size_t m = 0; m < metrics.size(); ++m)
      rows.push_back({controllers[k], metrics[m], stats[k][m]});
  return rows;
}

void write_summary(const std::vector<SummaryRow>& rows, const std::string& path) {
  std::string out = "controller,metric,n,missing,mean,std,p5,p50,p95,p99,min,max\n";
  for (const SummaryRow& r : rows) {
    const Statistics& s = r.stats;
    out += csv_field(r.controller) + "," + r.metric + "," + std::to_string(s.n) + "," +
           std::to_string(s.missing);
    for (double v : {s.mean, s.std, s.p5, s.p50, s.p95, s.p99, s.min, s.max})
      out += "," + report::csv_number(v);
    out += "\n";
  }
  const fs::path target(path);
  const fs::path tmp = target.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << out;
    if (!f.flush()) throw std::runtime_error(path + ": cannot write the summary");
  }
  fs::rename(tmp, target);
}

std::vector<report::Figure> distribution_figures(const std::vector<SummaryRow>& rows,
                                                 const std::string& dir_s) {
  const fs::path dir(dir_s);
  fs::create_directories(dir);
  std::vector<std::string> order;
  std::map<std::string, std::vector<const SummaryRow*>> by_metric;
  for (const SummaryRow& r : rows) {
    if (!by_metric.count(r.metric)) order.push_back(r.metric);
    by_metric[r.metric].push_back(&r);
  }
  std::vector<report::Figure> figures;
  for (const std::string& metric : order) {
    const auto& rs = by_metric[metric];
    bool varies = false;
    for (const SummaryRow* r : rs)
      varies = varies || (r->stats.n > 0 && r->stats.max > r->stats.min);
    if (!varies) continue;
    std::vector<report::DistributionBox> boxes;
    for (const SummaryRow* r : rs) {
      const Statistics& st = r->stats;
      boxes.push_back({r->controller, st.p5, st.min, st.max, st.p95, st.p50, st.p99, st.mean});
    }
    figures.push_back(report::distribution_figure(dir, metric, boxes));
  }
  return figures;
}

}  // namespace ridelab::sweep
