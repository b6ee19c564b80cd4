// Speed of the mission replay with the reference real gas (issue 9, sec. 2 and "Performance"):
// the default mission (1000 corrections) with gas.model = "reference" and
// feed_line.regulator = "isenthalpic" against the ideal-gas replay, in both mass-flow modes.
// With simulation.mass_flow = "design" (the default) the nozzles' T_0 is never read, so the
// isenthalpic throttle is not solved: the cost is the tank's first law (one Helmholtz evaluation
// per right-hand side). With "stagnation" every right-hand side also solves T(p_0, h_tank)
// (2-D Newton, warm-started: ~2 evaluations). Run: bench_real_gas; compare CPU times of the same
// run (the machine may be shared) and the per-correction counters.
//
// Figures (2-core AMD EPYC build machine, shared, load ~4-6; CPU time, medians of 5 repetitions;
// RHS evaluations per correction in brackets):
//   ideal, design flow (the default replay)          2.57 ms  (24.0)
//   reference, isothermal, design flow               7.36 ms  (24.0)   2.9x
//   reference, isenthalpic, design flow              7.40 ms  (24.0)   2.9x (T_0 not read: no throttle solve)
//   ideal, stagnation flow                           2.68 ms  (24.0)
//   reference, isothermal, stagnation flow           7.26 ms  (24.0)   2.7x
//   reference, isenthalpic, stagnation flow         19.4 ms   (26.1)   7.2x the ideal stagnation replay,
//                                                                      7.5x the default (goal: within 10x)
// With tank.heat_transfer = "wall" (issue 9 sec. 3), first with the rests integrated (~70 steps a
// correction; `coldgas simulate` on the same machine, wall time printed, best of 3):
//   ideal, design flow                                 2.9 ms
//   ideal, wall, design flow                         161 ms    (55x)
//   reference, isenthalpic, design flow                7.4 ms
//   reference, isenthalpic, wall, design flow        360-400 ms (~130x the ideal replay: the goal of 10x is NOT met)
//   reference, isenthalpic, wall, stagnation flow    550 ms    (~130x the ideal stagnation replay, 4.3 ms)
// The cost was the rests' steps (a decay over 20-60 gas-wall time constants, at rtol 1e-8), not the
// right-hand side (~0.7 us with the film held over the rest). Now (this benchmark, CPU time, the
// same machine at load ~2-4; ideal design 2.5-3.6 ms in the same runs): the rests in closed form
// (sim/mission.cpp ClosedFormWallRest: 17 pieces a rest, no integrator step) and the film held over
// each jet and coast too:
//   ideal, wall, design flow                          32-35 ms  (12.5 steps, 118 RHS a correction: 9-14x)
//   reference, isenthalpic, wall, design flow         65-78 ms  (12.1 steps, 112 RHS: 21-26x, goal 10x NOT met)
//   reference, isenthalpic, wall, stagnation flow    120-160 ms (12.3 steps, 113 RHS)
// Medians of 3 (the last run, load ~3): ideal 3.51 ms; reference, isenthalpic 8.72 ms; reference,
// isenthalpic, wall 54.5 ms (15.5x); ideal, wall 32.1 ms; stagnation flow: ideal 3.68 ms, reference,
// isenthalpic 28.7 ms, with the wall 158 ms; BM_AssessDefault 2.51 s CPU (3.7 s real).
// (before the film was held in the jets: 369 ms, the rests already in closed form). What is left is
// the jets and coasts: 12 steps a correction instead of 3, their heat h(|T_w - T|) A (T_w - T) not
// smooth (probably where the Geankoplis correlation jumps, Ra = 1e4 and 1e9, and where it
// meets the conduction floor; not examined).
// Session of 2026-12-15 (CPU time, medians; callgrind instructions of ReplayMission alone in
// brackets, the figures to compare on this noisy machine; the last row with
// --benchmark_enable_random_interleaving, medians of 6):
//                                              ideal     ref + isenthalpic + wall    ideal + wall
//   before                                     2.69 ms   64.1 ms (~650 M) = 24x      26.9 ms
//   + Ra = 1e9 as an event, warm first step    2.63      38.1 (357 M)                18.7
//   + one film a correction, pressure-only d   2.70      30.0 (278 M)                14.7
//   + dropout witness only where it can cross,
//     the tank state without entropy           1.97      20.8 (251 M; ideal 22.2 M)  12.1
//   + the open-loop coast in closed form, the
//     film's density from the tank's           2.02      20.0 (236 M)                12.1
//   = 9.9x by CPU time (six runs of eight interleaved repetitions: 9.7, 9.75, 9.8, 9.95, 10.1,
//   10.1), 10.6x by instructions: within the goal of 10x, by a thin margin.
// RHS a correction 110 -> 53 (ideal 21), steps 12.1 -> 5.9 (ideal 3). What bought it:
// (1) the jump of Geankoplis's correlation at Ra = 1e9 as a state event with its side held
// (sim/mission.cpp, convection_turbulent): 110 -> 69 RHS, and ten times more accurate (the step
// control misjudged the steps across the jump: tests/sim/wall_heat_mission_test.cpp); holding
// every corner of h = max(floor, Geankoplis) (five ranges) gave 83: where T_w - T changes sign at
// a jet's start Ra runs through all of them in microseconds, each switch a restart; (2) the first
// step of each wall jet and coast the one the same phase took first a correction ago: 69 -> 53
// (tried and worse: 1.25-2x that step, 56-61; just past the last switch, 54; the step before a
// switch after it, more); (3) ResidualAlpha sums its power terms grouped by l
// (models/helmholtz.hpp): 2575 -> 2373 instructions a call (nitrogen; without FMA, the baseline
// x86-64 target, six multiply-adds a term are the floor of this form); (4) the witnesses' tank
// pressure from the RHS's cached state at a step's end, and by ResidualDeltaDerivative (1.6 k)
// elsewhere; (5) the film's properties once a correction instead of at each phase's start (4 -> 1
// films, ~7 Helmholtz evaluations and two transport evaluations each); (6) the dropout witness
// not evaluated in a jet that cannot reach p_f (RegulatorMayDropOut: the same replay to the bit);
// (7) the RHS's tank state without the entropy (no logarithms); (8) the open-loop coast's tank
// and wall in closed form as a rest's (7 RHS with a Helmholtz evaluation each for a heat of
// ~1e-5 K); (9) the film's density Newton started from the tank's. Left, per correction: ~48
// Helmholtz evaluations at ~2.4 k instructions (44 of them the RHS's), ARKODE's ~35 k; the first
// jet's ~34 RHS (two steps to the switch, one after it, one refused step) against 7 in one step.
// A Helmholtz evaluation of nitrogen costs ~0.2 us: the tank's first law takes one a right-hand
// side; the throttle two more (warm-started 2-D Newton steps), its tank state shared with the first
// law (ReferenceGas's cache; before that: 23.3 ms, 8.4x).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/blowdown.hpp"
#include "sim/mission.hpp"
#include "studies/assess.hpp"
#include "scenario/blowdown_scenario.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace coldgas;

#ifdef COLDGAS_SOURCE_DIR
std::string DefaultScenario() { return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml"; }
#else
std::string DefaultScenario() { return "scenarios/default.toml"; }
#endif

class StreamingLedger final : public sim::MissionRecorder {
 public:
  void OnCorrection(const sim::CorrectionRecord& row) override {
    checksum += row.end.pressure_Pa + row.end.temperature_K + row.end.gas_mass_kg + row.achieved_angle_rad;
  }
  double checksum = 0.0;
};

struct Mission {
  Scenario scenario;
  SizingResult design;
};

// range(0): 0 ideal, 1 reference + isothermal, 2 reference + isenthalpic, 3 reference + isenthalpic
// + wall (tank.heat_transfer = "wall": the rests integrated, the film's properties every RHS),
// 4 ideal + wall; range(1): 0 design, 1 stagnation.
const Mission& MissionFor(int physics, int stagnation) {
  static std::map<std::pair<int, int>, Mission> cache;
  const auto key = std::pair{physics, stagnation};
  auto it = cache.find(key);
  if (it == cache.end()) {
    std::vector<std::string> overrides;
    if (physics >= 1 && physics <= 3) overrides.push_back("gas.model=reference");
    if (physics == 2 || physics == 3) overrides.push_back("feed_line.regulator=isenthalpic");
    if (physics >= 3) overrides.push_back("tank.heat_transfer=wall");
    if (stagnation == 1) overrides.push_back("simulation.mass_flow=stagnation");
    Scenario scenario = LoadScenario(DefaultScenario(), overrides);
    SizingResult design = SizeDesign(scenario);
    it = cache.emplace(key, Mission{std::move(scenario), std::move(design)}).first;
  }
  return it->second;
}

void BM_ReplayDefaultMissionGas(benchmark::State& state) {
  const Mission& mission = MissionFor(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  sim::MissionResult result;
  for (auto _ : state) {
    StreamingLedger ledger;
    result = sim::ReplayMission(mission.scenario, mission.scenario.simulation, mission.design, ledger);
    benchmark::DoNotOptimize(ledger.checksum);
  }
  const double per = 1.0 / result.corrections_simulated;
  state.counters["steps_per_correction"] = static_cast<double>(result.counters.steps) * per;
  state.counters["rhs_per_correction"] = static_cast<double>(result.counters.rhs_evaluations) * per;
  state.counters["supported"] = result.corrections_supported;
  state.counters["rest_pieces_per_correction"] = static_cast<double>(result.wall.rest_pieces) * per;
  state.counters["convection_switches_per_correction"] = static_cast<double>(result.wall.convection_switches) * per;
  static const char* kPhysics[] = {"ideal", "reference, isothermal", "reference, isenthalpic",
                                   "reference, isenthalpic, wall", "ideal, wall"};
  state.SetLabel(std::string(kPhysics[state.range(0)]) + (state.range(1) ? ", stagnation flow" : ", design flow"));
}
BENCHMARK(BM_ReplayDefaultMissionGas)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

// coldgas assess of the default design (issue 9, "Performance": within 5 s): every departure's
// replay and its root-finding on the load (studies/assess.hpp). Measured 1.0-1.2 s (CLI, shared
// machine) when it was added.
void BM_AssessDefault(benchmark::State& state) {
  const Scenario scenario = LoadScenario(DefaultScenario());
  const SizingResult design = SizeDesign(scenario);
  for (auto _ : state) benchmark::DoNotOptimize(coldgas::studies::Assess(scenario, design));
}
BENCHMARK(BM_AssessDefault)->Unit(benchmark::kMillisecond)->Iterations(2);

// One run of `blowdown --calibrate`'s fit (sim::FitPressure) on Haque I1 against a measured series
// of 200000 points (issue 20 item 15; a calibration is 35 of them). Each measured time was a state
// of the dense output and its full right-hand side (wall film included); it is now one cubic per
// integrator step through four pressures. Measured (2-core shared build machine, CPU time):
// 1027 ms before, 5.06 ms after (medians of 3): the integration itself, 149 steps.
void BM_FitPressure200000Points(benchmark::State& state) {
  const BlowdownParams params = ResolveBlowdown(
      LoadBlowdownScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/validation/haque1992_I1.toml"));
  std::vector<double> times, pressures;
  for (int i = 0; i < 200000; ++i) {
    times.push_back(0.3 + 99.0 * i / 199999.0);
    pressures.push_back(150e5 * std::exp(-times.back() / 30.0));
  }
  for (auto _ : state) benchmark::DoNotOptimize(coldgas::sim::FitPressure(params, times, pressures));
}
BENCHMARK(BM_FitPressure200000Points)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
