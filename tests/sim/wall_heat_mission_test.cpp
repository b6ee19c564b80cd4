// The replay with the tank wall (tank.heat_transfer = "wall", issue 9 sec. 3): the energy of gas,
// wall and structure is conserved; a wall pinned to the structure with a huge inner coefficient
// re-warms the rests to the report's equilibrium; a wall that exchanges nothing is the adiabatic
// replay (jets isentropic, rests without re-warming).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "models/real_gas.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "tests/sim/replay_support.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace wall_heat_mission_test {

using replay_support::MemoryRecorder;
using replay_support::Replayed;
using replay_support::ScenarioPath;

/// The default scenario with the overrides, sized and replayed.
Replayed Replay(const std::vector<std::string>& overrides) { return replay_support::Replay("default.toml", overrides); }

double Relative(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

// Energy conservation over the whole default mission (1000 corrections, two years): the gas's
// m u + the wall's C_w T_w + the enthalpy the jets carried out - the heat the structure gave is
// what it was at t = 0, to 1e-9 of the energy scale (the load's m_i c_p T_i plus the wall's
// C_w T_i; the bound). The ledger states are integrated with the others in the jets and
// coasts, and summed from the closed form's heats in the rests, where the gas ends in the state
// with the heat it took (sim/mission.cpp, ClosedFormWallRest): measured 2e-14 (perfect gas) and
// 3e-15 (reference gas, isenthalpic, stagnation flow). A missing
// term (Q_wall not in the gas, or a wrong c_v in q = Q/(m c_v)) breaks it by orders of magnitude
// since the wall gives the gas ~10 % of its energy over the mission (checked below).
void ExpectEnergyConserved(const std::vector<std::string>& overrides, std::size_t corrections = 1000,
                           bool may_be_stiff = false) {
  const Replayed r = Replay(overrides);
  const WallLedger& w = r.result.wall;
  ASSERT_GT(w.wall_heat_capacity_J_per_K, 0.0);
  const auto [imbalance, scale_J] = replay_support::WallEnergyLedger(r);
  std::printf("energy imbalance %.3e of %.6g J; heat wall->gas %.6g J, structure->wall %.6g J, enthalpy out %.6g J\n",
              imbalance, scale_J, w.heat_to_gas_J, w.heat_from_structure_J, w.enthalpy_out_J);
  EXPECT_LT(imbalance, 1e-9);
  EXPECT_GT(w.heat_to_gas_J, 0.01 * scale_J);  // the wall does matter
  EXPECT_EQ(r.recorder.rows.size(), corrections);
  if (!may_be_stiff) {
    EXPECT_EQ(w.stiff_phases, 0);  // the correlation's exchange: never stiff
  }
}

// Issue 20 item 1: where the exchange pins the gas to its wall (tank.inner_coefficient_scale =
// 1000), Ra sits at 1e9 through the jets and convection_turbulent chattered: each side's h drove
// Ra straight back across (34,000 roots in 8 s, no progress, a hang at correction 204). Past
// kMaxConvectionSwitchesPerPhase switches the side is held for the rest of the phase: the replay
// ends, the ledger closes, and that happened in some phases (convection_freezes). Not stiff: the
// gas's time constant against the wall is still ~1 s against phases of ~0.5 s.
TEST(WallHeatReplay, AChatteringConvectionWitnessIsHeldAndTheReplayEnds) {
  const Replayed r = Replay({"tank.heat_transfer=\"wall\"", "tank.inner_coefficient_scale=1000"});
  EXPECT_EQ(r.recorder.rows.size(), 1000U);
  EXPECT_GT(r.result.wall.convection_freezes, 0);
  EXPECT_EQ(r.result.wall.stiff_phases, 0);
  ExpectEnergyConserved({"tank.heat_transfer=\"wall\"", "tank.inner_coefficient_scale=1000"});
}

// Issue 20 item 1: a wall pinned to the structure (G = 1e9 W/K: C_w/G ~ 3 us) made every jet
// stiff; the explicit default crawled at its stability limit (~1e5 steps a correction, hours for
// the mission). Such phases are integrated by CVODE BDF (kStiffTimeConstantFraction): the replay
// ends in about a second with the ledger closed. The same for an inner coefficient at its bound.
TEST(WallHeatReplay, StiffWallPhasesAreIntegratedImplicitly) {
  for (const char* forced : {"tank.wall_to_structure_W_per_K=1e9", "tank.inner_coefficient_scale=1e6"}) {
    const Replayed r = Replay({"tank.heat_transfer=\"wall\"", forced});
    EXPECT_EQ(r.recorder.rows.size(), 1000U) << forced;
    EXPECT_GT(r.result.wall.stiff_phases, 0) << forced;
    EXPECT_LT(r.result.counters.steps, 2'000'000) << forced;  // measured ~2e5 and ~5e4; ERK alone took ~1e8
    ExpectEnergyConserved({"tank.heat_transfer=\"wall\"", forced}, 1000, true);
  }
}

TEST(WallHeatReplay, EnergyOfGasWallAndStructureIsConservedIdealGas) {
  ExpectEnergyConserved({"tank.heat_transfer=\"wall\""});
}

TEST(WallHeatReplay, EnergyOfGasWallAndStructureIsConservedReferenceGasIsenthalpic) {
  ExpectEnergyConserved({"tank.heat_transfer=\"wall\"", "gas.model=\"reference\"", "feed_line.regulator=\"isenthalpic\"",
                         "simulation.mass_flow=\"stagnation\""});
}

// The wall takes every gas of coldgas (issue 23): helium and argon, each with its own transport
// correlations in the film (models/real_gas.hpp), perfect and reference; the same ledger closes.
const std::vector<std::string> kHelium = {"gas.name=\"helium\"", "gas.gas_constant_J_per_kgK=2077.26",
                                          "gas.heat_capacity_ratio=1.6667"};
const std::vector<std::string> kArgon = {"gas.name=\"argon\"", "gas.gas_constant_J_per_kgK=208.13",
                                         "gas.heat_capacity_ratio=1.6667"};
std::vector<std::string> With(std::vector<std::string> gas, const std::vector<std::string>& more) {
  gas.insert(gas.end(), more.begin(), more.end());
  return gas;
}
TEST(WallHeatReplay, EnergyIsConservedWithHeliumAndArgon) {
  for (const auto& gas : {kHelium, kArgon}) {
    SCOPED_TRACE(gas[0]);
    ExpectEnergyConserved(With(gas, {"tank.heat_transfer=\"wall\""}));
    ExpectEnergyConserved(With(gas, {"tank.heat_transfer=\"wall\"", "gas.model=\"reference\""}));
  }
}

// Past the end of life (1400 corrections scheduled) the tank blows down unregulated to grams, whose
// time constant against the wall falls to milliseconds: stiff in the jets and coasts (the rests are
// in closed form whatever the mass), so this replay runs with CVODE's BDF (with the explicit
// default it took 2.1e6 steps, 7 s; BDF 0.4 s), and the ledger must still close.
TEST(WallHeatReplay, EnergyIsConservedPastTheEndOfLifeDownToGrams) {
  ExpectEnergyConserved({"tank.heat_transfer=\"wall\"", "simulation.corrections=1400", "simulation.integrator=\"cvode-bdf\""},
                        1400, true);
}

// A wall pinned to the structure (G = 1e6 W/K: C_w/G ~ 1 ms) and an inner coefficient 1e4 times
// the correlation's (the gas's m c_v/(h A) from ~1e3 s to ~0.1 s) re-warm every rest of 63072 s
// to T_i: every correction starts at T_i as in the report's "equilibrium", to 1e-9 relative
// (e^-(rest/tau) is nil; what is left is the integrator's tolerance, BDF for the stiff system).
// With the default wall (G = 0.5 W/K) the rest does not get there: the gas starts ~1.6e-7 below
// T_i (measured), so the check (> 1e-8) tells the two apart.
TEST(WallHeatReplay, PinnedWallWithHugeInnerCoefficientRewarmsToTheEquilibrium) {
  const std::vector<std::string> common = {"tank.heat_transfer=\"wall\"", "simulation.corrections=5",
                                           "simulation.integrator=\"cvode-bdf\""};
  std::vector<std::string> pinned = common;
  pinned.push_back("tank.wall_to_structure_W_per_K=1e6");
  pinned.push_back("tank.inner_coefficient_scale=1e4");
  const Replayed r = Replay(pinned);
  const Replayed equilibrium = Replay({"simulation.corrections=5", "simulation.integrator=\"cvode-bdf\""});
  ASSERT_EQ(r.recorder.rows.size(), 5u);
  const double t_i = r.scenario.satellite.temperature_K;
  for (const CorrectionRecord& row : r.recorder.rows) {
    EXPECT_LT(Relative(row.start.temperature_K, t_i), 1e-9) << row.index;
    EXPECT_LT(Relative(row.start.wall_temperature_K, t_i), 1e-9) << row.index;
  }
  // The same rest start as the equilibrium model: the start pressure of correction n is that of
  // the gas left at T_i (the jets differ: with this coefficient they are nearly isothermal).
  for (std::size_t i = 0; i < r.recorder.rows.size(); ++i) {
    const TankState& s = r.recorder.rows[i].start;
    const TankState& e = equilibrium.recorder.rows[i].start;
    EXPECT_LT(Relative(s.pressure_Pa / s.gas_mass_kg, e.pressure_Pa / e.gas_mass_kg), 1e-9) << i;
  }
  const Replayed loose = Replay(common);
  EXPECT_GT(Relative(loose.recorder.rows.back().start.temperature_K, t_i), 1e-8);
}

// No exchange at all (G = 0, inner coefficient x 0): the jets are the adiabatic replay's, the
// rests change nothing, the wall stays at T_i.
// - correction 1 equals the adiabatic replay's to 1e-12 relative (the same right-hand side for the
//   gas and attitude, bit for bit; the integrator's error norm now counts eight states instead
//   of four, so its steps may differ at the tolerance, rtol 1e-12);
// - each rest is exact: T at the start of n+1 is T at the end of n, bit for bit (zero rates);
// - the perfect gas without re-warming expands isentropically over the whole mission:
//   T_n = T_i (m_n/m_i)^(k-1) (eq. 2.38 with the rests removed), to 1e-10 relative (the
//   integrator's 1e-12 per step over ~2000 jets).
TEST(WallHeatReplay, NoExchangeIsTheAdiabaticReplayWithoutRewarming) {
  const Replayed wall =
      Replay({"tank.heat_transfer=\"wall\"", "tank.wall_to_structure_W_per_K=0", "tank.inner_coefficient_scale=0"});
  const Replayed adiabatic = Replay({});
  const CorrectionRecord& a = adiabatic.recorder.rows.front();
  const CorrectionRecord& w = wall.recorder.rows.front();
  EXPECT_LT(Relative(w.end.temperature_K, a.end.temperature_K), 1e-12);
  EXPECT_LT(Relative(w.end.gas_mass_kg, a.end.gas_mass_kg), 1e-12);
  EXPECT_LT(Relative(w.end.pressure_Pa, a.end.pressure_Pa), 1e-12);
  EXPECT_LT(Relative(w.achieved_angle_rad, a.achieved_angle_rad), 1e-12);
  EXPECT_TRUE(std::isnan(a.end.wall_temperature_K));
  const double t_i = wall.scenario.satellite.temperature_K;
  const double k = wall.scenario.gas.heat_capacity_ratio;
  const double m_i = wall.result.initial.gas_mass_kg;
  double worst = 0.0;
  for (std::size_t i = 0; i < wall.recorder.rows.size(); ++i) {
    const CorrectionRecord& row = wall.recorder.rows[i];
    EXPECT_EQ(row.start.wall_temperature_K, t_i);
    EXPECT_EQ(row.end.wall_temperature_K, t_i);
    if (i > 0) {
      EXPECT_EQ(row.start.temperature_K, wall.recorder.rows[i - 1].end.temperature_K);
    }
    if (!row.regulated) break;
    worst = std::max(worst, Relative(row.end.temperature_K, t_i * std::pow(row.end.gas_mass_kg / m_i, k - 1.0)));
  }
  std::printf("worst departure from the isentrope: %.3e\n", worst);
  EXPECT_LT(worst, 1e-10);
  EXPECT_EQ(wall.result.wall.heat_to_gas_J, 0.0);
  EXPECT_EQ(wall.result.wall.heat_from_structure_J, 0.0);
}

// The closed-form rest (sim/mission.cpp, ClosedFormWallRest), and the closed-form coast before it
// (ClosedFormWallCoast, open loop), against the same rest and coast integrated by the ODE solver
// at the scenario's rtol 1e-12 (ReplayOptions::integrate_wall_rests; the film held at the
// correction's start in both). What differs is only the conductance H = s_h h A: the closed form
// holds it over each piece at the mean of its ends (kWallRestConductanceChange = 0.1), the
// integrator follows h(|T_w - T|) continuously; and for the reference gas the closed form's m c_v
// is the rest's start value (the integrated rest's follows T). Compared: the temperatures where
// the next correction starts, relative to what the rest changed (T_start(n+1) - T_end(n), ~0.1 K);
// the tolerance is stated with the measured figure at each call.
/// The agreement asked of the closed form, relative to what the rest changed. Measured (10, 5 and
/// 3 corrections below): the gas 2.7e-6 (perfect gas), 1.5e-5 (reference gas: its c_v held at the
/// rest's start adds to the held H), 2.7e-6 (free rest), i.e. <= 2.4e-6 K of a ~0.1 K rest; the
/// wall 7.0e-3, 5.6e-3, 7.0e-3 of its smaller change (the structure's heat and the gas's nearly
/// cancel in it), <= 7.8e-7 K. The bounds are ~7x and ~4x those: a conductance held at the
/// rest's start instead of per piece, or a wrong capacity, misses them by orders of magnitude.
/// Both far below what the correlation knows (~20 % of h).
constexpr double kGasRestAgreement = 1e-4;
constexpr double kWallRestAgreement = 3e-2;

struct RestComparison {
  double worst_gas = 0.0;   // |T_cf - T_int| / |rest's change of T|
  double worst_wall = 0.0;  // the same for T_w
  double worst_gas_K = 0.0, worst_wall_K = 0.0;  // the same in kelvin
};

RestComparison CompareRests(const std::vector<std::string>& overrides) {
  Replayed closed;
  closed.scenario = LoadScenario(ScenarioPath("default.toml"), overrides);
  closed.design = SizeDesign(closed.scenario);
  closed.result = ReplayMission(closed.scenario, closed.scenario.simulation, closed.design, closed.recorder);
  MemoryRecorder integrated;
  ReplayOptions options;
  options.integrate_wall_rests = true;
  ReplayMission(closed.scenario, closed.scenario.simulation, closed.design, integrated, options);
  RestComparison c;
  EXPECT_EQ(closed.recorder.rows.size(), integrated.rows.size());
  for (std::size_t i = 1; i < closed.recorder.rows.size() && i < integrated.rows.size(); ++i) {
    const CorrectionRecord& a = closed.recorder.rows[i];
    const CorrectionRecord& b = integrated.rows[i];
    const CorrectionRecord& before = integrated.rows[i - 1];
    c.worst_gas = std::max(c.worst_gas, std::abs(a.start.temperature_K - b.start.temperature_K) /
                                            std::abs(b.start.temperature_K - before.end.temperature_K));
    c.worst_wall = std::max(c.worst_wall, std::abs(a.start.wall_temperature_K - b.start.wall_temperature_K) /
                                              std::abs(b.start.wall_temperature_K - before.end.wall_temperature_K));
    c.worst_gas_K = std::max(c.worst_gas_K, std::abs(a.start.temperature_K - b.start.temperature_K));
    c.worst_wall_K = std::max(c.worst_wall_K, std::abs(a.start.wall_temperature_K - b.start.wall_temperature_K));
  }
  std::printf("closed-form rest against the integrated one: gas %.3e, wall %.3e of the rest's change (%.3e K, %.3e K)\n",
              c.worst_gas, c.worst_wall, c.worst_gas_K, c.worst_wall_K);
  return c;
}

TEST(WallHeatReplay, ClosedFormRestAgreesWithTheIntegratedRestIdealGas) {
  const RestComparison c = CompareRests({"tank.heat_transfer=\"wall\"", "simulation.corrections=10"});
  EXPECT_LT(c.worst_gas, kGasRestAgreement);
  EXPECT_LT(c.worst_wall, kWallRestAgreement);
}

TEST(WallHeatReplay, ClosedFormRestAgreesWithTheIntegratedRestReferenceGasIsenthalpic) {
  const RestComparison c = CompareRests({"tank.heat_transfer=\"wall\"", "gas.model=\"reference\"",
                                         "feed_line.regulator=\"isenthalpic\"", "simulation.mass_flow=\"stagnation\"",
                                         "simulation.corrections=5"});
  EXPECT_LT(c.worst_gas, kGasRestAgreement);
  EXPECT_LT(c.worst_wall, kWallRestAgreement);
}

// The free rest (simulation.rest_attitude = "free") in three axes: the attitude integrated with
// the tank held, the tank in closed form (its samples from the closed form); the same agreement.
TEST(WallHeatReplay, ClosedFormFreeRestInThreeAxesAgreesWithTheIntegratedRest) {
  const RestComparison c = CompareRests({"tank.heat_transfer=\"wall\"", "simulation.attitude=\"three_axis\"",
                                         "simulation.rest_attitude=\"free\"", "simulation.corrections=3"});
  EXPECT_LT(c.worst_gas, kGasRestAgreement);
  EXPECT_LT(c.worst_wall, kWallRestAgreement);
}

// The regulator-dropout witness is not evaluated in a jet that cannot take the tank down to p_f
// (sim/mission.cpp RegulatorMayDropOut): the whole default mission with the reference gas and
// the wall, through the dropout at its end, is the replay with the witness watched in every jet,
// to the bit (rows and events), the same steps and root-finder calls (each without the
// Helmholtz evaluation the dropout witness costs).
TEST(WallHeatReplay, UnwatchedDropoutWitnessChangesNothing) {
  const Replayed lean = Replay({"tank.heat_transfer=\"wall\"", "gas.model=\"reference\"", "feed_line.regulator=\"isenthalpic\""});
  MemoryRecorder every;
  ReplayOptions options;
  options.watch_every_witness = true;
  const MissionResult every_result = ReplayMission(lean.scenario, lean.scenario.simulation, lean.design, every, options);
  ASSERT_EQ(lean.recorder.rows.size(), every.rows.size());
  for (std::size_t i = 0; i < every.rows.size(); ++i) {
    const CorrectionRecord& a = lean.recorder.rows[i];
    const CorrectionRecord& b = every.rows[i];
    EXPECT_EQ(a.end.pressure_Pa, b.end.pressure_Pa) << i;
    EXPECT_EQ(a.end.temperature_K, b.end.temperature_K) << i;
    EXPECT_EQ(a.end.wall_temperature_K, b.end.wall_temperature_K) << i;
    EXPECT_EQ(a.end.gas_mass_kg, b.end.gas_mass_kg) << i;
    EXPECT_EQ(a.achieved_angle_rad, b.achieved_angle_rad) << i;
    EXPECT_EQ(a.regulated, b.regulated) << i;
  }
  ASSERT_EQ(lean.recorder.events.size(), every.events.size());
  ASSERT_FALSE(every.events.empty());  // the dropout is in the replay
  for (std::size_t i = 0; i < every.events.size(); ++i) EXPECT_EQ(lean.recorder.events[i].time_s, every.events[i].time_s);
  EXPECT_EQ(lean.result.counters.steps, every_result.counters.steps);
  EXPECT_EQ(lean.result.counters.root_evaluations, every_result.counters.root_evaluations);
}

// The records carry the wall: full output's samples and the correction rows.
TEST(WallHeatReplay, WallTemperatureIsRecorded) {
  const Replayed r = Replay({"tank.heat_transfer=\"wall\"", "simulation.corrections=3", "simulation.output=\"full\""});
  ASSERT_FALSE(r.recorder.samples.empty());
  for (const Sample& s : r.recorder.samples) EXPECT_TRUE(std::isfinite(s.tank.wall_temperature_K));
  // The gas cools in the jets, the wall gives it heat: below T_i at the end of the first correction.
  EXPECT_LT(r.recorder.rows.front().end.wall_temperature_K, r.scenario.satellite.temperature_K);
  EXPECT_GT(r.recorder.rows.front().end.wall_temperature_K, r.recorder.rows.front().end.temperature_K);
}

// The crossing of Ra = 1e9 (Geankoplis's turbulent jump, +24 % in h) as a state event with the
// side of it held in between (sim/mission.cpp, convection_turbulent), against h evaluated as it
// is at every right-hand side, the jump inside the steps (ReplayOptions::evaluate_convection_as_is),
// both at the scenario's rtol 1e-12 and against the same replays at rtol 1e-14 (which agree with
// each other to 9e-10 K). Compared: the gas and wall temperatures at every correction's end, 60
// corrections. Measured: the event 3.7e-9 K (gas) and 2.3e-9 K (wall) from the tight replay; as it
// is 3.4e-8 K and 1.9e-8 K, ten times more: across the jump the embedded error estimate accepts
// steps whose error is above the tolerance. Bound for the event 1e-8 K: the global error of ~300
// jet and coast steps at the local tolerance rtol T = 2.7e-10 K (at most 8e-8 K if every step's
// error added up), 2.7x the measured value; and the evaluation as it is must be the worse one.
TEST(WallHeatReplay, TurbulentSwitchAsAnEventIsMoreAccurateThanTheJumpInsideTheSteps) {
  auto run = [](const char* tolerance, bool as_is) {
    const std::vector<std::string> overrides = {
        "tank.heat_transfer=\"wall\"", "gas.model=\"reference\"", "feed_line.regulator=\"isenthalpic\"",
        "simulation.corrections=60", std::string("simulation.relative_tolerance=") + tolerance,
        std::string("simulation.absolute_tolerance_scale=") + tolerance};
    Replayed r;
    r.scenario = LoadScenario(ScenarioPath("default.toml"), overrides);
    r.design = SizeDesign(r.scenario);
    ReplayOptions options;
    options.evaluate_convection_as_is = as_is;
    r.result = ReplayMission(r.scenario, r.scenario.simulation, r.design, r.recorder, options);
    return r;
  };
  struct Worst {
    double gas_K = 0.0, wall_K = 0.0;
  };
  auto worst = [](const Replayed& a, const Replayed& b) {
    Worst w;
    EXPECT_EQ(a.recorder.rows.size(), b.recorder.rows.size());
    for (std::size_t i = 0; i < a.recorder.rows.size() && i < b.recorder.rows.size(); ++i) {
      w.gas_K = std::max(w.gas_K, std::abs(a.recorder.rows[i].end.temperature_K - b.recorder.rows[i].end.temperature_K));
      w.wall_K = std::max(w.wall_K, std::abs(a.recorder.rows[i].end.wall_temperature_K -
                                             b.recorder.rows[i].end.wall_temperature_K));
    }
    return w;
  };
  const Replayed tight = run("1e-14", false);
  const Replayed held = run("1e-12", false);
  const Replayed as_is = run("1e-12", true);
  const Worst event_error = worst(held, tight);
  const Worst as_is_error = worst(as_is, tight);
  std::printf("from the rtol 1e-14 replay: event gas %.3e K wall %.3e K; as is gas %.3e K wall %.3e K; switches %ld\n",
              event_error.gas_K, event_error.wall_K, as_is_error.gas_K, as_is_error.wall_K,
              held.result.wall.convection_switches);
  EXPECT_LT(event_error.gas_K, 1e-8);
  EXPECT_LT(event_error.wall_K, 1e-8);
  EXPECT_GT(as_is_error.gas_K, event_error.gas_K);
  EXPECT_GE(held.result.wall.convection_switches, 60);  // every first jet crosses 1e9 early in the mission
  EXPECT_EQ(as_is.result.wall.convection_switches, 0);
}
}  // namespace
}  // namespace coldgas::sim
