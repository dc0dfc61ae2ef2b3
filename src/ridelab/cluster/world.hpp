#pragma once
// Past one machine (docs/scaling.md): ridelab as the ranks of an MPI job, started by the
// cluster's own launcher (mpirun, srun). The same binary runs without one: MPI is initialised
// only when a launcher started this process as one of several ranks, and a build without MPI
// (no libopenmpi-dev) runs the single-process path and says so in `ridelab --version`.
#include <string>

namespace ridelab::cluster {

/// The MPI library this binary was built with ("Open MPI v4.1.4, ..."), or "" without one.
std::string mpi_library();
/// A launcher started this process as one rank of several (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
/// PMIX_SIZE above 1, or SLURM_STEP_NUM_TASKS: a step of srun).
bool launched_as_ranks();
/// The launcher a printed command to continue a run starts with: "mpirun -np N " under
/// OpenMPI's mpirun, "srun " in a step of srun, "" in one process.
std::string launcher_prefix();

/// The job: MPI initialised (MPI_THREAD_FUNNELED: only the main thread calls MPI) when built with
/// it and launched as ranks; otherwise a world of one. One per process, for its lifetime.
class World {
 public:
  World(int& argc, char**& argv);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  bool distributed() const noexcept { return size_ > 1; }
  /// A launcher said this is one task of several, but MPI sees a world of one (srun without
  /// --mpi=pmix, or a build without MPI): every task would run the whole command.
  bool ranks_unseen() const noexcept { return size_ == 1 && launched_as_ranks(); }
  /// The process's world, or nullptr before it is made.
  static World* current() noexcept;
  /// Rank 0 of a command whose other ranks wait for work (sweep): until release(), the
  /// destructor tells them to stop, so that no rank waits for a rank 0 that has returned.
  void hold_others() noexcept { held_ = true; }
  /// Sends kTagStop to every other rank still held and waits (at most 2 s) for each one's
  /// kTagBye; `stopped[r]` marks ranks already told.
  void release();
  /// The other ranks were released by whoever held them (each said kTagBye).
  void let_go() noexcept { held_ = false; }
  /// A collective step was given up (a rank is gone and the launcher is ending the job): the
  /// destructor does not finalise MPI, which would wait for the ranks that are gone.
  void abandon() noexcept { abandoned_ = true; }

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false, held_ = false, abandoned_ = false;
};

// The messages between rank 0 and the others (cluster/sweep_ranks.cpp).
inline constexpr int kTagReady = 1;  ///< a rank wants work
inline constexpr int kTagWork = 2;   ///< rank 0 -> a rank: case indices (uint64)
inline constexpr int kTagStop = 3;   ///< rank 0 -> a rank: no more work
inline constexpr int kTagRows = 4;   ///< a rank -> rank 0: one case's rows
inline constexpr int kTagBye = 5;    ///< a rank -> rank 0: stopped, after kTagStop
inline constexpr int kTagFinal = 6;  ///< rank 0 -> a rank waiting for a round: none will come
inline constexpr int kTagRound = 7;  ///< rank 0 -> a rank waiting for a round: it starts
inline constexpr int kTagError = 8;  ///< a rank -> rank 0: it failed (the text says why)

}  // namespace ridelab::cluster
