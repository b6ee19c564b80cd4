// The mission replay with the energy balance of a Helmholtz fluid (issue 9, sec. 2): with the
// perfect gas written as such a fluid it is today's replay; with nitrogen the jets are
// isentropic; tank.fill = "pressure" starts at the sized p_i; states outside the equation's
// validity stop the replay with a NumericalError naming them.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "models/errors.hpp"
#include "models/real_gas.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "tests/sim/replay_support.hpp"
#include "tests/models/ideal_gas_fluid.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace real_gas_mission_test {

using replay_support::MemoryRecorder;
using replay_support::Replayed;
using replay_support::ScenarioPath;
using replay_support::Replay;

double Relative(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

const std::vector<std::string> kReportCases = {
    "inpe3638/case01.toml", "inpe3638/case02.toml", "inpe3638/case03.toml", "inpe3638/case04.toml",
    "inpe3638/case05.toml", "inpe3638/case06.toml", "inpe3638/case07.toml", "inpe3638/case08.toml",
    "inpe3638/case09.toml", "inpe3638/case10.toml"};

/// The largest relative difference of the tank states of two replays, row by row.
double WorstTankDifference(const Replayed& a, const Replayed& b) {
  EXPECT_EQ(a.recorder.rows.size(), b.recorder.rows.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.recorder.rows.size(), b.recorder.rows.size()); ++i) {
    const CorrectionRecord& x = a.recorder.rows[i];
    const CorrectionRecord& y = b.recorder.rows[i];
    for (const auto& [u, v] : {std::pair{x.start, y.start}, std::pair{x.end, y.end}}) {
      worst = std::max({worst, Relative(u.pressure_Pa, v.pressure_Pa), Relative(u.temperature_K, v.temperature_K),
                        Relative(u.gas_mass_kg, v.gas_mass_kg)});
    }
    worst = std::max(worst, Relative(x.achieved_angle_rad, y.achieved_angle_rad));
  }
  return worst;
}

// The first law of models/reference_gas.hpp with the perfect gas written as a Helmholtz fluid
// (tests/models/ideal_gas_fluid.hpp: p = rho R T, u = c_v T) reproduces today's replay (IdealGas,
// the closed-form rate (k-1) T (dm/dt)/m) on the ten report cases, row by row, to 1e-12
// relative: the two right-hand sides agree to rounding (~1e-16), and the integrator at
// rtol 1e-12 takes the same steps. Also with the stagnation mass flow and the isenthalpic
// regulator, whose 2-D Newton solve of T(p_0, h) must return T_tank for a perfect gas.
// Measured worst: printed below.
TEST(EnergyBalanceReplay, PerfectGasFluidReproducesTodaysReplayOnTheReportCases) {
  for (const auto& name : kReportCases) {
    SCOPED_TRACE(name);
    for (const bool stagnation : {false, true}) {
      SCOPED_TRACE(stagnation ? "stagnation mass flow, isenthalpic regulator" : "design mass flow");
      std::vector<std::string> overrides;
      if (stagnation) overrides = {"simulation.mass_flow=stagnation", "feed_line.regulator=isenthalpic"};
      const Replayed today = Replay(name, stagnation ? std::vector<std::string>{"simulation.mass_flow=stagnation"}
                                                     : std::vector<std::string>{});
      const Scenario scenario = LoadScenario(ScenarioPath(name));
      const Fluid fluid = test_fluids::IdealGasFluid(scenario.gas.gas_constant_J_per_kgK, scenario.gas.heat_capacity_ratio);
      ReplayOptions options;
      options.reference_fluid = &fluid;
      const Replayed balance = Replay(name, overrides, options);
      const double worst = WorstTankDifference(balance, today);
      EXPECT_LT(worst, 1e-12);
      RecordProperty(name + (stagnation ? " stagnation" : " design"), fmt::format("{:.3e}", worst));
      EXPECT_EQ(balance.result.corrections_supported, today.result.corrections_supported);
      EXPECT_EQ(balance.result.events, today.result.events);
      EXPECT_LT(Relative(balance.result.initial.pressure_Pa, today.result.initial.pressure_Pa), 1e-14);
    }
  }
}

// During a jet the adiabatic tank expands isentropically: s(m/V, T) of nitrogen at every sample of
// every jet of the default mission (output "full") equals s at the correction's start. The scale:
// the change an isothermal expansion over the same correction would give, R ln(m_start/m_end)
// (~0.3 J/(kg K)). Tolerance 1e-6 of it: the integrator holds m and T to ~1e-12 relative,
// ~1e-9 J/(kg K) of s. The energy balance without its rho (du/drho)_T term misses by ~0.3 of
// the scale (models/reference_gas_test.cpp).
TEST(EnergyBalanceReplay, ReferenceNitrogenJetsAreIsentropic) {
  const Replayed r = Replay("default.toml", {"gas.model=reference", "simulation.output=full", "simulation.corrections=50"});
  const Fluid& n2 = Nitrogen();
  const double volume = r.design.tank_volume_m3;
  int checked = 0;
  double worst = 0.0;
  for (const CorrectionRecord& row : r.recorder.rows) {
    const double s0 = StateFromDensityTemperature(n2, row.start.gas_mass_kg / volume, row.start.temperature_K).entropy_J_per_kgK;
    const double scale = n2.SpecificGasConstant_J_per_kgK() * std::log(row.start.gas_mass_kg / row.end.gas_mass_kg);
    for (const Sample& sample : r.recorder.samples) {
      if (sample.correction != row.index || sample.phase == Phase::kRest) continue;
      const double s = StateFromDensityTemperature(n2, sample.tank.gas_mass_kg / volume, sample.tank.temperature_K).entropy_J_per_kgK;
      worst = std::max(worst, std::fabs(s - s0) / scale);
      ++checked;
    }
  }
  EXPECT_GT(checked, 50 * 10);
  EXPECT_LT(worst, 1e-6);
  RecordProperty("worst_entropy_drift_over_isothermal_change", fmt::format("{:.3e}", worst));
}

// tank.fill = "pressure": the replay starts at the sized p_i, the mass from the equation of state,
// to 1e-10 relative (the density inversion stops at steps of 1e-12). fill = "mass": the sized m_i
// exactly, at the pressure nitrogen then has (Z = 1.007 at 159 bar, 273 K for the default).
TEST(TankFill, PressureFillStartsAtTheSizedPressure) {
  for (const auto& name : kReportCases) {
    SCOPED_TRACE(name);
    const Replayed by_pressure =
        Replay(name, {"gas.model=reference", "tank.fill=pressure", "simulation.corrections=2"});
    EXPECT_LT(Relative(by_pressure.result.initial.pressure_Pa, by_pressure.design.initial_pressure_Pa), 1e-10);
    EXPECT_LT(Relative(by_pressure.recorder.rows.front().start.pressure_Pa, by_pressure.design.initial_pressure_Pa), 1e-10);
    EXPECT_NE(by_pressure.result.initial.gas_mass_kg, by_pressure.design.initial_gas_mass_kg);
    const Replayed by_mass = Replay(name, {"gas.model=reference", "simulation.corrections=2"});
    EXPECT_EQ(by_mass.result.initial.gas_mass_kg, by_mass.design.initial_gas_mass_kg);
    EXPECT_GT(Relative(by_mass.result.initial.pressure_Pa, by_mass.design.initial_pressure_Pa), 1e-3);
  }
  // The ideal gas: both fills are the sizing's state (to rounding, 1e-14).
  const Replayed ideal = Replay("default.toml", {"tank.fill=pressure", "simulation.corrections=2"});
  EXPECT_LT(Relative(ideal.result.initial.gas_mass_kg, ideal.design.initial_gas_mass_kg), 1e-14);
  EXPECT_LT(Relative(ideal.result.initial.pressure_Pa, ideal.design.initial_pressure_Pa), 1e-14);
}

// The isenthalpic regulator with the stagnation mass flow: the nozzles' T_0 is the throttled
// gas's, some tens of kelvin below the tank's, so eq. 4.45 passes more gas per jet than the
// isothermal regulator (at the same tank state by sqrt(T_tank/T_0), ~6 %); the first jet's mass
// flow at the start of life shows it (the event-free first jet: from the gas used).
TEST(IsenthalpicRegulatorReplay, ColderNozzleGasPassesMoreMass) {
  const std::vector<std::string> common = {"gas.model=reference", "simulation.mass_flow=stagnation", "simulation.corrections=3"};
  std::vector<std::string> isenthalpic = common;
  isenthalpic.push_back("feed_line.regulator=isenthalpic");
  const Replayed cold = Replay("default.toml", isenthalpic);
  const Replayed warm = Replay("default.toml", common);
  const double ratio = cold.recorder.rows.front().gas_used_kg / warm.recorder.rows.front().gas_used_kg;
  // T_0 of nitrogen throttled from 160.5 bar, 273 K to 3 bar (models/reference_gas_test.cpp: 20-40 K colder).
  EXPECT_GT(ratio, std::sqrt(273.0 / 253.0));
  EXPECT_LT(ratio, std::sqrt(273.0 / 233.0));
}

// The throttle's Newton solve is warm-started from the last right-hand side's outlet state; the
// recording (output = "full") must not change what is computed: the same rows, bit for bit.
TEST(IsenthalpicRegulatorReplay, FullOutputComputesTheSameReplay) {
  const std::vector<std::string> physics = {"gas.model=reference", "simulation.mass_flow=stagnation",
                                            "feed_line.regulator=isenthalpic", "simulation.corrections=30"};
  std::vector<std::string> full = physics;
  full.push_back("simulation.output=full");
  const Replayed a = Replay("default.toml", physics);
  const Replayed b = Replay("default.toml", full);
  ASSERT_EQ(a.recorder.rows.size(), b.recorder.rows.size());
  for (std::size_t i = 0; i < a.recorder.rows.size(); ++i) {
    EXPECT_EQ(a.recorder.rows[i].end.pressure_Pa, b.recorder.rows[i].end.pressure_Pa) << i;
    EXPECT_EQ(a.recorder.rows[i].end.temperature_K, b.recorder.rows[i].end.temperature_K) << i;
    EXPECT_EQ(a.recorder.rows[i].achieved_angle_rad, b.recorder.rows[i].achieved_angle_rad) << i;
  }
  EXPECT_GT(b.recorder.samples.size(), 30u * 8u);
}

// gas.reference_evaluation = "tabulated" (models/reference_table.hpp) flies the pessimistic
// physics (reference gas, isenthalpic regulator, stagnation flow, wall) of the default design
// within 1e-8 of the direct equation, row by row over 200 corrections (tank p, T, m and the angle
// achieved): the table's 1e-8 in the properties (tests/models/reference_table_test.cpp) moves the
// states by no more (measured worst 1.5e-9: printed). And the
// table is in use: the two replays are not the same to the bit.
TEST(ReferenceGasReplay, TabulatedEquationFliesTheDirectOnesMission) {
  const std::vector<std::string> physics = {"gas.model=reference", "simulation.mass_flow=stagnation",
                                            "feed_line.regulator=isenthalpic", "tank.heat_transfer=wall",
                                            "simulation.corrections=200"};
  std::vector<std::string> tabulated = physics;
  tabulated.push_back("gas.reference_evaluation=tabulated");
  const Replayed direct = Replay("montecarlo.toml", physics);
  const Replayed table = Replay("montecarlo.toml", tabulated);
  const double worst = WorstTankDifference(table, direct);
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(worst, 0.0);
  EXPECT_EQ(table.result.corrections_supported, direct.result.corrections_supported);
  std::printf("tabulated against direct: worst %.3g relative\n", worst);
}

// A tank too cold for the table's box (nitrogen at 110 K: the box would end at 130 K, below
// 1.1 T_c = 139 K) is the direct equation's no solution, with its message, not an exit 1 of the
// table's set-up (seen failing: std::invalid_argument "the tabulated equation of state needs a box").
TEST(ReferenceGasReplay, TabulatedEquationOfAStateInTheDomeIsTheDirectOnesNoSolution) {
  for (const char* evaluation : {"gas.reference_evaluation=direct", "gas.reference_evaluation=tabulated"}) {
    try {
      Replay("default.toml", {"gas.model=reference", "satellite.temperature_K=110", evaluation});
      ADD_FAILURE() << evaluation << ": no NoSolutionError";
    } catch (const NoSolutionError& error) {
      EXPECT_NE(std::string(error.what()).find("inside the two-phase dome"), std::string::npos) << evaluation;
    }
  }
}

// States outside the equation's validity. At t = 0 (the tank, the tank filled to p_i, its gas
// throttled to p_0b) the model has no solution for these variables: NoSolutionError (exit 3, as
// assess and properties say of such a state; issue 20 item 11), found before any phase. A state
// the replay reaches later (the tank cooling, without re-warming, until its throttled gas is in
// the dome) ends the integration: a NumericalError (exit 4) naming the correction, the phase and
// the state the equation refused.
TEST(ReferenceGasReplay, StatesOutsideValidityAreNamed) {
  // Below the triple point at t = 0.
  try {
    Replay("default.toml", {"gas.model=reference", "satellite.temperature_K=50"});
    ADD_FAILURE() << "no NoSolutionError";
  } catch (const NoSolutionError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.equation(), "Span et al. (2000) nitrogen EOS");
    EXPECT_NE(message.find("at t = 0, the tank gas"), std::string::npos) << message;
    EXPECT_NE(message.find("below the triple point"), std::string::npos) << message;
  }
  // Throttled into the dome at t = 0: nitrogen at 140 K to 3 bar.
  try {
    Replay("default.toml", {"gas.model=reference", "satellite.temperature_K=140", "simulation.mass_flow=stagnation",
                            "feed_line.regulator=isenthalpic"});
    ADD_FAILURE() << "no NoSolutionError";
  } catch (const NoSolutionError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("at t = 0, the nitrogen throttled at constant enthalpy from the tank (140 K"),
              std::string::npos) << message;
    EXPECT_NE(message.find("no valid single-phase state"), std::string::npos) << message;
  }
  // fill = "pressure" at a (p_i, T_i) where nitrogen is no gas.
  EXPECT_THROW(Replay("default.toml", {"gas.model=reference", "tank.fill=pressure", "satellite.temperature_K=100"}),
               NoSolutionError);
  // Valid at t = 0 (164 K throttles to a gas at 3 bar), never re-warmed (tau = 1e9 s): the tank
  // cools correction by correction until, in correction 4, the equation refuses the state.
  try {
    Replay("default.toml", {"gas.model=reference", "satellite.temperature_K=164", "simulation.mass_flow=stagnation",
                            "feed_line.regulator=isenthalpic", "simulation.rewarming=relaxation",
                            "simulation.rewarming_time_constant_s=1e9"});
    ADD_FAILURE() << "no NumericalError";
  } catch (const NumericalError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("correction 4"), std::string::npos) << message;
    EXPECT_NE(message.find("second_jet"), std::string::npos) << message;
    EXPECT_NE(message.find("refused by the equation of state"), std::string::npos) << message;
  }
}

// A tank never re-warmed (relaxation with tau = 1e9 s, no wall): the default design's nitrogen cools
// along its isentrope correction by correction until, in correction 940's second jet, the gas meets
// the equation's two-phase dome on its vapour side (90.35 K, 3.71 bar, 7.9 % of the load). The gas
// would condense there: a limit of the single-phase tank, not its end (the vapour would flow on at
// the vapour pressure, above p_f here: still regulated), so no exhaustion but a NoSolutionError
// (exit 3) naming the correction, the phase, the time, p, T and the limit. Before: the integrator
// crawled into the refused states until ARK_TOO_MUCH_WORK, a NumericalError (exit 4; seen failing:
// the baseline binary's exit 4 on these keys). The state named lies on the dome: its p is the
// saturation pressure at its T (models/real_gas.hpp SaturationFromTemperature, the phase
// equilibrium of the equation itself) to 1e-4: the message's 6 digits of T (5e-5 K) move p_sat by
// 4e-6 (d ln p_sat/dT = 0.08 /K at 90 K), its 6 of p by 5e-7, and the last accepted state is within
// the integrator's smallest steps of the dome (its density is rho'' to the 6 digits printed).
TEST(ReferenceGasReplay, ATankGasThatReachesTheDomeIsTheModelsLimitNamed) {
  try {
    Replay("default.toml", {"gas.model=reference", "simulation.rewarming=relaxation",
                            "simulation.rewarming_time_constant_s=1e9"});
    ADD_FAILURE() << "no NoSolutionError";
  } catch (const NoSolutionError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.equation(), "Span et al. (2000) nitrogen EOS");
    EXPECT_NE(message.find("correction 940, phase second_jet at t = "), std::string::npos) << message;
    EXPECT_NE(message.find("the tank gas reached its saturated vapour line, the two-phase dome, at p = "),
              std::string::npos) << message;
    EXPECT_NE(message.find("expanded further it would condense"), std::string::npos) << message;
    double pressure_Pa = 0.0, temperature_K = 0.0;
    const std::size_t at = message.find("at p = ");
    ASSERT_EQ(std::sscanf(message.c_str() + at, "at p = %lf Pa, T = %lf K", &pressure_Pa, &temperature_K), 2) << message;
    const SaturationState saturation = SaturationFromTemperature(FluidOf(Gas::kNitrogen), temperature_K);
    EXPECT_LT(std::abs(pressure_Pa / saturation.pressure_Pa - 1.0), 1e-4) << message;
    EXPECT_GT(pressure_Pa, 3.0e5);  // above p_f = 3.13 bar: the regulator still held
  } catch (const NumericalError& error) {
    ADD_FAILURE() << "a NumericalError: " << error.what();
  }
}

// Past N_c in closed loop the second jet, no longer regulated, fires on to stop the turn (its cap is
// 0.9 of the interval) and the adiabatic tank's nitrogen expands until it is as cold as the
// equation of state goes (the triple point, 63.151 K) long before the mass floor (1e-9 m_i): a few
// kPa of gas the equation cannot follow further. That is the tank exhausted, as the blowdown ends
// at its validity_limit (sim/blowdown.cpp), not a numerical failure (it was ARK_TOO_MUCH_WORK on
// the refused states, exit 4): N_c = 10 corrections supported, the tank exhausted in the 11th's
// second jet where the gas reaches the feed's lowest_temperature witness, T_min (1 + 1e-3), the
// blowdown's margin (a step must be able to cross it without its stages falling below T_min).
TEST(ReferenceGasReplay, GasAtTheEquationsLowestTemperatureIsTheTankExhausted) {
  const Replayed r = Replay("default.toml", {"mission.corrections=10", "simulation.control=closed_loop",
                                             "gas.model=reference", "simulation.continue_until_depleted=true"});
  const MissionResult& result = r.result;
  EXPECT_EQ(result.corrections_simulated, 11);
  EXPECT_EQ(result.corrections_supported, 10);
  EXPECT_EQ(result.termination, Termination::kDesignFailed);
  EXPECT_NE(result.termination_message.find("the tank exhausted in correction 11"), std::string::npos)
      << result.termination_message;
  EXPECT_NE(result.termination_message.find("lowest temperature of the Span et al. (2000) nitrogen EOS (its triple point"),
            std::string::npos) << result.termination_message;
  ASSERT_TRUE(result.tank_exhausted_time_s.has_value());
  ASSERT_FALSE(r.recorder.events.empty());
  const EventRecord& exhausted = r.recorder.events.back();
  EXPECT_EQ(exhausted.kind, EventKind::kTankExhausted);
  EXPECT_EQ(exhausted.correction, 11);
  EXPECT_EQ(exhausted.phase, Phase::kSecondJet);
  EXPECT_EQ(exhausted.time_s, *result.tank_exhausted_time_s);
  EXPECT_GT(exhausted.before.thrust_N, 0.0);
  EXPECT_EQ(exhausted.after.thrust_N, 0.0);
  // The end state is the event's: the gas at T_min (1 + 1e-3) to the root's location. ARKODE
  // places a root within 100 ulps of (|t| + |h|) in time (arkRootfind's ttol), here ~1e-13 s
  // of a jet's ~1 s, where T falls at < 1e3 K/s: 1e-10 K, 2e-12 of T; 1e-9 relative bounds it
  // (measured: 1 ulp below T_floor).
  const double floor_K = 63.151 * (1.0 + 1e-3);
  EXPECT_NEAR(result.end_state.temperature_K / floor_K, 1.0, 1e-9) << result.end_state.temperature_K;
  EXPECT_NEAR(exhausted.before.tank.temperature_K / floor_K, 1.0, 1e-9);
  // Still gas, well above the mass floor: what the equation stops, not the gas.
  EXPECT_GT(result.end_state.gas_mass_kg, 1e3 * 1e-9 * r.design.initial_gas_mass_kg);
  EXPECT_LT(result.end_state.pressure_Pa, 1e4);  // a few kPa: empty for the mission
  std::printf("exhausted at %.17g K (T_floor %+.3e relative), %.6g Pa, %.6g kg\n", result.end_state.temperature_K,
              result.end_state.temperature_K / floor_K - 1.0, result.end_state.pressure_Pa, result.end_state.gas_mass_kg);
}

// Open loop, argon at p_0b = 0.5 bar (p_f = 1.12 bar, below twice argon's 0.69 bar at its triple
// point: the regulated jets watch the floor too): past N_c = 10 the 11th correction's first jet,
// unregulated, takes the gas to 1.001 times the triple point (83.806 K, Tegeler et al. 1999) with
// its 0.44 s not yet flown (ARK_TOO_MUCH_WORK before). The tank is exhausted there: the rest of
// that jet and the second jet, which starts with the gas at the floor, take no gas; the rest
// re-warms it, and the 12th correction's first jet fires again, to the floor again.
TEST(ReferenceGasReplay, OpenLoopJetAtTheLowestTemperatureExhaustsTheTank) {
  const Replayed r = Replay("default.toml", {"mission.corrections=10", "simulation.corrections=12", "gas.model=reference",
                                             "gas.name=argon", "gas.gas_constant_J_per_kgK=208.13",
                                             "gas.heat_capacity_ratio=1.667", "design.stagnation_pressure_Pa=0.5e5"});
  ASSERT_EQ(r.recorder.rows.size(), 12U);
  EXPECT_EQ(r.result.termination, Termination::kScheduleCompleted);
  EXPECT_EQ(r.result.corrections_supported, 9);  // open loop: the 10th's second jet drops out (as before)
  const double floor_K = 83.806 * (1.0 + 1e-3);
  std::vector<const EventRecord*> exhausted;
  for (const EventRecord& event : r.recorder.events) {
    if (event.kind == EventKind::kTankExhausted) exhausted.push_back(&event);
  }
  ASSERT_EQ(exhausted.size(), 2U);
  for (int i = 0; i < 2; ++i) {
    const EventRecord& event = *exhausted[static_cast<std::size_t>(i)];
    EXPECT_EQ(event.correction, 11 + i);
    EXPECT_EQ(event.phase, Phase::kFirstJet);
    EXPECT_LT(event.local_time_s, r.design.firing_time_s);
    EXPECT_NEAR(event.before.tank.temperature_K / floor_K, 1.0, 1e-9);  // the root's location, as above
    EXPECT_EQ(event.after.thrust_N, 0.0);
  }
  // No gas after the event in correction 11: its end is the event's tank, to the bit (the coast
  // and the second jet hold it; the second starts exhausted, the gas at the floor).
  const CorrectionRecord& eleventh = r.recorder.rows[10];
  EXPECT_EQ(eleventh.end.gas_mass_kg, exhausted[0]->before.tank.gas_mass_kg);
  EXPECT_EQ(eleventh.end.temperature_K, exhausted[0]->before.tank.temperature_K);
  EXPECT_FALSE(eleventh.supported);
  EXPECT_NE(r.result.termination_message.find("the tank exhausted in correction 11, first_jet"), std::string::npos)
      << r.result.termination_message;
  EXPECT_NE(r.result.termination_message.find("Tegeler et al. (1999) argon EOS (its triple point"), std::string::npos)
      << r.result.termination_message;
}

}  // namespace
}  // namespace coldgas::sim
