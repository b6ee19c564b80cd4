// The chapter-4 solver: every Table 4.2 case solved backwards from one forward design returns
// that design; the equations as printed ("report-text") are self-consistent on the ten report
// cases (each optimum is an optimum of what it optimises); and the combinations without a
// solution say which equation fails and why.

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/cost.hpp"
#include "models/errors.hpp"
#include "models/maneuver.hpp"
#include "models/nozzle.hpp"
#include "models/sizing.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace sizing_test {

Scenario Given(std::optional<double> f, std::optional<double> p0, std::optional<double> dg, std::optional<double> ds,
               double ambient_Pa) {
  Scenario s;  // defaults: the chapter-5 inputs
  s.satellite.ambient_pressure_Pa = ambient_Pa;
  s.design.thrust_N = f;
  s.design.stagnation_pressure_Pa = p0;
  s.design.throat_diameter_m = dg;
  s.design.exit_diameter_m = ds;
  return s;
}

void ExpectSameDesign(const SizingResult& a, const SizingResult& b, double tolerance, const std::string& what) {
  const auto near = [&](double x, double y, const char* name) {
    EXPECT_NEAR(x, y, tolerance * std::fabs(y)) << what << ": " << name;
  };
  near(a.thrust_N, b.thrust_N, "thrust_N");
  near(a.stagnation_pressure_Pa, b.stagnation_pressure_Pa, "stagnation_pressure_Pa");
  near(a.throat_diameter_m, b.throat_diameter_m, "throat_diameter_m");
  near(a.exit_diameter_m, b.exit_diameter_m, "exit_diameter_m");
  near(a.exit_mach, b.exit_mach, "exit_mach");
  near(a.mass_flow_kg_per_s, b.mass_flow_kg_per_s, "mass_flow_kg_per_s");
  near(a.initial_pressure_Pa, b.initial_pressure_Pa, "initial_pressure_Pa");
  near(a.firing_time_s, b.firing_time_s, "firing_time_s");
  near(a.tank_diameter_m, b.tank_diameter_m, "tank_diameter_m");
  near(a.total_cost, b.total_cost, "total_cost");
}

class RoundTrip : public ::testing::TestWithParam<double> {};

TEST_P(RoundTrip, EveryTable42CaseReturnsTheForwardDesign) {
  const double pa = GetParam();
  // Forward: Table 4.2 case 4 (F_e, p_0b), the report's case-8 design.
  const SizingResult forward = SizeDesign(Given(0.8, 3e5, {}, {}, pa));
  ASSERT_EQ(forward.solve_case, 4);
  const double f = forward.thrust_N, p0 = forward.stagnation_pressure_Pa;
  const double dg = forward.throat_diameter_m, ds = forward.exit_diameter_m;
  struct Backward { int solve_case; Scenario scenario; };
  std::vector<Backward> cases{
      {1, Given({}, p0, dg, {}, pa)}, {2, Given(f, {}, dg, {}, pa)}, {5, Given(f, {}, {}, ds, pa)},
      {6, Given({}, p0, {}, ds, pa)}, {7, Given(f, p0, dg, {}, pa)}, {8, Given(f, p0, {}, ds, pa)},
      {9, Given(f, {}, dg, ds, pa)},  {10, Given({}, p0, dg, ds, pa)}};
  if (pa > 0.0) cases.push_back({3, Given({}, {}, dg, ds, pa)});  // refused in vacuum, see below
  for (const Backward& b : cases) {
    const SizingResult back = SizeDesign(b.scenario);
    EXPECT_EQ(back.solve_case, b.solve_case);
    // Every solve converges to 1e-12; the chain of up to three solves keeps 1e-9.
    ExpectSameDesign(back, forward, 1e-9, fmt::format("Table 4.2 case {} with p_a = {} Pa", b.solve_case, pa));
  }
}

INSTANTIATE_TEST_SUITE_P(VacuumAndAmbient, RoundTrip, ::testing::Values(0.0, 10.0));

TEST(Sizing, Case3InVacuumIsRefusedWithTheReportsReason) {
  try {
    SizeDesign(Given({}, {}, 1.39e-3, 46.6e-3, 0.0));
    FAIL() << "expected NoSolutionError";
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 4.1a");
    EXPECT_NE(std::string(e.what()).find("p_a = 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("p_0b = 0"), std::string::npos) << e.what();
  }
}

TEST(Sizing, AThroatWiderThanThePipeHasNoNozzleInlet) {
  try {
    SizeDesign(Given(0.8, {}, 5e-3, {}, 0.0));
    FAIL();
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 4.6");
    EXPECT_NE(std::string(e.what()).find("5 mm"), std::string::npos) << e.what();
  }
}

TEST(Sizing, AThrustNeedingAThroatWiderThanThePipeNamesEq46) {
  // 1e6 N at 3 bar needs A_g >= F/(C_F,max p_0b) ~ 1.9 m2, against the 4 mm feed line.
  try {
    SizeDesign(Given(1e6, 3e5, {}, {}, 0.0));
    FAIL();
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 4.6");
  }
}

TEST(Sizing, MoreThrustThanTheThroatCanGiveHasNoExitMach) {
  // Case 7: at p_0b = 3 bar a 1 mm throat gives at most C_F,max p_0b A_g = 0.43 N.
  try {
    SizeDesign(Given(2.0, 3e5, 1e-3, {}, 0.0));
    FAIL();
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 4.2");
  }
}

TEST(Sizing, AMissionShorterThanItsCorrectionsIsRefused) {
  Scenario s = Given(0.8, 3e5, {}, {}, 0.0);
  s.mission.duration_s = 100.0;  // 1000 corrections of t_f = 0.92 s need 920 s
  try {
    SizeDesign(s);
    FAIL();
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 2.12");
  }
}

TEST(Sizing, GivenResidualFractionAndTimesAreKept) {
  Scenario s = Given(0.8, 3e5, {}, {}, 0.0);
  s.design.residual_fraction = 0.05;
  s.design.firing_time = FiringTimeChoice::kGivenCoastTime;
  s.design.coast_time_s = 0.1;
  const SizingResult r = SizeDesign(s);
  EXPECT_DOUBLE_EQ(r.residual_fraction, 0.05);
  EXPECT_NEAR(r.coast_time_s, 0.1, 1e-14);
  EXPECT_NEAR(2.0 * r.firing_time_s + r.coast_time_s, r.correction_time_s, 1e-14);
  EXPECT_NEAR(r.residual_gas_mass_kg, 0.05 * r.initial_gas_mass_kg, 1e-15);
  // The angle each correction turns (eq. 2.11 with I_s)
  const double alpha = s.thrusters.count * r.thrust_N * s.satellite.thruster_arm_m / (2.0 * s.satellite.inertia_kgm2);
  EXPECT_NEAR(CorrectionAngle(alpha, r.firing_time_s, r.coast_time_s), s.mission.correction_angle_rad, 1e-15);
  EXPECT_FALSE(r.residual_fraction_optimised);
  EXPECT_FALSE(r.firing_time_optimised);
}

TEST(Sizing, SolveCaseNumbersFollowTable42) {
  const auto c = [](bool f, bool p, bool g, bool s) {
    DesignVariables d;
    if (f) d.thrust_N = 1.0;
    if (p) d.stagnation_pressure_Pa = 1.0;
    if (g) d.throat_diameter_m = 1.0;
    if (s) d.exit_diameter_m = 1.0;
    return SolveCase(d);
  };
  EXPECT_EQ(c(false, true, true, false), 1);
  EXPECT_EQ(c(true, false, true, false), 2);
  EXPECT_EQ(c(false, false, true, true), 3);
  EXPECT_EQ(c(true, true, false, false), 4);
  EXPECT_EQ(c(true, false, false, true), 5);
  EXPECT_EQ(c(false, true, false, true), 6);
  EXPECT_EQ(c(true, true, true, false), 7);
  EXPECT_EQ(c(true, true, false, true), 8);
  EXPECT_EQ(c(true, false, true, true), 9);
  EXPECT_EQ(c(false, true, true, true), 10);
  EXPECT_EQ(c(true, false, false, false), 0);
  EXPECT_EQ(c(true, true, true, true), 0);
}

// "report-text" on the ten report cases: the equations as printed (typos corrected) do not
// reproduce Table 5.3 (t_1, m_i, V, m_T come out 17-39 % low, C_T 26-27 % low: digest sec. 8),
// so they are checked for what they claim instead: each optimum is an optimum.
class TextEquations : public ::testing::TestWithParam<int> {};

TEST_P(TextEquations, EachOptimumOptimisesWhatItClaims) {
  const Scenario s = LoadScenario(fmt::format("{}/scenarios/inpe3638/case{:02d}.toml", COLDGAS_SOURCE_DIR, GetParam()),
                                  {"model.equations=report-text"});
  ASSERT_EQ(s.model.fanno_log_coefficient_half, false);
  const SizingResult r = SizeDesign(s);
  const CostInputs in = DesignCostInputs(s, r);
  // t_1 of eq. 4.46 is the minimum of C_T of eq. 4.49
  const auto cost_at = [&](double t1) { return TotalCost(in, r.residual_fraction, t1, s.model); };
  EXPECT_NEAR(cost_at(r.firing_time_s), r.total_cost, 1e-12 * r.total_cost);
  const double h = 1e-4 * r.firing_time_s;
  EXPECT_LT(std::fabs(cost_at(r.firing_time_s + h) - cost_at(r.firing_time_s - h)) / (2 * h),
            1e-6 * r.total_cost / r.firing_time_s);
  EXPECT_GT(cost_at(1.02 * r.firing_time_s), r.total_cost);
  EXPECT_GT(cost_at(0.98 * r.firing_time_s), r.total_cost);
  // x_m of eq. 4.17 zeroes dC_T/dx_m
  const auto cost_x = [&](double x) { return TotalCost(in, x, r.firing_time_s, s.model); };
  const double hx = 1e-5 * r.residual_fraction;
  EXPECT_LT(std::fabs(cost_x(r.residual_fraction + hx) - cost_x(r.residual_fraction - hx)) / (2 * hx),
            1e-4 * r.total_cost / r.residual_fraction);
  // M_s of eq. 4.1 maximises alpha at the design's A_g and p_0b
  const auto alpha = [&](double m) {
    return AngularAcceleration(s.thrusters, s.satellite, r.throat_area_m2, m, r.stagnation_pressure_Pa,
                               s.gas.heat_capacity_ratio);
  };
  EXPECT_GT(alpha(r.exit_mach), alpha(1.01 * r.exit_mach));
  EXPECT_GT(alpha(r.exit_mach), alpha(0.99 * r.exit_mach));
  // The tank closes: p_i and m_s lead to p_f after N_c corrections (eq. 2.37 at n = N_c)
  EXPECT_NEAR(r.initial_gas_mass_kg * (1.0 - r.residual_fraction), s.mission.corrections * r.gas_per_correction_kg,
              1e-12 * r.initial_gas_mass_kg);
}

INSTANTIATE_TEST_SUITE_P(AllTenCases, TextEquations, ::testing::Range(1, 11),
                         [](const auto& info) { return fmt::format("case{:02d}", info.param); });

}  // namespace
}  // namespace coldgas
