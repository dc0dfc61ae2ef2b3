#include "ridelab/tune/optimise.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/archipelago.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/islands/thread_island.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include "ridelab/interrupt.hpp"
#include "ridelab/limits.hpp"

namespace ridelab::tune {
namespace {

// The exact bits of x: the key of the evaluation log.
std::string key_of(const std::vector<double>& x) {
  std::string k(x.size() * sizeof(double), '\0');
  if (!x.empty()) std::memcpy(k.data(), x.data(), k.size());
  return k;
}

// What every copy of the pagmo problem shares: the problem, the evaluation log and its index.
struct Shared {
  const Problem* p = nullptr;
  std::mutex mutex;
  std::unordered_map<std::string, std::size_t> index;  // key_of(x) -> row of state.evaluations
  std::size_t replay_rows = 0;                         // rows [0, replay_rows) were replayed
  Checkpoint state;
  std::atomic<unsigned> generation{0};
  std::size_t evaluations = 0, replayed = 0, repeated = 0;
};

// The pagmo user-defined problem around a Problem, answering logged points from the log.
struct Udp {
  std::shared_ptr<Shared> s;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const std::size_t nobj = s->p->objectives;
    const std::string key = key_of(x);
    {
      const std::lock_guard<std::mutex> lock(s->mutex);
      if (const auto it = s->index.find(key); it != s->index.end()) {
        ++(it->second < s->replay_rows ? s->replayed : s->repeated);
        const auto& f = s->state.evaluations[it->second].f;
        return {f.begin(), f.begin() + static_cast<std::ptrdiff_t>(nobj)};
      }
    }
    throw_if_interrupted();  // no new work after Ctrl-C
    std::vector<double> f = s->p->fitness(x);
    if (f.size() != nobj + s->p->recorded)
      throw std::logic_error("the fitness gave " + std::to_string(f.size()) + " values, not " +
                             std::to_string(nobj + s->p->recorded));
    // a value computed while an interrupt was pending is not trusted: it is not logged
    throw_if_interrupted();
    pagmo::vector_double out(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(nobj));
    const std::lock_guard<std::mutex> lock(s->mutex);
    ++s->evaluations;
    if (s->index.emplace(key, s->state.evaluations.size()).second)  // else: a twin, same value
      s->state.evaluations.push_back({s->generation.load(), x, std::move(f)});
    return out;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {s->p->lo, s->p->hi};
  }
  pagmo::vector_double::size_type get_nobj() const { return s->p->objectives; }
  std::string get_name() const { return "ridelab"; }
};

// pagmo's messages carry "function: ... where: FILE, LINE what: TEXT": the TEXT.
std::string pagmo_text(const std::string& what) {
  const auto at = what.find("what: ");
  std::string t = at == std::string::npos ? what : what.substr(at + 6);
  while (!t.empty() && (t.back() == '\n' || t.back() == ' '))
    t.pop_back();
  return t;
}

pagmo::algorithm make_algorithm(Algorithm a, unsigned seed) {
  switch (a) {
    case Algorithm::ga:
      return pagmo::algorithm(
          pagmo::sga(1u, 0.9, 1.0, 0.02, 1.0, 2u, "exponential", "polynomial", "tournament", seed));
    case Algorithm::pso:  // memory: velocities survive from one generation to the next
      return pagmo::algorithm(pagmo::pso(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed));
    case Algorithm::cmaes:
      return pagmo::algorithm(pagmo::cmaes(1u, -1, -1, -1, -1, 0.5, 1e-9, 1e-9, true, true, seed));
    case Algorithm::de:
      return pagmo::algorithm(pagmo::de(1u, 0.8, 0.9, 2u, 1e-9, 1e-9, seed));
    case Algorithm::nsga2:
      return pagmo::algorithm(pagmo::nsga2(1u, 0.95, 10.0, 0.01, 50.0, seed));
  }
  throw std::logic_error("unknown algorithm");
}

}  // namespace

std::string to_string(Algorithm a) {
  switch (a) {
    case Algorithm::ga:
      return "ga";
    case Algorithm::pso:
      return "pso";
    case Algorithm::cmaes:
      return "cmaes";
    case Algorithm::de:
      return "de";
    case Algorithm::nsga2:
      return "nsga2";
  }
  return "?";
}

Algorithm algorithm_from_string(const std::string& s) {
  for (Algorithm a :
       {Algorithm::ga, Algorithm::pso, Algorithm::cmaes, Algorithm::de, Algorithm::nsga2})
    if (to_string(a) == s) return a;
  throw std::invalid_argument("'" + s +
                              "' is not an algorithm; expected ga, pso, cmaes, de or nsga2");
}

std::size_t Options::islands() const {
  return threads ? threads : std::max(1u, std::thread::hardware_concurrency());
}

void Options::validate() const {
  if (generations < 1 || generations > kMaxGenerations)
    throw std::invalid_argument("--generations must be 1 ... " + std::to_string(kMaxGenerations));
  const unsigned min_pop = algorithm == Algorithm::de ? 5 : (algorithm == Algorithm::cmaes ? 5 : 2);
  if (population < min_pop)
    throw std::invalid_argument("--population must be at least " + std::to_string(min_pop) +
                                " for " + to_string(algorithm));
  if (algorithm == Algorithm::nsga2 && (population < 8 || population % 4 != 0))
    throw std::invalid_argument("--population must be a multiple of 4, at least 8, for nsga2");
  if (population > kMaxPopulation)
    throw std::invalid_argument("--population must be at most " + std::to_string(kMaxPopulation) +
                                " (individuals per island)");
  if (threads > static_cast<std::size_t>(kMaxThreads))
    throw std::invalid_argument("--threads must be 0 ... " + std::to_string(kMaxThreads));
  const unsigned long long runs = (generations + 1ull) * population * islands();
  if (runs > kMaxRuns)
    throw std::invalid_argument(
        "--generations " + std::to_string(generations) + " with --population " +
        std::to_string(population) + " on " + std::to_string(islands()) + " island" +
        (islands() == 1 ? "" : "s") + " is up to " + std::to_string(runs) +
        " runs; a tune is limited to " + std::to_string(kMaxRuns) +
        " (every run is kept for --resume): fewer generations, a smaller population or fewer "
        "--threads");
}

Optimum optimise(const Problem& p, const Options& o, const Hooks& hooks) {
  o.validate();
  if (p.lo.empty() || p.lo.size() != p.hi.size())
    throw std::invalid_argument("the problem needs at least one variable with bounds");
  if (p.objectives > 1 && o.algorithm != Algorithm::nsga2)
    throw std::invalid_argument(to_string(o.algorithm) +
                                " is single-objective; use nsga2 for several objectives");
  if (p.objectives < 2 && o.algorithm == Algorithm::nsga2)
    throw std::invalid_argument(
        "nsga2 needs at least two objectives (separated by ';' in --objective, or --objective "
        "repeated); for one objective use ga, pso, cmaes or de");
  const std::size_t islands = o.islands();
  const auto t0 = std::chrono::steady_clock::now();
  auto shared = std::make_shared<Shared>();
  shared->p = &p;
  if (hooks.replay) {
    for (const Evaluation& e : *hooks.replay) {
      if (e.x.size() != p.lo.size() || e.f.size() != p.objectives + p.recorded)
        throw std::invalid_argument("the evaluations to replay do not fit the problem (" +
                                    std::to_string(e.x.size()) + " variables, " +
                                    std::to_string(e.f.size()) + " values)");
      shared->index.emplace(key_of(e.x), shared->state.evaluations.size());
      shared->state.evaluations.push_back(e);
    }
    shared->replay_rows = shared->state.evaluations.size();
  }
  Checkpoint& state = shared->state;
  // After a failure: an interrupt saves what was finished and becomes Interrupted; pagmo's
  // std::invalid_argument becomes a message about ridelab's options; the rest goes up as it is.
  const auto fail = [&](std::exception_ptr e) {
    if (const int sig = interrupt_signal()) {
      if (hooks.checkpoint) hooks.checkpoint(state);
      throw Interrupted(sig);
    }
    try {
      std::rethrow_exception(e);
    } catch (const std::invalid_argument& ia) {
      throw std::invalid_argument(
          "--algorithm " + to_string(o.algorithm) + " cannot run with --population " +
          std::to_string(o.population) + " on " + std::to_string(p.lo.size()) + " variable" +
          (p.lo.size() == 1 ? "" : "s") + " and " + std::to_string(p.objectives) + " objective" +
          (p.objectives == 1 ? "" : "s") + ": " + pagmo_text(ia.what()));
    }
  };
  pagmo::archipelago archi;
  try {
    const pagmo::problem prob(Udp{shared});
    const pagmo::bfe bfe{pagmo::thread_bfe{}};
    for (std::size_t i = 0; i < islands; ++i) {
      const auto s = static_cast<unsigned>(o.seed * 7919u + 104729u * static_cast<unsigned>(i));
      // the first population is evaluated in parallel (thread_bfe fills it by index)
      pagmo::population pop(prob, bfe, o.population, s);
      archi.push_back(pagmo::thread_island{}, make_algorithm(o.algorithm, s + 1), std::move(pop));
    }
  } catch (...) {
    fail(std::current_exception());
  }
  Optimum r;
  r.islands = islands;
  double best = std::numeric_limits<double>::infinity();
  for (unsigned g = 1; g <= o.generations; ++g) {
    shared->generation = g;
    archi.evolve(1);
    try {
      archi.wait_check();
    } catch (...) {
      fail(std::current_exception());
    }
    double sum = 0;
    std::size_t n = 0;
    for (const auto& isl : archi) {
      const pagmo::population pop = isl.get_population();
      for (const auto& f : pop.get_f()) {
        sum += f[0];
        ++n;
        if (f[0] < best) best = f[0];
      }
    }
    state.history.push_back({g, best, n ? sum / static_cast<double>(n) : 0.0});
    state.generations_done = g;
    if (hooks.checkpoint) hooks.checkpoint(state);
    if (hooks.progress)
      hooks.progress(
          {g, o.generations, best,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    if (g < o.generations) throw_if_interrupted();  // the checkpoint holds generation g
  }
  // the best individual by its first objective, over all islands; ties to the lowest island
  std::vector<pagmo::vector_double> all_x, all_f;
  for (const auto& isl : archi) {
    const pagmo::population pop = isl.get_population();
    for (std::size_t k = 0; k < pop.size(); ++k) {
      all_x.push_back(pop.get_x()[k]);
      all_f.push_back(pop.get_f()[k]);
    }
  }
  std::size_t arg = 0;
  for (std::size_t k = 1; k < all_f.size(); ++k)
    if (all_f[k][0] < all_f[arg][0]) arg = k;
  r.x = all_x[arg];
  r.f = all_f[arg];
  if (p.objectives > 1) {
    const auto fronts = pagmo::fast_non_dominated_sorting(all_f);
    for (auto k : std::get<0>(fronts).front())
      r.pareto.emplace_back(all_x[k], all_f[k]);
    std::sort(r.pareto.begin(), r.pareto.end(),
              [](const auto& a, const auto& b) { return a.second < b.second; });
  }
  r.history = state.history;
  r.evaluations = shared->evaluations;
  r.replayed = shared->replayed;
  r.repeated = shared->repeated;
  r.log = std::move(state.evaluations);
  return r;
}

}  // namespace ridelab::tune
