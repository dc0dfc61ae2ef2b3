#include "ridelab/tune/optimise.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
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
#include <pagmo/bfe.hpp>
#include <pagmo/islands/thread_island.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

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
  std::vector<Evaluation> fresh;  // logged by this process since its last report to the others
  std::atomic<unsigned> generation{0};
  std::size_t evaluations = 0, replayed = 0, repeated = 0;
};

// A batch fitness evaluator on std::threads, each with its own copy of the problem made before it
// starts: what pagmo::thread_bfe does, but ordered in a way ThreadSanitizer sees (thread_bfe hands
// the problem to TBB's workers through queues inside uninstrumented libraries, and TSan reported
// the worker's first read of the problem's state as a race; tests/tsan.supp). The fitnesses are
// filled by index, so the result does not depend on the threads.
struct ThreadsBfe {
  pagmo::vector_double operator()(const pagmo::problem& prob,
                                  const pagmo::vector_double& dvs) const {
    const std::size_t nx = prob.get_nx(), nf = prob.get_nf(), n = dvs.size() / nx;
    pagmo::vector_double out(n * nf);
    const std::size_t threads =
        std::min<std::size_t>(n, std::max(1u, std::thread::hardware_concurrency()));
    std::vector<pagmo::problem> copies(threads, prob);
    std::atomic<std::size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        try {
          for (std::size_t i; (i = next.fetch_add(1)) < n;) {
            const pagmo::vector_double x(dvs.begin() + static_cast<std::ptrdiff_t>(i * nx),
                                         dvs.begin() + static_cast<std::ptrdiff_t>((i + 1) * nx));
            const pagmo::vector_double f = copies[t].fitness(x);
            std::copy(f.begin(), f.end(), out.begin() + static_cast<std::ptrdiff_t>(i * nf));
          }
        } catch (...) {
          const std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          next = n;  // the others stop at their next point
        }
      });
    for (auto& th : pool)
      th.join();
    if (error) std::rethrow_exception(error);
    return out;
  }
  std::string get_name() const { return "ridelab's std::thread evaluator"; }
};

// The pagmo user-defined problem around a Problem, answering logged points from the log.
struct Udp {
  std::shared_ptr<Shared> s;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const std::string key = key_of(x);
    const Problem* p = nullptr;
    std::size_t nobj = 0;
    {
      // the problem read under the mutex, which optimise() took once its setup was done: that
      // setup is then ordered before this evaluation for ThreadSanitizer too, which cannot see
      // into the TBB and pagmo queues that order it
      const std::lock_guard<std::mutex> lock(s->mutex);
      p = s->p;
      nobj = p->objectives;
      if (const auto it = s->index.find(key); it != s->index.end()) {
        ++(it->second < s->replay_rows ? s->replayed : s->repeated);
        const auto& f = s->state.evaluations[it->second].f;
        return {f.begin(), f.begin() + static_cast<std::ptrdiff_t>(nobj)};
      }
    }
    throw_if_interrupted();  // no new work after Ctrl-C
    std::vector<double> f = p->fitness(x);
    if (f.size() != nobj + p->recorded)
      throw std::logic_error("the fitness gave " + std::to_string(f.size()) + " values, not " +
                             std::to_string(nobj + p->recorded));
    // a value computed while an interrupt was pending is not trusted: it is not logged
    throw_if_interrupted();
    pagmo::vector_double out(f.begin(), f.begin() + static_cast<std::ptrdiff_t>(nobj));
    const std::lock_guard<std::mutex> lock(s->mutex);
    ++s->evaluations;
    if (s->index.emplace(key, s->state.evaluations.size()).second) {  // else: a twin, same value
      s->state.evaluations.push_back({s->generation.load(), x, std::move(f)});
      s->fresh.push_back(s->state.evaluations.back());
    }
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
  const auto flag = [&](const char* name) { return spell(spelling, name); };
  if (generations < 1 || generations > kMaxGenerations)
    throw std::invalid_argument(flag("generations") + " must be 1 ... " +
                                std::to_string(kMaxGenerations));
  const unsigned min_pop = algorithm == Algorithm::de ? 5 : (algorithm == Algorithm::cmaes ? 5 : 2);
  if (population < min_pop)
    throw std::invalid_argument(flag("population") + " must be at least " +
                                std::to_string(min_pop) + " for " + to_string(algorithm));
  if (algorithm == Algorithm::nsga2 && (population < 8 || population % 4 != 0))
    throw std::invalid_argument(flag("population") +
                                " must be a multiple of 4, at least 8, for nsga2");
  if (population > kMaxPopulation)
    throw std::invalid_argument(flag("population") + " must be at most " +
                                std::to_string(kMaxPopulation) + " (individuals per island)");
  if (threads > static_cast<std::size_t>(kMaxThreads))
    throw std::invalid_argument(flag("threads") + " must be 0 ... " + std::to_string(kMaxThreads));
  if (migrate_every > kMaxGenerations)
    throw std::invalid_argument(flag("migrate_every") + " must be 0 (never) ... " +
                                std::to_string(kMaxGenerations));
  if (processes < 1 || processes > 1000000)
    throw std::invalid_argument("a tune runs on 1 ... 1000000 processes");
  const unsigned long long runs = (generations + 1ull) * population * total_islands();
  if (runs > kMaxRuns)
    throw std::invalid_argument(
        flag("generations") + " " + std::to_string(generations) +
        (" with " + flag("population") + " ") + std::to_string(population) + " on " +
        std::to_string(total_islands()) + " island" + (total_islands() == 1 ? "" : "s") +
        " is up to " + std::to_string(runs) + " runs; a tune is limited to " +
        std::to_string(kMaxRuns) +
        (" (every run is kept for " + flag("resume") +
         "): fewer generations, a smaller population or fewer " + flag("threads")));
}

namespace {

// The bytes processes exchange: fixed-width numbers, in this machine's byte order (the ranks of
// a job run the same binary).
struct Writer {
  std::string b;
  void u64(std::uint64_t v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void f64(double v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    b += s;
  }
  void values(const std::vector<double>& v) {
    for (double d : v)
      f64(d);
  }
};

struct Reader {
  const std::string& b;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (b.size() - at < n) throw std::runtime_error("a process sent a truncated message");
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v;
    std::memcpy(&v, b.data() + at, 8);
    at += 8;
    return v;
  }
  double f64() {
    need(8);
    double v;
    std::memcpy(&v, b.data() + at, 8);
    at += 8;
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    need(n);
    std::string s = b.substr(at, n);
    at += n;
    return s;
  }
  std::vector<double> values(std::size_t n) {
    need(n * 8);
    std::vector<double> v(n);
    if (n) std::memcpy(v.data(), b.data() + at, n * 8);
    at += n * 8;
    return v;
  }
};

void write_evaluation(Writer& w, const Evaluation& e) {
  w.u64(e.generation);
  w.values(e.x);
  w.values(e.f);
}

Evaluation read_evaluation(Reader& r, std::size_t nx, std::size_t nf) {
  Evaluation e;
  e.generation = static_cast<unsigned>(r.u64());
  e.x = r.values(nx);
  e.f = r.values(nf);
  return e;
}

using Individual = std::pair<pagmo::vector_double, pagmo::vector_double>;  // x, f
using Population = std::vector<Individual>;

// What one process reports after the first populations or a generation.
struct Report {
  bool failed = false;
  int signal = 0;  // the interrupt it received (0: none)
  std::string why;
  std::size_t evaluations = 0, replayed = 0, repeated = 0;  // so far, by this process
  std::vector<Evaluation> fresh;                            // logged since its last report
  std::vector<Population> islands;                          // its islands, when it did not fail
};

// The best individual of a population: the lowest first objective (the first of equals), or for
// several objectives pagmo's best by non-domination and crowding.
std::size_t best_of(const Population& pop, std::size_t nobj) {
  if (nobj > 1) {
    std::vector<pagmo::vector_double> f;
    for (const auto& ind : pop)
      f.push_back(ind.second);
    return static_cast<std::size_t>(pagmo::select_best_N_mo(f, 1).front());
  }
  std::size_t arg = 0;
  for (std::size_t k = 1; k < pop.size(); ++k)
    if (pop[k].second[0] < pop[arg].second[0]) arg = k;
  return arg;
}

// The slot of `pop` the immigrant replaces, or pop.size() when it is no better than any.
std::size_t replaced_by(const Population& pop, const Individual& immigrant, std::size_t nobj) {
  if (nobj > 1) {
    std::vector<pagmo::vector_double> f;
    for (const auto& ind : pop)
      f.push_back(ind.second);
    f.push_back(immigrant.second);
    const auto keep = pagmo::select_best_N_mo(f, pop.size());
    std::vector<bool> kept(f.size(), false);
    for (auto k : keep)
      kept[static_cast<std::size_t>(k)] = true;
    for (std::size_t k = 0; k < pop.size(); ++k)
      if (!kept[k]) return k;
    return pop.size();
  }
  std::size_t worst = 0;
  for (std::size_t k = 1; k < pop.size(); ++k)
    if (pop[k].second[0] >= pop[worst].second[0]) worst = k;
  return immigrant.second[0] < pop[worst].second[0] ? worst : pop.size();
}

}  // namespace

Optimum optimise(const Problem& p, const Options& o, const Hooks& hooks) {
  const auto flag = [&](const char* name) { return spell(o.spelling, name); };
  o.validate();
  if (p.lo.empty() || p.lo.size() != p.hi.size())
    throw std::invalid_argument("the problem needs at least one variable with bounds");
  if (p.objectives > 1 && o.algorithm != Algorithm::nsga2)
    throw std::invalid_argument(to_string(o.algorithm) +
                                " is single-objective; use nsga2 for several objectives");
  if (p.objectives < 2 && o.algorithm == Algorithm::nsga2)
    throw std::invalid_argument(("nsga2 needs at least two objectives (separated by ';' in " +
                                 flag("objective") + ", or " + flag("objective") +
                                 " repeated); for one objective use ga, pso, cmaes or de"));
  // one process alone is a run of one peer, so that both take the same path
  Peers solo;
  solo.allgather = [](const std::string& mine) { return std::vector<std::string>{mine}; };
  const Peers& peers = hooks.peers ? *hooks.peers : solo;
  if (peers.size < 1 || peers.rank < 0 || peers.rank >= peers.size ||
      static_cast<std::size_t>(peers.size) != o.processes || !peers.allgather)
    throw std::logic_error("optimise: the peers do not match Options::processes");
  const std::size_t local = o.islands(), total = o.total_islands();
  const std::size_t first = static_cast<std::size_t>(peers.rank) * local;
  const std::size_t nx = p.lo.size(), nobj = p.objectives, nf = p.objectives + p.recorded;
  const auto t0 = std::chrono::steady_clock::now();
  auto shared = std::make_shared<Shared>();
  shared->p = &p;
  Checkpoint& state = shared->state;
  const auto log_row = [&](Evaluation e) {
    if (shared->index.emplace(key_of(e.x), state.evaluations.size()).second)
      state.evaluations.push_back(std::move(e));
  };
  {  // every process: the same identity and islands; rank 0's evaluations to replay, to all
    Writer w;
    w.str(peers.identity);
    w.u64(local);
    const bool replays = peers.rank == 0 && hooks.replay;
    w.u64(replays ? hooks.replay->size() : 0);
    if (replays)
      for (const Evaluation& e : *hooks.replay) {
        if (e.x.size() != nx || e.f.size() != nf)
          throw std::invalid_argument("the evaluations to replay do not fit the problem (" +
                                      std::to_string(e.x.size()) + " variables, " +
                                      std::to_string(e.f.size()) + " values)");
        write_evaluation(w, e);
      }
    const std::vector<std::string> all = peers.allgather(w.b);
    std::string id0;
    std::uint64_t islands0 = 0;
    for (int rank = 0; rank < peers.size; ++rank) {
      Reader rd{all[static_cast<std::size_t>(rank)]};
      const std::string id = rd.str();
      const std::uint64_t islands = rd.u64();
      if (rank == 0) {
        id0 = id;
        islands0 = islands;
      }
      // every process names the first that differs from rank 0, in the same words
      if (islands != islands0)
        throw std::invalid_argument(
            "rank " + std::to_string(rank) + " would run " + std::to_string(islands) +
            " islands and rank 0 " + std::to_string(islands0) +
            (" (" + flag("threads") +
             " 0 is each machine's number of cores): give every rank the same " + flag("threads")));
      if (id != id0)
        throw std::invalid_argument(
            "rank " + std::to_string(rank) +
            " does not read the inputs rank 0 reads or was given other settings (another "
            "scenario, a .fis or road file that differs, or other options): every rank must run "
            "the same command on the same files");
      const std::uint64_t n = rd.u64();
      for (std::uint64_t k = 0; k < n; ++k)
        log_row(read_evaluation(rd, nx, nf));
    }
    shared->replay_rows = state.evaluations.size();
  }
  // After a failure of this process: pagmo's std::invalid_argument becomes a message about
  // ridelab's options; the rest goes up as it is.
  const auto rethrow = [&](std::exception_ptr e) {
    try {
      std::rethrow_exception(e);
    } catch (const std::invalid_argument& ia) {
      throw std::invalid_argument(
          flag("algorithm") + " " + to_string(o.algorithm) +
          (" cannot run with " + flag("population") + " ") + std::to_string(o.population) + " on " +
          std::to_string(nx) + " variable" + (nx == 1 ? "" : "s") + " and " + std::to_string(nobj) +
          " objective" + (nobj == 1 ? "" : "s") + ": " + pagmo_text(ia.what()));
    }
  };
  pagmo::archipelago archi;
  std::size_t evaluations = 0, replayed = 0, repeated = 0;  // of all processes
  // Every process reports (`error`: how its step failed); each merges the others' points into
  // its log and learns every island's population. A failure stops every process, each with its
  // own error or the first failed process's, or, when a process was interrupted (its runs
  // stopped), with Interrupted once the checkpoint holds everything finished. An interrupt
  // during a step that every process finished sets `stop`: the step is kept, then all stop.
  int stop = 0;  // an interrupt some process received during a step that finished
  const auto exchange = [&](std::exception_ptr error) {
    Report mine;
    mine.signal = interrupt_signal();
    Writer w;
    w.u64(error ? 1 : 0);
    w.u64(static_cast<std::uint64_t>(mine.signal));
    // the failure's text, for the other processes only (alone, or interrupted, it is not read:
    // an island thread may still hold the exception, and TSan cannot see libstdc++'s
    // exception_ptr counts synchronise them)
    std::string why;
    if (error && peers.size > 1 && !mine.signal) try {
        std::rethrow_exception(error);
      } catch (const std::exception& e) {
        why = e.what();
      } catch (...) {
        why = "an unknown error";
      }
    w.str(why);
    {
      const std::lock_guard<std::mutex> lock(shared->mutex);
      w.u64(shared->evaluations);
      w.u64(shared->replayed);
      w.u64(shared->repeated);
      w.u64(shared->fresh.size());
      for (const Evaluation& e : shared->fresh)
        write_evaluation(w, e);
      shared->fresh.clear();
    }
    w.u64(error ? 0 : local);
    if (!error)
      for (const auto& isl : archi) {
        const pagmo::population pop = isl.get_population();
        w.u64(pop.size());
        for (std::size_t k = 0; k < pop.size(); ++k) {
          w.values(pop.get_x()[k]);
          w.values(pop.get_f()[k]);
        }
      }
    const std::vector<std::string> all = peers.allgather(w.b);
    std::vector<Population> pops;
    int signal = 0, failed = -1;
    std::string failure;
    evaluations = replayed = repeated = 0;
    for (int rank = 0; rank < peers.size; ++rank) {
      Reader rd{all[static_cast<std::size_t>(rank)]};
      const bool bad = rd.u64() != 0;
      const int sig = static_cast<int>(rd.u64());
      const std::string text = rd.str();
      if (bad && failed < 0) {
        failed = rank;
        failure = text;
      }
      if (sig && (!signal || rank == peers.rank)) signal = sig;
      evaluations += rd.u64();
      replayed += rd.u64();
      repeated += rd.u64();
      const std::uint64_t n = rd.u64();
      for (std::uint64_t k = 0; k < n; ++k) {
        Evaluation e = read_evaluation(rd, nx, nf);
        if (rank != peers.rank) {
          const std::lock_guard<std::mutex> lock(shared->mutex);
          log_row(std::move(e));
        }
      }
      const std::uint64_t islands = rd.u64();
      for (std::uint64_t i = 0; i < islands; ++i) {
        Population pop(rd.u64());
        for (auto& ind : pop) {
          ind.first = rd.values(nx);
          ind.second = rd.values(nobj);
        }
        pops.push_back(std::move(pop));
      }
    }
    if (failed >= 0) {
      if (signal) {
        if (hooks.checkpoint) hooks.checkpoint(state);
        throw Interrupted(signal);
      }
      if (error) rethrow(error);
      throw PeerFailure("rank " + std::to_string(failed) + " failed: " + failure);
    }
    stop = signal;
    return pops;
  };
  std::exception_ptr error;
  try {
    {  // publish the setup to the threads that evaluate: each evaluation starts under this mutex
      const std::lock_guard<std::mutex> lock(shared->mutex);
    }
    const pagmo::problem prob(Udp{shared});
    const pagmo::bfe bfe{ThreadsBfe{}};
    for (std::size_t i = first; i < first + local; ++i) {
      const auto s = static_cast<unsigned>(o.seed * 7919u + 104729u * static_cast<unsigned>(i));
      // the first population is evaluated in parallel (ThreadsBfe fills it by index)
      pagmo::population pop(prob, bfe, o.population, s);
      archi.push_back(pagmo::thread_island{}, make_algorithm(o.algorithm, s + 1), std::move(pop));
    }
  } catch (...) {
    error = std::current_exception();
  }
  std::vector<Population> pops = exchange(error);
  if (stop) {
    if (hooks.checkpoint) hooks.checkpoint(state);
    throw Interrupted(stop);
  }
  Optimum r;
  r.islands = total;
  double best = std::numeric_limits<double>::infinity();
  for (unsigned g = 1; g <= o.generations; ++g) {
    shared->generation = g;
    archi.evolve(1);
    try {
      archi.wait_check();
    } catch (...) {
      error = std::current_exception();
    }
    pops = exchange(error);
    double sum = 0;
    std::size_t n = 0;
    for (const auto& pop : pops)
      for (const auto& ind : pop) {
        sum += ind.second[0];
        ++n;
        if (ind.second[0] < best) best = ind.second[0];
      }
    state.history.push_back({g, best, n ? sum / static_cast<double>(n) : 0.0});
    state.generations_done = g;
    // along the ring, all islands at once, from the populations every process now holds
    if (o.migrate_every && g % o.migrate_every == 0 && g < o.generations && total > 1) {
      std::size_t i = first;
      for (auto& isl : archi) {
        const Population& from = pops[(i + total - 1) % total];
        const Individual& immigrant = from[best_of(from, nobj)];
        const std::size_t slot = replaced_by(pops[i], immigrant, nobj);
        if (slot < pops[i].size()) {
          pagmo::population pop = isl.get_population();
          pop.set_xf(slot, immigrant.first, immigrant.second);
          isl.set_population(pop);
        }
        ++i;
      }
    }
    if (hooks.checkpoint) hooks.checkpoint(state);
    if (hooks.progress)
      hooks.progress(
          {g, o.generations, best,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    // the checkpoint holds generation g; alone, a process also stops for an interrupt that came
    // since the exchange (the others, if any, learn of it at the next one)
    if (!stop && peers.size == 1) stop = interrupt_signal();
    if (stop && g < o.generations) throw Interrupted(stop);
  }
  // the best individual by its first objective, over all islands; ties to the lowest island
  std::vector<pagmo::vector_double> all_x, all_f;
  for (const auto& pop : pops)
    for (const auto& ind : pop) {
      all_x.push_back(ind.first);
      all_f.push_back(ind.second);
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
  r.evaluations = evaluations;
  r.replayed = replayed;
  r.repeated = repeated;
  r.log = std::move(state.evaluations);
  return r;
}

}  // namespace ridelab::tune
