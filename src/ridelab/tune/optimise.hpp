#pragma once
// Optimisation on pagmo2: a bounded problem, one of pagmo's algorithms, islands on threads.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace ridelab::tune {

enum class Algorithm { ga, pso, cmaes, de, nsga2 };
std::string to_string(Algorithm a);
/// Throws std::invalid_argument listing the names.
Algorithm algorithm_from_string(const std::string& s);

/// Caps that keep a typo from turning into a run of days or an exhausted memory; each is stated
/// in the message of the error that enforces it.
inline constexpr unsigned kMaxGenerations = 100000;
inline constexpr unsigned kMaxPopulation = 10000;  ///< individuals per island
/// (generations + 1) x population x islands.
inline constexpr unsigned long long kMaxRuns = 1000000;

/// A bounded problem. `fitness` must be safe to call from several threads at once; it returns
/// `objectives` values to minimise.
struct Problem {
  std::vector<double> lo, hi;
  std::size_t objectives = 1;
  std::function<std::vector<double>(const std::vector<double>&)> fitness;
};

struct Options {
  Algorithm algorithm = Algorithm::pso;
  unsigned generations = 20;
  unsigned population = 16;  ///< per island
  unsigned seed = 1;
  std::size_t threads = 0;  ///< islands, one per thread; 0: all cores
  /// The number of islands: `threads`, or the number of cores when it is 0.
  std::size_t islands() const;
  /// Throws std::invalid_argument when the algorithm cannot run with these numbers or they
  /// exceed the caps above.
  void validate() const;
};

struct HistoryRow {
  unsigned generation;
  double best;  ///< the best first objective so far, over all islands
  double mean;  ///< the mean first objective of the current populations
};

struct Progress {
  unsigned generation, generations;
  double best, elapsed_s;
};

struct Optimum {
  std::vector<double> x, f;  ///< the best (first objective) decision vector and its fitness
  std::vector<HistoryRow> history;
  /// nsga2: the non-dominated points of all islands' final populations, (x, f).
  std::vector<std::pair<std::vector<double>, std::vector<double>>> pareto;
  std::size_t islands = 0;
  std::size_t evaluations = 0;
};

/// Each island (one per thread) evolves its own population, seeded from `seed` and its index;
/// they do not migrate, so the same seed and thread count give the same result. Generation by
/// generation, `progress` is called from the calling thread. Throws std::invalid_argument for
/// options the algorithm cannot run with, in ridelab's terms.
Optimum optimise(const Problem& p, const Options& o,
                 const std::function<void(const Progress&)>& progress = {});

}  // namespace ridelab::tune
