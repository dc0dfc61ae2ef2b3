#include "ridelab/cluster/world.hpp"

#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#ifdef RIDELAB_HAVE_MPI
#include <mpi.h>
#endif

namespace ridelab::cluster {
namespace {
World* g_world = nullptr;

int env_size(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : 0;
}
}  // namespace

std::string mpi_library() {
#ifdef RIDELAB_HAVE_MPI
  char buf[MPI_MAX_LIBRARY_VERSION_STRING];
  int len = 0;
  MPI_Get_library_version(buf, &len);
  std::string s(buf, static_cast<std::size_t>(len));
  const auto nl = s.find_first_of("\r\n");
  if (nl != std::string::npos) s.resize(nl);
  while (!s.empty() && (s.back() == ' ' || s.back() == ','))
    s.pop_back();
  return s;
#else
  return "";
#endif
}

bool launched_as_ranks() {
  return env_size("OMPI_COMM_WORLD_SIZE") > 1 || env_size("PMI_SIZE") > 1 ||
         env_size("PMIX_SIZE") > 1 || env_size("SLURM_STEP_NUM_TASKS") > 1;
}

std::string launcher_prefix() {
  const World* world = World::current();
  if (!world || !world->distributed()) return "";
  if (std::getenv("OMPI_COMM_WORLD_SIZE"))
    return "mpirun -np " + std::to_string(world->size()) + " ";
  return std::getenv("SLURM_STEP_NUM_TASKS") ? "srun " : "";
}

World::World(int& argc, char**& argv) {
  g_world = this;
#ifdef RIDELAB_HAVE_MPI
  if (!launched_as_ranks()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  // errors are returned, not fatal: rank 0 keeps what it has when another rank is gone
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  (void)argc;
  (void)argv;
#endif
}

void World::release() {
#ifdef RIDELAB_HAVE_MPI
  if (!held_ || rank_ != 0 || !initialised_) return;
  held_ = false;
  for (int r = 1; r < size_; ++r)
    MPI_Send(nullptr, 0, MPI_BYTE, r, kTagStop, MPI_COMM_WORLD);
  // each answers with kTagBye (rows still on their way are dropped: nobody asked for them)
  std::vector<bool> bye(static_cast<std::size_t>(size_), false);
  int left = size_ - 1;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (left > 0 && std::chrono::steady_clock::now() < until) {
    int flag = 0;
    MPI_Status st;
    if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS) break;
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int bytes = 0;
    MPI_Get_count(&st, MPI_BYTE, &bytes);
    std::vector<char> sink(static_cast<std::size_t>(bytes) + 1);
    MPI_Recv(sink.data(), bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kTagBye && !bye[static_cast<std::size_t>(st.MPI_SOURCE)]) {
      bye[static_cast<std::size_t>(st.MPI_SOURCE)] = true;
      --left;
    }
  }
#endif
}

World::~World() {
#ifdef RIDELAB_HAVE_MPI
  if (initialised_ && !abandoned_) {
    release();
    MPI_Finalize();
  }
#endif
  g_world = nullptr;
}

World* World::current() noexcept {
  return g_world;
}

}  // namespace ridelab::cluster
