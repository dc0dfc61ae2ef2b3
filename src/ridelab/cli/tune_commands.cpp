// `ridelab tune`.
#include <cstdio>
#include <iostream>
#include <memory>

#include "ridelab/cli/commands.hpp"
#include "ridelab/cli/progress.hpp"
#include "ridelab/report/output_folder.hpp"
#include "ridelab/tune/tune.hpp"

namespace ridelab::cli {
namespace {

struct TuneArgs {
  std::string scenario, controller, algorithm = "pso", out;
  std::vector<std::string> vars, objectives, constraints;
  unsigned generations = 20, population = 16, seed = 1;
  std::size_t threads = 0;
  bool force = false;
};

int run_tune(const TuneArgs& a) {
  tune::TuneSpec spec;
  try {
    spec.scenario_path = a.scenario;
    spec.controller = a.controller;
    for (const auto& v : a.vars)
      spec.variables.push_back(tune::parse_variable(v));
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
      spec.constraints.push_back(tune::parse_constraint(c));
    spec.options.algorithm = tune::algorithm_from_string(a.algorithm);
    spec.options.generations = a.generations;
    spec.options.population = a.population;
    spec.options.seed = a.seed;
    spec.options.threads = a.threads;
  } catch (const std::invalid_argument& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const std::string out = a.out.empty() ? "out/tune-" + a.controller : a.out;
  std::vector<std::string> inputs = {a.scenario};
  try {
    inputs = scenario::input_files(scenario::read_scenario(a.scenario));
  } catch (const scenario::ScenarioError&) {
    // reported by run_tune below, with its context
  }
  report::OutputFolder folder(out, inputs, a.force, "tune");
  ProgressLine line;
  auto progress = [&](const tune::Progress& p) {
    const double left = p.elapsed_s * (p.generations - p.generation) / std::max(1u, p.generation);
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "tune: generation %u/%u, best %.6g, %.1f s elapsed, ~%.1f s left", p.generation,
                  p.generations, p.best, p.elapsed_s, left);
    line.show(buf, p.generation == p.generations);
  };
  tune::TuneResult r;
  try {
    r = tune::run_tune(spec, progress);
  } catch (const std::invalid_argument& e) {
    std::cerr << "ridelab: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  tune::write_tune_results(spec, r, folder.path());
  folder.commit();
  std::printf(
      "ridelab: tuned %s in %s (%s, %u generations x %u x %zu islands, seed %u, %zu runs)\n",
      a.controller.c_str(), a.scenario.c_str(), a.algorithm.c_str(), a.generations, a.population,
      r.optimum.islands, a.seed, r.optimum.evaluations);
  for (const auto& o : r.best)
    std::printf("  %s = %s\n", o.key.c_str(), o.value.c_str());
  std::printf("objective:");
  for (double f : r.optimum.f)
    std::printf(" %.6g", f);
  std::printf("\n\n  %-26s %14s %14s\n", "metric", "as given", "tuned");
  for (const char* m : {"iso2631_aw_m_s2", "vdv_m_s1_75", "body_accel_rms_m_s2",
                        "body_accel_peak_m_s2", "travel_peak_m", "travel_margin_m",
                        "tyre_load_rms_fraction", "force_peak_N", "force_rms_N"})
    std::printf("  %-26s %14.5g %14.5g\n", m, r.start_metrics.at(m), r.best_metrics.at(m));
  std::printf("\nwrote %s/ (best.toml, history.csv, comparison.csv%s)\n", out.c_str(),
              r.optimum.pareto.empty() ? "" : ", pareto.csv");
  return kExitOk;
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
  add_threads_option(t, a->threads, "Islands, one per thread");
  t->add_option("--out", a->out, "Output folder (default: out/tune-<controller>)");
  add_force_flag(t, a->force);
  t->callback([&run, a] { run = [a] { return run_tune(*a); }; });
}

}  // namespace ridelab::cli
