#pragma once
// A tune over the ranks of an MPI job (docs/scaling.md): every rank evolves its own islands on
// its threads; after the first populations and after each generation the ranks exchange their
// islands' populations and the points they evaluated (one allgather), so that each holds the
// whole run: rank 0 writes the checkpoint and the results, the migration along the ring of all
// islands (--migrate-every) reads the neighbour's population. The run is the one a single
// process with as many islands makes, bit for bit (tune/optimise.hpp, Peers).
#include <string>
#include <utility>

#include "ridelab/cluster/world.hpp"
#include "ridelab/tune/optimise.hpp"
#include "ridelab/tune/session.hpp"
#include "ridelab/tune/spec.hpp"

namespace ridelab::cluster {

/// The world's ranks as optimise()'s peers, with `identity` (tune::identity_text) to agree on.
/// Counts the bytes each rank sent in `bytes_sent` when given.
tune::Peers tune_peers(World& world, const std::string& identity,
                       std::size_t* bytes_sent = nullptr);

/// One collective step before the tune starts: each rank says whether it is ready ("") or why
/// not (bad input, rank 0's output folder refused). Returns the first rank that is not and its
/// text, or {-1, ""}. Throws std::runtime_error when the exchange fails.
std::pair<int, std::string> tune_ready(World& world, const std::string& error);

/// The ranks' agreement to start (tune_ready) as a tune::Session's gate.
class TuneStartGate : public tune::StartGate {
 public:
  explicit TuneStartGate(World& world) : world_(world) {}

 protected:
  std::pair<int, std::string> exchange(const std::string& why) override {
    return tune_ready(world_, why);
  }

 private:
  World& world_;
};

/// A rank > 0 of a distributed tune: the same validation and runs as rank 0, its islands in the
/// exchange, and nothing written or printed (rank 0 writes and reports for all). Rethrows what
/// stops it (tune::StartRefused when another rank could not start, tune::PeerFailure when one
/// failed later, Interrupted), having told the others when it could not start itself.
void run_tune_rank(const tune::TuneSpec& spec, World& world);

}  // namespace ridelab::cluster
