// Attitude hold in a deadband (sim/profiles/hold.hpp, issue 21) in one axis, against the closed
// forms of models/budget.hpp: the one-sided limit cycle's gas under a constant disturbance, the
// phase-plane law at every pulse, the pointing error's bound, the two-sided limit cycle's period
// and gas per cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "models/budget.hpp"
#include "models/hold_coast.hpp"
#include "sim/profiles/hold.hpp"
#include "tests/sim/activity_support.hpp"

namespace coldgas::sim {
namespace mission_hold_test {

using activity_support::Flight;
using activity_support::MakeFlight;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDay_s = 86400.0;

Maneuver Hold(double deadband_deg, double pulse_s, double torque_z_Nm, double end_s) {
  Maneuver hold;
  hold.kind = ManeuverKind::kHold;
  hold.deadband_rad = deadband_deg * kDeg;
  hold.rate_limit_rad_per_s = 0.05 * kDeg;
  hold.pulse_s = pulse_s;
  hold.disturbance_torque_Nm = {0.0, 0.0, torque_z_Nm};
  hold.start_s = 0.0;
  hold.end_s = end_s;
  return hold;
}

/// The law (models/hold_coast.hpp) at a pulse's command, the state on the switching line to the
/// root finder's last bits: a pulse against the error outside the deadband with the rate not
/// returning, or against a rate beyond the rate limit.
bool InsideLaw(const DeadbandLaw& law, const HoldPulse& p) {
  const double edge = law.deadband_rad * (1.0 - 1e-9), limit = law.rate_limit_rad_per_s * (1.0 - 1e-9);
  // At rest on the edge (omega = 0 to rounding) with the disturbance pushing outward: the rate
  // turns outward there, a command of the law.
  const double theta = p.before.angle_rad, omega = p.before.rate_rad_per_s, zero = 1e-12 * law.rate_limit_rad_per_s;
  if (p.command == -1) return (theta >= edge && omega >= -zero) || omega >= limit;
  if (p.command == 1) return (theta <= -edge && omega <= zero) || omega <= -limit;
  return false;
}

// 30 days against a constant 1.3e-5 N m about the axis: the pulses remove the momentum the
// disturbance puts in, |tau_d| T, at 1 / (R_a c) of gas per unit (models/budget.hpp
// HoldOneSidedGas). The bound 2 %: the replay differs from it by the state at the window's ends
// (at most one pulse's momentum of ~16000) and by the jets' c against the design's (the same
// nozzle law at the regulated p_0b); a wrong arm or couple moves it by the ratio.
TEST(MissionHold, ConstantDisturbanceSpendsItsMomentumInsideTheLaw) {
  const double window_s = 30.0 * kDay_s, torque_Nm = 1.3e-5, pulse_s = 0.002;
  const Maneuver hold = Hold(0.5, pulse_s, torque_Nm, window_s);
  auto flight = MakeFlight({}, {hold});
  const double inertia = flight->plant->attitude->AxisInertia()[0];
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  const DeadbandLaw law{hold.deadband_rad, hold.rate_limit_rad_per_s};
  // The one-pulse overshoot: a pulse fires at the edge with the arrival rate, below the rate
  // change of one pulse d_omega in the one-sided cycle; theta goes on by at most that times t_p.
  const double rate_change = flight->CouplePerNewton() * flight->design.thrust_N * pulse_s / inertia;
  const double bound_rad = hold.deadband_rad + rate_change * pulse_s;
  const double acceleration = torque_Nm / inertia;
  long outside_law = 0, beyond_bound = 0;
  profile.OnPulse([&](const HoldPulse& p) {
    if (!InsideLaw(law, p) && ++outside_law < 5) {
      ADD_FAILURE() << "pulse at " << p.start_s << " s, command " << p.command << ": theta " << p.before.angle_rad
                    << " rad, omega " << p.before.rate_rad_per_s << " rad/s";
    }
    // The coast after it, a parabola under the constant disturbance: its extremum in closed form.
    const double w = p.after.rate_rad_per_s;
    double extreme = std::max(std::abs(p.before.angle_rad), std::abs(p.after.angle_rad));
    if (w < 0.0) extreme = std::max(extreme, std::abs(p.after.angle_rad - w * w / (2.0 * acceleration)));
    if (extreme > bound_rad) ++beyond_bound;
  });
  const ActivityOutcome out = profile.Fly(flight->context, 0.0, window_s);
  const double expected_kg = torque_Nm * window_s / (flight->scenario.satellite.thruster_arm_m * flight->ExhaustVelocity());
  EXPECT_TRUE(out.completed);
  EXPECT_GT(out.pulses, 10000);
  std::printf("hold: %ld pulses, %.9g kg against %.9g kg (ratio %.9f)\n", out.pulses, out.gas_kg, expected_kg,
              out.gas_kg / expected_kg);
  EXPECT_NEAR(out.gas_kg / expected_kg, 1.0, 0.02) << out.gas_kg << " kg against " << expected_kg << " kg";
  EXPECT_EQ(outside_law, 0);
  EXPECT_EQ(beyond_bound, 0);
  EXPECT_LE(out.max_abs_angle_rad[0], bound_rad);
  EXPECT_GT(out.max_abs_angle_rad[0], hold.deadband_rad);  // it does reach the edge
  ASSERT_EQ(out.days.size(), 30u);
  double gas_kg = 0.0;
  long pulses = 0;
  for (const HoldDayRow& day : out.days) gas_kg += day.gas_kg, pulses += day.pulses;
  EXPECT_NEAR(gas_kg, out.gas_kg, 1e-12 * out.gas_kg);
  EXPECT_EQ(pulses, out.pulses);
  // The context at the window's end: the tank lost the gas, the mode a rest.
  EXPECT_EQ(flight->context.correction_start_s, window_s);
  EXPECT_EQ(flight->context.mode.phase, Phase::kRest);
  EXPECT_FALSE(flight->context.activity.active);
}

// No disturbance, an initial rate of 1.5 d_omega: the first edge takes two pulses (the rate
// still outward after one), leaving -d_omega/2; from then on one pulse at each edge, +-d_omega/2:
// the minimum-impulse limit cycle of models/budget.hpp TwoSidedLimitCycle, P = 8 theta_d /
// d_omega, 2 pulses a cycle. The bound 1 %: the closed form leaves out the pulses' own 2 t_p
// (2 t_p d_omega / (8 theta_d) = 4e-6 here), and the replay's d_omega differs from the design's
// by the jet's thrust (the regulated F_e), which moves the settled rate off d_omega/2 and the
// period by the square of that.
TEST(MissionHold, TwoSidedLimitCycleMatchesTheClosedForm) {
  const double pulse_s = 0.002;
  Maneuver hold = Hold(0.5, pulse_s, 0.0, 30.0 * kDay_s);
  auto flight = MakeFlight({}, {hold});
  const double inertia = flight->plant->attitude->AxisInertia()[0];
  const LimitCycle cycle = TwoSidedLimitCycle(flight->scenario.thrusters.count / 2, flight->design.thrust_N,
                                              flight->design.mass_flow_kg_per_s, flight->scenario.satellite.thruster_arm_m,
                                              inertia, pulse_s, hold.deadband_rad);
  const std::size_t rate = static_cast<std::size_t>(dynamic_cast<const SingleAxisBlock&>(*flight->plant->attitude).rate);
  flight->context.x[rate] = 1.5 * cycle.rate_change_rad_per_s;
  const double window_s = 12.5 * cycle.period_s;
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  std::vector<HoldPulse> pulses;
  profile.OnPulse([&](const HoldPulse& p) { pulses.push_back(p); });
  const ActivityOutcome out = profile.Fly(flight->context, 0.0, window_s);
  ASSERT_GE(pulses.size(), 20u);
  EXPECT_EQ(pulses[0].command, -1);
  EXPECT_EQ(pulses[1].command, -1);  // the first edge: two pulses
  // The settled cycles: from the third pulse on, alternating edges.
  const std::size_t first = 2, last = pulses.size() - 1 - (pulses.size() - 1 - first) % 2;
  const double cycles = static_cast<double>(last - first) / 2.0;
  const double period_s = (pulses[last].start_s - pulses[first].start_s) / cycles;
  double gas_kg = 0.0;
  for (std::size_t i = first; i < last; ++i) gas_kg += pulses[i].gas_kg;
  for (std::size_t i = first + 1; i <= last; ++i) EXPECT_EQ(pulses[i].command, -pulses[i - 1].command);
  std::printf("two-sided cycle: period %.9g s against %.9g s (ratio %.9f), gas a cycle %.9g kg against %.9g kg\n",
              period_s, cycle.period_s, period_s / cycle.period_s, gas_kg / cycles, cycle.gas_per_cycle_kg);
  EXPECT_NEAR(period_s / cycle.period_s, 1.0, 0.01);
  EXPECT_NEAR(gas_kg / cycles / cycle.gas_per_cycle_kg, 1.0, 0.01);
  EXPECT_NEAR(std::abs(pulses.back().after.rate_rad_per_s) / (0.5 * cycle.rate_change_rad_per_s), 1.0, 0.01);
  // The first edge's two pulses, arriving at 1.5 d_omega and leaving at 0.5 d_omega outward.
  EXPECT_LE(out.max_abs_angle_rad[0], hold.deadband_rad + 2.0 * cycle.rate_change_rad_per_s * pulse_s);
}

// A cyclic torque that keeps the constant's sign, 1.3e-5 + 0.8e-5 sin(2 pi t / 95 min) N m, over
// 10 days starting a year into the mission (the sinusoid's phase from mission time): still a
// one-sided limit cycle, whose gas is int |tau| dt / (R_a c) (models/budget.hpp
// AbsoluteTorqueImpulse), within 2 % as the constant's; every pulse inside the law. A coast that
// got the sinusoid wrong (its phase, its amplitude) moves the pulses off the edges.
TEST(MissionHold, CyclicTorqueOfOneSignSpendsItsImpulse) {
  const double start_s = 365.0 * kDay_s, window_s = 10.0 * kDay_s, bias_Nm = 1.3e-5, amplitude_Nm = 0.8e-5;
  Maneuver hold = Hold(0.5, 0.002, bias_Nm, start_s + window_s);
  hold.start_s = start_s;
  hold.cyclic_torque_Nm = {0.0, 0.0, amplitude_Nm};
  hold.cyclic_period_s = 95.0 * 60.0;
  auto flight = MakeFlight({}, {hold});
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  const DeadbandLaw law{hold.deadband_rad, hold.rate_limit_rad_per_s};
  long outside_law = 0;
  profile.OnPulse([&](const HoldPulse& p) { outside_law += InsideLaw(law, p) ? 0 : 1; });
  const ActivityOutcome out = profile.Fly(flight->context, start_s, start_s + window_s);
  const double impulse_Nms = AbsoluteTorqueImpulse(bias_Nm, amplitude_Nm, hold.cyclic_period_s, start_s, start_s + window_s);
  const double expected_kg = impulse_Nms / (flight->scenario.satellite.thruster_arm_m * flight->ExhaustVelocity());
  std::printf("hold, cyclic: %ld pulses, %.9g kg against %.9g kg (ratio %.9f)\n", out.pulses, out.gas_kg, expected_kg,
              out.gas_kg / expected_kg);
  EXPECT_NEAR(out.gas_kg / expected_kg, 1.0, 0.02);
  EXPECT_EQ(outside_law, 0);
  EXPECT_EQ(out.days.size(), 10u);
  EXPECT_DOUBLE_EQ(out.days.front().start_s, start_s);
}

// The worst error after acquisition (ActivityOutcome::max_abs_angle_acquired_rad): a hold that
// starts 3 theta_d off its reference at rest, the disturbance (1.3e-5 N m) pushing it back. The
// worst error is the start's 3 theta_d; after the error first comes inside the deadband the one-
// sided cycle's bound, theta_d + d_omega t_p (as ConstantDisturbanceSpendsItsMomentumInsideTheLaw),
// and it does reach the edge. Counting the acquisition (the pre-acquisition coast) fails the bound.
TEST(MissionHold, TheWorstErrorAfterAcquisitionLeavesOutTheApproach) {
  const double pulse_s = 0.002, torque_Nm = 1.3e-5;
  const Maneuver hold = Hold(0.5, pulse_s, torque_Nm, 2.0 * kDay_s);
  auto flight = MakeFlight({}, {hold});
  const auto& axis = dynamic_cast<const SingleAxisBlock&>(*flight->plant->attitude);
  flight->context.x[static_cast<std::size_t>(axis.angle)] = -3.0 * hold.deadband_rad;
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  const ActivityOutcome out = profile.Fly(flight->context, 0.0, hold.end_s);
  const double inertia = axis.axis.inertia_kgm2;
  const double rate_change = flight->CouplePerNewton() * flight->design.thrust_N * pulse_s / inertia;
  EXPECT_NEAR(out.max_abs_angle_rad[0], 3.0 * hold.deadband_rad, 1e-12);
  EXPECT_LE(out.max_abs_angle_acquired_rad[0], hold.deadband_rad + rate_change * pulse_s);
  EXPECT_GT(out.max_abs_angle_acquired_rad[0], hold.deadband_rad);
  EXPECT_EQ(out.max_abs_angle_acquired_rad[1], 0.0);
  // Started inside, the two agree.
  auto inside = MakeFlight({}, {hold});
  HoldProfile<IdealGas> again(*inside->simulator, {}, hold, 0, inside->scenario.simulation.correction_axis);
  const ActivityOutcome held = again.Fly(inside->context, 0.0, hold.end_s);
  EXPECT_EQ(held.max_abs_angle_acquired_rad[0], held.max_abs_angle_rad[0]);
}

// The tank's physics around the pulses: valve ramps (each pulse's thrust and flow through the
// valve's fraction, sim/jets.hpp), the leak (its gas not the jets': the tank loses both), the
// wall's heat, the relaxing re-warming. The gas still removes the disturbance's momentum at
// 1 / (R_a c) (thrust and flow scale together through the ramps; the jets' c is the nozzle law's),
// within the 2 % of the constant-disturbance test.
TEST(MissionHold, TheTankAroundThePulses) {
  const double window_s = 2.0 * kDay_s, torque_Nm = 1.3e-5;
  const Maneuver hold = Hold(0.5, 0.002, torque_Nm, window_s);
  const std::vector<std::vector<std::string>> variants = {
      {"thrusters.valve_opening_time_s=0.0005", "thrusters.valve_closing_time_s=0.0005", "tank.leak_rate_scc_per_s=0.01"},
      {"tank.heat_transfer=wall"},
      {"simulation.rewarming=relaxation"},
  };
  for (const std::vector<std::string>& overrides : variants) {
    SCOPED_TRACE(overrides.front());
    auto flight = MakeFlight(overrides, {hold});
    const Plant<IdealGas>& plant = *flight->plant;
    const double mass_kg = flight->context.x[static_cast<std::size_t>(plant.tank.mass)];
    HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
    const ActivityOutcome out = profile.Fly(flight->context, 0.0, window_s);
    const double expected_kg = torque_Nm * window_s / (flight->scenario.satellite.thruster_arm_m * flight->ExhaustVelocity());
    EXPECT_TRUE(out.completed);
    EXPECT_NEAR(out.gas_kg / expected_kg, 1.0, 0.02);
    const double leaked_kg = plant.leak ? flight->context.x[static_cast<std::size_t>(plant.leak->leaked)] : 0.0;
    if (plant.leak) {
      EXPECT_GT(leaked_kg, 0.0);
    }
    const double lost_kg = mass_kg - flight->context.x[static_cast<std::size_t>(plant.tank.mass)];
    EXPECT_NEAR(lost_kg, out.gas_kg + leaked_kg, 1e-9 * lost_kg);
  }
}

// A disturbance the load cannot hold for the window: the hold ends at the first pulse the
// regulator did not hold p_0b through (the tank at the design's residual, p = p_f, as a
// correction not regulated through both jets), the context there.
TEST(MissionHold, EndsWhereTheRegulatorDropsOut) {
  const double window_s = 2.0 * kDay_s;
  Maneuver hold = Hold(2.0, 0.05, 1e-2, window_s);
  hold.rate_limit_rad_per_s = 1.0 * kDeg;
  auto flight = MakeFlight({}, {hold});
  const Plant<IdealGas>& plant = *flight->plant;
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  const ActivityOutcome out = profile.Fly(flight->context, 0.0, window_s);
  EXPECT_FALSE(out.completed);
  EXPECT_FALSE(out.regulated);
  EXPECT_LT(out.end_s, window_s);
  EXPECT_DOUBLE_EQ(flight->context.correction_start_s, out.end_s);
  // The last pulse took the tank through p_f: within one pulse's fall of it.
  const double pressure_Pa = plant.Pressure(flight->context.x.data());
  EXPECT_LT(pressure_Pa, flight->design.final_pressure_Pa);
  EXPECT_GT(pressure_Pa, 0.99 * flight->design.final_pressure_Pa);
  const double mass_kg = flight->context.x[static_cast<std::size_t>(plant.tank.mass)];
  EXPECT_NEAR(out.gas_kg, plant.tank.initial_gas_mass_kg - mass_kg, 1e-9 * out.gas_kg);
}

// Three axes with a full inertia tensor, 1e-5 N m about each body axis for 3 days: the law per
// axis on the small-angle errors, a couple about each axis. The couples' impulse must cancel the
// disturbance's momentum on each axis (the body held near its reference, its rates bounded by
// the law), so the gas is sum_i |tau_i| T / (R_a c) (HoldOneSidedGas), to the state at the ends
// (a pulse per axis in ~1600) and the pulses the products of inertia make on the far edge (a
// couple about x accelerates y and z by (I^-1)_yx, _zx of it, ~3 % of (I^-1)_xx here): 2 %.
TEST(MissionHold, ThreeAxesFullTensorSpendTheMomentumPerAxis) {
  const double window_s = 3.0 * kDay_s, torque_Nm = 1e-5, pulse_s = 0.002;
  Maneuver hold = Hold(0.5, pulse_s, torque_Nm, window_s);
  hold.disturbance_torque_Nm = {torque_Nm, -torque_Nm, torque_Nm};
  const std::string tensor = "satellite.inertia_tensor_kgm2=[[9.7, 0.2, 0.3], [0.2, 8, -0.1], [0.3, -0.1, 11]]";
  auto flight = MakeFlight({"simulation.attitude=three_axis", tensor}, {hold});
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  const DeadbandLaw law{hold.deadband_rad, hold.rate_limit_rad_per_s};
  long outside_law = 0;
  profile.OnPulse([&](const HoldPulse& p) {
    if (!InsideLaw(law, p) && ++outside_law < 5) {
      ADD_FAILURE() << "pulse at " << p.start_s << " s about axis " << p.axis << ", command " << p.command
                    << ": theta " << p.before.angle_rad << " rad, omega " << p.before.rate_rad_per_s << " rad/s";
    }
  });
  const ActivityOutcome out = profile.Fly(flight->context, 0.0, window_s);
  const BudgetInputs in = flight->Budget();
  const double expected_kg = HoldOneSidedGas(in, hold);
  std::printf("hold, three axes: %ld pulses, %.9g kg against %.9g kg (ratio %.9f), max theta %.6g %.6g %.6g rad\n",
              out.pulses, out.gas_kg, expected_kg, out.gas_kg / expected_kg, out.max_abs_angle_rad[0],
              out.max_abs_angle_rad[1], out.max_abs_angle_rad[2]);
  EXPECT_TRUE(out.completed);
  EXPECT_NEAR(out.gas_kg / expected_kg, 1.0, 0.02);
  EXPECT_EQ(outside_law, 0);
  // The one-pulse overshoot, with the largest (I^-1)_ii, twice: an axis reaching its edge during
  // another axis's pulse is seen at that pulse's end (the coasts' witnesses are not watched in a
  // pulse), and its own pulse follows.
  const double rate_change = flight->CouplePerNewton() * flight->design.thrust_N * pulse_s / 8.0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(out.max_abs_angle_rad[i], hold.deadband_rad + 2.0 * rate_change * pulse_s) << "axis " << i;
    EXPECT_GT(out.max_abs_angle_rad[i], 0.9 * hold.deadband_rad) << "axis " << i;
  }
}

// Three axes: the coasts as Taylor series (models/rigid_coast.hpp, the default) against the same
// hold with its coasts integrated by the simulator (HoldProfile::IntegrateCoasts, rtol 1e-12), the
// issue's disturbance (1e-5 N m per axis plus 2e-5 N m at a 95-minute period) on the full tensor
// for 3 days (~7400 pulses). Each coast's series is within its remainder bound, 1e-10 of the
// deadband in theta (8.7e-13 rad), so a pulse's command moves by at most that over |omega_i| at
// the line (~1e-9 s at 1e-3 rad/s), the integrator's by its own error; the limit cycle is neutral
// (nothing contracts a time error between the pulses), so the two replays' differences walk, and
// a line crossed at a small rate (omega_i down to 1e-5 rad/s at the edge) turns a state's
// difference into a large time's: measured 2e-10 s at the first pulse, |dt omega_i| (the time's
// difference as an angle along the motion) within 7e-9 rad over the first 4000, dt within 4e-5 s.
// The tolerances: the first pulse within 1e-8 s; the first 4000 pulses (1.6 days) about the same
// axis with the same sign, |dt omega_i| within 5e-8 rad (6e-6 of the deadband) and dt within
// 1 ms; over the 3 days the pulse count and the gas within 0.1 % (measured: equal, the gas to
// 1e-9). Seen failing: omega x I omega left out of the series, the replays part at the 14th
// pulse (another axis fires), which MissionHold.ThreeAxesFullTensorSpendTheMomentumPerAxis passes.
TEST(MissionHold, ThreeAxesSeriesCoastsFlyTheIntegratedCoastsPulses) {
  const double window_s = 3.0 * kDay_s, pulse_s = 0.002;
  Maneuver hold = Hold(0.5, pulse_s, 0.0, window_s);
  hold.disturbance_torque_Nm = {1e-5, 1e-5, 1e-5};
  hold.cyclic_torque_Nm = {2e-5, 2e-5, 2e-5};
  hold.cyclic_period_s = 95.0 * 60.0;
  const std::string tensor = "satellite.inertia_tensor_kgm2=[[9.7, 0.2, 0.3], [0.2, 8, -0.1], [0.3, -0.1, 11]]";
  std::vector<HoldPulse> pulses[2];
  ActivityOutcome outs[2];
  for (int integrated = 0; integrated < 2; ++integrated) {
    auto flight = MakeFlight({"simulation.attitude=three_axis", tensor}, {hold});
    HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
    profile.IntegrateCoasts(integrated == 1);
    profile.OnPulse([&](const HoldPulse& p) { pulses[integrated].push_back(p); });
    outs[integrated] = profile.Fly(flight->context, 0.0, window_s);
    ASSERT_TRUE(outs[integrated].completed);
  }
  const std::vector<HoldPulse>& series = pulses[0];
  const std::vector<HoldPulse>& integrated = pulses[1];
  constexpr std::size_t kCompared = 4000;
  ASSERT_GE(std::min(series.size(), integrated.size()), kCompared);
  double first_s = std::abs(series[0].start_s - integrated[0].start_s), worst_s = 0.0, worst_rad = 0.0;
  for (std::size_t i = 0; i < kCompared; ++i) {
    ASSERT_EQ(series[i].axis, integrated[i].axis) << "pulse " << i << " at " << series[i].start_s << " s";
    ASSERT_EQ(series[i].command, integrated[i].command) << "pulse " << i << " at " << series[i].start_s << " s";
    worst_s = std::max(worst_s, std::abs(series[i].start_s - integrated[i].start_s));
    worst_rad = std::max(worst_rad, std::abs((series[i].start_s - integrated[i].start_s) * series[i].before.rate_rad_per_s));
  }
  std::printf("series against integrated coasts: %zu and %zu pulses; the first %zu alike, times within %.3g s (the first %.3g s), "
              "|dt omega_i| within %.3g rad; "
              "gas %.9g and %.9g kg (%.3g)\n", series.size(), integrated.size(), kCompared, worst_s, first_s, worst_rad, outs[0].gas_kg,
              outs[1].gas_kg, outs[0].gas_kg / outs[1].gas_kg - 1.0);
  EXPECT_LT(first_s, 1e-8);
  EXPECT_LT(worst_rad, 5e-8);
  EXPECT_LT(worst_s, 1e-3);
  EXPECT_NEAR(static_cast<double>(series.size()) / static_cast<double>(integrated.size()), 1.0, 1e-3);
  EXPECT_NEAR(outs[0].gas_kg / outs[1].gas_kg, 1.0, 1e-3);
  EXPECT_EQ(outs[0].pulses, static_cast<long>(series.size()));
}

// The closed-form coast (models/hold_coast.hpp) against the equations it solves: its state's
// derivatives are the rate and the disturbance's acceleration (central differences, to their
// truncation), and the coast stops on the switching line.
TEST(MissionHold, ClosedFormCoastSolvesItsEquations) {
  const DisturbedAxis axis{9.7, 1e-5, 2e-5, 5700.0};
  const AxisPhase start{0.001, -2e-5};
  const double t0 = 3.0e7;  // a year into the mission: the sinusoid's phase from mission time
  for (const double s : {0.5, 100.0, 2000.0, 9000.0}) {
    const double h = 1.0 / 64.0;  // t0 + s +- h exact in a double (t0 = 3e7 s has ulps of 2^-28 s)
    const AxisPhase minus = CoastState(axis, start, t0, t0 + s - h), plus = CoastState(axis, start, t0, t0 + s + h);
    const AxisPhase at = CoastState(axis, start, t0, t0 + s);
    EXPECT_NEAR((plus.angle_rad - minus.angle_rad) / (2 * h), at.rate_rad_per_s, 1e-12);
    EXPECT_NEAR((plus.rate_rad_per_s - minus.rate_rad_per_s) / (2 * h), CoastAcceleration(axis, t0 + s), 1e-14);
  }
  const DeadbandLaw law{0.5 * kDeg, 0.05 * kDeg};
  const CoastToPulse coast = CoastUntilPulse(axis, law, start, t0, t0 + 1e5);
  ASSERT_NE(coast.command, 0);
  EXPECT_NEAR(std::abs(coast.end.angle_rad), law.deadband_rad, 1e-15);
  EXPECT_EQ(PulseCommand(law, CoastState(axis, start, t0, coast.end_s + 1e-6)), coast.command);
  EXPECT_EQ(PulseCommand(law, CoastState(axis, start, t0, coast.end_s - 1e-6)), 0);
}

}  // namespace
}  // namespace coldgas::sim
