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

namespace ridelab::cluster {

/// The world's ranks as optimise()'s peers, with `identity` (tune::identity_text) to agree on.
/// Counts the bytes each rank sent in `bytes_sent` when given.
tune::Peers tune_peers(World& world, const std::string& identity,
                       std::size_t* bytes_sent = nullptr);

/// One collective step before the tune starts: each rank says whether it is ready ("") or why
/// not (bad input, rank 0's output folder refused). Returns the first rank that is not and its
/// text, or {-1, ""}. Throws std::runtime_error when the exchange fails.
std::pair<int, std::string> tune_ready(World& world, const std::string& error);

}  // namespace ridelab::cluster
