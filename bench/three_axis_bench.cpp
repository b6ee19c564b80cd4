// Speed of the replay in three axes (simulation.attitude = "three_axis", issue 10) against the
// single-axis replay: the default mission, couples layout, open loop. The goal of the issue:
// three_axis within 3x the single-axis time. Run: bench_three_axis; the ratio of the two medians
// is printed at the end. Compare CPU time (the machine may be shared: repeat, take medians).
//
// Measured (2-core build machine, shared with three other builds; CPU time, medians of 5,
// --benchmark_repetitions=5):
//   single_axis                               2.69 ms  (3 steps, 24 RHS a correction)
//   three_axis, default tensor (I_s on the diagonal)  3.66 ms = 1.36x  (the same 3 steps: phi and
//                                             omega stay on z and are polynomials in t)
//   three_axis, full tensor (products of inertia)    11.9 ms = 4.4x  (10 steps, 90 RHS a
//                                             correction: the cross-axis motion is not a
//                                             polynomial, the first step of a whole jet is refused)
// The goal (default mission, couples, within 3x) is met; the full tensor is outside it, by its
// steps, not by the cost of a step (1.2 us against 0.9 us a step).
// After issue 15's second session (single axis 21 RHS a correction) and the unrolled 8-element
// linear combination (sim/ode_integrator.cpp), quiet machine, medians of 5: single_axis 1.95 ms,
// three_axis 2.71 ms = 1.39x, full tensor 10.1 ms = 5.2x. (Before the 8-element kernel, the same
// day: 2.00 / 3.54 ms = 1.77x; the machine's timing moves by up to 40 % between runs.)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace coldgas;

#ifdef COLDGAS_SOURCE_DIR
std::string DefaultScenario() { return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml"; }
#else
std::string DefaultScenario() { return "scenarios/default.toml"; }
#endif

/// Reads every row (so nothing is optimised away) and keeps nothing.
class Checksum final : public sim::MissionRecorder {
 public:
  void OnCorrection(const sim::CorrectionRecord& row) override {
    sum += row.end.pressure_Pa + row.end.gas_mass_kg + row.achieved_angle_rad + row.cross_axis_error_rad;
  }
  double sum = 0.0;
};

void Replay(benchmark::State& state, const std::vector<std::string>& overrides) {
  const Scenario scenario = LoadScenario(DefaultScenario(), overrides);
  const SizingResult design = SizeDesign(scenario);
  sim::MissionResult result;
  for (auto _ : state) {
    Checksum sink;
    result = sim::ReplayMission(scenario, scenario.simulation, design, sink);
    benchmark::DoNotOptimize(sink.sum);
  }
  state.counters["steps_per_correction"] = static_cast<double>(result.counters.steps) / result.corrections_simulated;
  state.counters["rhs_per_correction"] =
      static_cast<double>(result.counters.rhs_evaluations) / result.corrections_simulated;
}

void BM_DefaultMissionSingleAxis(benchmark::State& state) { Replay(state, {}); }
BENCHMARK(BM_DefaultMissionSingleAxis)->Unit(benchmark::kMillisecond);

void BM_DefaultMissionThreeAxis(benchmark::State& state) { Replay(state, {"simulation.attitude=three_axis"}); }
BENCHMARK(BM_DefaultMissionThreeAxis)->Unit(benchmark::kMillisecond);

// With products of inertia: the turn about z drags x and y along (the same steps a correction,
// the cross products of Euler's equations and the rotation vector's kinematics no longer vanish).
void BM_DefaultMissionThreeAxisFullTensor(benchmark::State& state) {
  Replay(state, {"simulation.attitude=three_axis", "satellite.inertia_tensor_kgm2=[[9.7, 0.2, 0.3], [0.2, 8, -0.1], [0.3, -0.1, 11]]"});
}
BENCHMARK(BM_DefaultMissionThreeAxisFullTensor)->Unit(benchmark::kMillisecond);

/// Prints three_axis / single_axis from the medians (or the means without repetitions).
class RatioReporter final : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const std::string name = run.benchmark_name();
      const bool aggregate = run.run_type == Run::RT_Aggregate;
      if (aggregate && run.aggregate_name != "median") continue;
      const double cpu = run.GetAdjustedCPUTime();
      if (name.find("SingleAxis") != std::string::npos) single_ = cpu;
      if (name.find("ThreeAxis") != std::string::npos && name.find("FullTensor") == std::string::npos) three_ = cpu;
      if (name.find("FullTensor") != std::string::npos) full_ = cpu;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (single_ > 0.0) {
      std::printf("three_axis / single_axis CPU time: %.2f (principal axes), %.2f (full tensor); goal <= 3\n",
                  three_ / single_, full_ / single_);
    }
  }

 private:
  double single_ = 0.0, three_ = 0.0, full_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
