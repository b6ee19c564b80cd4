// Speed of the mission replay (sim/mission.*) against the closed-form recursion it reproduces
// (eq. 2.35-2.39) and against a bare Boost.odeint loop of the same schedule, with the
// integrator's work per correction, and how both scale with the number of corrections, for each
// integrator of [simulation] integrator. Run: bench_mission [--benchmark_filter=...]; the ratio
// replay / closed form of the default mission is printed at the end. Compare CPU time (the
// machine may be shared: repeat, take medians, compare with the odeint reference of the same run)
// and the per-correction work counters.
//
// History (2-core AMD EPYC build machine, shared; CPU time, medians of repetitions):
// - ARKODE ERK replay, before issue 15: 1000 corrections 3.5 ms (4.3-4.9 ms loaded); 3.0 steps, 24
//   RHS, 6 witness evaluations a correction. cvode-adams 24 ms (26.6 steps, 45.7 RHS, 29.6
//   witness evaluations), cvode-bdf 67 ms (61.5 steps, 77.2 RHS, 64.5 witness evaluations); the
//   closed form 26 us. 10^5 corrections: ERK 3.35 us a correction, Adams 1.9 s in all.
//   (Before the ERK: Adams alone, 23.5 ms.) The Fehlberg 8(7) pair took the same 3 steps at 2.1x
//   the time; Verner 6(5) 1.3x and less accurate where m/mdot ~ t_1.
// - Issue 15 (callgrind instructions per correction, default mission, simulate --json, the
//   startup subtracted by differencing 1000 and 11000 corrections):
//     before                                   38.1 k  (3.35 us)
//     own vector kernels (sim/ode_integrator.cpp: linear combination, scale, linear sum, WRMS
//     norm, abs, inv, min reading the serial content directly, bitwise the library's results)
//                                              29.3 k  (-23 %)
//     the linear combination unrolled for the 4-element state
//                                              26.6 k  (-30 % in all)
//   CPU time, one run (machine loaded: wall time ~1.5-2x CPU), medians of 3, 10^5 corrections:
//     odeint reference (BM_OdeintReference)    0.36 us a correction
//     arkode-erk replay (BM_ReplayScaling)      3.02 us (8.4x odeint; before: 3.35 us, 9.3x)
//     cvode-adams (BM_ReplayScalingAdams)      13.6 us  (24 steps, 38 RHS, 27 witness evaluations)
//     cvode-bdf (BM_ReplayScalingBdf)          63 us    (58 steps, 71 RHS, 61 witness evaluations)
//     replay + streamed HDF5 file (BM_ReplayToResultFile)  4.48 us
//   The floor: ARKODE's own code (its self cost, vector kernels and callbacks excluded) is 15.7 k
//   instructions a correction before and after (callgrind), 59 % of what is left; at the
//   machine's ~11 G instructions/s that alone is ~1.4 us, above the goal of ~1 us (3x odeint)
//   whatever the vector, the right-hand side and the replay cost. ERK stays the default: Adams
//   is 4.5x and BDF 20x its cost.
//   Of the 26.6 k, SUNDIALS' own bookkeeping (ERKStep's stage loop and solution assembly,
//   arkEvolve, the initial setup after each of the 3 resets, the step controller, the root
//   checks before and after each step, the Hermite interpolation at every stop time, which
//   also costs an 8th RHS per phase) is ~15 k, the vector kernels ~5 k, the right-hand side
//   and witnesses ~2.5 k, the replay itself ~2 k. A reset per phase is unavoidable with ERKStep
//   6.4: its first stage reuses f(t_n) of the last step, so a mode change without a reset fails
//   the error test (measured: a jump in the RHS at a stop time without ERKStepReset fails with
//   ARK_ERR_FAILURE).
// - Issue 15, second session (callgrind instructions per correction, simulate --json of the
//   default mission, startup removed by differencing 1000 and 11000 corrections; wall and CPU
//   times on this shared 2-core machine move by 30 % from run to run, instructions by < 0.1 %).
//   Every step gives bitwise the same corrections, closed form, events and samples on 14 variants
//   (rewarming, mass flow, closed loop, three axes, free rest, full output, real gas with the
//   isenthalpic regulator, one correction, the report's cases, CVODE); only the counters move.
//                                                     replay    simulate -o
//     before (this session's main)                    27.3 k    40.6 k
//     1. no interpolation at the stop time the first
//        step lands on exactly (ARKODE 6.4 returns at a
//        stop time by arkGetDky from its Hermite dense
//        output, one RHS and ~860 instructions a phase,
//        even when the step ended there; it is now told
//        the stop time only if the step falls short);
//        the counters read once (ERKStepReset keeps
//        them), the max step set only when it changes  23.8 k    -        (24 -> 21 RHS)
//     2. the 4-element scale unrolled, the linear
//        combination's general path out of line, one
//        copy of the state per step instead of three   22.3 k    35.6 k
//     3. the HDF5 ledger deflated at level 1, not 4
//        (18.7 % of the raw size instead of 17.8 %;
//        io/result_file.cpp)                               30.8 k  (zlib 9.7 k -> 4.9 k)
//     4. phases that watch no witness (the coast, a
//        relaxing rest) on a second ERKStep without
//        root finding (6 -> 4 witness evaluations)     21.6 k    30.1 k
//   In all: replay -21 %, simulate -o -26 %. Without compression the ledger would cost 23.6 k
//   (-o), but the file is 4.6x larger (2.3 MB for 11000 corrections instead of 0.5 MB): not done.
//   CPU time, medians of 5 (3 for CVODE) at 10^5 corrections, machine loaded (load average ~5.5):
//     odeint reference (BM_OdeintReference)      0.30 us a correction
//     arkode-erk replay (BM_ReplayScaling)        1.95 us (6.6x odeint; before 3.02 us, 8.4x)
//     replay + HDF5 file (BM_ReplayToResultFile)  2.85 us (a run of 3: 3.9 us; before 4.48 us)
//     cvode-adams (BM_ReplayScalingAdams)        12.1 us (24 steps, 38 RHS, 27 witness evaluations;
//                                                123 k instructions, 5.7x ERK)
//     cvode-bdf (BM_ReplayScalingBdf)            64 us   (58 steps, 71 RHS, 61 witness evaluations;
//                                                486 k instructions, 22x ERK)
//   simulate at 10^5 corrections, the whole process, CPU time (user + sys), minimum of 5, before
//   and after interleaved: --json 2.8 -> 2.1 us, -o 4.0 -> 3.2 us (0.1 us resolution). ERK stays
//   the default (Adams 5.7x, BDF 22x its instructions).
//   The floor, callgrind profile of the replay after step 4 (21.6 k instructions a correction):
//     ARKODE's own code                        12.5 k  57.6 %  erkStep_TakeStep 4.3 k (19.7 %),
//                                                              erkStep_ComputeSolutions 2.0 k (9.2 %),
//                                                              arkEvolve 0.9 k, arkAdapt 0.7 k,
//                                                              arkInitialSetup 0.6 k (3 resets),
//                                                              root finding 1.2 k, FullRHS 0.4 k,
//                                                              arkCompleteStep 0.4 k
//     SUNDIALS' N_V* dispatch, SUNRpowerR       1.6 k   7.5 %
//     pow (ARKODE's step controller)            0.7 k   3.1 %
//     the vector kernels ARKODE asks for        3.4 k  15.6 %  linear combination 2.2 k (10 %)
//     right-hand side and witnesses             2.0 k   9.3 %  21 RHS, 4 witness evaluations
//     the wrapper (sim/ode_integrator.cpp)      0.7 k   3.3 %
//     the replay (phases, the row)              0.6 k   3.0 %
//   ARKODE and what it calls of SUNDIALS and libm is 14.8 k, 68 %, with 3 steps and 3 resets a
//   correction that the schedule needs: at the 9-11 G instructions/s this machine runs the
//   replay at, 1.35-1.6 us a correction by itself, above the goal of ~1 us (3x odeint) even if
//   the right-hand side, the vector arithmetic and the replay cost nothing. The goal is not
//   reachable with ARKODE 6.4 as the integrator; the replay is now 1.46x that floor. The HDF5
//   ledger adds 8.5 k (zlib 4.9 k, HDF5's chunk buffers and memset 1.5 k, HDF5 1.0 k, the
//   closed-form row 0.4 k, the columns 0.6 k): simulate -o at 30.1 k (~3 us) against the goal of
//   1.5 us, which the replay alone exceeds. Left: releases after 6.4 can stop at a stop time
//   without interpolating and clear a stop time (ERKStepSetInterpolateStopTime,
//   ERKStepClearStopTime), which would make step 1 an option; Debian 12 has 6.4.1.
#include <benchmark/benchmark.h>
#include <boost/numeric/odeint.hpp>

#include <sys/resource.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>
#include <string>
#include <unistd.h>
#include <vector>

#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "sim/mission.hpp"
#include "io/result_file.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"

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

// Issue 22: the default mission with valve ramps (3 ms open, 5 ms close: each jet three phases,
// its ramps one Dormand-Prince step each, sim/one_step.hpp) and a leak of 1e-3 scc/s (one more
// state; the rests' closed form), open and closed loop, against BM_ReplayDefaultMission and
// BM_ReplayDefaultClosedLoop (the goal: within 1.5x). Callgrind instructions of ReplayMission
// (simulate -q of the default mission; its setup is below 0.1 M, so this is 1000 corrections'
// work): open loop 23.0 M -> 33.8 M (1.47x; the leak alone 23.8 M, 1.04x); closed loop
// 104.6 M -> 138.2 M (1.32x). Of the ramps' ~10 k a correction, the four one-step ramps were
// ~2 k each (7 right-hand sides, ~130 instructions each, and the step's own ~900); the stages'
// rows unrolled as compile-time constants (sim/one_step.hpp TakeStage, the same sums in the
// same order): the step's own ~800, open loop 32.7 M (1.42x), closed loop 135.8 M (1.30x).
// CPU time on the loaded 2-core machine (load average ~6.5, medians of 7, after the unrolling):
// open loop 1.98 -> 3.24 ms (1.64x: above the goal; the ramps' steps are a chain of dependent
// right-hand sides, fewer instructions a cycle than ARKODE's bookkeeping), closed loop 8.52 ->
// 12.3 ms (1.44x).
// Since, the speed2 merge (the integrator's one-step phase, static libraries) made the replay
// without ramps 2.4x cheaper and the ramps hardly so. Measured 2026-12-24 (callgrind of this
// binary, one iteration, ReplayMission; main at a510253): open loop 9.64 M -> 18.76 M (1.95x;
// the leak alone 10.35 M, 1.07x; the ramps alone 17.12 M, 1.78x), closed loop 102.6 M ->
// 133.2 M (1.30x); CPU time, medians of 9 (7) at load ~10: open loop 0.648 -> 1.86 ms (2.87x),
// closed loop 7.92 -> 11.1 ms (1.40x). Where the open loop's 9.1 k a correction go: the four
// ramps ~2.1 k each (7 right-hand sides of ~115 instructions, 2 witness calls of ~70, the step's
// own arithmetic ~750 for 5 states, ~300 of RunPhase/IntegratePhase/StepAcrossRamp around it),
// the leak ~0.7 k (its state in every phase, its term, its closed form in the rest).
// Then the ramps' mass floor unwatched where a ramp cannot reach it (sim/simulator.hpp
// MassFloorMayCross: 8 witness calls a correction, root evaluations 12 -> 4 a correction, the
// same replay to the bit) and ValveBlock::Fraction inlined again (GCC's LTO had put it out of
// line, ~14 instructions a ramp right-hand side): open loop 9.67 M -> 18.21 M (1.88x; the base
// +33 k, IntegratePhase's ramp test), closed loop 102.7 M -> 132.4 M (1.29x); CPU time open
// 0.651 -> 1.85 ms (2.84x), closed 8.03 -> 11.1 ms (1.38x). Closed loop is within the goal of
// 1.5x, open loop is not: a correction with ramps has 7 phases against 3, and at 1.5x each ramp
// could cost ~1 k instructions all in, about half of one Dormand-Prince step with its 7
// right-hand sides; in time the ramps run at about half the base's instructions a cycle.
// Measured and not kept: first same as last across a jet's phases (the open phase's last stage
// as the closing ramp's first, the opening ramp's last as the open phase's first, bitwise the
// same values: 4 right-hand sides fewer a correction, -0.5 M) cost more in its bookkeeping and
// in GCC's inlining elsewhere than it saved (+0.5 M net, the base +0.18 M). What a cheaper
// ramp needs (mpmath at 40 digits, a model of the default's 3 and 5 ms ramps: the adiabatic
// perfect gas at the design flow with the leak, the angle and rate, at start and end of life,
// against 200 DP5 sub-steps): the DP5 step's own error is ~2e-16 relative and its estimate 2.6e-4 of the
// tolerance at worst, so the step does far more than needed; but Bogacki-Shampine 3(2) (4
// stages), accurate to 7e-14, fails its order-2 estimate (the angle is cubic in t on a ramp:
// 3e5), and Merson 4(3) (5 stages) passes its estimate only above ~0.2 kg in the tank (23 at
// end of life). So not a cheaper table but an estimate exact on the states that are polynomials
// in t on a ramp (angle, rate, and the mass without the leak).
// Measured and not kept (ramp32): Kutta's third order (3 right-hand sides), the angle and rate
// left out of its test as exact (a cubic): its own error on the tank is 0.05-0.2 of the
// tolerance at the full tank and above it below ~0.5 kg (mpmath, the same model; T ~ m^(k-1)
// makes dT/dt quadratic in t on a ramp), its order-2 estimate ~4x that: 41 % of the ramps fell
// back to Dormand-Prince, 17.29 M. Kept: the ramp in closed form where it is one (sim/plant.hpp
// RampInClosedForm: the perfect gas's isentrope without the wall, the regulated feed, one axis:
// one log1p and two expm1 instead of 7 right-hand sides; tests/sim/valve_leak_test.cpp
// ClosedFormRampsAreTheIntegratedRamps against the integrated ramps). Callgrind of ReplayMission
// (simulate -q of the default), 2026-12-24 on main at 6b71c0a + ramp32: open loop without ramps
// 9.918 M (9.918 M before), with ramps and leak 18.73 M -> 14.03 M (1.415x, the goal 1.5x; the
// ramps alone 17.08 M -> 12.88 M, 1.30x; the leak alone 10.64 M, 1.073x, unchanged); closed loop
// 103.8 M, with ramps and leak 134.6 M -> 125.3 M (1.21x). The open loop's 4.1 M extra, ~1.0 k a
// ramp: the closed form ~310 (one log1p, two expm1, the attitude's cubic), ~140 of
// IntegratePhase's watching decisions, ~260 of the phase around it (RunPhase, SetMode, FlyJet,
// StepAcrossRamp, the state's copies), and the leak's ~180 (its state in every phase).
// CPU time (this binary against main's, load ~15, medians of 5): BM_ReplayDefaultMission 0.672
// -> 0.690 ms (noise), BM_ReplayValveRampsAndLeak 1.89 -> 1.32 ms (1.91x of the base, was 2.81x:
// the ramps' remaining instructions are the phases' bookkeeping and libm's expm1/log1p, fewer a
// cycle than the integrated phases').
// Then (ipc33, 2026-12-24, main at 7b322e2; perf on this VM has no hardware counters, so
// cpu-clock samples and callgrind): the ramps and the leak apart (BM_ReplayValveRamps,
// BM_ReplayLeak, medians of 5, load ~2): base 0.650 ms, ramps alone 0.907 (1.40x), leak alone
// 0.930 (1.43x for 1.07x the instructions), both 1.27 (1.95x). The leak was the expensive
// instructions: perf annotate put Plant::Derivatives at 0.40 ms of the leak's 1.02 (base 0.115),
// its samples on the divisions of mdot_0 (m R T / V) / p_0 and of the first law's / m after it,
// three dependent divsd (~13 cycles each on this EPYC) on the chain from one Dormand-Prince
// stage to the next in ~21 right-hand sides a correction. The perfect gas's leak as
// (mdot_0 R / (V p_0)) m T (sim/plant.hpp Plant::Leak; the coefficient's division does not wait
// for the state): leak alone 0.930 -> 0.799 ms, ramps and leak 1.27 -> 1.15 ms (1.78x of 0.643;
// callgrind of ReplayMission 14.04 M -> 14.07 M), the leak's rounding 1-2 ulps of leaked_gas_kg
// in 3 of compare_builds' 438 cases, nothing else changed. The ramps' own 0.26 ms (~65 ns a
// ramp, 4 a correction) are libm's two expm1 and one log1p (~80 instructions and ~15 ns a
// call, 12000 calls: 9.8 % of the samples), RampInClosedForm and IntegratePhase. Still above 1.5x.
// Then (coast34, 2026-12-24, main at 3feb0e5; medians of 5, load ~6-8, this binary against
// main's, each run twice): the leaking coast in closed form (sim/plant.hpp LeakCoastInClosedForm:
// the same right-hand sides, 21 a correction, without the tank's first law), the leak's
// coefficient worked out once, the jets' first law split so that the leak's term is beside the
// jets' division, the ramps' leak without libm's exp and off the temperature's expm1:
// BM_ReplayDefaultMission 0.681/0.688 -> 0.657/0.668 ms (noise), BM_ReplayLeak 0.818/0.835 ->
// 0.754/0.756, BM_ReplayValveRamps 0.913/0.924 -> 0.929/0.928 (unchanged: no-leak paths as
// they were, to the bit), BM_ReplayValveRampsAndLeak 1.17/1.19 -> 1.02/1.03 ms (1.72x -> 1.54x of
// the base); closed loop 7.92/8.05 -> 9.82/10.0 ms (1.24x) against 8.10/8.07 -> 9.80/9.73
// (1.21x). Callgrind of ReplayMission: open loop 9.93 M -> 14.07 M (1.42x) before, 9.96 M ->
// 13.78 M (1.38x) after; closed loop 103.8 M -> 125.4 M before, 103.9 M -> 125.1 M after. What is
// left of the leak (~0.1 ms, ~800 instructions a correction): its state in the integrator's
// vectors (~230: every stage's combination one element longer), its terms in the jets'
// right-hand sides (~230), the ramps' trapezoid (~160) and the phases' decisions (~110); the
// ramps alone are 1.40x (their 8 expm1 and 4 log1p a correction on the chain, ~0.1 ms, which
// the no-leak replay's bits pin). Still above 1.5x, by ~4 %.
// Then (series34, 2026-12-24; medians of 5, load ~5-7, this binary against coast34's, built
// from the same tree, interleaved, each run twice): the ramps' closed form by its series below
// a drawn fraction of 2^-14 (sim/plant.hpp RampPowerMinusOne, RampLogOfRemainder: no libm on
// its chain; every output of compare_builds' 422 cases the same, the ramps' too: the series'
// last-ulp differences from libm are below the mass's and temperature's ulps once added to m_0
// and T_0): BM_ReplayDefaultMission 0.654/0.661 -> 0.654/0.649 ms (noise), BM_ReplayValveRamps
// 0.928/0.911 -> 0.797/0.796, BM_ReplayValveRampsAndLeak 1.01/1.03 -> 0.927/0.932 ms (1.54x/1.56x
// -> 1.42x/1.44x of the base: below 1.5x), BM_ReplayLeak 0.755 -> 0.742; closed loop 8.09 ->
// 7.95 and 9.71 -> 9.56 ms. Callgrind of ReplayMission: ramps 12.95 M -> 12.63 M, ramps and
// leak 13.78 M -> 13.49 M, the default 9.96 M both.
const Mission& RampsAndLeakMission(bool closed_loop) {
  static std::map<bool, Mission> cache;
  auto it = cache.find(closed_loop);
  if (it == cache.end()) {
    std::vector<std::string> overrides = {"thrusters.valve_opening_time_s=0.003", "thrusters.valve_closing_time_s=0.005",
                                          "tank.leak_rate_scc_per_s=1e-3"};
    if (closed_loop) overrides.emplace_back("simulation.control=closed_loop");
    Scenario scenario = LoadScenario(DefaultScenario(), overrides);
    SizingResult design = SizeDesign(scenario);
    it = cache.emplace(closed_loop, Mission{std::move(scenario), std::move(design)}).first;
  }
  return it->second;
}

void ReplayMissionOf(benchmark::State& state, const Mission& mission) {
  sim::MissionResult result;
  for (auto _ : state) {
    StreamingLedger ledger;
    result = sim::ReplayMission(mission.scenario, mission.scenario.simulation, mission.design, ledger);
    benchmark::DoNotOptimize(ledger.checksum);
  }
  SetWorkCounters(state, result, mission.scenario.mission.corrections);
}

void BM_ReplayValveRampsAndLeak(benchmark::State& state) { ReplayMissionOf(state, RampsAndLeakMission(false)); }
BENCHMARK(BM_ReplayValveRampsAndLeak)->Unit(benchmark::kMillisecond);

// The two halves of BM_ReplayValveRampsAndLeak apart (open loop), to tell the ramps' time from the leak's.
const Mission& OverriddenMission(const std::vector<std::string>& overrides) {
  static std::map<std::vector<std::string>, Mission> cache;
  auto it = cache.find(overrides);
  if (it == cache.end()) {
    Scenario scenario = LoadScenario(DefaultScenario(), overrides);
    SizingResult design = SizeDesign(scenario);
    it = cache.emplace(overrides, Mission{std::move(scenario), std::move(design)}).first;
  }
  return it->second;
}
void BM_ReplayValveRamps(benchmark::State& state) {
  ReplayMissionOf(state, OverriddenMission({"thrusters.valve_opening_time_s=0.003", "thrusters.valve_closing_time_s=0.005"}));
}
BENCHMARK(BM_ReplayValveRamps)->Unit(benchmark::kMillisecond);
void BM_ReplayLeak(benchmark::State& state) { ReplayMissionOf(state, OverriddenMission({"tank.leak_rate_scc_per_s=1e-3"})); }
BENCHMARK(BM_ReplayLeak)->Unit(benchmark::kMillisecond);

void BM_ReplayDefaultClosedLoop(benchmark::State& state) {
  static const Mission mission = [] {
    Scenario scenario = LoadScenario(DefaultScenario(), {"simulation.control=closed_loop"});
    SizingResult design = SizeDesign(scenario);
    return Mission{std::move(scenario), std::move(design)};
  }();
  ReplayMissionOf(state, mission);
}
BENCHMARK(BM_ReplayDefaultClosedLoop)->Unit(benchmark::kMillisecond);

void BM_ReplayValveRampsAndLeakClosedLoop(benchmark::State& state) { ReplayMissionOf(state, RampsAndLeakMission(true)); }
BENCHMARK(BM_ReplayValveRampsAndLeakClosedLoop)->Unit(benchmark::kMillisecond);

// Issue 23 sec. 2: the conducting wall's replay (tank.wall_model = "conduction", every node a
// state) against the lumped wall's, the goal within 3x: the COPV design of the default mission
// (scenarios/examples/copv_default.toml: 0.8 mm aluminium liner, 1.38 mm carbon/epoxy overwrap,
// 20 cells a layer, 41 nodes) and the default's steel shell (one layer, 21 nodes).
// Before (rests integrated by CVODE BDF, banded, ~400-600 steps a rest at rtol 1e-12), measured
// 2026-12-24 (cond31, load ~13, medians of 3, CPU): COPV lumped 10.7 ms, conducting 2246 ms (210x);
// steel lumped 10.6 ms, conducting 1356 ms (128x). Callgrind of `simulate -q` (the whole process)
// on the COPV: lumped 108.2 M, conducting 31,991 M (the rests 72 %, the jets 24 %, the coasts 3 %).
// After (rest32: the rests in closed form, models/wall_conduction.hpp RelaxGasAndConductingWall,
// gas and nodes a chain by its slow modes, ~19 pieces a rest), 2026-12-24, load ~19, medians of
// 3, CPU, the same run of both binaries: COPV lumped 12.6 ms (main 11.3), conducting 1038 ms
// (main 2407): 82x; steel lumped 10.5 ms (main 12.0), conducting 522 ms (main 1441): 50x.
// Callgrind: COPV lumped 108.3 M, conducting 10,707 M; steel conducting 5,473 M. The goal of 3x
// is NOT met: what is left is the jets' and coasts' BDF steps (~160 a correction, ~7 M
// instructions: CVODE's banded factorisation and solve, its vector kernels) and the rests'
// chains (~1.7 M a correction: ~40 chain solutions of ~50 k instructions, most of it the Sturm
// counts' bisection). Closing it needs the jets' wall out of the integrator too: the nodes'
// response to the gas's heat, linear and of constant coefficients, by the wall's modes (computed
// once per design) convolved with the heat over each step, the gas integrated with the inner
// surface alone (an exponential integrator), or fewer cells where the liner's Biot number allows.
// After (copv34: the reduced wall, sim/blocks/wall.hpp: the modes slower than t_1/10 states, the
// faster ones at their steady response, the rests by the secular equation of gas and kept modes;
// every node a state is ReplayOptions::wall_method_of_lines), 2026-12-24, load ~7-9, medians of 5,
// CPU, main's binary the same hour: COPV lumped 10.8 ms (main 10.9), conducting 41.0 ms (main
// 1023): 3.8x; steel lumped 10.4 ms (main 10.5), conducting 37.4 ms (main 518): 3.6x. ~9 ERK steps
// a correction (the lumped wall's 6.6), no stiff phase. Callgrind of `simulate -q` (the whole
// process): COPV conducting 341 M (main 10,707 M), lumped 110 M; steel conducting 296 M (main
// 5,473 M); the COPV's replay 334 M, its jets and coasts 167 M, its rests 166 M. What is left: the
// rests' secular solves (~40 a correction, ~3.7 k instructions each: fewer pieces, or the solve
// of a piece reused for its trial) and the inner surface's fixed point (2-3 evaluations of h a
// right-hand side: a Newton step would take 2).
// After (copv35: the inner surface from h and its exponent at T_m alone, one evaluation of h a
// right-hand side, models/wall_conduction.hpp ReducedInnerTemperature_K; each rest's secular
// solves started from the last solve's roots moved along dmu/drho, ~2.2 evaluations of g a root
// instead of 5.3), 2026-12-24, load ~3.5, medians of 5, CPU, main's (f1c1a07) binary the same
// minute: COPV lumped 10.5 ms (main 10.6), conducting 25.0 ms (main 40.7): 2.38x (main 3.84x);
// steel lumped 10.1 ms (main 10.2), conducting 22.1 ms (main 37.1): 2.19x (main 3.64x).
// Callgrind of ReplayMission (--toggle-collect): COPV conducting 252.0 M (main 334.1 M), lumped
// 102.9 M (main 103.2 M): 2.45x (main 3.24x); steel conducting 221.4 M (main 289.7 M), lumped
// 100.1 M (main 100.4 M): 2.21x (main 2.89x). The COPV's rests 108 M (the secular solves 97 M,
// ~2.2 k instructions each, ~38 a correction), its jets and coasts 143 M.
const Mission& WallMission(const std::string& file, bool conducting) {
  static std::map<std::pair<std::string, bool>, Mission> cache;
  auto it = cache.find({file, conducting});
  if (it == cache.end()) {
    std::vector<std::string> overrides = {"tank.heat_transfer=wall"};
    if (conducting) overrides.emplace_back("tank.wall_model=conduction");
    const std::string directory = DefaultScenario().substr(0, DefaultScenario().size() - std::string("default.toml").size());
    Scenario scenario = LoadScenario(directory + file, overrides);
    SizingResult design = SizeDesign(scenario);
    it = cache.emplace(std::make_pair(file, conducting), Mission{std::move(scenario), std::move(design)}).first;
  }
  return it->second;
}
void BM_ReplayCopvLumpedWall(benchmark::State& state) {
  ReplayMissionOf(state, WallMission("examples/copv_default.toml", false));
}
BENCHMARK(BM_ReplayCopvLumpedWall)->Unit(benchmark::kMillisecond);
void BM_ReplayCopvConductingWall(benchmark::State& state) {
  ReplayMissionOf(state, WallMission("examples/copv_default.toml", true));
}
BENCHMARK(BM_ReplayCopvConductingWall)->Unit(benchmark::kMillisecond);
void BM_ReplaySteelLumpedWall(benchmark::State& state) { ReplayMissionOf(state, WallMission("default.toml", false)); }
BENCHMARK(BM_ReplaySteelLumpedWall)->Unit(benchmark::kMillisecond);
void BM_ReplaySteelConductingWall(benchmark::State& state) { ReplayMissionOf(state, WallMission("default.toml", true)); }
BENCHMARK(BM_ReplaySteelConductingWall)->Unit(benchmark::kMillisecond);

// The reference of issue 15: the default mission's replay written by hand with Boost.odeint (a
// controlled Dormand-Prince 5(4) at rtol = atol = 1e-12, one integrate_adaptive call per phase
// with the phase as the first step, the schedule known in advance, no events, no recording but
// the same streamed row). Its state and right-hand side are the replay's ("design" mass flow,
// equilibrium re-warming); its error control is odeint's (scalar tolerances), not SUNDIALS'.
void BM_OdeintReference(benchmark::State& state) {
  using namespace boost::numeric::odeint;
  using Vector = std::array<double, 4>;
  const int corrections = static_cast<int>(state.range(0));
  const Mission& mission = SizedMission(corrections);
  const auto& d = mission.design;
  const auto& s = mission.scenario;
  const double k = s.gas.heat_capacity_ratio;
  const double t_i = s.satellite.temperature_K;
  const double nozzles = 0.5 * s.thrusters.count;
  const double mass_rate = -nozzles * d.mass_flow_kg_per_s;
  const double torque = nozzles * d.thrust_N * s.satellite.thruster_arm_m;
  const double inertia = s.satellite.inertia_kgm2;
  double sign = 1.0;
  bool jet = true;
  const auto rhs = [&](const Vector& y, Vector& dydt, double) {
    dydt[0] = jet ? mass_rate : 0.0;
    dydt[1] = jet ? (k - 1.0) * y[1] * mass_rate / y[0] : 0.0;
    dydt[2] = y[3];
    dydt[3] = jet ? sign * torque / inertia : 0.0;
  };
  const double t1 = d.firing_time_s, td = d.coast_time_s;
  for (auto _ : state) {
    auto stepper = make_controlled<runge_kutta_dopri5<Vector>>(1e-12, 1e-12);
    StreamingLedger ledger;
    sim::CorrectionRecord row;
    Vector y{d.initial_gas_mass_kg, t_i, 0.0, 0.0};
    for (int n = 1; n <= corrections; ++n) {
      y[2] = y[3] = 0.0;
      jet = true, sign = 1.0;
      integrate_adaptive(stepper, rhs, y, 0.0, t1, t1);
      jet = false;
      integrate_adaptive(stepper, rhs, y, t1, t1 + td, td);
      jet = true, sign = -1.0;
      integrate_adaptive(stepper, rhs, y, t1 + td, 2 * t1 + td, t1);
      row.index = n;
      row.end = {y[0] * s.gas.gas_constant_J_per_kgK * y[1] / d.tank_volume_m3, y[1], y[0]};
      row.achieved_angle_rad = y[2];
      ledger.OnCorrection(row);
      y[1] = t_i;  // equilibrium re-warming
    }
    benchmark::DoNotOptimize(ledger.checksum);
  }
  state.counters["time_per_correction"] = benchmark::Counter(
      static_cast<double>(corrections), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_OdeintReference)->Arg(1000)->Arg(100000)->Unit(benchmark::kMillisecond);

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

void BM_ReplayScalingBdf(benchmark::State& state) {
  ReplayWith(state, static_cast<int>(state.range(0)), IntegratorMethod::kCvodeBdf);
}
BENCHMARK(BM_ReplayScalingBdf)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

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
