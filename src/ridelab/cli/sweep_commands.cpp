// `ridelab sweep`.
#include <unistd.h>

#include <algorithm>
#include <cerrno>  // program_invocation_name (glibc)
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/cluster/sweep_ranks.hpp"
#include "ridelab/cluster/world.hpp"
#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/scenario/scenario.hpp"
#include "ridelab/sweep/sweep.hpp"

namespace ridelab::cli {
namespace {

struct SweepArgs {
  std::string scenario, out;
  std::vector<std::string> vary, sample;
  std::size_t samples = 0;
  std::uint64_t seed = 1;
  std::string design = "random";
  std::size_t threads = 0, batch = 0;
  bool force = false, resume = false, no_figures = false;
};

// `s` as one word for a POSIX shell.
std::string shell_word(const std::string& s) {
  const char* plain = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=,:+-@%";
  if (!s.empty() && s.find_first_not_of(plain) == std::string::npos) return s;
  std::string q = "'";
  for (const char c : s)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The command that resumes this sweep, as the user would type it (the program as invoked).
std::string resume_command(const SweepArgs& a, const std::string& out) {
  // under a launcher, the launcher too (any number of ranks, or none, resumes it)
  std::string cmd = cluster::launcher_prefix();
  cmd += shell_word(program_invocation_name) + " sweep " + shell_word(a.scenario);
  for (const auto& v : a.vary)
    cmd += " --vary " + shell_word(v);
  for (const auto& v : a.sample)
    cmd += " --sample " + shell_word(v);
  if (!a.sample.empty())
    cmd += " --samples " + std::to_string(a.samples) + " --seed " + std::to_string(a.seed) +
           " --design " + a.design;
  if (a.no_figures) cmd += " --no-figures";
  if (a.threads != 0) cmd += " --threads " + std::to_string(a.threads);
  return cmd + " --out " + shell_word(out) + " --resume";
}

std::string path_in(const std::string& dir, const std::string& file) {
  return (std::filesystem::path(dir) / file).string();
}

// The progress of both stages on stderr, one ProgressLine each.
class SweepProgress {
 public:
  void operator()(const sweep::Progress& p) {
    char buf[200];
    const bool last = p.done == p.total;
    if (p.stage == sweep::Progress::Stage::checking) {
      if (!checking_) checking_.emplace();
      std::snprintf(buf, sizeof buf, "sweep: checking every value: %zu/%zu scenarios read, %.1f s",
                    p.done, p.total, checking_->elapsed_s());
      checking_->show(buf, last);
      return;
    }
    if (!running_) running_.emplace();
    const double el = running_->elapsed_s();
    std::snprintf(buf, sizeof buf, "sweep: %zu/%zu cases", p.done, p.total);
    std::string text = buf;
    if (p.before > 0) {
      std::snprintf(buf, sizeof buf, " (%zu from the interrupted run)", p.before);
      text += buf;
    }
    std::snprintf(buf, sizeof buf, ", %.1f s elapsed", el);
    text += buf;
    if (p.done > p.before && !last) {
      std::snprintf(
          buf, sizeof buf, ", ~%.1f s left",
          el * static_cast<double>(p.total - p.done) / static_cast<double>(p.done - p.before));
      text += buf;
    }
    running_->show(text, last);
  }

 private:
  std::optional<ProgressLine> checking_, running_;
};

// After Ctrl-C or SIGTERM: one line on stderr saying what was kept and how to resume.
void say_interrupted(const Interrupted& why, const std::string& kept) {
  std::cout.flush();
  std::cerr << (isatty(fileno(stderr)) ? "\n" : "") << "ridelab: " << why.what() << ": " << kept
            << "\n";
}

// The summary's terminal table: the metrics the cargo's protection is judged by.
void print_summary(const std::vector<sweep::SummaryRow>& rows, const sweep::Plan& plan) {
  const std::size_t points = plan.size() / plan.samples_per_point();
  std::printf("\nSummary over %zu case%s", plan.size(), plan.size() == 1 ? "" : "s");
  if (!plan.sampling().empty())
    std::printf(" (%zu grid point%s x %zu samples)", points, points == 1 ? "" : "s",
                plan.samples_per_point());
  std::printf(", runs that did not fail (summary.csv has every metric):\n");
  std::printf("  %-24s %-16s %6s %11s %11s %11s %11s %11s %11s\n", "metric", "controller", "n",
              "mean", "std", "p5", "p50", "p95", "p99");
  for (const char* key : evaluation::summary_metrics(evaluation::Summary::sweep))
    for (const auto& r : rows) {
      if (r.metric != key) continue;
      const auto& s = r.stats;
      std::printf("  %-24s %-16s %6zu %11.5g %11.5g %11.5g %11.5g %11.5g %11.5g\n", key,
                  r.controller.c_str(), s.n, s.mean, s.std, s.p5, s.p50, s.p95, s.p99);
    }
}

// A refused plan in the terms of the command line: the option of the part it is about.
// `prefixed`: a message of its own gets "--vary: ", "--sample: " or "--samples: " (Plan's);
// parse_sample's are about its text and say so themselves.
std::string plan_error_text(const sweep::PlanError& e, bool prefixed) {
  using Kind = sweep::PlanError::Kind;
  using Part = sweep::PlanError::Part;
  switch (e.kind()) {
    case Kind::key:
      return "--sample " + e.key() + ": " + e.detail();
    case Kind::samples_without_keys:
      return "--samples needs at least one --sample KEY=DIST";
    case Kind::keys_without_samples:
      return "--sample needs --samples N (N >= 1)";
    case Kind::samples_over_grid:
      return "--samples " + std::to_string(e.samples()) + " at each of the " +
             std::to_string(e.grid_points()) +
             " --vary grid points: the sweep would have more than " +
             std::to_string(e.max_cases()) + " cases; --samples may be at most " +
             std::to_string(e.max_cases() / e.grid_points()) + " with this grid";
    case Kind::message:
      break;
  }
  if (!prefixed) return e.what();
  return std::string(e.part() == Part::axes       ? "--vary: "
                     : e.part() == Part::sampling ? "--sample: "
                                                  : "--samples: ") +
         e.what();
}

// A folder that cannot be resumed, and what to do about it with the command's options.
std::string resume_error_text(const sweep::ResumeError& e) {
  using Kind = sweep::ResumeError::Kind;
  const std::string again =
      "run the sweep without --resume, or give the --out of the "
      "interrupted one";
  switch (e.kind()) {
    case Kind::not_a_folder:
      return e.subject() + " is not a folder: there is no interrupted sweep there to resume (" +
             again + ")";
    case Kind::no_sweep:
      return e.subject() + " holds no sweep.json: it is not a sweep that ridelab can resume (" +
             again + ")";
    case Kind::damaged:
      return e.subject() + " holds a damaged sweep (" + e.detail() +
             "); run the sweep again without --resume";
    case Kind::other_sweep:
      return e.subject() + " holds another sweep: " + e.detail() +
             "; resume with the same scenario and --vary options, or choose another --out";
    case Kind::damaged_row:
      return e.subject() + ": " + e.detail() +
             "; the table was edited or damaged: delete that case's lines to run it again, or "
             "run the sweep again without --resume";
  }
  return e.what();
}

// The sweep's plan from its options (every rank builds the same), or nothing and `error`.
std::optional<sweep::Plan> make_plan(const SweepArgs& a, std::string& error) {
  if (a.vary.empty() && a.sample.empty()) {
    error = "sweep needs --vary KEY=V1,V2,... or --sample KEY=DIST with --samples N (or both)";
    return std::nullopt;
  }
  sweep::Sampling sampling;
  for (const auto& v : a.sample) {
    try {
      sampling.keys.push_back(sweep::parse_sample(v));
    } catch (const sweep::PlanError& e) {
      error = plan_error_text(e, false);
      return std::nullopt;
    } catch (const std::invalid_argument& e) {
      error = e.what();
      return std::nullopt;
    }
  }
  sampling.samples = a.samples;
  sampling.seed = a.seed;
  sampling.design = a.design == "lhs" ? sweep::Design::lhs : sweep::Design::random;
  std::vector<sweep::Axis> axes;
  for (const auto& v : a.vary) {
    try {
      axes.push_back(sweep::parse_axis(v));
    } catch (const std::invalid_argument& e) {
      error = std::string("--vary ") + e.what();
      return std::nullopt;
    }
  }
  try {
    return std::optional<sweep::Plan>(std::in_place, a.scenario, axes, sampling);
  } catch (const sweep::PlanError& e) {
    error = plan_error_text(e, true);
    return std::nullopt;
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return std::nullopt;
  }
}

int run_sweep_here(const SweepArgs& a, cluster::World* world);

// summary.csv of a finished table in `dir` (a committed output folder), and each metric's
// distribution per controller (sampling only); returns the figures tried. Every file it writes
// is listed in the folder's marker, so that the next run into `dir` still knows the folder as
// ridelab's (also when interrupted while drawing). Throws Interrupted on Ctrl-C.
std::vector<report::Figure> summarise(const sweep::Plan& plan, const std::string& dir,
                                      bool no_figures, std::vector<sweep::SummaryRow>& summary) {
  summary = sweep::summarize(path_in(dir, "sweep.csv"), plan.columns().size());
  throw_if_interrupted();
  sweep::write_summary(summary, path_in(dir, "summary.csv"));
  report::add_to_output(dir, {"summary.csv"});
  if (plan.sampling().empty() || no_figures) return {};
  std::vector<report::Figure> figures;
  try {
    figures = sweep::distribution_figures(summary, path_in(dir, "figures"));
  } catch (...) {
    report::add_to_output(dir, {"figures"});
    throw;
  }
  report::add_to_output(dir, {"figures"});
  return figures;
}

// A rank > 0 whose sweep cannot start (its arguments are bad: rank 0 says why): it waits for rank
// 0's stop and leaves.
int leave_quietly() {
  cluster::serve_sweep(*cluster::World::current(), sweep::Plan("", {}), 1);
  return kExitBadInput;
}

int run_sweep(const SweepArgs& a) {
  cluster::World* world = cluster::World::current();
  if (world && world->distributed() && world->rank() > 0) {
    // a rank that runs what rank 0 hands out: the same plan, nothing printed, nothing written
    std::string error;
    const std::optional<sweep::Plan> plan = make_plan(a, error);
    if (!plan) return leave_quietly();
    return cluster::serve_sweep(*world, *plan, a.threads);
  }
  if (world && world->distributed()) world->hold_others();
  return run_sweep_here(a, world);
}

int run_sweep_here(const SweepArgs& a, cluster::World* world) {
  std::string error;
  const std::optional<sweep::Plan> plan = make_plan(a, error);
  if (!plan) {
    std::cerr << "ridelab: error: " << error << "\n";
    return kExitBadInput;
  }
  const scenario::Scenario first = plan->read(0);  // a ScenarioError ends here (exit 2)
  const std::string out = a.out.empty() ? "out/" + first.name + "-sweep" : a.out;
  const sweep::Identity id = sweep::identify(*plan, first);
  const std::string resume = resume_command(a, out);
  std::optional<sweep::Prior> prior;
  if (a.resume) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(path_in(out, "sweep.partial.csv"), ec))
      std::fprintf(stderr, "sweep: reading the cases kept in %s\n",
                   path_in(out, "sweep.partial.csv").c_str());  // a large one takes seconds
    try {
      prior = sweep::read_prior(out, id, *plan);
    } catch (const sweep::ResumeError& e) {
      std::cerr << "ridelab: error: --resume: " << resume_error_text(e) << "\n";
      return kExitBadInput;
    }
    if (!prior->note.empty()) std::cerr << "ridelab: note: " << prior->note << "\n";
    if (prior->complete) {
      std::printf("ridelab: %s already holds this sweep, finished (%zu cases); nothing to resume\n",
                  path_in(out, "sweep.csv").c_str(), id.cases);
      if (!std::filesystem::is_regular_file(path_in(out, "summary.csv"), ec)) {
        std::vector<sweep::SummaryRow> summary;  // (interrupted while summarising before)
        summarise(*plan, out, a.no_figures, summary);
        std::printf("wrote %s\n", path_in(out, "summary.csv").c_str());
      }
      return kExitOk;
    }
  }
  // the inputs of every case: the first case's, and every file an axis varies or a sampled key
  // chooses from (a .fis, a road)
  std::vector<std::string> inputs = scenario::input_files(first);
  const std::filesystem::path base = std::filesystem::path(a.scenario).parent_path();
  const auto add_files = [&](const std::string& key, const std::vector<std::string>& values) {
    const bool file_key = key == "road.file" || (key.size() > 4 && key.ends_with(".fis"));
    for (std::string v : file_key ? values : std::vector<std::string>{}) {
      if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front())
        v = v.substr(1, v.size() - 2);
      if (!v.empty())
        inputs.push_back(std::filesystem::path(v).is_absolute() ? v : (base / v).string());
    }
  };
  for (const auto& axis : plan->axes())
    add_files(axis.key, axis.values);
  for (const auto& k : plan->sampling().keys)
    add_files(k.key, k.choices);
  report::OutputFolder folder(out, inputs, a.force, "sweep", as_option);
  SweepProgress progress;
  const auto unchanged = [&] {
    return prior ? path_in(out, "sweep.partial.csv") + " is unchanged (" +
                       std::to_string(prior->cases_done) + " of " + std::to_string(id.cases) +
                       " cases); resume with: " + resume
                 : std::string("nothing was written");
  };
  try {
    sweep::check(*plan, a.threads, std::ref(progress));
  } catch (const Interrupted& e) {
    say_interrupted(e, "stopped while checking the values; " + unchanged());
    return e.exit_code();
  }
  const bool ranks = world && world->distributed();
  cluster::Traffic traffic;
  sweep::Runner runner;
  if (ranks)
    runner = [&](const sweep::Plan& p, const std::vector<bool>& skip, const sweep::Sink& sink,
                 const sweep::ProgressFn& pr) {
      return cluster::run_on_ranks(*world, p.size(), skip, a.batch, sink, pr, &traffic,
                                   id.inputs_hash);
    };
  const sweep::Outcome o = sweep::run_into(*plan, id, folder.path(), prior ? &*prior : nullptr,
                                           a.threads, resume, std::ref(progress), runner);
  if (!traffic.failure.empty()) {  // a rank failed or reads other inputs: the job was stopped
    std::cout.flush();
    std::cerr << "ridelab: error: " << traffic.failure << "\n";
    if (o.cases_done > 0) {
      folder.commit();
      std::cerr << "ridelab: kept " << o.cases_done << " of " << o.cases << " cases in "
                << path_in(out, o.table) << "; resume with: " << resume << "\n";
    }
    return kExitBadInput;
  }
  if (o.stats.signal != 0) {
    const Interrupted why(o.stats.signal);
    if (o.stats.cases_run == 0) {
      say_interrupted(why, "no further case finished; " + unchanged());
    } else {
      folder.commit();
      say_interrupted(why, "kept " + std::to_string(o.cases_done) + " of " +
                               std::to_string(o.cases) + " cases in " +
                               path_in(out, "sweep.partial.csv") + "; resume with: " + resume);
    }
    return why.exit_code();
  }
  // the table is kept first: a Ctrl-C (or a job's SIGTERM) while summarising loses nothing
  folder.commit();
  std::vector<sweep::SummaryRow> summary;
  std::vector<report::Figure> figures;
  try {
    figures = summarise(*plan, out, a.no_figures, summary);
  } catch (const Interrupted& e) {
    say_interrupted(e, path_in(out, "sweep.csv") + " is complete; stopped while summarising it: " +
                           resume + " writes summary.csv");
    return e.exit_code();
  }
  const std::size_t before = prior ? prior->cases_done : 0;
  std::printf("ridelab: sweep of %s: %zu cases x %zu controllers", a.scenario.c_str(), o.cases,
              first.controllers.size());
  if (before > 0) std::printf(", %zu of them from the interrupted run,", before);
  if (ranks)
    std::printf(" %s %d rank%s (rank 0 hands out and writes; %zu messages, %zu bytes) in %.3f s\n",
                before > 0 ? "the rest on" : "on", world->size() - 1, world->size() == 2 ? "" : "s",
                traffic.messages, traffic.bytes, o.stats.seconds);
  else
    std::printf(" %s %zu thread%s in %.3f s\n", before > 0 ? "the rest on" : "on", o.stats.threads,
                o.stats.threads == 1 ? "" : "s", o.stats.seconds);
  if (o.failed_runs) std::printf("%zu runs failed (status column)\n", o.failed_runs);
  print_summary(summary, *plan);
  std::printf("\nwrote %s, %s", path_in(out, "sweep.csv").c_str(),
              path_in(out, "summary.csv").c_str());
  const auto drawn = static_cast<std::size_t>(std::count_if(
      figures.begin(), figures.end(), [](const report::Figure& f) { return f.drawn; }));
  if (drawn > 0) std::printf(" and %zu figures in %s", drawn, path_in(out, "figures").c_str());
  std::printf("\n");
  if (const std::string missing = report::missing_figures_line(figures); !missing.empty()) {
    std::fflush(stdout);
    std::fprintf(stderr, "ridelab: %s\n", missing.c_str());
  }
  return kExitOk;
}

}  // namespace

void add_sweep_commands(CLI::App& app, std::function<int()>& run) {
  auto sw = std::make_shared<SweepArgs>();
  CLI::App* swc = app.add_subcommand(
      "sweep",
      "Run every combination of the values given for some scenario keys (one simulation of "
      "each controller per combination, on all cores) into one CSV of metrics");
  swc->add_option("scenario", sw->scenario, "Scenario file (.toml)")->required();
  swc->add_option("--vary", sw->vary,
                  "KEY=V1,V2,...: a dotted scenario key (vehicle.body_mass_kg, road.height_m, "
                  "controllers.pid.kp, ...) and its values; repeat for more keys (each once)");
  swc->add_option("--sample", sw->sample,
                  "KEY=DIST: a key drawn at random, DIST one of uniform(lo,hi), normal(mu,sigma), "
                  "lognormal(mu,sigma) (of the logarithm), int(lo,hi), choice(a,b,...); every "
                  "grid point of --vary gets every sample; repeat for more keys");
  swc->add_option("--samples", sw->samples, "N: samples of the --sample keys")
      ->check(CLI::Range(std::size_t(1), sweep::kMaxSamples));
  swc->add_option("--seed", sw->seed,
                  "S: the sampling's seed (default 1); each sample is the same for the same seed "
                  "and index, whatever the threads");
  swc->add_option("--design", sw->design, "random (default) or lhs (Latin hypercube)")
      ->check(CLI::IsMember({"random", "lhs"}));
  swc->add_flag("--no-figures", sw->no_figures,
                "No distribution figures (sampling draws one per metric, per controller)");
  add_threads_option(swc, sw->threads, "Worker threads (per rank under mpirun)");
  swc->add_option("--batch", sw->batch,
                  "Under mpirun: cases per hand-out to a rank (default: about an eighth of each "
                  "rank's share, 1 to 256)")
      ->check(CLI::Range(std::size_t(1), std::size_t(1'000'000)));
  swc->add_option("--out", sw->out, "Output folder (default: out/<scenario name>-sweep)");
  swc->add_flag("--resume", sw->resume,
                "Finish the sweep interrupted into --out (Ctrl-C kept its finished cases in "
                "sweep.partial.csv): run only the missing cases, then write sweep.csv");
  add_force_flag(swc, sw->force);
  swc->callback([&run, sw] { run = [sw] { return run_sweep(*sw); }; });
}

}  // namespace ridelab::cli
