#include "ridelab/sweep/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "ridelab/evaluation/evaluation.hpp"
#include "ridelab/fuzzy/error.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/sim/simulate.hpp"
#include "ridelab/sweep/pool.hpp"

namespace ridelab::sweep {
namespace {

using detail::Clock;
using detail::kProgressEvery;
using detail::worker_count;

// How far ahead of the oldest unfinished case the workers may go: bounds the rows held back
// (a slow case does not let the others pile up) and keeps every worker busy.
constexpr std::size_t kWindowPerThread = 64;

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

}  // namespace ridelab::sweep
