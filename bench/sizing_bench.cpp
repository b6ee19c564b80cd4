// Speed of the analytic sizing: one chapter-4 solve of the report's selected design (Table 4.2
// case 4, both optimisations on), and of a three-variable case without the exit-Mach search.
// The sweep's cost per grid point is essentially BM_SizeDefault.

#include <benchmark/benchmark.h>

#include "models/sizing.hpp"

namespace coldgas {
namespace {

SystemParams ReportCase8() {
  SystemParams s;  // the chapter-5 inputs are the defaults
  s.model = ModelOptionsFor(EquationSet::kReportProgram);
  s.design.thrust_N = 0.8;
  s.design.stagnation_pressure_Pa = 3e5;
  return s;
}

void BM_SizeDefault(benchmark::State& state) {
  const SystemParams s = ReportCase8();
  for (auto _ : state) benchmark::DoNotOptimize(SizeDesign(s));
}
BENCHMARK(BM_SizeDefault)->Unit(benchmark::kMicrosecond);

void BM_SizeThreeGiven(benchmark::State& state) {
  SystemParams s = ReportCase8();
  s.design.throat_diameter_m = SizeDesign(s).throat_diameter_m;  // Table 4.2 case 7: eq. 4.2 solved for M_s
  for (auto _ : state) benchmark::DoNotOptimize(SizeDesign(s));
}
BENCHMARK(BM_SizeThreeGiven)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace coldgas

BENCHMARK_MAIN();
