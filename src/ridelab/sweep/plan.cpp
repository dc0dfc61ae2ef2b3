#include "ridelab/sweep/sweep.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/model/vehicle.hpp"
#include "ridelab/sweep/pool.hpp"
#include "ridelab/text.hpp"

namespace ridelab::sweep {
namespace {

using detail::kProgressEvery;
using detail::worker_count;

// The place a key names: a controller given by name is written by index ("controllers.#2.kp"),
// found as scenario::apply_override finds it (the last one whose name or index matches).
// Controller names changed by another axis are not followed.
std::string place_of(const std::string& key, const std::vector<std::string>& names,
                     std::size_t* controller) {
  const std::string prefix = "controllers.";
  if (key.rfind(prefix, 0) != 0) return key;
  const auto dot = key.find('.', prefix.size());
  if (dot == std::string::npos) return key;
  const std::string which = key.substr(prefix.size(), dot - prefix.size());
  std::size_t found = names.size();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == which || std::to_string(k) == which) found = k;
  if (found == names.size()) return key;
  *controller = found;
  return prefix + "#" + std::to_string(found) + key.substr(dot);
}

// The names of the [[controllers]] of a scenario file, by position ("" for an entry without
// one); nothing when the file cannot be read (Plan::read reports that).
std::vector<std::string> controller_names_in(const std::string& path) {
  std::vector<std::string> names;
  try {
    const toml::table root = toml::parse_file(path);
    if (const toml::array* arr = root["controllers"].as_array())
      for (const auto& c : *arr)
        names.push_back(c.is_table() ? (*c.as_table())["name"].value_or(std::string())
                                     : std::string());
  } catch (const std::exception&) {
    names.clear();
  }
  return names;
}

}  // namespace

PlanError PlanError::about_key(const std::string& key, const std::string& detail) {
  PlanError e(Part::sampling, Kind::key, key + ": " + detail);
  e.key_ = key;
  e.detail_ = detail;
  return e;
}

PlanError PlanError::samples_without_keys() {
  return PlanError(Part::samples, Kind::samples_without_keys,
                   "a number of samples needs at least one sampled key (KEY=DIST)");
}

PlanError PlanError::keys_without_samples() {
  return PlanError(Part::sampling, Kind::keys_without_samples,
                   "sampled keys need a number of samples (N >= 1)");
}

PlanError PlanError::samples_over_grid(std::size_t samples, std::size_t grid_points,
                                       std::size_t max_cases) {
  PlanError e(Part::samples, Kind::samples_over_grid,
              std::to_string(samples) + " samples at each of the " + std::to_string(grid_points) +
                  " grid points: the sweep would have more than " + std::to_string(max_cases) +
                  " cases; at most " + std::to_string(max_cases / grid_points) +
                  " samples with this grid");
  e.samples_ = samples;
  e.grid_points_ = grid_points;
  e.max_cases_ = max_cases;
  return e;
}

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

Plan::Plan(std::string path, std::vector<Axis> axes, Sampling sampling, std::size_t max_cases)
    : path_(std::move(path)),
      axes_(std::move(axes)),
      sampler_(std::move(sampling)),
      names_(controller_names_in(path_)) {
  std::map<std::string, std::string> seen;  // place -> the key that named it
  const auto claim = [&](const std::string& key, bool sampled) {
    std::size_t controller = 0;
    const auto [it, fresh] = seen.emplace(place_of(key, names_, &controller), key);
    if (fresh) return;
    const std::string& other = it->second;
    const PlanError::Part part = sampled ? PlanError::Part::sampling : PlanError::Part::axes;
    if (other == key)
      throw PlanError(part,
                      key + (sampled ? " is sampled twice, or both varied and sampled; give it once"
                                     : " is varied twice; give all its values in one list (" + key +
                                           "=V1,V2,...)"));
    throw PlanError(part, other + " and " + key + " are the same key (controller " +
                              std::to_string(controller) + " is '" + names_[controller] +
                              "'); give it once");
  };
  for (const Axis& a : axes_) {
    if (a.values.empty()) throw PlanError(PlanError::Part::axes, a.key + ": no values");
    claim(a.key, false);
  }
  for (const SampledKey& k : sampler_.sampling().keys)
    claim(k.key, true);
  for (const Axis& a : axes_) {
    if (size_ > max_cases / a.values.size())
      throw PlanError(PlanError::Part::axes, "the sweep would have more than " +
                                                 std::to_string(max_cases) +
                                                 " cases (the product of the value lists); "
                                                 "give fewer values");
    size_ *= a.values.size();
  }
  const std::size_t samples = sampler_.sampling().samples;
  per_point_ = std::max<std::size_t>(1, samples);
  if (size_ > max_cases / per_point_) {
    if (size_ == 1)
      throw PlanError(PlanError::Part::samples, "at most " + std::to_string(max_cases) +
                                                    " (the cases of one sweep), got " +
                                                    std::to_string(samples));
    throw PlanError::samples_over_grid(samples, size_, max_cases);
  }
  size_ *= per_point_;
  strides_.assign(axes_.size(), 1);
  for (std::size_t i = axes_.size(); i-- > 1;)
    strides_[i - 1] = strides_[i] * axes_[i].values.size();
  // the table's metrics: the catalog's for case 0's vehicle (a file that cannot be read is
  // reported by check() and read(); its rows have no values)
  try {
    metrics_ = sweep::metric_names(read(0));
  } catch (const std::exception&) {
    metrics_ = sweep::metric_names(scenario::Scenario{});
  }
}

std::vector<Axis> Plan::columns() const {
  std::vector<Axis> c = axes_;
  for (const SampledKey& k : sampler_.sampling().keys)
    c.push_back({k.key, {k.text}});
  return c;
}

std::vector<std::string> Plan::values(std::size_t c) const {
  std::vector<std::string> v;
  const std::size_t g = c / per_point_, s = c % per_point_;
  const auto& keys = sampler_.sampling().keys;
  v.reserve(axes_.size() + keys.size());
  for (std::size_t i = 0; i < axes_.size(); ++i)
    v.push_back(axes_[i].values[(g / strides_[i]) % axes_[i].values.size()]);
  for (std::size_t j = 0; j < keys.size(); ++j)
    v.push_back(sampler_.value(s, j));
  return v;
}

std::vector<scenario::Override> Plan::overrides(std::size_t c) const {
  // (per case: the keys read in place, not through columns(), which copies every axis's values)
  std::vector<scenario::Override> ov;
  auto v = values(c);
  const auto& keys = sampler_.sampling().keys;
  ov.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    ov.push_back({i < axes_.size() ? axes_[i].key : keys[i - axes_.size()].key, std::move(v[i])});
  return ov;
}

namespace {
std::string label_of(const std::vector<scenario::Override>& ov) {
  std::string label;
  for (const auto& o : ov)
    label += (label.empty() ? "" : ", ") + o.key + "=" + o.value;
  return label;
}
}  // namespace

std::string Plan::label(std::size_t c) const {
  return label_of(overrides(c));
}

std::vector<std::pair<std::string, std::vector<scenario::Override>>> Plan::checks() const {
  std::vector<std::pair<std::string, std::vector<scenario::Override>>> out;
  const std::vector<scenario::Override> base = overrides(0);
  out.push_back({"sweep case 0: " + label_of(base), base});
  for (std::size_t i = 0; i < axes_.size(); ++i)
    for (std::size_t j = 1; j < axes_[i].values.size(); ++j) {
      const std::size_t c = j * strides_[i] * per_point_;
      out.push_back({"sweep case " + std::to_string(c) + ": " + label(c), overrides(c)});
    }
  for (std::size_t j = 0; j < sampler_.sampling().keys.size(); ++j)
    for (const std::string& v : sampler_.check_values(j)) {
      std::vector<scenario::Override> ov = base;
      ov[axes_.size() + j].value = v;
      out.push_back({"a value the sampling can give: " + ov[axes_.size() + j].key + "=" + v, ov});
    }
  return out;
}

scenario::Scenario Plan::read(std::size_t c) const {
  try {
    return scenario::read_scenario(path_, overrides(c));
  } catch (const scenario::ScenarioError& e) {
    throw scenario::ScenarioError(std::string(e.what()) + " (sweep case " + std::to_string(c) +
                                  ": " + label(c) + ")");
  }
}

void check(const Plan& plan, std::size_t threads, const ProgressFn& progress) {
  // case 0, then each further value of each axis with the others at their first, then the
  // values each sampled key can reach
  const auto todo = plan.checks();
  const std::size_t n = todo.size();
  std::mutex m;  // guards the counters and `error`
  std::condition_variable cv;
  std::size_t next = 0, done = 0, first_bad = n, active = worker_count(threads, n);
  bool stop = false;
  std::exception_ptr error;
  // Tasks are taken in order and none after a bad one, so the error kept is the first in order.
  const auto worker = [&] {
    for (;;) {
      std::size_t k = 0;
      {
        std::lock_guard lock(m);
        if (stop || next >= std::min(n, first_bad)) break;
        k = next++;
      }
      std::exception_ptr bad;
      try {
        try {
          (void)scenario::read_scenario(plan.path(), todo[k].second);
        } catch (const scenario::ScenarioError& e) {
          throw scenario::ScenarioError(std::string(e.what()) + " (" + todo[k].first + ")");
        }
      } catch (...) {
        bad = std::current_exception();
      }
      std::lock_guard lock(m);
      ++done;
      if (bad && k < first_bad) first_bad = k, error = bad;
      cv.notify_all();
    }
    std::lock_guard lock(m);
    --active;
    cv.notify_all();
  };
  std::vector<std::thread> pool;
  const auto stop_and_join = [&] {
    {
      std::lock_guard lock(m);
      stop = true;
    }
    for (auto& t : pool)
      t.join();
    pool.clear();
  };
  try {
    for (std::size_t i = 0, w = active; i < w; ++i)
      pool.emplace_back(worker);
    if (progress) progress({Progress::Stage::checking, 0, n, 0});
    for (;;) {
      std::size_t d = 0;
      bool finished = false;
      {
        std::unique_lock lock(m);
        cv.wait_for(lock, kProgressEvery, [&] { return active == 0; });
        d = done;
        finished = active == 0;
      }
      if (finished) break;
      if (progress) progress({Progress::Stage::checking, d, n, 0});
      if (interrupted()) break;
    }
    stop_and_join();
  } catch (...) {
    stop_and_join();
    throw;
  }
  if (error) std::rethrow_exception(error);
  throw_if_interrupted();
  if (progress) progress({Progress::Stage::checking, n, n, 0});
}

std::vector<Case> expand(const std::string& path, const std::vector<Axis>& axes,
                         std::size_t max_cases) {
  const Plan plan(path, axes, {}, max_cases);
  std::vector<Case> cases;
  cases.reserve(plan.size());
  for (std::size_t c = 0; c < plan.size(); ++c)
    cases.push_back({plan.values(c), plan.read(c)});
  return cases;
}

std::vector<std::string> metric_names(const scenario::Scenario& s) {
  return evaluation::metric_names(*model::make_plant(s.vehicle));
}

}  // namespace ridelab::sweep
