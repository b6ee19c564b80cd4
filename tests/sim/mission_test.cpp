// Verification of the mission replay against exact solutions: the report's closed forms
// (eq. 2.35-2.39, 2.11), the exact isentropic blow-down with choked flow, the exact dropout time,
// the exponential re-warming. Every design is the real sizing of a shipped scenario file.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "models/errors.hpp"
#include "models/gas.hpp"
#include "models/nozzle.hpp"
#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "tests/sim/replay_support.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace mission_test {

using replay_support::MemoryRecorder;
using replay_support::Replayed;
using replay_support::ScenarioPath;

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
double AchievedDeg(const CorrectionRecord& row) { return row.achieved_angle_rad * kDegreesPerRadian; }
double EndRateDegPerS(const CorrectionRecord& row) { return row.end_rate_rad_per_s * kDegreesPerRadian; }

Replayed Replay(Scenario scenario) {
  Replayed r;
  r.design = SizeDesign(scenario);
  r.scenario = std::move(scenario);
  r.result = ReplayMission(r.scenario, r.scenario.simulation, r.design, r.recorder);
  return r;
}

using replay_support::Replay;

double Relative(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }

const std::vector<std::string> kReportCases = {
    "inpe3638/case01.toml", "inpe3638/case02.toml", "inpe3638/case03.toml", "inpe3638/case04.toml",
    "inpe3638/case05.toml", "inpe3638/case06.toml", "inpe3638/case07.toml", "inpe3638/case08.toml",
    "inpe3638/case09.toml", "inpe3638/case10.toml"};

// ---------------------------------------------------------------------------------------------
// "design" mass flow: the replay is the report's own model, so it must give its closed forms.
// Tolerance 1e-9 relative: the integrator runs at rtol 1e-12; the mass is linear in t (exact for
// Adams), the temperature follows T ~ m^(k-1) within ~1e-12 per jet and is reset every correction.
// A wrong exponent, a wrong nozzle count per jet or a wrong reset shows at the 1e-4 level.
TEST(DesignMassFlow, EveryReportCaseReplaysTheClosedForms) {
  for (const auto& name : kReportCases) {
    SCOPED_TRACE(name);
    const Replayed r = Replay(name);
    const auto& d = r.design;
    const double k = r.scenario.gas.heat_capacity_ratio;
    const double t_i = r.scenario.satellite.temperature_K;
    const int n_c = r.scenario.mission.corrections;
    const double target_deg = r.scenario.mission.correction_angle_rad * kDegreesPerRadian;
    ASSERT_EQ(r.result.corrections_simulated, n_c);
    ASSERT_EQ(static_cast<int>(r.recorder.rows.size()), n_c);
    EXPECT_EQ(r.result.corrections_supported, n_c);
    EXPECT_TRUE(r.recorder.events.empty());
    for (const auto& row : r.recorder.rows) {
      const TankClosedForm cf =
          TankAfterCorrections(row.index, d.initial_gas_mass_kg, d.gas_per_correction_kg, d.initial_pressure_Pa, t_i, k);
      ASSERT_LT(Relative(row.start.pressure_Pa, cf.start_pressure_Pa), 1e-9) << "n = " << row.index;  // eq. 2.36
      ASSERT_LT(Relative(row.end.pressure_Pa, cf.end_pressure_Pa), 1e-9) << "n = " << row.index;      // eq. 2.37
      ASSERT_LT(Relative(row.end.temperature_K, cf.end_temperature_K), 1e-9) << "n = " << row.index;  // eq. 2.38
      ASSERT_LT(Relative(row.end.gas_mass_kg, cf.end_gas_mass_kg), 1e-9) << "n = " << row.index;      // eq. 2.39
      // eq. 2.11: every correction turns the satellite by delta psi and leaves it at rest.
      ASSERT_LT(std::abs(AchievedDeg(row) - target_deg), 1e-9) << "n = " << row.index;
      ASSERT_LT(std::abs(EndRateDegPerS(row)), 1e-9) << "n = " << row.index;
      ASSERT_TRUE(row.regulated) << "n = " << row.index;
    }
    // End of life (eq. 2.40-2.42 = 2.37-2.39 at n = N_c): the design ends at p_f, T_f, m_f.
    const TankClosedForm eol =
        TankAfterCorrections(n_c, d.initial_gas_mass_kg, d.gas_per_correction_kg, d.initial_pressure_Pa, t_i, k);
    EXPECT_EQ(r.result.end_of_life_correction, n_c);
    EXPECT_LT(Relative(r.result.end_of_life.pressure_Pa, eol.end_pressure_Pa), 1e-9);
    EXPECT_LT(Relative(r.result.end_of_life.temperature_K, eol.end_temperature_K), 1e-9);
    EXPECT_LT(Relative(r.result.end_of_life.gas_mass_kg, eol.end_gas_mass_kg), 1e-9);
    // ... and those are the sizing's own end-of-life numbers (eq. 4.11, 4.19, 4.52).
    EXPECT_LT(Relative(r.result.end_of_life.pressure_Pa, d.final_pressure_Pa), 1e-9);
    EXPECT_LT(Relative(r.result.end_of_life.temperature_K, d.final_temperature_K), 1e-9);
    EXPECT_LT(Relative(r.result.end_of_life.gas_mass_kg, d.residual_gas_mass_kg), 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------
// "stagnation" mass flow: mdot = C p_0b / sqrt(T) with T = T_0 (m/m_0)^(k-1) at fixed volume, so
//   dm/dt = -c0 (m/m_0)^(-(k-1)/2),  c0 = (N_b/2) C p_0b / sqrt(T_0),
// which integrates to m(t)^((k+1)/2) = m_0^((k+1)/2) - (k+1)/2 c0 m_0^((k-1)/2) t: the exact jet.
struct ExactTank {
  double mass_kg;
  double temperature_K;
};

ExactTank ExactStagnationJet(ExactTank start, double duration_s, double nozzles_per_jet, double choked_coefficient,
                             double regulated_pressure_Pa, double k) {
  const double c0 = nozzles_per_jet * choked_coefficient * regulated_pressure_Pa / std::sqrt(start.temperature_K);
  const double e = 0.5 * (k + 1.0);
  const double m_e = std::pow(start.mass_kg, e) - e * c0 * std::pow(start.mass_kg, e - 1.0) * duration_s;
  const double mass = std::pow(m_e, 1.0 / e);
  return {mass, start.temperature_K * std::pow(mass / start.mass_kg, k - 1.0)};
}

// Tolerance 1e-9 relative. Here the gas used depends on T, so the replay's mass error is not
// reset by the re-warming: it accumulates, systematically (measured: ~0.3 rtol m_i per
// correction), and at end of life it is ~N_c rtol m_i / m_f relative. At the default rtol 1e-12
// that is 1e-8 for x_m = 0.02, so this test runs at rtol = 1e-14 (3e-10 expected) and checks
// the ordering: the default tolerance is less accurate, not differently biased. The supported
// count is exact: the recursion and the replay must cross p_f in the same correction (the margin
// at the crossing is checked to be far above the error).
TEST(StagnationMassFlow, JetsEndOfLifeAndSupportedCorrectionsMatchTheExactRecursion) {
  const Replayed r = Replay("default.toml", {"simulation.mass_flow=stagnation", "simulation.continue_until_depleted=true",
                                             "simulation.relative_tolerance=1e-14", "simulation.absolute_tolerance_scale=1e-14"});
  const auto& d = r.design;
  const auto& s = r.scenario;
  const double k = s.gas.heat_capacity_ratio;
  const double R = s.gas.gas_constant_J_per_kgK;
  const double t_i = s.satellite.temperature_K;
  const double nozzles_per_jet = 0.5 * s.thrusters.count;
  const double choked = d.mass_flow_kg_per_s * std::sqrt(d.final_temperature_K) / d.stagnation_pressure_Pa;
  // The choked coefficient from eq. 4.45: the design mdot is the flow at T_f (end of life).
  EXPECT_LT(Relative(ChokedMassFlow(d.throat_area_m2, d.stagnation_pressure_Pa, d.final_temperature_K, k, R),
                     d.mass_flow_kg_per_s),
            1e-9);
  const auto pressure = [&](ExactTank t) { return t.mass_kg * R * t.temperature_K / d.tank_volume_m3; };

  ExactTank tank{d.initial_gas_mass_kg, t_i};
  int exact_supported = 0;
  double crossing_margin = 1.0;
  double exact_end_of_life_mass_kg = 0.0;
  for (const auto& row : r.recorder.rows) {
    if (!row.regulated) break;
    SCOPED_TRACE(row.index);
    ASSERT_LT(Relative(row.start.gas_mass_kg, tank.mass_kg), 1e-9);
    const ExactTank after_first = ExactStagnationJet(tank, d.firing_time_s, nozzles_per_jet, choked, d.stagnation_pressure_Pa, k);
    const ExactTank after_second =
        ExactStagnationJet(after_first, d.firing_time_s, nozzles_per_jet, choked, d.stagnation_pressure_Pa, k);
    ASSERT_LT(Relative(row.end.gas_mass_kg, after_second.mass_kg), 1e-9);
    ASSERT_LT(Relative(row.end.temperature_K, after_second.temperature_K), 1e-9);
    ASSERT_LT(Relative(row.end.pressure_Pa, pressure(after_second)), 1e-9);
    if (row.index == s.mission.corrections) {
      exact_end_of_life_mass_kg = after_second.mass_kg;
      EXPECT_LT(Relative(r.result.end_of_life.gas_mass_kg, after_second.mass_kg), 1e-9);
      EXPECT_LT(Relative(r.result.end_of_life.temperature_K, after_second.temperature_K), 1e-9);
      EXPECT_LT(Relative(r.result.end_of_life.pressure_Pa, pressure(after_second)), 1e-9);
    }
    tank = {after_second.mass_kg, t_i};  // "equilibrium" re-warming
    crossing_margin = pressure(after_second) / d.final_pressure_Pa - 1.0;
    ++exact_supported;
  }
  // The exact recursion continued: the first correction whose second jet ends below p_f.
  ExactTank probe = tank;
  while (true) {
    const ExactTank a = ExactStagnationJet(probe, d.firing_time_s, nozzles_per_jet, choked, d.stagnation_pressure_Pa, k);
    const ExactTank b = ExactStagnationJet(a, d.firing_time_s, nozzles_per_jet, choked, d.stagnation_pressure_Pa, k);
    if (pressure(b) < d.final_pressure_Pa) break;
    ++exact_supported;
    probe = {b.mass_kg, t_i};
  }
  EXPECT_GT(crossing_margin, 1e-7);  // the count does not hinge on the last digits
  // Ordering: at the default tolerance the end of life is further from the exact recursion.
  const Replayed coarse = Replay("default.toml", {"simulation.mass_flow=stagnation"});
  const double fine_error = Relative(r.result.end_of_life.gas_mass_kg, exact_end_of_life_mass_kg);
  const double coarse_error = Relative(coarse.result.end_of_life.gas_mass_kg, exact_end_of_life_mass_kg);
  EXPECT_LT(fine_error, coarse_error);
  EXPECT_LT(coarse_error, 1e-7);  // N_c rtol / x_m = 5e-8: the bound of the accumulation
  EXPECT_EQ(r.result.corrections_supported, exact_supported);
  EXPECT_EQ(r.result.corrections_simulated, exact_supported + 1);  // the failing one is recorded
  // Less gas than the design's constant mdot: the stagnation design outlives N_c.
  EXPECT_GT(exact_supported, s.mission.corrections);
}

// ---------------------------------------------------------------------------------------------
// Regulator dropout: with "until depleted" the design-mode tank goes past N_c. Correction N_c + 1
// starts after re-warming at p_i x_m (eq. 2.36) and falls along one isentrope p = p_0 (m/m_0)^k
// through both jets (the coast changes nothing) at the constant rate (N_b/2) mdot, so p = p_f at
//   m* = m_0 (p_f/p_0)^(1/k),  t* = (m_0 - m*)/((N_b/2) mdot)  (+ t_d if past the first jet).
// Tolerance 1e-9 s: CVODE locates the root to ~1e-14 s; what remains is the state error
// (~1e-12 relative in p) over dp/dt/p ~ 1e-3 /s.
TEST(Events, RegulatorDropoutAtItsExactTime) {
  const Replayed r = Replay("default.toml", {"simulation.continue_until_depleted=true"});
  const auto& d = r.design;
  const auto& s = r.scenario;
  const int n_c = s.mission.corrections;
  const double k = s.gas.heat_capacity_ratio;
  EXPECT_EQ(r.result.corrections_supported, n_c);
  ASSERT_EQ(r.result.corrections_simulated, n_c + 1);
  ASSERT_GE(r.recorder.events.size(), 1u);
  const EventRecord& dropout = r.recorder.events.front();
  EXPECT_EQ(dropout.kind, EventKind::kRegulatorDropout);
  EXPECT_EQ(dropout.correction, n_c + 1);

  const double m0 = d.initial_gas_mass_kg - n_c * d.gas_per_correction_kg;
  const double p0 = d.initial_pressure_Pa * m0 / d.initial_gas_mass_kg;
  const double m_star = m0 * std::pow(d.final_pressure_Pa / p0, 1.0 / k);
  const double jet_rate = 0.5 * s.thrusters.count * d.mass_flow_kg_per_s;
  double t_star = (m0 - m_star) / jet_rate;
  if (t_star > d.firing_time_s) t_star += d.coast_time_s;
  ASSERT_GT(t_star, 1e-3);                                        // mid-jet, not at a phase end
  ASSERT_LT(t_star, 2 * d.firing_time_s + d.coast_time_s - 1e-3);
  EXPECT_NEAR(dropout.local_time_s, t_star, 1e-9);
  EXPECT_NEAR(dropout.time_s, n_c * CorrectionInterval(s, s.simulation) + t_star, 1e-6);  // global: 6e7 s in doubles
  EXPECT_NEAR(dropout.before.tank.pressure_Pa / d.final_pressure_Pa, 1.0, 1e-11);
  EXPECT_NEAR(dropout.before.tank.gas_mass_kg / m_star, 1.0, 1e-11);
  // The thrust is continuous through the dropout (p_0 = p_f / ratio = p_0b), then falls.
  EXPECT_NEAR(dropout.after.thrust_N / dropout.before.thrust_N, 1.0, 1e-9);
  const CorrectionRecord& failing = r.recorder.rows.back();
  EXPECT_FALSE(failing.regulated);
  EXPECT_LT(failing.end.pressure_Pa, d.final_pressure_Pa);
  // After the dropout the thrust falls with p: the correction falls short (the second jet also
  // brakes less, so the rate left over is positive).
  EXPECT_GT(std::abs(AchievedDeg(failing) - 1.0) + std::abs(EndRateDegPerS(failing)), 1e-9);
}

// A regulator that cannot hold p_0b from the first jet on (p_f set above p_i, the line ratio with
// it): the feed is decided from the state at the jet's start, unregulated from its first instant,
// and that is a dropout event at local time 0, exactly (issue 8 item 3). The later jets stay
// unregulated (equilibrium re-warming cannot lift p above p_f): no second event.
TEST(Events, RegulatorDropoutAtAJetStartIsAnEvent) {
  Scenario s = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=3"});
  SizingResult d = SizeDesign(s);
  d.final_pressure_Pa = 1.5 * d.initial_pressure_Pa;
  d.feed_line_stagnation_ratio = d.final_pressure_Pa / d.stagnation_pressure_Pa;
  MemoryRecorder recorder;
  const MissionResult result = ReplayMission(s, s.simulation, d, recorder);
  ASSERT_EQ(recorder.events.size(), 1u);
  const EventRecord& e = recorder.events.front();
  EXPECT_EQ(e.kind, EventKind::kRegulatorDropout);
  EXPECT_EQ(e.correction, 1);
  EXPECT_EQ(e.phase, Phase::kFirstJet);
  EXPECT_EQ(e.local_time_s, 0.0);
  EXPECT_EQ(e.before.tank.pressure_Pa, recorder.rows[0].start.pressure_Pa);
  EXPECT_EQ(e.before.thrust_N, d.thrust_N);  // as the regulator would have fed it
  // Unregulated: p_0 = p_i / (p_f/p_0b) = p_0b / 1.5, and with p_a = 0 the thrust is linear in p_0.
  EXPECT_NEAR(e.after.thrust_N / d.thrust_N, 1.0 / 1.5, 1e-12);
  ASSERT_TRUE(result.regulator_dropout_time_s.has_value());
  EXPECT_EQ(*result.regulator_dropout_time_s, 0.0);
  EXPECT_FALSE(result.tank_exhausted_time_s.has_value());
  EXPECT_EQ(result.events, 1);
  EXPECT_EQ(result.corrections_supported, 0);
  for (const auto& row : recorder.rows) EXPECT_FALSE(row.regulated) << "n = " << row.index;
}

// The case of issue 8 item 3: relaxation re-warming with this tau ends correction 1000's first jet
// with p crossing p_f within kSimultaneousEventTime_s of its end (the jet ends as it was), so the
// second jet starts below p_f: unregulated from its start, with the dropout recorded there. Two
// ulps lower in tau the first jet ends just above p_f and the witness finds the crossing 1.5e-14 s
// into the second jet; two ulps higher the first jet's root falls exactly on its end (which used to
// stop the replay with ARK_ILL_INPUT: a restart with no interval left). All are the same event
// within 1e-9 s (the dropout tests' tolerance).
TEST(Events, RegulatorDropoutAtTheSecondJetsStartIsAnEvent) {
  for (const double tau : {159127.49584425372, 159127.49584425366, 159127.4958442538}) {
    char text[64];
    const auto end = std::to_chars(text, text + sizeof text, tau).ptr;  // shortest round trip
    const std::string key = "simulation.rewarming_time_constant_s=" + std::string(text, end);
    SCOPED_TRACE(key);
    const Replayed r = Replay("default.toml", {"simulation.rewarming=relaxation", key, "simulation.continue_until_depleted=true"});
    const auto& d = r.design;
    const int n_c = r.scenario.mission.corrections;
    ASSERT_EQ(r.result.corrections_simulated, n_c);
    EXPECT_EQ(r.result.corrections_supported, n_c - 1);
    ASSERT_FALSE(r.recorder.rows.back().regulated);
    ASSERT_EQ(r.recorder.events.size(), 1u);
    const EventRecord& e = r.recorder.events.front();
    EXPECT_EQ(e.kind, EventKind::kRegulatorDropout);
    EXPECT_EQ(e.correction, n_c);
    EXPECT_EQ(e.phase, Phase::kSecondJet);
    const double jet_start = d.firing_time_s + d.coast_time_s;
    EXPECT_GE(e.local_time_s, jet_start);
    EXPECT_LT(e.local_time_s - jet_start, 1e-9);
    EXPECT_NEAR(e.before.tank.pressure_Pa / d.final_pressure_Pa, 1.0, 1e-11);
    ASSERT_TRUE(r.result.regulator_dropout_time_s.has_value());
    EXPECT_EQ(*r.result.regulator_dropout_time_s, e.time_s);
  }
}

// Zero coast: the profile is bang-bang, eq. 2.11 with t_d = 0 gives dpsi = alpha t_1^2.
TEST(Events, ZeroCoastTime) {
  Scenario s = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=20", "simulation.output=full"});
  s.design.firing_time = FiringTimeChoice::kGivenCoastTime;
  s.design.coast_time_s = 0.0;
  const Replayed r = Replay(s);
  ASSERT_EQ(r.design.coast_time_s, 0.0);
  ASSERT_EQ(r.recorder.rows.size(), 20u);
  for (const auto& row : r.recorder.rows) {
    EXPECT_NEAR(AchievedDeg(row), 1.0, 1e-9);  // tolerance as above
    EXPECT_EQ(row.coast_time_s, 0.0);
    const TankClosedForm cf = TankAfterCorrections(row.index, r.design.initial_gas_mass_kg, r.design.gas_per_correction_kg,
                                                   r.design.initial_pressure_Pa, r.scenario.satellite.temperature_K, 1.4);
    EXPECT_LT(Relative(row.end.pressure_Pa, cf.end_pressure_Pa), 1e-9);
  }
  for (const auto& sample : r.recorder.samples) ASSERT_NE(sample.phase, Phase::kCoast);
}

// N_c = 1: one correction, sized for one, ends at p_f.
TEST(Events, SingleCorrection) {
  const Replayed r = Replay("default.toml", {"mission.corrections=1"});
  ASSERT_EQ(r.result.corrections_simulated, 1);
  ASSERT_EQ(r.recorder.rows.size(), 1u);
  EXPECT_EQ(r.result.corrections_supported, 1);
  EXPECT_NEAR(AchievedDeg(r.recorder.rows[0]), 1.0, 1e-9);
  EXPECT_LT(Relative(r.result.end_of_life.pressure_Pa, r.design.final_pressure_Pa), 1e-9);
  EXPECT_LT(Relative(r.result.end_of_life.gas_mass_kg, r.design.residual_gas_mass_kg), 1e-9);
}

// A tank that runs out mid-jet. With p_a > 0 the nozzle's thrust vanishes at a stagnation
// pressure p_0c > 0 (eq. 4.2: F = A_g J_1 J_2^(-1/2)/M_s (lambda k M^2 p_0 + p_0 - p_a J_2^(k/(k-1)))):
// past the dropout the unregulated tank blows down until p_tank/ratio = p_0c, mid-jet, and the
// jet stops there. Tolerances: p_0 at the event to 1e-9 (the root is found on the interpolant).
TEST(Events, TankRunsOutMidJet) {
  const Replayed r = Replay("default.toml", {"satellite.ambient_pressure_Pa=50", "simulation.corrections=1400"});
  const auto& d = r.design;
  const double k = r.scenario.gas.heat_capacity_ratio;
  const double pa = r.scenario.satellite.ambient_pressure_Pa;
  const double j2 = 1.0 + 0.5 * (k - 1.0) * d.exit_mach * d.exit_mach;
  const double p_cutoff = pa * std::pow(j2, k / (k - 1.0)) / (d.thrust_coefficient_factor * k * d.exit_mach * d.exit_mach + 1.0);
  EXPECT_NEAR(NozzleThrust(d.throat_area_m2, d.exit_mach, p_cutoff, pa, d.thrust_coefficient_factor, k) / d.thrust_N, 0.0, 1e-12);
  ASSERT_EQ(r.result.corrections_simulated, 1400);
  const EventRecord* exhausted = nullptr;
  for (const auto& e : r.recorder.events) {
    if (e.kind == EventKind::kTankExhausted) {
      exhausted = &e;
      break;
    }
  }
  ASSERT_NE(exhausted, nullptr);
  ASSERT_TRUE(r.result.tank_exhausted_time_s.has_value());
  EXPECT_TRUE(exhausted->phase == Phase::kFirstJet || exhausted->phase == Phase::kSecondJet);
  const double jet_start = exhausted->phase == Phase::kFirstJet ? 0.0 : d.firing_time_s + d.coast_time_s;
  EXPECT_GT(exhausted->local_time_s, jet_start + 1e-6);  // mid-jet
  EXPECT_LT(exhausted->local_time_s, jet_start + d.firing_time_s - 1e-6);
  EXPECT_NEAR(exhausted->before.tank.pressure_Pa / d.feed_line_stagnation_ratio / p_cutoff, 1.0, 1e-9);
  EXPECT_EQ(exhausted->after.thrust_N, 0.0);
  EXPECT_EQ(exhausted->after.mass_flow_kg_per_s, 0.0);
  // That correction and the later ones fall far short of their angle.
  const auto& row = r.recorder.rows[static_cast<std::size_t>(exhausted->correction - 1)];
  EXPECT_FALSE(row.regulated);
  EXPECT_GT(std::abs(AchievedDeg(row) - 1.0), 1e-3);
  EXPECT_LT(r.recorder.rows.back().gas_used_kg, 1e-3 * d.gas_per_correction_kg);
}

// A tank that runs out of mass mid-jet: the real design of default.toml with its regulator made
// to hold down to (almost) zero pressure, p_f = 1e-15 p_i (not a physical regulator: the only
// way a regulated tank reaches the mass floor 1e-9 m_i before the regulator drops out).
TEST(Events, TankMassFloorMidJet) {
  Scenario s = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=1200"});
  SizingResult d = SizeDesign(s);
  d.final_pressure_Pa = 1e-15 * d.initial_pressure_Pa;
  d.feed_line_stagnation_ratio = d.final_pressure_Pa / d.stagnation_pressure_Pa;
  MemoryRecorder recorder;
  const MissionResult result = ReplayMission(s, s.simulation, d, recorder);
  ASSERT_FALSE(recorder.events.empty());
  const EventRecord& e = recorder.events.front();
  EXPECT_EQ(e.kind, EventKind::kTankExhausted);
  // Exact: the regulated mass falls linearly, m_i - (N_b/2) mdot t_total_flowing.
  const double jet_rate = 0.5 * s.thrusters.count * d.mass_flow_kg_per_s;
  const double floor = kExhaustedMassFraction * d.initial_gas_mass_kg;
  const double flowing_s = (d.initial_gas_mass_kg - floor) / jet_rate;  // total jet time to the floor
  const int full_corrections = static_cast<int>(flowing_s / (2 * d.firing_time_s));
  const double in_correction_s = flowing_s - full_corrections * 2 * d.firing_time_s;
  const double t_star = in_correction_s > d.firing_time_s ? in_correction_s + d.coast_time_s : in_correction_s;
  EXPECT_EQ(e.correction, full_corrections + 1);
  // Tolerance 1e-7 s: the exact time is a difference of two numbers of ~1000 s of flowing time.
  EXPECT_NEAR(e.local_time_s, t_star, 1e-7);
  EXPECT_NEAR(e.before.tank.gas_mass_kg / floor, 1.0, 1e-6);
  EXPECT_EQ(result.corrections_supported, full_corrections);
  EXPECT_EQ(e.after.thrust_N, 0.0);
}

// "relaxation": between corrections T = T_i - (T_i - T_end) exp(-t/tau), exactly. tau = 3e4 s
// against a 63072 s interval leaves exp(-2.1) = 0.12 of the drop, so the test separates the
// models; tolerance 1e-9 relative on T (integration error ~1e-12).
TEST(Rewarming, RelaxationFollowsItsExponential) {
  const Replayed r = Replay("default.toml", {"simulation.rewarming=relaxation", "simulation.rewarming_time_constant_s=30000",
                                             "simulation.corrections=50"});
  const double t_i = r.scenario.satellite.temperature_K;
  const double tau = 30000.0;
  const double rest_s = CorrectionInterval(r.scenario, r.scenario.simulation) - (2 * r.design.firing_time_s + r.design.coast_time_s);
  ASSERT_EQ(r.recorder.rows.size(), 50u);
  for (std::size_t i = 1; i < r.recorder.rows.size(); ++i) {
    const auto& previous = r.recorder.rows[i - 1];
    const auto& row = r.recorder.rows[i];
    const double expected = t_i - (t_i - previous.end.temperature_K) * std::exp(-rest_s / tau);
    ASSERT_LT(Relative(row.start.temperature_K, expected), 1e-9) << "n = " << row.index;
    ASSERT_LT(t_i - row.start.temperature_K, 0.2 * (t_i - previous.end.temperature_K));  // not equilibrium
    ASSERT_GT(t_i - row.start.temperature_K, 0.05 * (t_i - previous.end.temperature_K));
    ASSERT_EQ(row.start.gas_mass_kg, previous.end.gas_mass_kg);  // isochoric, closed
  }
}

// A short time constant (1 s against a rest of 63071 s): the gas is back at T_i long before the
// next correction, so the replay must equal the equilibrium closed forms (2.36-2.39) at every
// correction, to the 1e-9 of the design tests. (Integrating the whole rest with an explicit
// method at this stiffness used to fail as a numerical error.)
TEST(Rewarming, ShortTimeConstantReachesEquilibrium) {
  for (const char* tau : {"simulation.rewarming_time_constant_s=1", "simulation.rewarming_time_constant_s=1e-3"}) {
    const Replayed r = Replay("default.toml", {"simulation.rewarming=relaxation", tau, "simulation.corrections=20"});
    ASSERT_EQ(r.recorder.rows.size(), 20u) << tau;
    for (const auto& row : r.recorder.rows) {
      const TankClosedForm cf = TankAfterCorrections(row.index, r.design.initial_gas_mass_kg, r.design.gas_per_correction_kg,
                                                     r.design.initial_pressure_Pa, r.scenario.satellite.temperature_K,
                                                     r.scenario.gas.heat_capacity_ratio);
      ASSERT_EQ(row.start.temperature_K, r.scenario.satellite.temperature_K) << tau << " n = " << row.index;
      ASSERT_LT(Relative(row.start.pressure_Pa, cf.start_pressure_Pa), 1e-9) << tau << " n = " << row.index;
      ASSERT_LT(Relative(row.end.pressure_Pa, cf.end_pressure_Pa), 1e-9) << tau << " n = " << row.index;
    }
  }
}

// Disturbance torque tau_d: with it the profile is no longer symmetric. Exact: the angle is a
// quadratic in each phase, psi(t_f) = dpsi + tau_d t_f^2 / (2 I), the rate left tau_d t_f / I.
TEST(Attitude, DisturbanceTorqueAddsItsExactDrift) {
  const Replayed r = Replay("default.toml", {"simulation.disturbance_torque_Nm=1e-3", "simulation.corrections=3"});
  const double t_f = 2 * r.design.firing_time_s + r.design.coast_time_s;
  const double inertia = r.scenario.satellite.inertia_kgm2;
  for (const auto& row : r.recorder.rows) {
    EXPECT_NEAR(AchievedDeg(row), 1.0 + 1e-3 * t_f * t_f / (2 * inertia) * kDegreesPerRadian, 1e-9);
    EXPECT_NEAR(EndRateDegPerS(row), 1e-3 * t_f / inertia * kDegreesPerRadian, 1e-9);
  }
}

// Numerical failure is reported as such, with the state and the solver's own flag (CV_... from
// CVODE, ARK_... from ARKODE): an impossible accuracy demand, with every integrator.
TEST(Integrator, FailureIsANumericalErrorWithTheState) {
  Scenario s = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=2"});
  s.simulation.relative_tolerance = 1e-30;
  s.simulation.absolute_tolerance_scale = 1e-40;
  const SizingResult d = SizeDesign(s);
  const std::vector<std::pair<IntegratorMethod, std::string>> methods = {
      {IntegratorMethod::kCvodeAdams, "CV_"}, {IntegratorMethod::kCvodeBdf, "CV_"}, {IntegratorMethod::kArkodeErk, "ARK_"}};
  for (const auto& [method, flag_prefix] : methods) {
    SCOPED_TRACE(flag_prefix);
    NullRecorder sink;
    try {
      ReplayMission(s, s.simulation, d, sink, {method});
      FAIL() << "expected a NumericalError";
    } catch (const NumericalError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(flag_prefix), std::string::npos) << message;
      EXPECT_NE(message.find("m = "), std::string::npos) << message;
      EXPECT_NE(message.find("t = "), std::string::npos) << message;
    }
  }
}

// Every integrator of [simulation] integrator replays the default mission's closed forms
// (eq. 2.36-2.39, 2.11) to 1e-9, as the default one does for every report case above; the
// scenario key reaches the replay.
TEST(Integrator, EveryMethodReplaysTheClosedForms) {
  const std::vector<std::pair<std::string, IntegratorMethod>> methods = {
      {"cvode-adams", IntegratorMethod::kCvodeAdams}, {"cvode-bdf", IntegratorMethod::kCvodeBdf},
      {"arkode-erk", IntegratorMethod::kArkodeErk}};
  for (const auto& [name, method] : methods) {
    SCOPED_TRACE(name);
    const Replayed r = Replay("default.toml", {"simulation.integrator=" + name});
    ASSERT_EQ(r.scenario.simulation.integrator, method);
    const auto& d = r.design;
    const double t_i = r.scenario.satellite.temperature_K;
    const double k = r.scenario.gas.heat_capacity_ratio;
    ASSERT_EQ(r.result.corrections_simulated, r.scenario.mission.corrections);
    EXPECT_EQ(r.result.corrections_supported, r.scenario.mission.corrections);
    EXPECT_TRUE(r.recorder.events.empty());
    EXPECT_GT(r.result.counters.steps, 0);
    for (const auto& row : r.recorder.rows) {
      const TankClosedForm cf =
          TankAfterCorrections(row.index, d.initial_gas_mass_kg, d.gas_per_correction_kg, d.initial_pressure_Pa, t_i, k);
      ASSERT_LT(Relative(row.end.pressure_Pa, cf.end_pressure_Pa), 1e-9) << "n = " << row.index;
      ASSERT_LT(Relative(row.end.temperature_K, cf.end_temperature_K), 1e-9) << "n = " << row.index;
      ASSERT_LT(Relative(row.end.gas_mass_kg, cf.end_gas_mass_kg), 1e-9) << "n = " << row.index;
      ASSERT_LT(std::abs(AchievedDeg(row) - 1.0), 1e-9) << "n = " << row.index;
      ASSERT_LT(std::abs(EndRateDegPerS(row)), 1e-9) << "n = " << row.index;
    }
  }
}

// Why the replay ended, in the result: the schedule done, the design failing past it ("until
// depleted"), or the cap of max(scheduled, 100 N_c) corrections reached with the design still
// holding (which used to end the run silently). The capped design: sized for N_c = 1, loaded with
// 300 times its gas and a regulator that holds to 1e-15 p_i, so it outlives 100 corrections.
TEST(Termination, TheResultSaysWhyTheReplayEnded) {
  const Replayed scheduled = Replay("default.toml", {"simulation.corrections=5"});
  EXPECT_EQ(scheduled.result.termination, Termination::kScheduleCompleted);
  EXPECT_NE(scheduled.result.termination_message.find("5 corrections"), std::string::npos)
      << scheduled.result.termination_message;

  const Replayed failed = Replay("default.toml", {"simulation.continue_until_depleted=true"});
  EXPECT_EQ(failed.result.termination, Termination::kDesignFailed);
  EXPECT_NE(failed.result.termination_message.find("correction 1001"), std::string::npos)
      << failed.result.termination_message;

  Scenario s = LoadScenario(ScenarioPath("default.toml"), {"mission.corrections=1", "simulation.continue_until_depleted=true"});
  SizingResult d = SizeDesign(s);
  d.initial_gas_mass_kg *= 300.0;
  d.final_pressure_Pa = 1e-15 * d.initial_pressure_Pa;
  d.feed_line_stagnation_ratio = d.final_pressure_Pa / d.stagnation_pressure_Pa;
  MemoryRecorder recorder;
  const MissionResult capped = ReplayMission(s, s.simulation, d, recorder);
  EXPECT_EQ(capped.termination, Termination::kCorrectionCap);
  EXPECT_EQ(capped.corrections_simulated, 100);
  EXPECT_EQ(capped.corrections_supported, 100);
  EXPECT_NE(capped.termination_message.find("100 corrections"), std::string::npos) << capped.termination_message;
}

// ReplayOptions::initial_temperature_K: the gas starts at another temperature (an as-built tank),
// T_i stays the re-warming target. p = m R T / V at the start, exactly as the replay computes it;
// the second correction starts back at T_i (equilibrium re-warming).
TEST(Options, InitialTemperatureIsTheGasAtTimeZero) {
  const Scenario s = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=2"});
  const SizingResult d = SizeDesign(s);
  MemoryRecorder recorder;
  ReplayOptions options;
  options.initial_temperature_K = 263.0;
  ReplayMission(s, s.simulation, d, recorder, options);
  ASSERT_EQ(recorder.rows.size(), 2u);
  EXPECT_EQ(recorder.rows[0].start.temperature_K, 263.0);
  EXPECT_EQ(recorder.rows[0].start.pressure_Pa,
            d.initial_gas_mass_kg * s.gas.gas_constant_J_per_kgK * 263.0 / d.tank_volume_m3);
  EXPECT_EQ(recorder.rows[1].start.temperature_K, s.satellite.temperature_K);
}

// ---------------------------------------------------------------------------------------------
// The output level changes what is recorded, never what is computed (issue 8 item 4): the full
// output's samples come from the dense output between the very steps the corrections-only replay
// takes, so the rows, the events and the verdict are the same to the last bit, with every
// integrator. (Capping the step for the samples used to change the last digits, which flipped
// the verdict of a design that ends exactly at p = p_f.)
/// The first difference between two replays' rows, events and verdicts, or "" (bitwise equality).
std::string FirstDifference(const Replayed& a, const Replayed& b) {
  const auto same_tank = [](const TankState& x, const TankState& y) {
    return x.pressure_Pa == y.pressure_Pa && x.temperature_K == y.temperature_K && x.gas_mass_kg == y.gas_mass_kg;
  };
  if (a.recorder.rows.size() != b.recorder.rows.size()) return "row count";
  for (std::size_t i = 0; i < a.recorder.rows.size(); ++i) {
    const auto& x = a.recorder.rows[i];
    const auto& y = b.recorder.rows[i];
    if (!same_tank(x.start, y.start) || !same_tank(x.end, y.end) || x.achieved_angle_rad != y.achieved_angle_rad ||
        x.end_rate_rad_per_s != y.end_rate_rad_per_s || x.regulated != y.regulated) {
      return "row " + std::to_string(x.index);
    }
  }
  if (a.recorder.events.size() != b.recorder.events.size()) return "event count";
  for (std::size_t i = 0; i < a.recorder.events.size(); ++i) {
    const auto& x = a.recorder.events[i];
    const auto& y = b.recorder.events[i];
    if (x.kind != y.kind || x.correction != y.correction || x.local_time_s != y.local_time_s ||
        !same_tank(x.before.tank, y.before.tank)) {
      return "event " + std::to_string(i);
    }
  }
  if (a.result.corrections_supported != b.result.corrections_supported) return "corrections supported";
  if (a.result.counters.steps != b.result.counters.steps) return "steps";
  return "";
}

TEST(Output, FullOutputTakesTheSameSteps) {
  const std::vector<std::vector<std::string>> cases = {
      {"simulation.continue_until_depleted=true"},                           // a regulator dropout
      {"satellite.ambient_pressure_Pa=50", "simulation.corrections=1400"},  // and the thrust cutoff
      {"simulation.rewarming=relaxation", "simulation.rewarming_time_constant_s=30000", "simulation.corrections=50"},
      {"simulation.integrator=cvode-adams", "simulation.continue_until_depleted=true"},
      {"simulation.integrator=cvode-bdf", "simulation.corrections=30"},
  };
  for (const auto& overrides : cases) {
    SCOPED_TRACE(overrides.front());
    const Replayed corrections = Replay("default.toml", overrides);
    std::vector<std::string> full = overrides;
    full.push_back("simulation.output=full");
    const Replayed sampled = Replay("default.toml", full);
    EXPECT_TRUE(corrections.recorder.samples.empty());
    EXPECT_FALSE(sampled.recorder.samples.empty());
    EXPECT_EQ(FirstDifference(corrections, sampled), "");
  }
}

// What the full output samples: every phase start and end, every step and every event, and a
// phase's eighths from the dense output in between, in time order. The design-mode jet loses mass
// linearly, m = m_0 - (N_b/2) mdot t: the interpolated samples follow it to 1e-12 relative (the
// degree-5 Hermite interpolant is exact for a line; what is left is rounding and the step's error).
TEST(Output, FullOutputSamplesEveryPhaseFromTheDenseOutput) {
  const Replayed r = Replay("default.toml", {"simulation.corrections=3", "simulation.output=full"});
  const auto& d = r.design;
  const double jet_rate = 0.5 * r.scenario.thrusters.count * d.mass_flow_kg_per_s;
  std::size_t first_jet_samples = 0;
  for (std::size_t i = 0; i < r.recorder.samples.size(); ++i) {
    const Sample& s = r.recorder.samples[i];
    if (i > 0) {
      ASSERT_GE(s.time_s, r.recorder.samples[i - 1].time_s) << i;
    }
    if (s.correction != 1 || s.phase != Phase::kFirstJet) continue;
    ++first_jet_samples;
    const double expected = d.initial_gas_mass_kg - jet_rate * s.time_s;
    EXPECT_LT(Relative(s.tank.gas_mass_kg, expected), 1e-12) << "t = " << s.time_s;
  }
  EXPECT_EQ(first_jet_samples, 9u);  // start, 7 eighths, end (the ERK crosses the jet in one step)
}

}  // namespace
}  // namespace coldgas::sim
