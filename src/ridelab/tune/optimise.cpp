#include "ridelab/tune/optimise.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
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

namespace ridelab::tune {
namespace {

// The pagmo user-defined problem around a Problem.
struct Udp {
  std::shared_ptr<const Problem> p;
  std::shared_ptr<std::atomic<std::size_t>> count;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    count->fetch_add(1, std::memory_order_relaxed);
    return p->fitness(x);
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {p->lo, p->hi};
  }
  pagmo::vector_double::size_type get_nobj() const { return p->objectives; }
  std::string get_name() const { return "ridelab"; }
};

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

void Options::validate() const {
  if (generations < 1) throw std::invalid_argument("--generations must be at least 1");
  const unsigned min_pop = algorithm == Algorithm::de ? 5 : (algorithm == Algorithm::cmaes ? 5 : 2);
  if (population < min_pop)
    throw std::invalid_argument("--population must be at least " + std::to_string(min_pop) +
                                " for " + to_string(algorithm));
  if (algorithm == Algorithm::nsga2 && (population < 8 || population % 4 != 0))
    throw std::invalid_argument("--population must be a multiple of 4, at least 8, for nsga2");
  if (population > 100000) throw std::invalid_argument("--population is too large");
}

Optimum optimise(const Problem& p, const Options& o,
                 const std::function<void(const Progress&)>& progress) {
  o.validate();
  if (p.lo.empty() || p.lo.size() != p.hi.size())
    throw std::invalid_argument("the problem needs at least one variable with bounds");
  if (p.objectives > 1 && o.algorithm != Algorithm::nsga2)
    throw std::invalid_argument(to_string(o.algorithm) +
                                " is single-objective; use nsga2 for several objectives");
  std::size_t islands = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const auto t0 = std::chrono::steady_clock::now();
  auto shared = std::make_shared<const Problem>(p);
  auto count = std::make_shared<std::atomic<std::size_t>>(0);
  const pagmo::problem prob(Udp{shared, count});
  const pagmo::bfe bfe{pagmo::thread_bfe{}};
  pagmo::archipelago archi;
  for (std::size_t i = 0; i < islands; ++i) {
    const auto s = static_cast<unsigned>(o.seed * 7919u + 104729u * static_cast<unsigned>(i));
    // the first population is evaluated in parallel (thread_bfe fills it by index)
    pagmo::population pop(prob, bfe, o.population, s);
    archi.push_back(pagmo::thread_island{}, make_algorithm(o.algorithm, s + 1), std::move(pop));
  }
  Optimum r;
  r.islands = islands;
  double best = std::numeric_limits<double>::infinity();
  for (unsigned g = 1; g <= o.generations; ++g) {
    archi.evolve(1);
    archi.wait_check();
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
    r.history.push_back({g, best, n ? sum / static_cast<double>(n) : 0.0});
    if (progress)
      progress({g, o.generations, best,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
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
  r.evaluations = count->load();
  return r;
}

}  // namespace ridelab::tune
