#include "ridelab/sweep/sweep.hpp"

#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/model/vehicle.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "ridelab/fuzzy/error.hpp"
#include "ridelab/hash.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/metrics/peaks.hpp"
#include "ridelab/metrics/ride.hpp"
#include "ridelab/report/figures.hpp"
#include "ridelab/report/files.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/text.hpp"
#include "ridelab/version.hpp"

namespace ridelab::sweep {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kProgressEvery = std::chrono::milliseconds(200);
// How far ahead of the oldest unfinished case the workers may go: bounds the rows held back
// (a slow case does not let the others pile up) and keeps every worker busy.
constexpr std::size_t kWindowPerThread = 64;
constexpr const char* kFormat = "ridelab sweep 1";

std::size_t worker_count(std::size_t threads, std::size_t work) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  return std::max<std::size_t>(1, std::min(threads, work));
}

// The row's values in the table's columns (`names`, the catalog's for the sweep's vehicle): a
// case whose vehicle has other metrics leaves the ones it lacks empty.
std::vector<double> metric_values(const evaluation::Evaluation& ev,
                                  const std::vector<std::string>& names) {
  const auto all = ev.values();
  std::vector<double> v(names.size(), std::numeric_limits<double>::quiet_NaN());
  // in the same order when the vehicle is the table's: one pass from where the last one was
  auto from = all.begin();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto named = [&](const auto& nv) { return nv.first == names[i]; };
    auto it = std::find_if(from, all.end(), named);
    if (it == all.end()) {
      it = std::find_if(all.begin(), from, named);
      if (it == from) continue;  // not this vehicle's: left empty
    }
    v[i] = it->second;
    from = it + 1;
  }
  return v;
}

// The rows of one case; a run that fails gets the reason in its status. Interrupted and
// internal errors propagate.
std::vector<Row> run_case(std::size_t c, const scenario::Scenario& s, sim::Trace& trace,
                          const std::vector<std::string>& names) {
  std::vector<Row> rows;
  rows.reserve(s.controllers.size());
  evaluation::Evaluation ev;
  ev.trace = std::move(trace);  // its storage, reused
  for (const auto& spec : s.controllers) {
    Row row;
    row.case_index = c;
    row.controller = spec.name;
    try {
      evaluation::evaluate_into(ev, s, spec);
      row.values = metric_values(ev, names);
    } catch (const sim::SimulationError& e) {
      row.status = e.what();
    } catch (const fuzzy::FisError& e) {
      row.status = e.what();
    } catch (const std::invalid_argument& e) {
      row.status = e.what();
    }
    rows.push_back(std::move(row));
  }
  trace = std::move(ev.trace);
  return rows;
}

// The cases [0, total) not in `skip`, handed out in order to a pool of workers, finished in
// any order and given to `sink` in order on the calling thread. `one` computes a case.
using CaseFn = std::function<std::vector<Row>(std::size_t, sim::Trace&)>;

Stats run_cases(std::size_t total, const std::vector<bool>& skip, std::size_t threads,
                const CaseFn& one, const Sink& sink, const ProgressFn& progress) {
  const auto skipped = [&](std::size_t c) { return c < skip.size() && skip[c]; };
  std::size_t before = 0;
  for (std::size_t c = 0; c < total; ++c)
    before += skipped(c);
  Stats st;
  st.threads = worker_count(threads, total - before);
  const std::size_t window = kWindowPerThread * st.threads;

  std::mutex m;  // guards everything below up to `error`
  std::condition_variable room, finished_cv;
  std::size_t next = 0;   // the next case to hand out
  std::size_t front = 0;  // the oldest case not yet given to the sink
  std::map<std::size_t, std::vector<Row>> finished;
  bool stop = false;
  std::exception_ptr error;
  const auto skip_ahead = [&](std::size_t& i) {
    while (i < total && skipped(i))
      ++i;
  };
  skip_ahead(next);

  const auto worker = [&] {
    sim::Trace trace;  // reused: no allocation after the first run
    for (;;) {
      std::size_t c = 0;
      {
        std::unique_lock lock(m);
        room.wait(lock, [&] { return stop || next >= total || next < front + window; });
        if (stop || next >= total) return;
        c = next++;
        skip_ahead(next);
      }
      try {
        throw_if_interrupted();
        std::vector<Row> rows = one(c, trace);
        std::lock_guard lock(m);
        finished.emplace(c, std::move(rows));
      } catch (const Interrupted&) {
        std::lock_guard lock(m);
        stop = true;
      } catch (...) {
        std::lock_guard lock(m);
        if (!error) error = std::current_exception();
        stop = true;
      }
      finished_cv.notify_one();
      room.notify_all();  // the others stop too when this one set `stop`
    }
  };

  const auto t0 = Clock::now();
  std::vector<std::thread> pool;
  const auto stop_and_join = [&] {
    {
      std::lock_guard lock(m);
      stop = true;
    }
    room.notify_all();
    for (auto& t : pool)
      t.join();
    pool.clear();
  };
  const auto account = [&](std::vector<Row>& rows) {
    ++st.cases_run;
    for (const Row& r : rows)
      st.failed_runs += r.status != "ok";
  };
  bool all = false;
  try {
    if (before < total)
      for (std::size_t i = 0; i < st.threads; ++i)
        pool.emplace_back(worker);
    if (progress) progress({Progress::Stage::running, before, total, before});
    auto last = Clock::now();
    for (;;) {
      std::vector<std::pair<std::size_t, std::vector<Row>>> ready;
      bool stopping = false;
      {
        std::unique_lock lock(m);
        const auto take_ready = [&] {
          for (skip_ahead(front); front < total; skip_ahead(front)) {
            const auto it = finished.find(front);
            if (it == finished.end()) break;
            ready.emplace_back(front++, std::move(it->second));
            finished.erase(it);
          }
          return stop || front >= total || !ready.empty();
        };
        finished_cv.wait_for(lock, kProgressEvery, take_ready);
        stopping = stop;
        all = front >= total;
      }
      room.notify_all();
      for (auto& [c, rows] : ready) {
        account(rows);
        sink(c, std::move(rows));
      }
      if (all || stopping) break;
      if (interrupted()) break;
      const auto now = Clock::now();
      if (progress && (!ready.empty() || now - last >= kProgressEvery)) {
        progress({Progress::Stage::running, before + st.cases_run, total, before});
        last = now;
      }
      if (interrupted()) break;  // e.g. asked for by the progress callback
    }
    stop_and_join();
  } catch (...) {
    stop_and_join();
    throw;
  }
  st.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (error) std::rethrow_exception(error);
  if (!all) {  // interrupted: the cases finished after the oldest unfinished one are kept too
    for (auto& [c, rows] : finished) {
      account(rows);
      sink(c, std::move(rows));
    }
    st.signal = interrupt_signal();
    if (st.signal == 0) st.signal = SIGINT;  // cannot happen: only an interrupt stops early
    return st;
  }
  if (progress) progress({Progress::Stage::running, total, total, before});
  return st;
}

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

// CSV records, each with its "\n"; a quoted field may hold line breaks. `whole` (if given) is
// false for a record cut short: the file ends inside it, before its line break.
bool next_record(std::istream& in, std::string& rec, bool* whole = nullptr) {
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

// The fields of a record, unquoted (the record ends at its unquoted line break).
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

// Field `k` of a record, unquoted ("" when it has fewer).
std::string field(const std::string& rec, std::size_t k) {
  std::vector<std::string> f = fields(rec);
  return k < f.size() ? std::move(f[k]) : std::string();
}

// The case number of a record, or npos when it does not start with one.
std::size_t case_of(const std::string& rec) {
  std::size_t c = 0, i = 0;
  for (; i < rec.size() && rec[i] >= '0' && rec[i] <= '9' && i < 19; ++i)
    c = c * 10 + static_cast<std::size_t>(rec[i] - '0');
  return i > 0 && i < rec.size() && rec[i] == ',' ? c : std::string::npos;
}

// The rows of a partial table (its first `bytes`, those read_prior() vouched for), copied into a
// new one in case order between the new cases.
class PriorRows {
 public:
  PriorRows(const std::string& path, std::uint64_t bytes, std::size_t status_field)
      : status_field_(status_field), left_(bytes) {
    if (path.empty()) return;
    in_.open(path, std::ios::binary);
    if (!in_) throw std::runtime_error(path + ": cannot read the partial sweep table");
    std::string header;
    std::getline(in_, header);
    left_ -= std::min<std::uint64_t>(left_, header.size() + 1);
    advance();
  }
  // Copies the rows of every case before `c`.
  void copy_before(std::size_t c, std::ostream& out) {
    while (has_ && case_of(rec_) < c) {
      out << rec_;
      failed_ += field(rec_, status_field_) != "ok";
      advance();
    }
  }
  // Copies the rest as it is (fast: an interrupted run ends promptly); not counted.
  void copy_rest(std::ostream& out) {
    if (!has_) return;
    out << rec_;
    has_ = false;
    std::vector<char> buf(1 << 16);
    while (left_ > 0 && in_) {
      in_.read(buf.data(),
               static_cast<std::streamsize>(std::min<std::uint64_t>(buf.size(), left_)));
      const auto got = static_cast<std::uint64_t>(in_.gcount());
      if (got == 0) break;
      out.write(buf.data(), static_cast<std::streamsize>(got));
      left_ -= got;
    }
  }
  std::size_t failed() const { return failed_; }

 private:
  void advance() {
    has_ = in_.is_open() && left_ > 0 && next_record(in_, rec_);
    if (has_) left_ -= std::min<std::uint64_t>(left_, rec_.size());
  }
  std::ifstream in_;
  std::string rec_;
  bool has_ = false;
  std::size_t status_field_, failed_ = 0;
  std::uint64_t left_;  // bytes of rows not yet read
};

std::string describe(const std::vector<Axis>& axes) {
  std::string s;
  for (const Axis& a : axes) {
    s += (s.empty() ? "" : " ") + a.key + "=";
    for (std::size_t i = 0; i < a.values.size(); ++i)
      s += (i ? "," : "") + a.values[i];
  }
  return s.empty() ? "nothing" : s;
}

void write_json(const fs::path& p, const Identity& id, bool complete, std::size_t done,
                const std::string& resume_command) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["ridelab"] = kVersion;
  j["complete"] = complete;
  j["scenario"] = id.scenario;
  j["inputs_hash"] = id.inputs_hash;
  j["axes"] = nlohmann::json::array();
  for (const Axis& a : id.axes)
    j["axes"].push_back({{"key", a.key}, {"values", a.values}});
  if (!id.sampling.empty()) j["sampling"] = id.sampling;
  j["cases"] = id.cases;
  j["cases_done"] = done;
  j["header"] = id.header;
  if (!complete) j["resume"] = resume_command;
  std::ofstream f(p, std::ios::binary);
  f << j.dump(2) << "\n";
  if (!f.flush()) throw std::runtime_error(p.string() + ": cannot write the sweep's description");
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
    throw std::invalid_argument("--samples " + std::to_string(samples) + " at each of the " +
                                std::to_string(size_) +
                                " --vary grid points: the sweep would have more than " +
                                std::to_string(max_cases) + " cases; --samples may be at most " +
                                std::to_string(max_cases / size_) + " with this grid");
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

namespace {
// Case `c` of a plan: read by the worker that runs it; a combination bad only as a whole gets
// its reason in every row's status.
std::vector<Row> run_plan_case(const Plan& plan, std::size_t c, sim::Trace& trace) {
  scenario::Scenario s;
  try {
    s = scenario::read_scenario(plan.path(), plan.overrides(c));
  } catch (const scenario::ScenarioError& e) {
    std::vector<Row> rows;
    for (const auto& name : plan.controller_names())
      rows.push_back({c, name, e.what(), {}});
    if (rows.empty()) rows.push_back({c, "", e.what(), {}});
    return rows;
  }
  return run_case(c, s, trace, plan.metric_names());
}
}  // namespace

Stats run(const Plan& plan, std::size_t threads, const std::vector<bool>& skip, const Sink& sink,
          const ProgressFn& progress) {
  const auto one = [&plan](std::size_t c, sim::Trace& trace) {
    return run_plan_case(plan, c, trace);
  };
  return run_cases(plan.size(), skip, threads, one, sink, progress);
}

Stats run_list(const Plan& plan, const std::vector<std::size_t>& cases, std::size_t threads,
               const Sink& sink, const ProgressFn& progress) {
  const auto one = [&](std::size_t i, sim::Trace& trace) {
    return run_plan_case(plan, cases[i], trace);
  };
  const auto mapped = [&](std::size_t i, std::vector<Row>&& rows) {
    sink(cases[i], std::move(rows));
  };
  return run_cases(cases.size(), {}, threads, one, mapped, progress);
}

Result run(std::vector<Case> cases, std::vector<Axis> axes, std::size_t threads,
           const ProgressFn& progress) {
  Result r;
  r.axes = std::move(axes);
  r.cases = std::move(cases);
  r.metric_names =
      r.cases.empty() ? metric_names(scenario::Scenario{}) : metric_names(r.cases.front().scenario);
  const auto one = [&r](std::size_t c, sim::Trace& trace) {
    return run_case(c, r.cases[c].scenario, trace, r.metric_names);
  };
  const auto keep = [&r](std::size_t, std::vector<Row>&& rows) {
    for (auto& row : rows)
      r.rows.push_back(std::move(row));
  };
  const Stats st = run_cases(r.cases.size(), {}, threads, one, keep, progress);
  if (st.signal) throw Interrupted(st.signal);
  r.threads = st.threads;
  r.seconds = st.seconds;
  return r;
}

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
    append_rows(out, r.cases[r.rows[i].case_index].values, rows, r.metric_names.size());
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

Identity identify(const Plan& plan, const scenario::Scenario& first) {
  Identity id;
  std::error_code ec;
  const fs::path abs = fs::absolute(plan.path()).lexically_normal();
  const fs::path canonical = fs::weakly_canonical(abs, ec);
  id.scenario = (ec ? abs : canonical).string();
  Fnv1a64 h;
  for (const auto& f : scenario::input_files(first)) {
    std::ifstream in(f, std::ios::binary);
    if (!in.is_open()) throw scenario::ScenarioError(f + ": cannot read it");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string t = text.str();
    h.mix(std::to_string(t.size()) + ":");  // so that moving bytes between files changes it
    h.mix(t);
  }
  id.inputs_hash = h.text();
  id.axes = plan.axes();
  const Sampling& sm = plan.sampling();
  if (!sm.empty()) {
    id.sampling = std::to_string(sm.samples) + " samples, seed " + std::to_string(sm.seed) +
                  ", design " + design_names()[static_cast<std::size_t>(sm.design)] + ":";
    for (const SampledKey& k : sm.keys)
      id.sampling += " " + k.key + "=" + k.text + ";";
  }
  id.cases = plan.size();
  id.header = csv_header(plan.columns(), plan.metric_names());
  return id;
}

Prior read_prior(const std::string& dir, const Identity& id, const Plan& plan) {
  const fs::path d(dir);
  const std::string where = "'" + dir + "'";
  std::error_code ec;
  if (!fs::is_directory(d, ec))
    throw ResumeError(where +
                      " is not a folder: there is no interrupted sweep there to resume (run the "
                      "sweep without --resume, or give the --out of the interrupted one)");
  std::ifstream in(d / "sweep.json", std::ios::binary);
  if (!in)
    throw ResumeError(where +
                      " holds no sweep.json: it is not a sweep that ridelab can resume (run the "
                      "sweep without --resume, or give the --out of the interrupted one)");
  const auto damaged = [&](const std::string& why) {
    return ResumeError(where + " holds a damaged sweep (" + why +
                       "); run the sweep again without --resume");
  };
  const auto differs = [&](const std::string& what) {
    return ResumeError(where + " holds another sweep: " + what +
                       "; resume with the same scenario and --vary options, or choose another "
                       "--out");
  };
  Prior p;
  std::size_t recorded_done = 0;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format").get<std::string>() != kFormat)
      throw damaged("sweep.json: unknown format '" + j.at("format").get<std::string>() + "'");
    const auto scenario = j.at("scenario").get<std::string>();
    if (scenario != id.scenario) throw differs("it swept " + scenario + ", not " + id.scenario);
    if (j.at("inputs_hash").get<std::string>() != id.inputs_hash)
      throw differs("the scenario or a file it reads has changed since it ran");
    std::vector<Axis> axes;
    for (const auto& a : j.at("axes"))
      axes.push_back(
          {a.at("key").get<std::string>(), a.at("values").get<std::vector<std::string>>()});
    if (axes != id.axes)
      throw differs("it varied " + describe(axes) + ", not " + describe(id.axes));
    const std::string sampling = j.value("sampling", std::string());
    if (sampling != id.sampling)
      throw differs("it sampled " + (sampling.empty() ? std::string("nothing") : sampling) +
                    ", not " + (id.sampling.empty() ? std::string("nothing") : id.sampling));
    if (j.at("header").get<std::string>() != id.header ||
        j.at("cases").get<std::size_t>() != id.cases)
      throw differs("its table has other columns (written by another version of ridelab)");
    p.complete = j.at("complete").get<bool>();
    recorded_done = j.at("cases_done").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw damaged(std::string("sweep.json: ") + e.what());
  }
  if (p.complete) {
    if (!fs::is_regular_file(d / "sweep.csv", ec)) throw damaged("sweep.csv is missing");
    p.cases_done = id.cases;
    return p;
  }
  p.partial_csv = (d / "sweep.partial.csv").string();
  std::ifstream t(p.partial_csv, std::ios::binary);
  if (!t) throw damaged("sweep.partial.csv is missing");
  std::string header;
  if (!std::getline(t, header) || header + "\n" != id.header)
    throw damaged("sweep.partial.csv has another header");
  p.partial_bytes = header.size() + 1;
  // Every row is checked as the run wrote it: its fields, its case in order and in range, that
  // case's values, one row per controller, and numbers where the status is "ok" (nothing where
  // it is a failure's reason). A damaged row is refused; only an end cut short (a run killed
  // while writing) is run again.
  const std::vector<std::string> names = fields(id.header);
  const std::size_t n_values = plan.columns().size(), f_controller = 1 + n_values,
                    f_status = 2 + n_values, f_metrics = 3 + n_values;
  const std::vector<std::string>& controllers = plan.controller_names();
  const std::size_t per_case = std::max<std::size_t>(1, controllers.size());
  bool renamed = false;  // an axis that renames a controller: its rows are checked by count
  for (const Axis& a : plan.columns())
    renamed = renamed || (a.key.starts_with("controllers.") && a.key.ends_with(".name"));
  const auto refuse = [&](std::size_t line, const std::string& column, const std::string& what) {
    return ResumeError(p.partial_csv + ":" + std::to_string(line) + ": " +
                       (column.empty() ? "" : column + ": ") + what +
                       "; the table was edited or damaged: delete that case's lines to run it "
                       "again, or run the sweep again without --resume");
  };
  p.done.assign(id.cases, false);
  std::string rec;
  std::vector<std::string> expected;
  std::size_t last = std::string::npos, rows = 0, line = 1, case_line = 0;
  std::uint64_t case_start = p.partial_bytes;  // the offset of the current case's first row
  bool whole = true;
  while (next_record(t, rec, &whole)) {
    const std::size_t at = ++line;
    line += static_cast<std::size_t>(std::count(rec.begin(), rec.end(), '\n')) - 1;
    if (!whole) break;  // the last line, cut short
    const std::vector<std::string> f = fields(rec);
    if (f.size() != names.size())
      throw refuse(at, "",
                   std::to_string(f.size()) + " fields, expected " + std::to_string(names.size()) +
                       " (" + names.front() + " ... " + names.back() + ")");
    const std::size_t c = case_of(rec);
    if (c == std::string::npos || f[0] != std::to_string(c) || c >= id.cases)
      throw refuse(at, names[0],
                   "expected a case number 0 ... " + std::to_string(id.cases - 1) + ", got " +
                       excerpt(f[0]));
    if (last != std::string::npos && c < last)
      throw refuse(at, names[0],
                   "case " + std::to_string(c) + " after case " + std::to_string(last) +
                       ": the cases must be in order");
    if (c != last) {
      if (last != std::string::npos && rows != per_case)
        throw refuse(case_line, names[0],
                     "case " + std::to_string(last) + " has " + std::to_string(rows) +
                         " rows, expected " + std::to_string(per_case) + " (one per controller)");
      p.done[c] = true, ++p.cases_done;
      last = c, rows = 0, case_line = at, case_start = p.partial_bytes;
      expected = plan.values(c);
    }
    if (rows == per_case)
      throw refuse(at, names[0],
                   "case " + std::to_string(c) + " has more than " + std::to_string(per_case) +
                       " rows (one per controller)");
    for (std::size_t i = 0; i < n_values; ++i)
      if (f[1 + i] != expected[i])
        throw refuse(at, names[1 + i],
                     "expected " + excerpt(expected[i]) + " (case " + std::to_string(c) +
                         " of this sweep), got " + excerpt(f[1 + i]));
    if (!renamed && !controllers.empty() && f[f_controller] != controllers[rows])
      throw refuse(at, names[f_controller],
                   "expected " + excerpt(controllers[rows]) + " (the scenario's controller " +
                       std::to_string(rows) + "), got " + excerpt(f[f_controller]));
    const bool ok = f[f_status] == "ok";
    if (f[f_status].empty())
      throw refuse(at, names[f_status], "expected ok or the reason a run failed, got nothing");
    for (std::size_t k = f_metrics; k < f.size(); ++k) {
      const std::string& v = f[k];
      double x = 0;
      const auto [stop, err] = std::from_chars(v.data(), v.data() + v.size(), x);
      const bool number = !v.empty() && err == std::errc() && stop == v.data() + v.size();
      if (ok && !number)
        throw refuse(at, names[k], "expected a number (the status is ok), got " + excerpt(v));
      if (!ok && !v.empty())
        throw refuse(at, names[k],
                     "expected nothing (the status " + excerpt(f[f_status]) +
                         " is a failed run's), got " + excerpt(v));
    }
    ++rows;
    p.partial_bytes += rec.size();
  }
  // the end cut short (a line, or a case's rows): its case is dropped and run again
  const bool short_case = last != std::string::npos && rows != per_case;
  if (short_case) p.done[last] = false, --p.cases_done, p.partial_bytes = case_start;
  const bool cut = short_case || !whole;
  if (cut)
    p.note = p.partial_csv + ":" + std::to_string(line) + ": the table ends in the middle of " +
             (whole ? "a case" : "a line") + " (a run killed while writing it?): " +
             (short_case ? "case " + std::to_string(last) : std::string("the case it began")) +
             " is run again";
  if (p.cases_done > recorded_done)
    throw damaged("sweep.partial.csv holds " + std::to_string(p.cases_done) +
                  " cases, sweep.json says " + std::to_string(recorded_done));
  if (p.cases_done < recorded_done && !cut)
    p.note = "sweep.partial.csv holds " + std::to_string(p.cases_done) + " cases, sweep.json " +
             "says " + std::to_string(recorded_done) + ": the missing cases are run again";
  return p;
}

Outcome run_into(const Plan& plan, const Identity& id, const std::string& folder,
                 const Prior* prior, std::size_t threads, const std::string& resume_command,
                 const ProgressFn& progress, const Runner& runner) {
  const fs::path dir(folder);
  const fs::path table = dir / "sweep.csv";
  std::ofstream out(table, std::ios::binary);
  if (!out) throw std::runtime_error(table.string() + ": cannot write the sweep table");
  out << id.header;
  // status: after case, the axes and controller
  PriorRows old(prior && !prior->complete ? prior->partial_csv : "",
                prior ? prior->partial_bytes : 0, 2 + plan.columns().size());
  const std::size_t n_metrics = plan.metric_names().size();
  std::string text;
  const auto sink = [&](std::size_t c, std::vector<Row>&& rows) {
    old.copy_before(c, out);
    text.clear();
    append_rows(text, plan.values(c), rows, n_metrics);
    out << text;
  };
  Outcome o;
  o.cases = plan.size();
  const std::vector<bool> none;
  const std::vector<bool>& skip = prior && !prior->complete ? prior->done : none;
  o.stats = runner ? runner(plan, skip, sink, progress) : run(plan, threads, skip, sink, progress);
  o.cases_done = (prior && !prior->complete ? prior->cases_done : 0) + o.stats.cases_run;
  const bool complete = o.cases_done == o.cases;
  if (complete) {
    old.copy_before(std::numeric_limits<std::size_t>::max(), out);
    o.failed_runs = old.failed() + o.stats.failed_runs;
  } else {
    old.copy_rest(out);
    o.failed_runs = o.stats.failed_runs;
  }
  out.flush();
  if (!out) throw std::runtime_error(table.string() + ": cannot write the sweep table");
  out.close();
  o.table = complete ? "sweep.csv" : "sweep.partial.csv";
  if (!complete) fs::rename(table, dir / o.table);
  write_json(dir / "sweep.json", id, complete, o.cases_done, resume_command);
  return o;
}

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
    report::Figure f;
    f.name = "distribution_" + metric;
    f.title = metric + " per controller";
    f.caption = "Box p5-p95 with the median, whiskers to the extremes, p99 (dot) and mean (x)";
    {
      std::ofstream dat(dir / (f.name + ".dat"));
      std::size_t i = 0;
      for (const SummaryRow* r : rs) {
        const Statistics& st = r->stats;
        dat << ++i << "," << report::csv_number(st.p5) << "," << report::csv_number(st.min) << ","
            << report::csv_number(st.max) << "," << report::csv_number(st.p95) << ","
            << report::csv_number(st.p50) << "," << report::csv_number(st.p99) << ","
            << report::csv_number(st.mean) << "," << report::detail::quote(r->controller) << "\n";
      }
    }
    std::ostringstream body;
    body << "set datafile separator ','\nset title " << report::detail::quote(f.title)
         << " noenhanced\nset ylabel " << report::detail::quote(metric)
         << " noenhanced\nset xtics noenhanced\nset grid ytics\n"
         << "set xrange [0.4:" << static_cast<double>(rs.size()) + 0.6
         << "]\nset boxwidth 0.5\nset key outside\n"
         << "plot '" << f.name << ".dat' using 1:2:3:4:5:xticlabels(9) with candlesticks "
         << "whiskerbars 0.5 lw 2 title 'p5-p95, min-max', \\\n"
         << "  '' using 1:6:6:6:6 with candlesticks lt -1 lw 2 title 'p50', \\\n"
         << "  '' using 1:7 with points pt 7 ps 1.2 title 'p99', \\\n"
         << "  '' using 1:8 with points pt 2 ps 1.2 title 'mean'\n";
    figures.push_back(
        report::detail::run_gnuplot(dir, f, report::detail::terminal_block(f.name, body.str())));
  }
  return figures;
}

}  // namespace ridelab::sweep
