#pragma once
// Parameter sweeps: every combination of the values given for some scenario keys, one
// simulation of every controller each, on all cores; the metrics streamed, in case order, into
// one table. Nothing is kept per case but its row while it waits for the cases before it, so a
// sweep of 10^6 combinations needs little memory and starts at once.
//
//   const sweep::Plan plan("data/paper.toml", {sweep::parse_axis("vehicle.body_mass_kg=400,500"),
//                                              sweep::parse_axis("road.height_m=-0.05,-0.1")});
//   const scenario::Scenario first = plan.read(0);   // ScenarioError naming the case
//   sweep::check(plan, 0, on_progress);              // every value once, before any run
//   const sweep::Identity id = sweep::identify(plan, first);
//   sweep::Outcome o = sweep::run_into(plan, id, folder, nullptr, 0, resume_cmd, on_progress);
//   // o.stats.signal != 0: interrupted; folder holds sweep.partial.csv (+ sweep.json), and
//   // run_into(plan, id, folder2, &prior, ...) with prior = read_prior(folder, id, plan) finishes
//   it.
//
// A case is read (scenario::read_scenario with its overrides) by the worker that runs it.
// check() reads each axis value once beforehand (the other axes at their first value), so a
// bad key or value stops the sweep before any simulation; a combination that is bad only
// together with another value (e.g. a step and a controller rate that do not divide) is found
// when its case runs and reported in the status column of its rows, like a diverging run.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/report/gnuplot.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sweep/plan_error.hpp"
#include "ridelab/sweep/sample.hpp"

namespace ridelab::sweep {

/// One varied key and its values, from "KEY=V1,V2,...".
struct Axis {
  std::string key;
  std::vector<std::string> values;
  bool operator==(const Axis&) const = default;
};
/// Throws std::invalid_argument on a malformed text (no '=', empty key or value).
Axis parse_axis(const std::string& text);

/// The combinations of some axes over one scenario file, the last axis varying fastest, and,
/// with a Sampling, every combination with every sample (case = grid point x samples + sample).
/// Case `c` is computed from its index (nothing is stored per case).
class Plan {
 public:
  /// Checks the axes and sampled keys: each axis has values, no two name the same key (also
  /// `controllers.NAME.KEY` against `controllers.INDEX.KEY` for the same controller of the
  /// file, and a key both varied and sampled), and there are at most `max_cases` cases;
  /// PlanError naming the key otherwise (a bad Sampling: the Sampler's PlanError).
  /// Reads the file's controller names for that (a file that cannot be read is reported by read()).
  Plan(std::string path, std::vector<Axis> axes, Sampling sampling = {},
       std::size_t max_cases = 1'000'000);

  const std::string& path() const noexcept { return path_; }
  const std::vector<Axis>& axes() const noexcept { return axes_; }
  const Sampling& sampling() const noexcept { return sampler_.sampling(); }
  /// The table's value columns: the axes, then each sampled key (its one "value" the
  /// distribution's text).
  std::vector<Axis> columns() const;
  std::size_t size() const noexcept { return size_; }
  /// Samples per grid point (1 without sampling).
  std::size_t samples_per_point() const noexcept { return per_point_; }
  /// The controllers' names in the file, in order (the rows of a case that cannot be read).
  const std::vector<std::string>& controller_names() const noexcept { return names_; }
  /// The table's metric columns: the catalog's for case 0's vehicle (evaluation/catalog.hpp),
  /// so that a half car's sweep carries its axles', pitch and cargo metrics.
  const std::vector<std::string>& metric_names() const noexcept { return metrics_; }

  /// The value of each axis in case `c`.
  std::vector<std::string> values(std::size_t c) const;
  std::vector<scenario::Override> overrides(std::size_t c) const;
  /// "KEY=V, KEY=V" of case `c`, for messages.
  std::string label(std::size_t c) const;
  /// Reads and validates case `c`; a ScenarioError ends with "(sweep case C: KEY=V, ...)".
  scenario::Scenario read(std::size_t c) const;
  /// What check() reads, each a set of overrides and its label for messages: case 0, each
  /// further value of each axis with the rest as in case 0, and each sampled key's check
  /// values (Sampler::check_values) likewise.
  std::vector<std::pair<std::string, std::vector<scenario::Override>>> checks() const;

 private:
  std::string path_;
  std::vector<Axis> axes_;
  Sampler sampler_;
  std::vector<std::size_t> strides_;
  std::vector<std::string> names_;
  std::vector<std::string> metrics_;
  std::size_t size_ = 1, per_point_ = 1;
};

/// Where a stage of a sweep is: `done` of `total`; `before` cases were finished by an earlier,
/// interrupted run (a resumed sweep; counted in `done`).
struct Progress {
  enum class Stage { checking, running };
  Stage stage = Stage::running;
  std::size_t done = 0, total = 0, before = 0;
};
/// Called from the calling thread when a stage starts, as cases finish, at least five times a
/// second while it waits, and once at the end of the stage (unless interrupted).
using ProgressFn = std::function<void(const Progress&)>;

/// Reads every axis value once, the other axes at their first value (1 + sum of (values - 1)
/// scenarios), and each sampled key's check values (Plan::checks), on `threads` threads (0: all
/// cores). Throws the ScenarioError of the first bad one in that order (named as in
/// Plan::read), Interrupted on Ctrl-C.
void check(const Plan& plan, std::size_t threads, const ProgressFn& progress = {});

/// Every combination, read and validated (a ScenarioError names the first bad one). For small
/// sweeps held in memory; Plan and run() stream instead.
struct Case {
  std::vector<std::string> values;
  scenario::Scenario scenario;
};
std::vector<Case> expand(const std::string& path, const std::vector<Axis>& axes,
                         std::size_t max_cases = 1'000'000);

struct Row {
  std::size_t case_index = 0;
  std::string controller;
  std::string status = "ok";   ///< "ok", or why the run failed (diverged, a bad combination)
  std::vector<double> values;  ///< per the table's metric_names(); empty when the run failed
};

/// The metric columns of a sweep of `s`: evaluation::metric_names of its vehicle (Table 2's
/// peaks, then the ride, per-axle, pitch and cargo metrics, then the diagnostics).
std::vector<std::string> metric_names(const scenario::Scenario& s);

/// What one run() did.
struct Stats {
  std::size_t threads = 1;
  std::size_t cases_run = 0;    ///< cases finished by this call
  std::size_t failed_runs = 0;  ///< rows among them whose status is not "ok"
  double seconds = 0.0;         ///< wall time of the simulations
  int signal = 0;  ///< SIGINT or SIGTERM when interrupted (Interrupted is not thrown), else 0
};

/// Receives the rows of one case (by controller, in the scenario's order), in increasing case
/// order, on the calling thread.
using Sink = std::function<void(std::size_t case_index, std::vector<Row>&& rows)>;

/// Runs the cases of `plan` not marked in `skip` (empty: none) on `threads` threads (0: all
/// cores), each read by the worker that runs it. Every finished case goes to `sink`; on Ctrl-C
/// or SIGTERM the workers stop within one simulation step, the cases finished by then (also
/// those after a gap) go to the sink, and Stats::signal says so. The rows do not depend on the
/// number of threads. At most 64 cases per thread wait for an earlier one, whatever the size.
Stats run(const Plan& plan, std::size_t threads, const std::vector<bool>& skip, const Sink& sink,
          const ProgressFn& progress = {});

/// Runs the cases `cases` of `plan` (in that order; any subset) on `threads` threads as run()
/// does: the sink gets them in that order, with their own case indices.
Stats run_list(const Plan& plan, const std::vector<std::size_t>& cases, std::size_t threads,
               const Sink& sink, const ProgressFn& progress = {});

/// What runs a sweep's unfinished cases (`skip` marks the finished ones) and gives every case's
/// rows to the sink in case order: run() on this process's threads, or the ranks of an MPI job
/// (cluster/sweep_ranks.hpp).
using Runner = std::function<Stats(const Plan&, const std::vector<bool>& skip, const Sink&,
                                   const ProgressFn&)>;

/// All rows of a sweep held in memory (small sweeps, benchmarks).
struct Result {
  std::vector<Axis> axes;
  std::vector<Case> cases;
  std::vector<std::string> metric_names;
  std::vector<Row> rows;  ///< by case, then by controller in the scenario's order
  std::size_t threads = 1;
  double seconds = 0.0;  ///< wall time of the simulations
};
/// Runs every case of `cases` (from expand()); throws Interrupted on Ctrl-C.
Result run(std::vector<Case> cases, std::vector<Axis> axes, std::size_t threads,
           const ProgressFn& progress = {});

/// case,<axis keys...>,controller,status,<metrics...>: written to a temporary file beside
/// `path` and renamed. Throws std::runtime_error on I/O failure.
void write_csv(const Result& r, const std::string& path);
/// The header line of that table (with its "\n").
std::string csv_header(const std::vector<Axis>& axes, const std::vector<std::string>& metrics);

// ---- Keeping what was finished, and resuming ----------------------------------------------
//
// A folder written by run_into() holds, besides ridelab's marker:
//   finished:    sweep.csv          every row, in case order
//                sweep.json         the sweep's identity, "complete": true
//   interrupted: sweep.partial.csv  the rows of the finished cases, in case order, with gaps
//                sweep.json         the identity, "complete": false, the cases done and the
//                                   command that resumes
// Both tables have the same header and the same rows, byte for byte, as an uninterrupted run.

/// What makes two sweeps the same: the scenario file (absolute), a hash of its text and of
/// every file it reads (.fis, road profile), the axes, the sampling, and the table's header
/// (its metrics).
struct Identity {
  std::string scenario;
  std::string inputs_hash;  ///< "fnv1a64:<16 hex digits>"
  std::vector<Axis> axes;
  std::string sampling;  ///< "" or "N samples, seed S, design D: KEY=DIST; ..."

  std::size_t cases = 0;
  std::string header;
};
/// Throws ScenarioError when an input cannot be read.
Identity identify(const Plan& plan, const scenario::Scenario& first);

/// An output folder that cannot be resumed from: what is wrong, where (`subject`: the folder,
/// or for a damaged row "FILE:LINE") and the particulars (`detail`: why it is damaged, what
/// differs, the column and what is wrong in it). what() says it in words; the command line
/// adds what to do with its own options (cli/sweep_commands.cpp).
class ResumeError : public std::runtime_error {
 public:
  enum class Kind {
    not_a_folder,  ///< "'DIR' is not a folder: ..."
    no_sweep,      ///< no sweep.json: not a sweep written by run_into()
    damaged,       ///< sweep.json or a table damaged, missing or inconsistent
    other_sweep,   ///< another sweep's (its identity differs)
    damaged_row,   ///< a row of sweep.partial.csv
  };
  ResumeError(Kind kind, std::string subject, std::string detail = {});
  Kind kind() const noexcept { return kind_; }
  const std::string& subject() const noexcept { return subject_; }
  const std::string& detail() const noexcept { return detail_; }

 private:
  Kind kind_;
  std::string subject_, detail_;
};

/// The earlier result in a folder, checked against `id`.
struct Prior {
  bool complete = false;  ///< sweep.csv: nothing left to run
  std::size_t cases_done = 0;
  std::vector<bool> done;           ///< by case (partial only)
  std::string partial_csv;          ///< DIR/sweep.partial.csv (partial only)
  std::uint64_t partial_bytes = 0;  ///< its header and the rows of `done`, the rest not read
  std::string note;  ///< "" or what is run again (the table's end cut short), to tell the user
};
/// Reads DIR/sweep.json and checks every row of DIR/sweep.partial.csv against `plan` as the run
/// wrote it: its count of fields, its case number (in range, in order), the case's values, one
/// row per controller, numbers where the status is "ok" and none where it is a failure's
/// reason. ResumeError when DIR holds no sweep written by run_into(), a sweep with another
/// identity (the message says what differs), or a damaged one (the message names the file, the
/// line and the column). An end cut short (the last line without its line break, or the last
/// case without all its rows: a run killed while writing) is not an error: that case is left
/// out of `done`, to be run again, and `note` says so; so are cases that sweep.json counts and
/// the table lacks.
Prior read_prior(const std::string& dir, const Identity& id, const Plan& plan);

struct Outcome {
  Stats stats;                  ///< this run (stats.signal: interrupted)
  std::size_t cases = 0;        ///< of the sweep
  std::size_t cases_done = 0;   ///< finished in all, the prior result's included
  std::size_t failed_runs = 0;  ///< rows whose status is not "ok": in the whole table when it
                                ///< is complete, else in this run's cases
  std::string table;            ///< "sweep.csv" or "sweep.partial.csv"
};
/// Runs the cases of `plan` that `prior` (may be null) has not finished, writing into `folder`
/// (a temporary folder, e.g. report::OutputFolder::path()) the prior rows merged with the new
/// ones: sweep.csv when every case is done, else sweep.partial.csv, and sweep.json recording
/// `id` and `resume_command`. Throws std::runtime_error on I/O failure.
Outcome run_into(const Plan& plan, const Identity& id, const std::string& folder,
                 const Prior* prior, std::size_t threads, const std::string& resume_command,
                 const ProgressFn& progress = {}, const Runner& runner = {});

// ---- The summary of a finished sweep ------------------------------------------------------

/// One metric of one controller over the rows whose status is "ok": the count of numbers
/// (NaN, e.g. "not settled", left out and counted in `missing`), the mean, the sample standard
/// deviation (n - 1; 0 for n = 1), percentiles as numpy.percentile's default (linear between
/// the order statistics: rank p (n - 1) / 100), the extremes. All NaN when n = 0.
struct Statistics {
  std::size_t n = 0, missing = 0;
  double mean = 0, std = 0, p5 = 0, p50 = 0, p95 = 0, p99 = 0, min = 0, max = 0;
};
struct SummaryRow {
  std::string controller, metric;
  Statistics stats;
};
/// numpy.percentile(sorted, p) of sorted numbers (none: NaN).
double percentile(const std::vector<double>& sorted, double p);
/// The statistics of some numbers (NaN left out).
Statistics statistics(std::vector<double> values);
/// Per controller (the table's order) and metric (metric_names() order), read from a finished
/// sweep table with `value_columns` columns between case and controller. Reads the table in as
/// many passes as keep its numbers within `max_bytes`. Throws std::runtime_error when it cannot
/// be read.
std::vector<SummaryRow> summarize(const std::string& sweep_csv, std::size_t value_columns,
                                  std::size_t max_bytes = std::size_t(512) << 20);
/// controller,metric,n,missing,mean,std,p5,p50,p95,p99,min,max, written to a temporary file
/// beside `path` and renamed.
void write_summary(const std::vector<SummaryRow>& rows, const std::string& path);
/// One figure per metric that varies (report/distribution.hpp: distribution_METRIC.dat, .gp,
/// .svg, .png in `dir`): per controller, a box from p5 to p95 with its median, whiskers to the
/// extremes, and the p99 and the mean as points. Returns the figures tried, drawn or not (a
/// missing one says why: report::missing_figures_line).
std::vector<report::Figure> distribution_figures(const std::vector<SummaryRow>& rows,
                                                 const std::string& dir);

}  // namespace ridelab::sweep
