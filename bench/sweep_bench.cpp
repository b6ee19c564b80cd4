// Speed of the design sweep (issue 7, section 4: a sweep of 100 x 100 designs, thrust x regulated
// pressure on the default scenario, within 1 s on 2 threads).
//
// Figures (CPU and wall time on this 2-core machine, the other core often busy with builds):
//   before (commit ef625e7, each point re-read its TOML with --set): 6.5 s on 2 threads as the
//     issue measured it on a quiet machine; 3.9 s wall here under load (the command, 10^4 points).
//   after (typed points: the scenario copied and the varied keys set through the schema, no TOML;
//     sweep columns from the sizing field table instead of a JSON object per point):
//     BM_Sweep100x100/threads:2 below; the whole `coldgas sweep ... -o sweep.csv` process took
//     0.99 s wall, 0.94 s CPU for 10^4 points under load.
// Per point the sweep now costs one sizing (bench_sizing: BM_SizeDefault) and a Scenario copy.

#include <benchmark/benchmark.h>

#include <string>

#include "studies/sweep.hpp"
#include "scenario/scenario.hpp"
#include "io/sweep_file.hpp"

namespace coldgas {
namespace {

const Scenario& DefaultScenario() {
  static const Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml");
  return scenario;
}

void BM_Sweep100x100(benchmark::State& state) {
  const std::vector<SweepAxis> axes = {ParseSweepAxis("design.thrust_N=0.4:2.0:100"),
                                       ParseSweepAxis("design.stagnation_pressure_Pa=2e5:8e5:100")};
  SweepOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const Sweep sweep = SweepDesigns(DefaultScenario(), axes, options);
    benchmark::DoNotOptimize(sweep.points.data());
  }
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_Sweep100x100)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The columns of the sweep file for the same grid: what writing adds before HDF5 or CSV.
void BM_SweepColumns100x100(benchmark::State& state) {
  const Sweep sweep = SweepDesigns(DefaultScenario(),
                                   {ParseSweepAxis("design.thrust_N=0.4:2.0:100"),
                                    ParseSweepAxis("design.stagnation_pressure_Pa=2e5:8e5:100")},
                                   {});
  for (auto _ : state) benchmark::DoNotOptimize(SweepColumns(sweep));
}
BENCHMARK(BM_SweepColumns100x100)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace coldgas

BENCHMARK_MAIN();
