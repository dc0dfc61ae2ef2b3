// The sweep's dispatcher alone (cluster/sweep_ranks.hpp): rank 0 handing out 20 000 cases of zero
// cost to the other ranks and receiving each case's rows, as large as a real case's (3 controllers,
// 52 metrics), in case order. What it bounds: the cases per second rank 0 can serve, whatever the
// simulations cost. Run under mpirun (one rank alone has nobody to hand out to):
//   mpirun -np 3 --oversubscribe build/ridelab-bench-mpi
// Compare the batch sizes with each other (batch 1 is the peer), not the absolute times: the ranks
// share this machine's cores with rank 0.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <vector>

#include "ridelab/cluster/sweep_ranks.hpp"
#include "ridelab/cluster/world.hpp"
#include "ridelab/sweep/sweep.hpp"

namespace {

using namespace ridelab;

constexpr std::size_t kCases = 20000;
cluster::World* g_world = nullptr;

// A rank's batch: each case's rows at once.
sweep::Stats zero_cost(const std::vector<std::size_t>& cases, const sweep::Sink& sink,
                       const sweep::ProgressFn&) {
  const std::size_t metrics = sweep::metric_names(scenario::Scenario{}).size();
  for (std::size_t c : cases) {
    std::vector<sweep::Row> rows;
    for (const char* name : {"passive", "fuzzy", "pid"})
      rows.push_back({c, name, "ok", std::vector<double>(metrics, 0.5)});
    sink(c, std::move(rows));
  }
  sweep::Stats st;
  st.cases_run = cases.size();
  return st;
}

void BM_DispatchZeroCostCases(benchmark::State& state) {
  const auto batch = static_cast<std::size_t>(state.range(0));
  std::size_t received = 0;
  cluster::Traffic t;
  for (auto _ : state) {
    received = 0;
    cluster::start_round(*g_world);
    const sweep::Stats st = cluster::run_on_ranks(
        *g_world, kCases, {}, batch,
        [&](std::size_t, std::vector<sweep::Row>&& rows) { received += rows.size(); }, {}, &t);
    benchmark::DoNotOptimize(st);
  }
  if (received != 3 * kCases) state.SkipWithError("rows lost");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kCases));
  state.counters["messages_per_case"] = static_cast<double>(t.messages) / kCases;
  state.counters["bytes_per_case"] = static_cast<double>(t.bytes) / kCases;
  state.counters["worker_ranks"] = g_world->size() - 1;
}
BENCHMARK(BM_DispatchZeroCostCases)
    ->ArgName("batch")
    ->Arg(1)
    ->Arg(16)
    ->Arg(256)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cluster::World world(argc, argv);
  g_world = &world;
  if (world.rank() > 0) {  // serve every round until rank 0 says there are no more
    while (cluster::wait_for_round(world))
      cluster::serve(world, zero_cost);
    return 0;
  }
  if (!world.distributed()) {
    std::fprintf(stderr, "ridelab-bench-mpi: run it under mpirun -np 2 or more\n");
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  cluster::send_final(world);
  return 0;
}
