#include "ridelab/cluster/tune_ranks.hpp"

#include <chrono>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ridelab/interrupt.hpp"

#ifdef RIDELAB_HAVE_MPI
#include <mpi.h>
#endif

namespace ridelab::cluster {
namespace {

#ifdef RIDELAB_HAVE_MPI
void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw std::runtime_error(std::string("the ranks could not exchange ") + what + " (" +
                           std::string(text, static_cast<std::size_t>(len)) + "): a rank is gone");
}

// Waits for a collective step, polling the interrupt flag: after Ctrl-C or SIGTERM every rank
// comes to the step within a run's time (optimise() stops starting runs), so a step still
// unfinished kGraceS later waits for a rank that is gone (the launcher ends the job): it is
// given up with Interrupted, the checkpoint of the step before kept. OpenMPI's mpirun follows
// its SIGTERM with SIGKILL a second later (odls_base_sigkill_timeout): the grace is a quarter of
// that, so that rank 0 can still say what it kept on a loaded machine. Giving up on a rank that
// was only slow costs the step being exchanged, never the checkpoint.
constexpr double kGraceS = 0.25;
void wait(World& world, MPI_Request& req, const char* what) {
  std::chrono::steady_clock::time_point since{};
  for (;;) {
    int done = 0;
    check(MPI_Test(&req, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    if (const int sig = interrupt_signal()) {
      const auto now = std::chrono::steady_clock::now();
      if (since == std::chrono::steady_clock::time_point{}) since = now;
      if (std::chrono::duration<double>(now - since).count() > kGraceS) {
        world.abandon();
        throw Interrupted(sig);
      }
    }
    // a rank waiting here leaves the cores to the ranks still running (3 ranks on 2 cores)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}
#endif

std::vector<std::string> allgather(World& world, const std::string& mine) {
  if (!world.distributed()) return {mine};
#ifdef RIDELAB_HAVE_MPI
  const auto n = static_cast<std::size_t>(world.size());
  if (mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("a rank's state is over 2 GiB: fewer islands or a smaller population");
  int size = static_cast<int>(mine.size());
  std::vector<int> sizes(n), offsets(n);
  MPI_Request req;
  check(MPI_Iallgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD, &req), "sizes");
  wait(world, req, "sizes");
  std::size_t total = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (total + static_cast<std::size_t>(sizes[r]) >
        static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::runtime_error("the ranks' state is over 2 GiB: fewer islands or ranks");
    offsets[r] = static_cast<int>(total);
    total += static_cast<std::size_t>(sizes[r]);
  }
  std::string all(total, '\0');
  check(MPI_Iallgatherv(mine.data(), size, MPI_BYTE, all.data(), sizes.data(), offsets.data(),
                        MPI_BYTE, MPI_COMM_WORLD, &req),
        "their islands");
  wait(world, req, "their islands");
  std::vector<std::string> out(n);
  for (std::size_t r = 0; r < n; ++r)
    out[r] = all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(sizes[r]));
  return out;
#else
  throw std::logic_error("a distributed world without MPI");
#endif
}

}  // namespace

tune::Peers tune_peers(World& world, const std::string& identity, std::size_t* bytes_sent) {
  tune::Peers p;
  p.rank = world.rank();
  p.size = world.size();
  p.identity = identity;
  p.allgather = [&world, bytes_sent](const std::string& mine) {
    if (bytes_sent) *bytes_sent += mine.size();
    return allgather(world, mine);
  };
  return p;
}

std::pair<int, std::string> tune_ready(World& world, const std::string& error) {
  const std::vector<std::string> all = allgather(world, error.empty() ? "" : "!" + error);
  for (std::size_t r = 0; r < all.size(); ++r)
    if (!all[r].empty()) return {static_cast<int>(r), all[r].substr(1)};
  return {-1, ""};
}

void run_tune_rank(const tune::TuneSpec& spec, World& world) {
  TuneStartGate gate(world);
  const tune::Peers peers = tune_peers(world, tune::identity_text(spec));
  tune::TuneHooks hooks;
  hooks.peers = &peers;
  hooks.started = [&gate] { gate.start(); };
  try {
    (void)tune::run_tune(spec, hooks);
  } catch (const std::exception& e) {
    // before the start, the others wait to learn why this rank will not (rank 0 says it); after
    // it, optimise's own exchange told them
    if (!gate.told()) gate.refuse(e.what());
    throw;
  }
}

}  // namespace ridelab::cluster
