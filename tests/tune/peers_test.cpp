// A tune shared between processes (tune/optimise.hpp, Peers), with the processes played by
// threads of this test exchanging through memory: the same islands give the single process's
// run bit for bit, with or without migration; a failure or an interrupt in one process stops
// all of them. (Suite OptimisePeers: `make tsan` leaves it out, as it does the other tests that
// optimise twice in one process, see the Makefile.)
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "ridelab/interrupt.hpp"
#include "ridelab/tune/optimise.hpp"

namespace ridelab::tune {
namespace {

// An allgather between the threads playing the processes.
class Board {
 public:
  explicit Board(int n) : n_(n), slots_(static_cast<std::size_t>(n)) {}
  std::vector<std::string> exchange(int rank, const std::string& mine) {
    std::unique_lock<std::mutex> lock(m_);
    const std::uint64_t round = round_;
    slots_[static_cast<std::size_t>(rank)] = mine;
    if (++arrived_ == n_) {
      result_ = slots_;
      arrived_ = 0;
      ++round_;
      cv_.notify_all();
      return result_;
    }
    cv_.wait(lock, [&] { return round_ != round; });
    return result_;  // the next round cannot end before this thread joins it
  }

 private:
  int n_, arrived_ = 0;
  std::uint64_t round_ = 0;
  std::vector<std::string> slots_, result_;
  std::mutex m_;
  std::condition_variable cv_;
};

// Process `rank` of `size`, exchanging through `board`.
Peers on_board(Board& board, int rank, int size, std::string identity = "same") {
  Peers p;
  p.rank = rank;
  p.size = size;
  p.identity = std::move(identity);
  p.allgather = [&board, rank](const std::string& mine) { return board.exchange(rank, mine); };
  return p;
}

Problem rastrigin(std::size_t objectives) {
  Problem p;
  p.lo = {-5, -5, -5};
  p.hi = {5, 5, 5};
  p.objectives = objectives;
  p.recorded = 1;
  p.fitness = [objectives](const std::vector<double>& x) {
    double f = 30;
    for (double v : x)
      f += v * v - 10 * std::cos(6.283185307179586 * v);
    std::vector<double> out = {f};
    if (objectives > 1) out.push_back((x[0] - 2) * (x[0] - 2) + x[1] * x[1]);
    out.push_back(x[0] + x[1]);  // recorded
    return out;
  };
  return p;
}

struct Outcome {
  Optimum result;
  std::string error;
};

// `processes` threads, each optimising its share of the islands.
std::vector<Outcome> run_shared(const Problem& p, Options o, int processes,
                                const std::vector<std::string>& identities = {}) {
  o.processes = static_cast<std::size_t>(processes);
  Board board(processes);
  std::vector<Outcome> out(static_cast<std::size_t>(processes));
  std::vector<std::thread> threads;
  for (int r = 0; r < processes; ++r)
    threads.emplace_back([&, r] {
      const Peers peers =
          on_board(board, r, processes,
                   identities.empty() ? "same" : identities[static_cast<std::size_t>(r)]);
      Hooks h;
      h.peers = &peers;
      try {
        out[static_cast<std::size_t>(r)].result = optimise(p, o, h);
      } catch (const std::exception& e) {
        out[static_cast<std::size_t>(r)].error = e.what();
      }
    });
  for (auto& t : threads)
    t.join();
  return out;
}

std::vector<std::pair<std::vector<double>, std::vector<double>>> points(const Optimum& r) {
  std::vector<std::pair<std::vector<double>, std::vector<double>>> v;
  for (const auto& e : r.log)
    v.emplace_back(e.x, e.f);
  std::sort(v.begin(), v.end());
  return v;
}

void expect_same(const Optimum& a, const Optimum& b, const std::string& what) {
  EXPECT_EQ(a.x, b.x) << what;
  EXPECT_EQ(a.f, b.f) << what;
  ASSERT_EQ(a.history.size(), b.history.size()) << what;
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].best, b.history[i].best) << what << " generation " << i + 1;
    EXPECT_EQ(a.history[i].mean, b.history[i].mean) << what << " generation " << i + 1;
  }
  EXPECT_EQ(points(a), points(b)) << what;
  EXPECT_EQ(a.pareto, b.pareto) << what;
  EXPECT_EQ(a.islands, b.islands) << what;
}

// Every algorithm, with and without migration: 4 islands in one process, on 2 processes of 2
// and on 4 of 1 end in the same place, bit for bit; every process holds the whole result.
TEST(OptimisePeers, SharedIslandsGiveTheSingleProcessRun) {
  for (Algorithm a :
       {Algorithm::ga, Algorithm::pso, Algorithm::cmaes, Algorithm::de, Algorithm::nsga2}) {
    for (unsigned migrate : {0u, 2u}) {
      const std::string what = to_string(a) + ", migrating every " + std::to_string(migrate);
      const Problem p = rastrigin(a == Algorithm::nsga2 ? 2 : 1);
      Options o;
      o.algorithm = a;
      o.generations = 7;
      o.population = 8;
      o.seed = 5;
      o.threads = 4;
      o.migrate_every = migrate;
      const Optimum one = optimise(p, o);
      EXPECT_EQ(one.islands, 4u);
      for (int processes : {2, 4}) {
        o.threads = 4 / static_cast<std::size_t>(processes);
        const auto shared = run_shared(p, o, processes);
        for (int r = 0; r < processes; ++r) {
          ASSERT_EQ(shared[static_cast<std::size_t>(r)].error, "") << what;
          expect_same(one, shared[static_cast<std::size_t>(r)].result,
                      what + ", rank " + std::to_string(r) + " of " + std::to_string(processes));
        }
      }
    }
  }
}

// Migration changes the run (the best of each island reaches the next), and the result stays a
// function of the seed.
TEST(OptimisePeers, MigrationMovesTheBestAlongTheRing) {
  const Problem p = rastrigin(1);
  Options o;
  o.algorithm = Algorithm::ga;
  o.generations = 12;
  o.population = 8;
  o.seed = 9;
  o.threads = 3;
  const Optimum alone = optimise(p, o);
  o.migrate_every = 1;
  const Optimum ring = optimise(p, o), again = optimise(p, o);
  expect_same(ring, again, "the same migrating run twice");
  bool differs = false;
  for (std::size_t i = 0; i < ring.history.size(); ++i)
    differs = differs || ring.history[i].mean != alone.history[i].mean;
  EXPECT_TRUE(differs) << "migration did not change any generation's mean";
}

// A failure in one process (here its fitness throws at a point) stops every process: the failed
// one with its own error, the others naming it.
TEST(OptimisePeers, AFailureInOneProcessStopsThemAll) {
  Problem p = rastrigin(1);
  const auto inner = p.fitness;
  Options o;
  o.algorithm = Algorithm::pso;
  o.generations = 6;
  o.population = 6;
  o.seed = 2;
  o.threads = 1;
  o.processes = 2;
  Board board(2);
  std::vector<std::string> errors(2);
  std::vector<std::thread> threads;
  for (int r = 0; r < 2; ++r)
    threads.emplace_back([&, r] {
      Problem mine = p;
      std::atomic<int> calls{0};
      if (r == 1)
        mine.fitness = [&, inner](const std::vector<double>& x) {
          if (++calls == 20) throw std::logic_error("the model broke");
          return inner(x);
        };
      const Peers peers = on_board(board, r, 2);
      Hooks h;
      h.peers = &peers;
      try {
        (void)optimise(mine, o, h);
      } catch (const PeerFailure& e) {
        errors[static_cast<std::size_t>(r)] = std::string("peer: ") + e.what();
      } catch (const std::exception& e) {
        errors[static_cast<std::size_t>(r)] = e.what();
      }
    });
  for (auto& t : threads)
    t.join();
  EXPECT_EQ(errors[1], "the model broke");
  EXPECT_EQ(errors[0], "peer: rank 1 failed: the model broke");
}

// Processes that disagree (another identity: other inputs; other --threads) are refused before
// any run, every process giving the same reason.
TEST(OptimisePeers, ProcessesThatDisagreeAreRefused) {
  const Problem p = rastrigin(1);
  Options o;
  o.algorithm = Algorithm::de;
  o.generations = 2;
  o.population = 6;
  o.threads = 1;
  const auto out = run_shared(p, o, 3, {"a", "a", "b"});
  for (const auto& r : out)
    EXPECT_NE(r.error.find("rank 2 does not read the inputs rank 0 reads"), std::string::npos)
        << r.error;
  // a peer count that is not the options' is a programming error
  Peers peers;
  peers.size = 2;
  peers.allgather = [](const std::string& m) { return std::vector<std::string>{m, m}; };
  Hooks h;
  h.peers = &peers;
  EXPECT_THROW((void)optimise(p, o, h), std::logic_error);
}

// An interrupt (Ctrl-C reaches every process of a job; here the flag is the test's, shared)
// after a generation: every process stops with Interrupted once the generation is kept, and
// rank 0's checkpoint holds the points of both processes.
TEST(OptimisePeers, AnInterruptStopsEveryProcessWithTheCheckpointSaved) {
  const Problem p = rastrigin(1);
  Options o;
  o.algorithm = Algorithm::pso;
  o.generations = 50;
  o.population = 6;
  o.seed = 4;
  o.threads = 1;
  o.processes = 2;
  Board board(2);
  std::vector<int> signals(2, 0);
  Checkpoint saved;
  std::vector<std::thread> threads;
  for (int r = 0; r < 2; ++r)
    threads.emplace_back([&, r] {
      const Peers peers = on_board(board, r, 2);
      Hooks h;
      h.peers = &peers;
      if (r == 0) h.checkpoint = [&](const Checkpoint& c) { saved = c; };
      if (r == 1)
        h.progress = [](const Progress& pr) {
          if (pr.generation == 3) request_interrupt(SIGTERM);
        };
      try {
        (void)optimise(p, o, h);
      } catch (const Interrupted& e) {
        signals[static_cast<std::size_t>(r)] = e.signal();
      }
    });
  for (auto& t : threads)
    t.join();
  clear_interrupt();
  EXPECT_EQ(signals[0], SIGTERM);
  EXPECT_EQ(signals[1], SIGTERM);
  EXPECT_EQ(saved.generations_done, 3u);
  EXPECT_EQ(saved.history.size(), 3u);
  // both processes' first populations and three generations are in rank 0's log (pso moves
  // every particle: each evaluation is a new point), and what a process finished of the fourth
  // before it saw the interrupt (the flag is this test's, raised by rank 1 after its third)
  EXPECT_GE(saved.evaluations.size(), 2u * 6u * 4u);
  EXPECT_LE(saved.evaluations.size(), 2u * 6u * 5u);
  for (const auto& e : saved.evaluations)
    EXPECT_LE(e.generation, 4u);
}

}  // namespace
}  // namespace ridelab::tune
