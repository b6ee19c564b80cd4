// Speed of a timeline's attitude hold (sim/profiles/hold.hpp, issue 21) alone: the issue's hold
// (a 0.5 deg deadband against 1e-5 N m per axis plus a cyclic 2e-5 N m at a 95-minute period) on
// the default design with 2 ms pulses, for 30 days and a year, in one axis (the coasts in closed
// form) and in three with a full inertia tensor (the coasts integrated to the activity's
// witnesses). The issue's goal for the whole 3-year timeline: within 10 s on one core, ~1e5-1e6
// pulses, so ~10 us a pulse and its coast. Counters: pulses, and pulses per second of CPU.
// Run: bench_hold (--benchmark_repetitions=3 on a shared machine; compare CPU time).
//
// Measured (2-core build machine shared with other sessions, load 11-13; CPU time, one run each,
// 2026-12-24; the default design sized for 4000 corrections, so that the load lasts the year in
// three axes):
//   one axis,    30 days    46 ms    25 074 pulses  1.8 us a pulse   (1 step, 7 RHS: the pulse's one
//                                                                      Dormand-Prince step; the coast
//                                                                      in closed form)
//   one axis,    1 year    537 ms   304 997 pulses  1.8 us a pulse
//   three axes,  30 days   156 ms    73 911 pulses  2.1 us a pulse   (the coasts as Taylor series,
//                                                                      models/rigid_coast.hpp: 1.11
//                                                                      series steps a pulse)
//   three axes,  30 days   676 ms    73 863 pulses  9.2 us a pulse   (...Integrated: the coasts
//                                                                      integrated at rtol 1e-12, 5.9
//                                                                      steps and 57 RHS a pulse: the
//                                                                      series' reference)
//   three axes,  1 year    1.99 s   897 392 pulses  2.2 us a pulse   (integrated, before the series:
//                                                                      9.33 s, 898 110 pulses)
// The two three-axis 30-day runs part after ~1.6 days (the limit cycle is neutral: the series'
// and the integrator's last bits walk apart, tests/sim/mission_hold_test.cpp), so their pulses
// and gas differ by 0.07 % here; a change of the series' last bits alone moves them by as much.
// The gas against the budget's one-sided closed form (gas_over_one_sided): 1.077 in one axis,
// 1.058 in three: the cyclic torque (2e-5 against 1e-5 N m) reverses the disturbance twice an
// orbit, and each reversal sends the body across the deadband to the other edge, which its pulses
// must stop (the budget's two-sided term, HoldTwoSidedGas, is the floor without disturbance).
// (Before the coast's first step from the last coast, without the rate-reversal witnesses and
// with the error taken once for the three witnesses: three axes, 30 days, 1655 ms.)
#include <benchmark/benchmark.h>

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "models/budget.hpp"
#include "models/equation_of_state.hpp"
#include "models/sizing.hpp"
#include "sim/plant_factory.hpp"
#include "sim/profiles/hold.hpp"
#include "sim/recorders.hpp"
#include "sim/simulator.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace coldgas;

constexpr double kDay_s = 86400.0;
constexpr double kDeg = std::numbers::pi / 180.0;

Maneuver IssueHold(double days) {
  Maneuver hold;
  hold.kind = ManeuverKind::kHold;
  hold.deadband_rad = 0.5 * kDeg;
  hold.rate_limit_rad_per_s = 0.05 * kDeg;
  hold.pulse_s = 0.002;
  hold.disturbance_torque_Nm = {1e-5, 1e-5, 1e-5};
  hold.cyclic_torque_Nm = {2e-5, 2e-5, 2e-5};
  hold.cyclic_period_s = 95.0 * 60.0;
  hold.end_s = days * kDay_s;
  return hold;
}

void Hold(benchmark::State& state, const std::vector<std::string>& overrides, double days, bool integrated = false) {
  // The default design sized for 4000 corrections: a load (~8 kg) that lasts a year of the
  // issue's hold in three axes (~4 kg; the default's ~2 kg runs out in about half of it).
  std::vector<std::string> sized = {"mission.corrections=4000"};
  sized.insert(sized.end(), overrides.begin(), overrides.end());
  Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml", sized);
  const SizingResult design = SizeDesign(scenario);
  const Maneuver hold = IssueHold(days);
  scenario.timeline = {hold};
  const IdealGas gas{scenario.gas.gas_constant_J_per_kgK, scenario.gas.heat_capacity_ratio};
  const double start_K = scenario.satellite.temperature_K;
  auto plant = sim::MakeReplayPlant(gas, scenario, scenario.simulation, design, start_K);
  sim::SimulatorOptions options;
  options.integrator.relative_tolerance = scenario.simulation.relative_tolerance;
  options.integrator.method = scenario.simulation.integrator;
  options.design_mass_flow_kg_per_s = design.mass_flow_kg_per_s;
  sim::NullRecorder recorder;
  long pulses = 0;
  double gas_kg = 0.0;
  bool completed = false;
  sim::IntegratorCounters counters;
  long series_steps = 0;
  for (auto _ : state) {
    sim::Simulator<IdealGas> simulator(*plant, options, recorder);
    sim::ReplayContext context = sim::StartContext(*plant, start_K);
    simulator.Reinit(context, 0.0);
    sim::HoldProfile<IdealGas> profile(simulator, {}, hold, 0, scenario.simulation.correction_axis);
    profile.IntegrateCoasts(integrated);
    const sim::ActivityOutcome out = profile.Fly(context, 0.0, hold.end_s);
    pulses = out.pulses;
    gas_kg = out.gas_kg;
    completed = out.completed;
    counters = simulator.counters();
    series_steps = profile.series_steps();
    benchmark::DoNotOptimize(out.gas_kg);
  }
  // The replay's gas against the budget's one-sided closed form (models/budget.hpp): one axis the
  // axis's torque, three axes HoldOneSidedGas.
  BudgetInputs in;
  in.inertia_kgm2 = scenario.simulation.inertia_tensor_kgm2.value_or(std::array<double, 9>{
      scenario.satellite.inertia_kgm2, 0, 0, 0, scenario.satellite.inertia_kgm2, 0, 0, 0, scenario.satellite.inertia_kgm2});
  in.arm_m = scenario.satellite.thruster_arm_m;
  in.nozzles = scenario.thrusters.count;
  in.thrust_N = design.thrust_N;
  in.mass_flow_kg_per_s = design.mass_flow_kg_per_s;
  const double one_sided_kg =
      scenario.simulation.attitude == AttitudeModel::kThreeAxis
          ? HoldOneSidedGas(in, hold)
          : AbsoluteTorqueImpulse(hold.disturbance_torque_Nm[2], hold.cyclic_torque_Nm[2], hold.cyclic_period_s, 0.0,
                                  hold.end_s) * in.mass_flow_kg_per_s / (in.thrust_N * in.arm_m);
  state.counters["gas_over_one_sided"] = gas_kg / one_sided_kg;
  state.counters["pulses"] = static_cast<double>(pulses);
  state.counters["completed"] = completed ? 1.0 : 0.0;
  state.counters["steps_per_pulse"] = static_cast<double>(counters.steps) / static_cast<double>(pulses);
  state.counters["rhs_per_pulse"] = static_cast<double>(counters.rhs_evaluations) / static_cast<double>(pulses);
  state.counters["roots_per_pulse"] = static_cast<double>(counters.root_evaluations) / static_cast<double>(pulses);
  state.counters["series_steps_per_pulse"] = static_cast<double>(series_steps) / static_cast<double>(pulses);
  state.counters["pulses_per_s"] = benchmark::Counter(static_cast<double>(pulses), benchmark::Counter::kIsIterationInvariantRate);
}

const std::string kTensor = "satellite.inertia_tensor_kgm2=[[9.7, 0.2, 0.3], [0.2, 8, -0.1], [0.3, -0.1, 11]]";

void BM_HoldSingleAxis30Days(benchmark::State& state) { Hold(state, {}, 30.0); }
BENCHMARK(BM_HoldSingleAxis30Days)->Unit(benchmark::kMillisecond);
void BM_HoldSingleAxisYear(benchmark::State& state) { Hold(state, {}, 365.0); }
BENCHMARK(BM_HoldSingleAxisYear)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_HoldThreeAxes30Days(benchmark::State& state) { Hold(state, {"simulation.attitude=three_axis", kTensor}, 30.0); }
BENCHMARK(BM_HoldThreeAxes30Days)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_HoldThreeAxes30DaysIntegrated(benchmark::State& state) {
  Hold(state, {"simulation.attitude=three_axis", kTensor}, 30.0, true);
}
BENCHMARK(BM_HoldThreeAxes30DaysIntegrated)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_HoldThreeAxesYear(benchmark::State& state) { Hold(state, {"simulation.attitude=three_axis", kTensor}, 365.0); }
BENCHMARK(BM_HoldThreeAxesYear)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
