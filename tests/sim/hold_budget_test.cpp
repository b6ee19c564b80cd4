// The hold's closed form of models/budget.hpp (HoldOneSidedGas + HoldAxisExcessGas: a check, not a
// bound) against the replay (sim/profiles/hold.hpp flies the phase-plane law exactly in one axis,
// the coasts in closed form) over a grid of regimes, 10 days each on the default design (0.5 deg
// deadband, 2 ms pulses: d_omega = 1.65e-4 rad/s, tau_eq = I d_omega^2 / (2 D) = 7.56e-6 N m).
//
// Measured (replay / closed form), the tolerance of each row stated from it:
//   constant, tau / tau_eq = 0.005, 0.02            0.988, 0.962   (the ratchet's d_omega / (6 D))
//   constant, 0.05 - 0.3                            0.69 - 0.93    (periodic orbits: no closed form)
//   constant, 0.4, 0.6, 1, 3                        1.0000 to 1e-4 (one-sided, trapped from rest)
//   cyclic of one sign, 1.3e-5 + 0.8e-5 sin         0.99993
//   reversing, 1e-5 + 2e-5 sin (the issue's)        1.023
//   reversing, 0 + 2e-5 sin                         0.982
//   reversing, 5e-6 + 1e-5 sin, 2e-6 + 4e-6 sin     1.028, 0.992
//   reversing, 2 deg deadband, 1e-5 + 2e-5 sin      1.007
//   no torque, initial rate 1.5, 1.2 d_omega        1.001, 0.641   (against the upper bound; 4 phi
//                                                                   (1 - phi) of it: 0.64 at 1.2)
// Worst outside the locked band (0.02 < tau / tau_eq < 0.343 of a constant torque): 3.8 %.
// (The 3-year three-axis benchmark, bench/timeline_three_years.toml, whose torque never leaves the
// ratchet's band, tau < 0.3 tau_eq: the replay 91.0 kg against 102.6 kg, 0.887.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "models/budget.hpp"
#include "sim/profiles/hold.hpp"
#include "tests/sim/activity_support.hpp"

namespace coldgas::sim {
namespace hold_budget_test {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDay_s = 86400.0;

struct Regime {
  std::string name;
  double bias_Nm = 0.0;      // about the axis (z)
  double cyclic_Nm = 0.0;    // at 5700 s
  double deadband_deg = 0.5;
  double initial_rate = 0.0;  // in d_omega
  double expected_ratio = 1.0;  // replay / closed form the regime's analysis gives
  double tolerance = 0.0;
  double pulse_s = 0.002;
  double window_days = 10.0;
  double rate_limit_deg_per_s = 0.05;
};

struct Flown {
  double replay_kg, closed_kg, d_omega, tau_eq_Nm;
};

/// The effective time of one pulse of command t_p with opening and closing times t_o, t_c, written
/// out here from issue 22's closed forms (not from models/valve.hpp): t_p - t_o/2 + t_c/2 for
/// t_p >= t_o, t_p^2 / (2 t_o) (1 + t_c / t_o) below.
double EffectiveTime(double t_p, double t_o, double t_c) {
  return t_p >= t_o ? t_p - 0.5 * t_o + 0.5 * t_c : t_p * t_p / (2.0 * t_o) * (1.0 + t_c / t_o);
}

/// The regime's hold flown on the default design with `overrides` (the valve's ramps, if any), and
/// its closed form with the design's valve (BudgetInputs::valve).
Flown Fly(const Regime& r, const std::vector<std::string>& overrides = {}) {
  Maneuver hold;
  hold.kind = ManeuverKind::kHold;
  hold.deadband_rad = r.deadband_deg * kDeg;
  hold.rate_limit_rad_per_s = r.rate_limit_deg_per_s * kDeg;
  hold.pulse_s = r.pulse_s;
  hold.disturbance_torque_Nm = {0.0, 0.0, r.bias_Nm};
  hold.cyclic_torque_Nm = {0.0, 0.0, r.cyclic_Nm};
  hold.cyclic_period_s = 5700.0;
  hold.end_s = r.window_days * kDay_s;
  auto flight = activity_support::MakeFlight(overrides, {hold});
  const double inertia = flight->plant->attitude->AxisInertia()[0];
  BudgetInputs in;
  in.inertia_kgm2 = {inertia, 0.0, 0.0, 0.0, inertia, 0.0, 0.0, 0.0, inertia};
  in.arm_m = flight->scenario.satellite.thruster_arm_m;
  in.nozzles = flight->scenario.thrusters.count;
  in.thrust_N = flight->design.thrust_N;
  in.mass_flow_kg_per_s = flight->design.mass_flow_kg_per_s;
  const ThrusterParams& thrusters = flight->scenario.thrusters;
  in.valve = {thrusters.valve_opening_time_s, thrusters.valve_closing_time_s};
  // The pulse's rate change from its effective time (t_p without ramps).
  const double effective_s = EffectiveTime(hold.pulse_s, thrusters.valve_opening_time_s, thrusters.valve_closing_time_s);
  const LimitCycle cycle = TwoSidedLimitCycle(in.nozzles / 2, in.thrust_N, in.mass_flow_kg_per_s, in.arm_m, inertia,
                                              effective_s, hold.deadband_rad);
  const std::size_t rate = static_cast<std::size_t>(dynamic_cast<const SingleAxisBlock&>(*flight->plant->attitude).rate);
  flight->context.x[rate] = r.initial_rate * cycle.rate_change_rad_per_s;
  HoldProfile<IdealGas> profile(*flight->simulator, {}, hold, 0, flight->scenario.simulation.correction_axis);
  const ActivityOutcome out = profile.Fly(flight->context, 0.0, hold.end_s);
  EXPECT_TRUE(out.completed);
  // The axis's own terms: the one-sided term of z alone (x, y carry no torque), its excess.
  const double one_sided_kg = AbsoluteTorqueImpulse(r.bias_Nm, r.cyclic_Nm, hold.cyclic_period_s, 0.0, hold.end_s) /
                              (in.arm_m * in.thrust_N / in.mass_flow_kg_per_s);
  const double d_omega = cycle.rate_change_rad_per_s;
  return {out.gas_kg, one_sided_kg + HoldAxisExcessGas(in, hold, 2), d_omega,
          inertia * d_omega * d_omega / (4.0 * hold.deadband_rad)};
}

// Each regime within its tolerance: the analysis's limit (ratchet, one-sided, 1/2 pulse a
// reversal) within the measured scatter around it (the reversal's 1/2 is the phases' mean of 0-2
// pulses, the ratchet's rate drifts below d_omega / (6 D) as tau grows), rounded up; the
// periodic orbits' band within its measured 0.6-1.0 (an upper bound there); the no-torque cycle of
// an initial rate against the upper bound times 4 phi (1 - phi), phi = frac(w_0 / d_omega) (the
// cycle's rates w and d_omega - w: period 2 D / w + 2 D / (d_omega - w)), to 1 % as
// TwoSidedLimitCycleMatchesTheClosedForm. A closed form without the excess (the one-sided term
// alone) fails the ratchet rows and three of the four reversing ones at 0.5 deg; with the upper bound added (the budget before this
// form) fails all but the no-torque rows.
TEST(HoldBudget, ClosedFormAgainstTheReplayOverTheRegimes) {
  const double tau_eq = 7.561e-6;
  const Regime regimes[] = {
      {"constant 0.005 tau_eq", 0.005 * tau_eq, 0.0, 0.5, 0.0, 1.0, 0.03},
      {"constant 0.02 tau_eq", 0.02 * tau_eq, 0.0, 0.5, 0.0, 1.0, 0.05},
      {"constant 0.2 tau_eq (periodic orbits)", 0.2 * tau_eq, 0.0, 0.5, 0.0, 0.8, 0.2},
      {"constant 0.4 tau_eq", 0.4 * tau_eq, 0.0, 0.5, 0.0, 1.0, 0.01},
      {"constant 3 tau_eq", 3.0 * tau_eq, 0.0, 0.5, 0.0, 1.0, 0.01},
      {"cyclic of one sign", 1.3e-5, 0.8e-5, 0.5, 0.0, 1.0, 0.01},
      {"reversing, the issue's", 1e-5, 2e-5, 0.5, 0.0, 1.0, 0.04},
      {"reversing, no bias", 0.0, 2e-5, 0.5, 0.0, 1.0, 0.04},
      {"reversing, 5e-6 + 1e-5 sin", 5e-6, 1e-5, 0.5, 0.0, 1.0, 0.04},
      {"reversing, 2e-6 + 4e-6 sin", 2e-6, 4e-6, 0.5, 0.0, 1.0, 0.04},
      {"reversing, 2 deg", 1e-5, 2e-5, 2.0, 0.0, 1.0, 0.03},
      {"no torque, 1.5 d_omega", 0.0, 0.0, 0.5, 1.5, 1.0, 0.01},
      {"no torque, 1.2 d_omega", 0.0, 0.0, 0.5, 1.2, 4.0 * 0.8 * 0.2, 0.01},
  };
  double worst = 0.0;
  for (const Regime& r : regimes) {
    SCOPED_TRACE(r.name);
    const Flown f = Fly(r);
    if (r.deadband_deg == 0.5) {
      EXPECT_NEAR(f.tau_eq_Nm, tau_eq, 1e-3 * tau_eq);  // the grid's scale is this design's
    }
    const double ratio = f.replay_kg / f.closed_kg;
    std::printf("%-40s replay %.6g kg, closed form %.6g kg, ratio %.5f\n", r.name.c_str(), f.replay_kg, f.closed_kg, ratio);
    EXPECT_NEAR(ratio, r.expected_ratio, r.tolerance);
    if (r.expected_ratio == 1.0 && r.tolerance < 0.1) worst = std::max(worst, std::abs(ratio - 1.0));
  }
  std::printf("worst relative error outside the periodic orbits' band: %.4f\n", worst);
}

// With valve ramps of 3 ms (opening) and 5 ms (closing) the closed form's pulse is its effective
// time t_e (the impulse and the gas of one pulse are F t_e and mdot t_e, models/valve.hpp): a
// 2 ms pulse is on the opening ramp (t_e = 1.778 ms, the partial form), a 10 ms one past it
// (t_e = 11 ms; 3 days, its 5.5 times d_omega pulses 5.5 times as often). The torques and the rate
// limit are the grid's in units of tau_eq and d_omega (at the grid's 0.05 deg/s a 10 ms pulse's
// d_omega = 0.052 deg/s is above the rate limit and the rate line fires, 1.44 times the gas). tau_eq and d_omega are those of t_e. Rows: the one-sided cycle (trapped from rest,
// 1 % as above), the reversing torque (4 %, as above), the no-torque cycle (1 %: the
// two-sided term, which goes as t_e^2: with t_p in place of t_e the ratio would be (t_p / t_e)^2,
// 1.27 and 0.83, far outside). The ramps change the pulse's shape, not its momentum: the phase
// plane is the same map with d_omega of t_e, so the tolerances measured without ramps hold.
// Measured (replay / closed form): 2 ms 1.00001, 1.0068, 1.0002; 10 ms 0.99997, 1.0059, 0.9998.
TEST(HoldBudget, WithValveRampsTheClosedFormTakesThePulsesEffectiveTime) {
  const std::vector<std::string> ramps = {"thrusters.valve_opening_time_s=0.003", "thrusters.valve_closing_time_s=0.005"};
  for (const double pulse_s : {0.002, 0.010}) {
    const double t_e = EffectiveTime(pulse_s, 0.003, 0.005);
    const double tau_eq = 7.561e-6 * (t_e / 0.002) * (t_e / 0.002);  // I d_omega^2 / (2 D), d_omega of t_e
    const double scale = tau_eq / 7.561e-6, days = pulse_s < 0.003 ? 10.0 : 3.0;
    const double rate_limit = 0.05 * t_e / 0.002;  // the grid's 5.3 d_omega (below d_omega the rate line fires)
    const Regime regimes[] = {
        {"constant 3 tau_eq", 3.0 * tau_eq, 0.0, 0.5, 0.0, 1.0, 0.01, pulse_s, days, rate_limit},
        {"reversing, the issue's (scaled by tau_eq)", 1e-5 * scale, 2e-5 * scale, 0.5, 0.0, 1.0, 0.04, pulse_s, days, rate_limit},
        {"no torque, 1.5 d_omega", 0.0, 0.0, 0.5, 1.5, 1.0, 0.01, pulse_s, days, rate_limit},
    };
    for (const Regime& r : regimes) {
      SCOPED_TRACE(r.name + " at " + std::to_string(pulse_s) + " s");
      const Flown f = Fly(r, ramps);
      EXPECT_NEAR(f.tau_eq_Nm, tau_eq, 1e-3 * tau_eq);  // the ramps' scale is t_e's
      const double ratio = f.replay_kg / f.closed_kg;
      std::printf("ramps, t_p %.3f s: %-40s replay %.6g kg, closed form %.6g kg, ratio %.5f\n", pulse_s, r.name.c_str(),
                  f.replay_kg, f.closed_kg, ratio);
      EXPECT_NEAR(ratio, r.expected_ratio, r.tolerance);
    }
  }
}

}  // namespace
}  // namespace coldgas::sim
