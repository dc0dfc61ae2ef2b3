#pragma once
// Optimisation on pagmo2: a bounded problem, one of pagmo's algorithms, islands on threads,
// and runs that can be stopped and resumed exactly.
//
// Resuming is exact by construction: pagmo's algorithms are deterministic given their seeds and
// the fitness values they are given, so a run is fully described by its options and the
// fitness of every decision vector it evaluated. A checkpoint is that evaluation log (bit for
// bit) and the number of generations completed; resuming replays the run from the start with
// the log as a cache keyed by the exact bits of x (no fitness call for a logged point), then
// continues live. Same options, same seed, same islands: the same result as a run that was
// never stopped, without serialising pagmo's internal state.
#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridelab/spelling.hpp"

namespace ridelab::tune {

enum class Algorithm { ga, pso, cmaes, de, nsga2 };
std::string to_string(Algorithm a);
/// Throws std::invalid_argument listing the names.
Algorithm algorithm_from_string(const std::string& s);

/// Caps that keep a typo from turning into a run of days or an exhausted memory; each is stated
/// in the message of the error that enforces it.
inline constexpr unsigned kMaxGenerations = 100000;
inline constexpr unsigned kMaxPopulation = 10000;  ///< individuals per island
/// (generations + 1) x population x islands: every run is kept in the evaluation log.
inline constexpr unsigned long long kMaxRuns = 1000000;

/// A bounded problem. `fitness` must be safe to call from several threads at once and give
/// the same values for the same x (resuming relies on it); it returns `objectives` values to
/// minimise, then `recorded` more that the optimiser does not see but the evaluation log keeps
/// (tune: the violation of each constraint).
struct Problem {
  std::vector<double> lo, hi;
  std::size_t objectives = 1;
  std::size_t recorded = 0;
  std::function<std::vector<double>(const std::vector<double>&)> fitness;
};

struct Options {
  Algorithm algorithm = Algorithm::pso;
  unsigned generations = 20;
  unsigned population = 16;  ///< per island
  unsigned seed = 1;
  std::size_t threads = 0;  ///< islands, one per thread; 0: all cores
  /// Every `migrate_every` generations (0: never), each island's best individual migrates to
  /// the next island along a ring of all the islands (of all processes), replacing its worst
  /// when it is better; synchronous, so the result stays a function of the seed and the islands.
  unsigned migrate_every = 0;
  /// The processes of a distributed run (Peers), each with `islands()` islands.
  std::size_t processes = 1;
  /// How messages spell the settings ("generations", "population", "threads", "migrate_every",
  /// "algorithm", "objective", "resume", ...): `ridelab tune` gives its flags.
  Spelling spelling;
  /// The number of islands of this process: `threads`, or the number of cores when it is 0.
  std::size_t islands() const;
  /// Of all processes: islands() x processes.
  std::size_t total_islands() const { return islands() * processes; }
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

/// One evaluated decision vector and what `fitness` returned for it, bit for bit.
struct Evaluation {
  unsigned generation = 0;   ///< 0: the first populations; g: during generation g
  std::vector<double> x, f;  ///< f: the objectives, then the recorded values
};

/// A run so far: the generations completed, their history and every distinct point evaluated
/// (in the order the evaluations finished; a point evaluated again is not logged again).
struct Checkpoint {
  unsigned generations_done = 0;
  std::vector<HistoryRow> history;  ///< one row per generation done
  std::vector<Evaluation> evaluations;
};

/// The processes of a distributed run (cluster/tune_ranks.hpp makes them the ranks of an MPI
/// job). Process `rank` evolves the islands [rank x islands(), (rank + 1) x islands()) of
/// total_islands(), each seeded from the seed and its global index, so that the run is the one
/// a single process with total_islands() threads makes, bit for bit. After the first
/// populations and after every generation the processes exchange their islands' populations,
/// the points evaluated since the last exchange and whether they were interrupted or failed:
/// every process then holds the whole run's state and log.
struct Peers {
  int rank = 0, size = 1;
  /// Every process gives its bytes and receives every process's, in rank order (an
  /// allgather); called by every process the same number of times, from the thread that called
  /// optimise(). Throws std::runtime_error when the exchange fails (a process is gone).
  std::function<std::vector<std::string>(const std::string&)> allgather;
  /// What every process must agree on (the tune's identity: its inputs and settings); a process
  /// whose differs from rank 0's fails the run, naming it.
  std::string identity;
};

struct Hooks {
  /// Generation by generation, from the calling thread.
  std::function<void(const Progress&)> progress;
  /// The evaluations of an earlier run with the same problem and options (algorithm,
  /// population, seed, islands; generations may differ): a point found here is answered from
  /// it without calling `fitness`.
  const std::vector<Evaluation>* replay = nullptr;
  /// After each generation, before `progress`; and, when the run is interrupted, once more
  /// with everything finished (the evaluations of the unfinished generation included) before
  /// Interrupted is thrown.
  std::function<void(const Checkpoint&)> checkpoint;
  /// A distributed run's processes (Options::processes must be their number); nullptr: this
  /// process alone. Only rank 0's `replay` is read (the others receive it); the checkpoint and
  /// progress hooks are for rank 0 (every process calls its own, with the same state).
  const Peers* peers = nullptr;
};

/// Another process of a distributed run failed (its text says why) or is gone: this one stops.
class PeerFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Optimum {
  std::vector<double> x, f;  ///< the best (first objective) decision vector and its fitness
  std::vector<HistoryRow> history;
  /// nsga2: the non-dominated points of all islands' final populations, (x, f).
  std::vector<std::pair<std::vector<double>, std::vector<double>>> pareto;
  std::size_t islands = 0;      ///< of all processes
  std::size_t evaluations = 0;  ///< calls of Problem::fitness (by all processes)
  std::size_t replayed = 0;     ///< points answered from Hooks::replay
  std::size_t repeated = 0;     ///< points evaluated earlier in this run, answered from the log
  /// Every distinct point evaluated (the replayed ones first), with the recorded values.
  std::vector<Evaluation> log;
};

/// Each island (one per thread) evolves its own population, seeded from `seed` and its index;
/// they migrate only at the generations Options::migrate_every names, all at once, so the same
/// seed and number of islands give the same result (with any number of processes). Polls the
/// interrupt flag (interrupt.hpp) between evaluations and generations: on Ctrl-C or SIGTERM it
/// stops, hands what was finished to Hooks::checkpoint and throws Interrupted. Throws
/// std::invalid_argument for options the algorithm cannot run with, in ridelab's terms.
Optimum optimise(const Problem& p, const Options& o, const Hooks& hooks);
inline Optimum optimise(const Problem& p, const Options& o,
                        const std::function<void(const Progress&)>& progress = {}) {
  Hooks h;
  h.progress = progress;
  return optimise(p, o, h);
}

}  // namespace ridelab::tune
