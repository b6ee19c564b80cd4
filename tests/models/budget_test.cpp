// The propellant budget of a mission timeline (models/budget.hpp, issue 21) against closed forms
// computed by hand here, and its sizing against the report's (SizeDesign).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "models/budget.hpp"
#include "models/sizing.hpp"
#include "scenario/scenario.hpp"
#include "tests/models/round_budget.hpp"

namespace coldgas {
namespace budget_test {

const std::string kSource = COLDGAS_SOURCE_DIR;
constexpr double kPi = std::numbers::pi;

// int |b + a sin(w t)| dt by the composite midpoint rule with n cells: the reference for the
// closed form where |a| > |b|. The integrand is Lipschitz with kinks at its zeros; its error is
// below (b + a) w T h / 2 ... in practice ~1e-10 relative at n = 2e6 over a few periods.
double Midpoint(double b, double a, double period_s, double t0, double t1, int n) {
  const double h = (t1 - t0) / n, w = 2.0 * kPi / period_s;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += std::fabs(b + a * std::sin(w * (t0 + (i + 0.5) * h)));
  return sum * h;
}

TEST(Budget, AbsoluteTorqueImpulseMatchesItsClosedForms) {
  // A constant torque: |b| T (exact up to one rounding).
  EXPECT_DOUBLE_EQ(AbsoluteTorqueImpulse(-2e-5, 0.0, 0.0, 100.0, 2.5e6), 2e-5 * (2.5e6 - 100.0));
  // |a| < |b|: one sign throughout, |b T + (a P / 2 pi)(1 - cos(2 pi T / P))| from t = 0 (1e-12:
  // a few roundings of numbers of one sign).
  const double P = 5700.0, T = 3.3 * P;
  EXPECT_NEAR(AbsoluteTorqueImpulse(3e-6, 2e-6, P, 0.0, T),
              3e-6 * T + 2e-6 * P / (2.0 * kPi) * (1.0 - std::cos(2.0 * kPi * T / P)), 1e-12 * 3e-6 * T);
  // b = 0 over whole periods: 4 |a| / w = 2 |a| P / pi per period (1e-12 relative).
  EXPECT_NEAR(AbsoluteTorqueImpulse(0.0, -4e-6, P, 0.0, 7.0 * P), 7.0 * 2.0 * 4e-6 * P / kPi, 1e-12 * 4e-6 * 7.0 * P);
  // |a| > |b|, a window that starts and ends mid-period: against the midpoint rule (2e6 cells,
  // error ~1e-10 relative; tolerance 1e-8).
  for (const double b : {1e-6, -1e-6, 0.0}) {
    const double exact = AbsoluteTorqueImpulse(b, 3e-6, P, 1234.5, 1234.5 + 4.37 * P);
    const double quadrature = Midpoint(b, 3e-6, P, 1234.5, 1234.5 + 4.37 * P, 2000000);
    EXPECT_NEAR(exact, quadrature, 1e-8 * quadrature) << "b = " << b;
  }
}

TEST(Budget, TwoSidedLimitCycleIsThePhasePlanesByHand) {
  // n = 2, F = 0.5 N, mdot = 1e-3 kg/s, R_a = 0.5 m, I = 10 kg m^2, t_p = 0.1 s, theta_d = 0.01 rad:
  // d_omega = 2 * 0.5 * 0.5 * 0.1 / 10 = 5e-3 rad/s; P_lc = 8 * 0.01 / 5e-3 = 16 s; two pulses of
  // 2 * 1e-3 * 0.1 kg = 4e-4 kg a cycle; 1600 s = 100 cycles = 0.04 kg. (1e-14: a few roundings.)
  const LimitCycle cycle = TwoSidedLimitCycle(2, 0.5, 1e-3, 0.5, 10.0, 0.1, 0.01);
  EXPECT_NEAR(cycle.rate_change_rad_per_s, 5e-3, 1e-14 * 5e-3);
  EXPECT_NEAR(cycle.period_s, 16.0, 1e-14 * 16.0);
  EXPECT_NEAR(cycle.gas_per_cycle_kg, 4e-4, 1e-14 * 4e-4);
  EXPECT_NEAR(TwoSidedLimitCycleGas(cycle, 1600.0), 0.04, 1e-14 * 0.04);
}

/// The deadband law flown exactly in the phase plane (piecewise constant acceleration, no
/// integrator): coast at constant rate; at an edge, moving outward, one pulse of t_p at the
/// acceleration -sign(omega) d_omega / t_p. Returns the time from the first pulse at +theta_d to
/// the next one there (two pulses per period).
double FlownLimitCyclePeriod(double d_omega, double pulse_s, double deadband_rad, double rate) {
  double theta = 0.0, omega = rate, t = 0.0, first_pulse = -1.0;
  for (int pulses = 0; pulses < 5; ++pulses) {
    const double edge = omega > 0.0 ? deadband_rad : -deadband_rad;
    if ((edge - theta) * omega > 0.0) {  // coast to the edge ahead
      t += (edge - theta) / omega;
      theta = edge;
    }
    if (edge > 0.0 && first_pulse >= 0.0) return t - first_pulse;
    if (edge > 0.0) first_pulse = t;
    const double alpha = (omega > 0.0 ? -1.0 : 1.0) * d_omega / pulse_s;
    theta += omega * pulse_s + 0.5 * alpha * pulse_s * pulse_s;
    omega += alpha * pulse_s;
    t += pulse_s;
  }
  return -1.0;
}

// The phase-plane closed form against the law flown exactly: at the least rate d_omega / 2 the
// period is 8 theta_d / d_omega plus the two pulses' own 2 t_p (the closed form leaves out, a
// relative 2 t_p d_omega / (8 theta_d): 1.25e-3 here, ~1e-6 for the shipped example); 1e-12: a few
// roundings. Any other rate w in (0, d_omega) alternates with d_omega - w and takes longer, so
// TwoSidedLimitCycle's gas rate is the largest the deadband allows.
TEST(Budget, TheLimitCycleIsThePhasePlanesFlownExactly) {
  const LimitCycle cycle = TwoSidedLimitCycle(2, 0.5, 1e-3, 0.5, 10.0, 0.1, 0.01);
  const double flown = FlownLimitCyclePeriod(cycle.rate_change_rad_per_s, 0.1, 0.01, cycle.rate_change_rad_per_s / 2.0);
  EXPECT_NEAR(flown, cycle.period_s + 2.0 * 0.1, 1e-12 * flown);
  for (const double share : {0.1, 0.3, 0.45, 0.7}) {
    const double other = FlownLimitCyclePeriod(cycle.rate_change_rad_per_s, 0.1, 0.01, share * cycle.rate_change_rad_per_s);
    EXPECT_GT(other, flown) << "rate " << share << " d_omega";
  }
}

TEST(Budget, HoldAndDetumbleAreMomentumOverArmTimesExhaustVelocity) {
  const BudgetInputs in = test_budget::RoundBudgetInputs();
  Maneuver hold;
  hold.kind = ManeuverKind::kHold;
  hold.start_s = 0.0;
  hold.end_s = 30.0 * 86400.0;
  hold.disturbance_torque_Nm = {1e-5, 0.0, -2e-5};
  hold.deadband_rad = 0.01;
  hold.pulse_s = 0.1;
  // One-sided: (1e-5 + 2e-5) N m * 2592000 s = 77.76 N m s, times 2e-3 kg per N m s = 0.15552 kg.
  EXPECT_NEAR(HoldOneSidedGas(in, hold), 0.15552, 1e-12 * 0.15552);
  // Two-sided: per axis n mdot t_p T d_omega / (4 theta_d), n = 2, d_omega = 2 * 1 * 0.5 * 0.1 / I:
  // 2e-4 * 2592000 * (0.1 / 10 + 0.1 / 20 + 0.1 / 30) / 0.04 = 237.6 kg.
  EXPECT_NEAR(HoldTwoSidedGas(in, hold), 237.6, 1e-12 * 237.6);

  Maneuver detumble;
  detumble.kind = ManeuverKind::kDetumble;
  detumble.initial_rate_rad_per_s = {0.1, -0.2, 0.01};
  detumble.rate_threshold_rad_per_s = 0.05;
  // |H| per axis 1, 4, 0.3 N m s less I_ii 0.05 = 0.5, 1, 1.5: 0.5 + 3 + 0 (below the threshold)
  // = 3.5 N m s, times 2e-3 kg per N m s = 7e-3 kg.
  EXPECT_NEAR(DetumbleGas(in, detumble), 7e-3, 1e-14 * 7e-3);
  // A full tensor: H = I omega_0 = [10*0.1 + 2*(-0.2), 2*0.1 + 20*(-0.2), 30*0.01] = [0.6, -3.8, 0.3]
  // less [0.5, 1, 1.5]: 0.1 + 2.8 + 0 = 2.9 N m s = 5.8e-3 kg.
  BudgetInputs tensor = in;
  tensor.inertia_kgm2 = {10.0, 2.0, 0.0, 2.0, 20.0, 0.0, 0.0, 0.0, 30.0};
  EXPECT_NEAR(DetumbleGas(tensor, detumble), 5.8e-3, 1e-13 * 5.8e-3);
}

Maneuver Slew(double angle_deg, int count) {
  Maneuver slew;
  slew.kind = ManeuverKind::kSlew;
  slew.angle_rad = angle_deg * kPi / 180.0;
  slew.count = count;
  return slew;
}

// One slew entry of N_c at the mission's angle is the report's mission: every number of the
// sizing bit for bit, for the default and the ten report cases (each case's own firing time).
TEST(Budget, OneSlewIsTheReportsMissionBitForBit) {
  std::vector<std::string> paths = {kSource + "/scenarios/default.toml"};
  for (int c = 1; c <= 10; ++c) paths.push_back(kSource + "/scenarios/inpe3638/case" + (c < 10 ? "0" : "") + std::to_string(c) + ".toml");
  for (const std::string& path : paths) {
    const Scenario s = LoadScenario(path);
    SystemParams timeline = s;
    timeline.timeline = {Slew(0.0, s.mission.corrections)};
    timeline.timeline[0].angle_rad = s.mission.correction_angle_rad;
    timeline.mission.corrections = 1;  // not used: the timeline's slews are N_c
    timeline.mission.correction_angle_rad = 0.5;
    const SizingResult report = SizeDesign(s);
    const TimelineSizing sized = SizeTimeline(timeline, std::nullopt);
    const SizingResult& r = sized.design;
    EXPECT_EQ(r.initial_gas_mass_kg, report.initial_gas_mass_kg) << path;
    EXPECT_EQ(r.total_cost, report.total_cost) << path;
    EXPECT_EQ(r.firing_time_s, report.firing_time_s) << path;
    EXPECT_EQ(r.initial_pressure_Pa, report.initial_pressure_Pa) << path;
    EXPECT_EQ(r.tank_diameter_m, report.tank_diameter_m) << path;
    EXPECT_EQ(r.total_mass_kg, report.total_mass_kg) << path;
    ASSERT_EQ(r.criteria.size(), report.criteria.size()) << path;
    for (std::size_t i = 0; i < r.criteria.size(); ++i) EXPECT_EQ(r.criteria[i].value, report.criteria[i].value) << path;
    ASSERT_EQ(sized.budget.size(), 1u);
    EXPECT_EQ(sized.budget[0].gas_kg, s.mission.corrections * report.gas_per_correction_kg) << path;
  }
}

// The general path (several entries) against the report's: N_c slews split into two entries of
// the same angle are the same mission; the load, the tank and C_T agree to rounding (1e-13:
// the same sums in another order).
TEST(Budget, TwoEntriesOfOneAngleAreTheReportsMission) {
  const Scenario s = LoadScenario(kSource + "/scenarios/default.toml", {"mission.gas_margin_fraction=0.1"});
  SystemParams timeline = s;
  timeline.timeline = {Slew(1.0, 400), Slew(1.0, 600)};
  const SizingResult report = SizeDesign(s);
  const TimelineSizing sized = SizeTimeline(timeline, std::nullopt);
  const SizingResult& r = sized.design;
  EXPECT_NEAR(r.initial_gas_mass_kg, report.initial_gas_mass_kg, 1e-13 * report.initial_gas_mass_kg);
  EXPECT_NEAR(r.total_cost, report.total_cost, 1e-13 * report.total_cost);
  EXPECT_NEAR(r.tank_mass_kg, report.tank_mass_kg, 1e-13 * report.tank_mass_kg);
  EXPECT_NEAR(r.residual_gas_mass_kg, report.residual_gas_mass_kg, 1e-13 * report.residual_gas_mass_kg);
  EXPECT_EQ(r.passes_all(), report.passes_all());
}

// The budget's sum is the load without the residual and the margin: m_i (1 - x_m) / (1 + margin)
// to 1e-12, on the shipped example (four kinds of entry, a 10 % margin).
TEST(Budget, SumIsTheLoadLessResidualAndMargin) {
  const Scenario s = LoadScenario(kSource + "/scenarios/examples/timeline.toml");
  const TimelineSizing sized = SizeTimeline(s, s.simulation.inertia_tensor_kgm2);
  double sum = 0.0;
  for (const BudgetLine& line : sized.budget) sum += line.gas_kg;
  const SizingResult& r = sized.design;
  const double expected = r.initial_gas_mass_kg * (1.0 - r.residual_fraction) / (1.0 + s.mission.gas_margin_fraction);
  EXPECT_NEAR(sum, expected, 1e-12 * expected);
  EXPECT_EQ(sum, sized.budget_gas_kg);
  ASSERT_EQ(sized.budget.size(), 4u);
  EXPECT_GT(sized.budget[0].gas_kg, 0.0);  // each kind spends gas
  EXPECT_GT(sized.budget[3].one_sided_gas_kg, 0.0);
  EXPECT_GT(sized.budget[3].two_sided_gas_kg, 0.0);
}

// Each slew's firing time is a criterion: a slew with a given t_1 below limits.min_firing_time_s
// fails min_firing_time with that t_1, whichever entry it is; one above passes.
TEST(Budget, TheFiringTimeLimitHoldsForEverySlew) {
  const Scenario s = LoadScenario(kSource + "/scenarios/default.toml");
  SystemParams timeline = s;
  timeline.timeline = {Slew(1.0, 500), Slew(2.0, 100)};
  timeline.timeline[1].firing_time = SlewFiringTime::kGiven;
  timeline.timeline[1].firing_time_s = 0.3;  // below 0.4 s
  TimelineSizing sized = SizeTimeline(timeline, std::nullopt);
  const Criterion* c = FindCriterion(sized.design, CriterionId::kMinFiringTime);
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->pass);
  EXPECT_EQ(c->value, 0.3);
  EXPECT_TRUE(sized.budget[0].firing_time_passes);
  EXPECT_FALSE(sized.budget[1].firing_time_passes);
  timeline.timeline[1].firing_time_s = 0.5;
  sized = SizeTimeline(timeline, std::nullopt);
  EXPECT_TRUE(FindCriterion(sized.design, CriterionId::kMinFiringTime)->pass);
  // A 2 deg slew at t_1 = 0.5 s: m_s = N_b mdot t_1 (eq. 4.50), 100 of them.
  EXPECT_EQ(sized.budget[1].gas_kg, 100 * (4 * sized.design.mass_flow_kg_per_s * 0.5));
}

// thrusters.axes = 3: the couples repeat about each body axis, three sets of N_b nozzles. Their
// mass is the sizing's: m_b = m_b0 + rho_b e_b (A_s - (1.625 - 0.625 cos theta)^2 A_g) / tan theta,
// eq. 3.18's nozzle (its divergent as the report's cone between the inlet-equivalent throat and the
// exit, at the arm R_a, I_b = m_b R_a^2), 3 N_b m_b for the three sets (the tolerance 1e-12:
// A_s from eq. 4.3 here, from eq. 3.19's area-Mach relation inside I_b, equal to rounding). The
// cost C_T (eq. 4.49) has no nozzle-hardware term: every other number of the sizing, C_T included,
// is the one set's to the bit.
TEST(Budget, ThreeThrusterSetsCountThreeSetsOfNozzles) {
  SystemParams one = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml");
  SystemParams three = one;
  three.thrusters.axes = 3;
  const SizingResult a = SizeDesign(one), b = SizeDesign(three);
  const ThrusterParams& t = one.thrusters;
  const double c = 1.625 - 0.625 * std::cos(t.half_angle_rad);
  const double m_b = t.base_mass_kg + t.density_kg_per_m3 * t.wall_thickness_m *
                                          (a.exit_area_m2 - c * c * a.throat_area_m2) / std::tan(t.half_angle_rad);
  EXPECT_NEAR(a.nozzle_mass_kg / m_b, 1.0, 1e-12);
  EXPECT_NEAR(a.thrusters_mass_kg / (t.count * m_b), 1.0, 1e-12);
  EXPECT_NEAR(b.thrusters_mass_kg / (3 * t.count * m_b), 1.0, 1e-12);
  EXPECT_EQ(b.nozzle_mass_kg, a.nozzle_mass_kg);
  EXPECT_EQ(b.total_cost, a.total_cost);
  EXPECT_EQ(b.initial_gas_mass_kg, a.initial_gas_mass_kg);
  EXPECT_EQ(b.total_mass_kg, a.total_mass_kg);
}


// The hold's excess over the one-sided term (models/budget.hpp HoldAxisExcessGas), by hand on the
// round inputs' x axis: I = 10, d_omega = 2 * 1 * 0.5 * 0.1 / 10 = 0.01 rad/s, theta_d = 0.01 (D =
// 0.02), a pulse's gas 2 * 1e-3 * 0.1 = 2e-4 kg, tau_eq = I d_omega^2 / (2 D) = 0.025 N m, 1 / (R_a c)
// = 2e-3 kg per N m s.
TEST(Budget, HoldExcessOfReversalsAndOfTheRatchet) {
  const BudgetInputs in = test_budget::RoundBudgetInputs();
  Maneuver hold;
  hold.kind = ManeuverKind::kHold;
  hold.deadband_rad = 0.01;
  hold.pulse_s = 0.1;
  hold.start_s = 0.0;
  hold.end_s = 1025.0;
  hold.cyclic_period_s = 100.0;
  // Reversing, no bias, a = 0.4 N m (16 tau_eq): its zeros at t = 50, 100, ..., 1000 s, 20 reversals
  // of 1/2 pulse; |tau| < 0.343 tau_eq where |sin| < 0.343 / 16, 4 asin(0.343 / 16) of each 2 pi,
  // at (2/3) tau_eq.
  hold.cyclic_torque_Nm = {0.4, 0.0, 0.0};
  const double ratchet_s = 1025.0 * 4.0 * std::asin(0.025 / (std::pow(1.0 + std::sqrt(0.5), 2.0) * 0.4)) / (2.0 * std::numbers::pi);
  EXPECT_NEAR(HoldAxisExcessGas(in, hold, 0), 20 * 0.5 * 2e-4 + 2.0 / 3.0 * 0.025 * ratchet_s * 2e-3, 1e-12);
  // A constant 0.1 tau_eq (below 0.343 of it): the ratchet, (2/3) tau_eq T / (R_a c).
  hold.cyclic_torque_Nm = {0.0, 0.0, 0.0};
  hold.disturbance_torque_Nm = {0.0025, 0.0, 0.0};
  EXPECT_NEAR(HoldAxisExcessGas(in, hold, 0), 2.0 / 3.0 * 0.025 * 1025.0 * 2e-3, 1e-12);
  // 0.4 tau_eq: trapped one-sided, no excess; no torque: the two-sided cycle's bound.
  hold.disturbance_torque_Nm = {0.01, 0.0, 0.0};
  EXPECT_EQ(HoldAxisExcessGas(in, hold, 0), 0.0);
  const LimitCycle cycle = TwoSidedLimitCycle(2, 1.0, 1e-3, 0.5, 20.0, 0.1, 0.01);
  EXPECT_NEAR(HoldAxisExcessGas(in, hold, 1), TwoSidedLimitCycleGas(cycle, 1025.0), 1e-15);
  EXPECT_NEAR(HoldExcessGas(in, hold), HoldAxisExcessGas(in, hold, 1) + HoldAxisExcessGas(in, hold, 2), 1e-15);
}
}  // namespace
}  // namespace coldgas
