// Speed of the mission replay (sim/mission.*) against the closed-form recursion it reproduces
// (eq. 2.35-2.39), with the integrator's work per correction, and how both scale with the number
// of corrections, for each integrator of [simulation] integrator. Run: bench_mission
// [--benchmark_filter=...]; the ratio replay / closed form of the default mission is printed at
// the end. Compare CPU time (the machine may be shared) and the per-correction work counters.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <unistd.h>
#include <vector>

#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "sim/mission.hpp"
#include "tools/io/result_file.hpp"
#include "tools/io/scenario.hpp"
#include "tools/io/sizing_report.hpp"

namespace {

using namespace coldgas;

// bench/CMakeLists.txt may define COLDGAS_SOURCE_DIR; otherwise run from the checkout.
#ifdef COLDGAS_SOURCE_DIR
std::string DefaultScenario() { return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml"; }
#else
std::string DefaultScenario() { return "scenarios/default.toml"; }
#endif

struct Mission {
  Scenario scenario;
  SizingResult design;
};

/// The default mission, re-sized for `corrections` corrections over the same two years.
const Mission& SizedMission(int corrections) {
  static std::map<int, Mission> cache;
  auto it = cache.find(corrections);
  if (it == cache.end()) {
    Scenario scenario = LoadScenario(DefaultScenario(), {"mission.corrections=" + std::to_string(corrections)});
    SizingResult design = SizeDesign(scenario);
    it = cache.emplace(corrections, Mission{std::move(scenario), std::move(design)}).first;
  }
  return it->second;
}

/// A ledger that reads every row it is given (so nothing is optimised away) and keeps nothing.
class StreamingLedger final : public sim::MissionRecorder {
 public:
  void OnCorrection(const sim::CorrectionRecord& row) override {
    checksum += row.end.pressure_Pa + row.end.temperature_K + row.end.gas_mass_kg + row.achieved_angle_rad;
  }
  double checksum = 0.0;
};

double MaxResidentMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

void SetWorkCounters(benchmark::State& state, const sim::MissionResult& result, int corrections) {
  const double per = 1.0 / result.corrections_simulated;
  state.counters["steps_per_correction"] = static_cast<double>(result.counters.steps) * per;
  state.counters["rhs_per_correction"] = static_cast<double>(result.counters.rhs_evaluations) * per;
  state.counters["roots_per_correction"] = static_cast<double>(result.counters.root_evaluations) * per;
  state.counters["time_per_correction"] = benchmark::Counter(static_cast<double>(corrections),
                                                             benchmark::Counter::kIsIterationInvariantRate |
                                                                 benchmark::Counter::kInvert);
  state.counters["max_rss_MB"] = MaxResidentMegabytes();
}

void ReplayWith(benchmark::State& state, int corrections, IntegratorMethod method) {
  const Mission& mission = SizedMission(corrections);
  sim::MissionResult result;
  for (auto _ : state) {
    StreamingLedger ledger;
    result = sim::ReplayMission(mission.scenario, mission.scenario.simulation, mission.design, ledger, {method});
    benchmark::DoNotOptimize(ledger.checksum);
  }
  SetWorkCounters(state, result, corrections);
}

// The default mission: 1000 corrections, per-correction ledger streamed, with the scenario's
// integrator (the default, "arkode-erk"), then each [simulation] integrator for the method choice.
void BM_ReplayDefaultMission(benchmark::State& state) {
  ReplayWith(state, 1000, SizedMission(1000).scenario.simulation.integrator);
}
BENCHMARK(BM_ReplayDefaultMission)->Unit(benchmark::kMillisecond);

// ARKODE ERKStep, Dormand-Prince 5(4), first step the whole phase.
void BM_ReplayDefaultMissionArkodeErk(benchmark::State& state) { ReplayWith(state, 1000, IntegratorMethod::kArkodeErk); }
BENCHMARK(BM_ReplayDefaultMissionArkodeErk)->Unit(benchmark::kMillisecond);

// CVODE Adams-Moulton (order <= 12), fixed-point iteration.
void BM_ReplayDefaultMissionAdams(benchmark::State& state) { ReplayWith(state, 1000, IntegratorMethod::kCvodeAdams); }
BENCHMARK(BM_ReplayDefaultMissionAdams)->Unit(benchmark::kMillisecond);

// CVODE BDF + Newton + dense direct solver.
void BM_ReplayDefaultMissionBdf(benchmark::State& state) { ReplayWith(state, 1000, IntegratorMethod::kCvodeBdf); }
BENCHMARK(BM_ReplayDefaultMissionBdf)->Unit(benchmark::kMillisecond);

// The closed forms of eq. 2.35-2.39 for every correction of the same mission, into the same ledger.
void BM_ClosedFormDefaultMission(benchmark::State& state) {
  const Mission& mission = SizedMission(1000);
  const auto& d = mission.design;
  const double t_i = mission.scenario.satellite.temperature_K;
  const double k = mission.scenario.gas.heat_capacity_ratio;
  const int n_c = mission.scenario.mission.corrections;
  for (auto _ : state) {
    StreamingLedger ledger;
    sim::CorrectionRecord row;
    for (int n = 1; n <= n_c; ++n) {
      const TankClosedForm cf = TankAfterCorrections(n, d.initial_gas_mass_kg, d.gas_per_correction_kg, d.initial_pressure_Pa, t_i, k);
      row.index = n;
      row.end = {cf.end_pressure_Pa, cf.end_temperature_K, cf.end_gas_mass_kg};
      ledger.OnCorrection(row);
    }
    benchmark::DoNotOptimize(ledger.checksum);
  }
  state.counters["time_per_correction"] = benchmark::Counter(
      static_cast<double>(n_c), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ClosedFormDefaultMission)->Unit(benchmark::kMicrosecond);

// Scaling: the default satellite sized for 10^3, 10^4, 10^5 corrections over the same two years,
// with the default integrator, and with CVODE Adams for comparison.
void BM_ReplayScaling(benchmark::State& state) {
  const int corrections = static_cast<int>(state.range(0));
  ReplayWith(state, corrections, SizedMission(corrections).scenario.simulation.integrator);
}
BENCHMARK(BM_ReplayScaling)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_ReplayScalingAdams(benchmark::State& state) {
  ReplayWith(state, static_cast<int>(state.range(0)), IntegratorMethod::kCvodeAdams);
}
BENCHMARK(BM_ReplayScalingAdams)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// The whole HDF5 result file streamed (create, /sizing/, rows in chunks, commit), memory flat.
void BM_ReplayToResultFile(benchmark::State& state) {
  const int corrections = static_cast<int>(state.range(0));
  const Mission& mission = SizedMission(corrections);
  const std::string path = (std::filesystem::temp_directory_path() / ("coldgas_bench_" + std::to_string(getpid()) + ".h5")).string();
  const nlohmann::json sizing = SizingJson(mission.scenario, mission.design);
  sim::MissionResult result;
  for (auto _ : state) {
    ResultFileWriter writer(path, mission.scenario, mission.design, sizing);
    result = sim::ReplayMission(mission.scenario, mission.scenario.simulation, mission.design, writer);
    writer.Commit({});
  }
  std::filesystem::remove(path);
  SetWorkCounters(state, result, corrections);
}
BENCHMARK(BM_ReplayToResultFile)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

/// The console output, plus the ratio replay / closed form at the end.
class RatioReporter final : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      // One iteration run, or the median of repetitions (--benchmark_repetitions); CPU time.
      const bool usable = run.run_type == Run::RT_Iteration || run.aggregate_name == "median";
      if (usable && !run.error_occurred) {
        times_[run.run_name.function_name] = run.GetAdjustedCPUTime() /
                                             benchmark::GetTimeUnitMultiplier(run.time_unit);  // seconds
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto closed = times_.find("BM_ClosedFormDefaultMission");
    if (closed == times_.end()) return;
    std::printf("\ndefault mission (1000 corrections), closed form %.3f us; replay / closed form:\n", closed->second * 1e6);
    const std::pair<const char*, const char*> replays[] = {
        {"BM_ReplayDefaultMission", "default integrator"},
        {"BM_ReplayDefaultMissionArkodeErk", "arkode-erk"},
        {"BM_ReplayDefaultMissionAdams", "cvode-adams"},
        {"BM_ReplayDefaultMissionBdf", "cvode-bdf"}};
    for (const auto& [name, label] : replays) {
      const auto replay = times_.find(name);
      if (replay == times_.end()) continue;
      std::printf("  %-20s replay %8.3f ms, ratio %.0f\n", label, replay->second * 1e3, replay->second / closed->second);
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
