#include "ridelab/sweep/sweep.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"

namespace ridelab::sweep {
namespace {

// The metrics of one run: the paper's peaks, then what the cargo feels (metrics::named_values).
std::vector<std::string> metric_names() {
  std::vector<std::string> n;
  for (const char* sig : {"deflection_m", "velocity_m_per_s", "acceleration_m_per_s2"})
    for (const char* stat : {"max", "min", "width"})
      n.push_back(std::string(sig) + "_" + stat);
  for (const auto& [name, value] : metrics::named_values(metrics::RideMetrics{}))
    n.push_back(name);
  return n;
}

std::vector<double> metric_values(const sim::Trace& t, const scenario::Scenario& s) {
  std::vector<double> v;
  for (const auto* sig : {&t.deflection_m, &t.velocity_m_per_s, &t.acceleration_m_per_s2}) {
    const metrics::Peaks p = metrics::peaks(*sig);
    v.insert(v.end(), {p.max, p.min, p.width});
  }
  for (const auto& [name, value] :
       metrics::named_values(metrics::ride_metrics(t, s.vehicle, s.metrics)))
    v.push_back(value);
  return v;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

Axis parse_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw std::invalid_argument("'" + text + "': expected KEY=V1,V2,...");
  Axis a;
  a.key = trim_blanks(text.substr(0, eq));
  if (a.key.empty()) throw std::invalid_argument("'" + text + "': the key is empty");
  // values split at commas outside quotes and brackets
  std::string cur;
  int depth = 0;
  bool quoted = false;
  const std::string rest = text.substr(eq + 1);
  for (std::size_t i = 0; i <= rest.size(); ++i) {
    const char c = i < rest.size() ? rest[i] : ',';
    if (c == '"' && i < rest.size()) quoted = !quoted;
    if (!quoted && (c == '[' || c == '{')) ++depth;
    if (!quoted && (c == ']' || c == '}')) --depth;
    if (c == ',' && !quoted && depth == 0 && i <= rest.size()) {
      const std::string v = trim_blanks(cur);
      if (v.empty())
        throw std::invalid_argument("'" + text + "': empty value in the list for " + a.key);
      a.values.push_back(v);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return a;
}

std::vector<Case> expand(const std::string& path, const std::vector<Axis>& axes,
                         std::size_t max_cases) {
  std::size_t total = 1;
  for (const Axis& a : axes) {
    if (a.values.empty()) throw std::invalid_argument(a.key + ": no values");
    if (total > max_cases / a.values.size())
      throw std::invalid_argument("the sweep would have more than " + std::to_string(max_cases) +
                                  " combinations");
    total *= a.values.size();
  }
  std::vector<Case> cases;
  cases.reserve(total);
  std::vector<std::size_t> idx(axes.size(), 0);
  for (std::size_t c = 0; c < total; ++c) {
    std::vector<scenario::Override> ov;
    Case k;
    std::string label;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      ov.push_back({axes[i].key, axes[i].values[idx[i]]});
      k.values.push_back(axes[i].values[idx[i]]);
      label += (label.empty() ? "" : ", ") + axes[i].key + "=" + axes[i].values[idx[i]];
    }
    try {
      k.scenario = scenario::read_scenario(path, ov);
    } catch (const scenario::ScenarioError& e) {
      throw scenario::ScenarioError(std::string(e.what()) + " (sweep case " + std::to_string(c) +
                                    ": " + label + ")");
    }
    cases.push_back(std::move(k));
    for (std::size_t i = axes.size(); i-- > 0;) {  // odometer, last axis fastest
      if (++idx[i] < axes[i].values.size()) break;
      idx[i] = 0;
    }
  }
  return cases;
}

Result run(std::vector<Case> cases, std::vector<Axis> axes, std::size_t threads,
           const std::function<void(std::size_t, std::size_t)>& progress) {
  Result r;
  r.axes = std::move(axes);
  r.cases = std::move(cases);
  r.metric_names = metric_names();
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, std::max<std::size_t>(1, r.cases.size()));
  r.threads = threads;
  std::vector<std::vector<Row>> per_case(r.cases.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr internal;
  auto worker = [&] {
    sim::Trace trace;  // reused: no allocation after the first run
    for (;;) {
      const std::size_t c = next.fetch_add(1);
      if (c >= r.cases.size()) return;
      const scenario::Scenario& s = r.cases[c].scenario;
      for (const auto& spec : s.controllers) {
        Row row;
        row.case_index = c;
        row.controller = spec.name;
        try {
          auto ctl = scenario::make_controller(spec);
          sim::simulate_into(trace, s.vehicle, s.road, *ctl, s.actuator, s.sim);
          row.values = metric_values(trace, s);
        } catch (const sim::SimulationError& e) {
          row.status = e.what();
        } catch (const fuzzy::FisError& e) {
          row.status = e.what();
        } catch (const std::invalid_argument& e) {
          row.status = e.what();
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!internal) internal = std::current_exception();
          failed = true;
          next = r.cases.size();  // the other workers stop after their current case
        }
        per_case[c].push_back(std::move(row));
      }
      done.fetch_add(1);
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < threads; ++i)
    pool.emplace_back(worker);
  if (progress) {
    while (done.load() < r.cases.size() && !failed.load()) {
      progress(done.load(), r.cases.size());
      for (int i = 0; i < 20 && done.load() < r.cases.size() && !failed.load(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  for (auto& t : pool)
    t.join();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (internal) std::rethrow_exception(internal);
  if (progress) progress(done.load(), r.cases.size());
  for (auto& rows : per_case)
    for (auto& row : rows)
      r.rows.push_back(std::move(row));
  return r;
}

void write_csv(const Result& r, const std::string& path) {
  namespace fs = std::filesystem;
  std::string out = "case";
  for (const Axis& a : r.axes)
    out += "," + csv_field(a.key);
  out += ",controller,status";
  for (const auto& m : r.metric_names)
    out += "," + m;
  out += "\n";
  for (const Row& row : r.rows) {
    out += std::to_string(row.case_index);
    for (const auto& v : r.cases[row.case_index].values)
      out += "," + csv_field(v);
    out += "," + csv_field(row.controller) + "," + csv_field(row.status);
    for (std::size_t m = 0; m < r.metric_names.size(); ++m)
      out += "," + (m < row.values.size() ? report::csv_number(row.values[m]) : std::string());
    out += "\n";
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
