// `ridelab tune`.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/cluster/tune_ranks.hpp"
#include "ridelab/cluster/world.hpp"
#include "ridelab/evaluation/catalog.hpp"
#include "ridelab/interrupt.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/tune/session.hpp"
#include "ridelab/tune/tune.hpp"

namespace ridelab::cli {
namespace {

struct TuneArgs {
  std::string scenario, controller, algorithm = "pso", out;
  std::vector<std::string> vars, objectives, constraints;
  unsigned generations = 20, population = 16, seed = 1, migrate_every = 0;
  std::size_t threads = 0;
  bool force = false, resume = false;
};

// `word` as the shell reads it back: bare when it is plain, else in single quotes.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyz"
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_./:=+,-@%") == std::string::npos;
  if (plain) return word;
  std::string q = "'";
  for (const char c : word)
    q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// How this program was started (argv[0]), so that the command printed runs as typed.
std::string program_name() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string argv0;
  if (in && std::getline(in, argv0, '\0') && !argv0.empty()) return argv0;
  return "ridelab";
}

// The command that continues this run: every setting the checkpoint must match, explicit.
std::string resume_command(const TuneArgs& a, const std::string& out, std::size_t islands) {
  // under a launcher, the launcher too: the same islands on any number of ranks resume it
  std::string c = cluster::launcher_prefix();
  c += shell_word(program_name()) + " tune " + shell_word(a.scenario) + " --controller " +
       shell_word(a.controller);
  for (const auto& v : a.vars)
    c += " --var " + shell_word(v);
  for (const auto& o : a.objectives)
    c += " --objective " + shell_word(o);
  for (const auto& k : a.constraints)
    c += " --constraint " + shell_word(k);
  c += " --algorithm " + shell_word(a.algorithm) + " --generations " +
       std::to_string(a.generations) + " --population " + std::to_string(a.population) +
       " --seed " + std::to_string(a.seed) + " --threads " + std::to_string(islands) +
       (a.migrate_every ? " --migrate-every " + std::to_string(a.migrate_every) : "") + " --out " +
       shell_word(out) + " --resume";
  return c;
}

// A rank > 0 of a distributed tune: nothing printed (rank 0 reports for all).
int run_other_rank(const tune::TuneSpec& spec, cluster::World& world) {
  try {
    cluster::run_tune_rank(spec, world);
    return kExitOk;
  } catch (const Interrupted& e) {
    return e.exit_code();
  } catch (const tune::PeerFailure&) {
    return kExitInternal;
  } catch (const std::exception&) {
    return kExitBadInput;  // this rank's input, or another's refusal: rank 0 says it
  }
}

int run_tune(const TuneArgs& a) {
  cluster::World* world = cluster::World::current();
  const bool ranks = world && world->distributed();
  tune::TuneSpec spec;
  try {
    spec.scenario_path = a.scenario;
    spec.controller = a.controller;
    for (const auto& v : a.vars)
      spec.variables.push_back(tune::parse_variable(v, as_option));
    for (const auto& text : a.objectives) {  // several objectives: ';' between them, or repeat
      std::size_t b = 0;
      for (;;) {
        const std::size_t e = text.find(';', b);
        spec.objectives.emplace_back(text.substr(b, e == std::string::npos ? e : e - b));
        if (e == std::string::npos) break;
        b = e + 1;
      }
    }
    for (const auto& c : a.constraints)
      spec.constraints.push_back(tune::parse_constraint(c, as_option));
    spec.options.spelling = as_option;
    spec.options.algorithm = tune::algorithm_from_string(a.algorithm);
    spec.options.generations = a.generations;
    spec.options.population = a.population;
    spec.options.seed = a.seed;
    spec.options.threads = a.threads;
    spec.options.migrate_every = a.migrate_every;
    spec.options.processes = ranks ? static_cast<std::size_t>(world->size()) : 1;
  } catch (const std::invalid_argument& e) {
    // the same arguments on every rank: each fails here; rank 0 says why
    if (!ranks || world->rank() == 0) std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (ranks && world->rank() > 0) return run_other_rank(spec, *world);
  const std::string out = a.out.empty() ? "out/tune-" + a.controller : a.out;
  std::vector<std::string> inputs = {a.scenario};
  try {
    inputs = scenario::input_files(scenario::read_scenario(a.scenario));
  } catch (const scenario::ScenarioError&) {
    // reported by the run below, with its context
  }
  // Under mpirun, the ranks learn at once when rank 0 cannot start (its folder is refused, or
  // the input is bad), and rank 0 when one of them cannot.
  std::optional<cluster::TuneStartGate> gate;
  if (ranks) gate.emplace(*world);
  const auto refuse = [](const std::string& why) {
    std::cerr << "ridelab: error: " << why << "\n";
    return kExitBadInput;
  };
  std::optional<tune::Session> session;
  try {
    session.emplace(spec, tune::SessionOptions{out, inputs, a.force, a.resume},
                    gate ? &*gate : nullptr);
  } catch (const std::invalid_argument& e) {
    return refuse(e.what());
  } catch (const report::OutputError& e) {
    return refuse(e.what());
  }
  if (const tune::CheckpointFiles* files = session->resumed())
    std::fprintf(stderr,
                 "tune: resuming %s/: %u of %u generations done, %zu runs kept (replayed "
                 "without simulating)\n",
                 out.c_str(), files->generations_done(), a.generations,
                 files->evaluations().size());
  if (session->replaces_unfinished())
    std::fprintf(stderr,
                 "tune: note: %s/ holds an unfinished run; this one replaces it (stop now and "
                 "add --resume to continue that one instead)\n",
                 out.c_str());
  std::optional<tune::Peers> peers;
  std::size_t sent = 0;  // by rank 0, over every exchange
  if (ranks) peers = cluster::tune_peers(*world, tune::identity_text(spec), &sent);
  ProgressLine line;
  tune::TuneHooks hooks;
  hooks.peers = peers ? &*peers : nullptr;
  hooks.progress = [&](const tune::Progress& p) {
    const double left = p.elapsed_s * (p.generations - p.generation) / std::max(1u, p.generation);
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "tune: generation %u/%u, best %.6g, %.1f s elapsed, ~%.1f s left", p.generation,
                  p.generations, p.best, p.elapsed_s, left);
    line.show(buf, p.generation == p.generations);
  };
  tune::TuneResult r;
  try {
    r = session->run(hooks);
  } catch (const std::invalid_argument& e) {
    return refuse(e.what());
  } catch (const scenario::ScenarioError& e) {
    return refuse(e.what());
  } catch (const tune::PeerFailure& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitInternal;
  } catch (const Interrupted& e) {
    const auto kept = session->kept();
    if (!kept) throw;  // nothing was kept; DIR is as it was
    std::cout.flush();
    std::fprintf(stderr,
                 "%sridelab: %s after %u of %u generations%s; kept %s/ (checkpoint.toml, "
                 "history.csv, evaluations.csv: %zu runs); continue with: %s\n",
                 isatty(fileno(stderr)) ? "\n" : "", e.what(), kept->generations_done,
                 a.generations,
                 kept->generations_done >= a.generations ? ", while writing the results" : "",
                 out.c_str(), kept->rows, resume_command(a, out, spec.options.islands()).c_str());
    return e.exit_code();
  }
  const std::size_t runs = r.optimum.evaluations + r.optimum.replayed;
  std::string replayed;
  if (r.optimum.replayed)
    replayed = ", " + std::to_string(r.optimum.replayed) + " of them from the checkpoint";
  const std::string where = ranks ? " on " + std::to_string(world->size()) + " ranks x " +
                                        std::to_string(spec.options.islands()) +
                                        (spec.options.islands() == 1 ? " thread" : " threads")
                                  : std::string();
  const std::string migration =
      a.migrate_every ? ", migrating every " + std::to_string(a.migrate_every) + " generations"
                      : std::string();
  std::printf(
      "ridelab: %s %s in %s (%s, %u generations x %u x %zu islands%s%s, seed %u, %zu runs%s)\n",
      r.feasible() ? "tuned" : "found no feasible point for", a.controller.c_str(),
      a.scenario.c_str(), a.algorithm.c_str(), a.generations, a.population, r.optimum.islands,
      where.c_str(), migration.c_str(), a.seed, runs, replayed.c_str());
  if (ranks)
    std::printf(
        "ranks: %zu exchanges (one per generation, two to start), rank 0 sending %.1f KiB "
        "in each on average\n",
        r.optimum.history.size() + 2,
        static_cast<double>(sent) / 1024.0 / static_cast<double>(r.optimum.history.size() + 2));
  if (!r.feasible()) std::printf("the best point found (not a tuned result):\n");
  for (const auto& o : r.best)
    std::printf("  %s = %s\n", o.key.c_str(), o.value.c_str());
  std::printf("objective:");
  for (double f : r.optimum.f)
    std::printf(" %.6g", f);
  std::printf("%s\n\n  %-26s %14s %14s\n", r.feasible() ? "" : " (with the penalties)", "metric",
              "as given", r.feasible() ? "tuned" : "best found");
  for (const char* m : evaluation::summary_metrics(evaluation::Summary::tune))
    std::printf("  %-26s %14.5g %14.5g\n", m, r.start_metrics.at(m), r.best_metrics.at(m));
  if (r.feasible()) {
    std::printf("\nwrote %s/ (best.toml, history.csv, comparison.csv%s, evaluations.csv)\n",
                out.c_str(), r.optimum.pareto.empty() ? "" : ", pareto.csv");
    return kExitOk;
  }
  std::printf("\nwrote %s/ (best-infeasible.toml, history.csv, evaluations.csv%s); no best.toml\n",
              out.c_str(), r.optimum.pareto.empty() ? "" : ", pareto.csv");
  std::string why;
  for (const auto& v : r.violations) {
    char buf[300];
    if (std::isnan(v.by))
      std::snprintf(buf, sizeof buf, "%s has no value (%s)", v.constraint.c_str(),
                    v.metric.c_str());
    else
      std::snprintf(buf, sizeof buf, "%s is violated by %.6g (%s = %.6g)", v.constraint.c_str(),
                    v.by, v.metric.c_str(), v.value);
    why += (why.empty() ? "" : "; ") + std::string(buf);
  }
  std::cerr << "ridelab: no feasible point found"
            << (r.feasible_points ? " at the end (" + std::to_string(r.feasible_points) +
                                        " points tried met every constraint: see evaluations.csv)"
                                  : " in " + std::to_string(r.optimum.log.size()) + " points tried")
            << ": at the best point, " << why << "\n";
  return kExitNoFeasiblePoint;
}

void add_count_option(CLI::App* app, const std::string& name, unsigned& value, long long min,
                      long long max, const std::string& help) {
  app->add_option_function<long long>(
         name, [&value](long long n) { value = static_cast<unsigned>(n); },
         help + " (" + std::to_string(min) + " ... " + std::to_string(max) + "; default " +
             std::to_string(value) + ")")
      ->check(CLI::Range(min, max));
}

}  // namespace

void add_tune_commands(CLI::App& app, std::function<int()>& run) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* t = app.add_subcommand(
      "tune",
      "Tune a controller of a scenario by optimisation (pagmo2) against an objective "
      "over the run's metrics");
  t->add_option("scenario", a->scenario, "Scenario file (.toml)")->required();
  t->add_option("--controller", a->controller, "The [[controllers]] name to tune")->required();
  t->add_option("--var", a->vars,
                "KEY=LO:HI: a key of that controller (kp, ki, kd, weight_small, output_scale, "
                "input_scale.0, mf_warp.deflection, ...) and its bounds; repeat, each key once")
      ->required();
  t->add_option("--objective", a->objectives,
                "An expression over metrics to minimise (e.g. \"aw + 0.5*travel_rms\"); nsga2: "
                "several, separated by ';' or repeated")
      ->required();
  t->add_option("--constraint", a->constraints, "NAME>=VALUE or NAME<=VALUE; repeat");
  t->add_option("--algorithm", a->algorithm, "ga, pso, cmaes, de or nsga2")->capture_default_str();
  add_count_option(t, "--generations", a->generations, 1, tune::kMaxGenerations, "Generations");
  add_count_option(t, "--population", a->population, 1, tune::kMaxPopulation,
                   "Individuals per island");
  add_count_option(t, "--seed", a->seed, 0, 4294967295LL, "Seed");
  add_threads_option(t, a->threads, "Islands, one per thread (per rank under mpirun)");
  add_count_option(t, "--migrate-every", a->migrate_every, 0, tune::kMaxGenerations,
                   "Every G generations, each island's best migrates to the next island along a "
                   "ring of all islands (of all ranks), replacing its worst when better; 0: never");
  t->add_option("--out", a->out,
                "Output folder (default: out/tune-<controller>); it holds the run's checkpoint "
                "from the first generation on");
  add_force_flag(t, a->force);
  t->add_flag("--resume", a->resume,
              "Continue the run whose checkpoint is in --out (after Ctrl-C, SIGTERM or a crash; "
              "or a finished one, with more --generations); the other settings must be the "
              "same");
  t->callback([&run, a] { run = [a] { return run_tune(*a); }; });
}

}  // namespace ridelab::cli
