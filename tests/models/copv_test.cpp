// tank.construction = "copv" (issue 23 sec. 3): the composite-overwrapped sphere of the sizing.
//  - The metal default is the report's design to the bit (construction given as "metal" or not).
//  - The COPV's overwrap is the netting analysis's: the fibres at the burst pressure carry the
//    sphere's membrane load p_b D_r / 4, half of their thickness in any one direction
//    (sigma_f V_f t_c / 2 = p_b D_r / 4); its masses are the shells' exact volumes; C_T is eq. 3.23
//    with them; the criterion min_burst_factor stands in for D_r/e_p.
//  - With p_i and t_1 given as the steel design's, the gas, the volume and D_r are the steel's and
//    only the shell differs (the example's mass saving).
//  - "optimal" t_1 and x_m of a COPV are C_T's minimum: C_T is not lower a little either side.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "models/sizing.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace copv_test {

std::string SourcePath(const std::string& relative) { return std::string(COLDGAS_SOURCE_DIR) + "/" + relative; }
constexpr double kPi = std::numbers::pi;

double ShellVolume(double diameter_m, double thickness_m) {
  const double outer = diameter_m + 2.0 * thickness_m;
  return kPi / 6.0 * (outer * outer * outer - diameter_m * diameter_m * diameter_m);
}

TEST(Copv, MetalIsTheReportsDesignToTheBit) {
  const SizingResult a = SizeDesign(LoadScenario(SourcePath("scenarios/default.toml")));
  const SizingResult b = SizeDesign(LoadScenario(SourcePath("scenarios/default.toml"), {"tank.construction=metal"}));
  EXPECT_FALSE(a.copv);
  EXPECT_EQ(a.total_cost, b.total_cost);
  EXPECT_EQ(a.tank_mass_kg, b.tank_mass_kg);
  EXPECT_EQ(a.tank_wall_thickness_m, b.tank_wall_thickness_m);
  EXPECT_EQ(a.criteria[3].name, "max_diameter_to_thickness");
  EXPECT_EQ(a.tank_overwrap_mass_kg, 0.0);
  EXPECT_NEAR(a.total_cost, 406.89, 0.005);  // the report's C_T, Table 5.1 case 8
}

TEST(Copv, OverwrapIsTheNettingAnalysisAtTheBurstPressure) {
  const Scenario s = LoadScenario(SourcePath("scenarios/examples/copv_default.toml"));
  ASSERT_EQ(s.tank.construction, TankConstruction::kCopv);
  const SizingResult r = SizeDesign(s);
  ASSERT_TRUE(r.copv);
  const TankParams& t = s.tank;
  const double p_b = t.burst_factor * r.initial_pressure_Pa;
  EXPECT_NEAR(r.tank_burst_pressure_Pa / p_b, 1.0, 1e-15);
  // equilibrium of the net: sigma_f (V_f t_c) / 2 = p_b D_r / 4
  EXPECT_NEAR(t.fibre_strength_Pa * t.fibre_volume_fraction * r.tank_overwrap_thickness_m / 2.0 /
                  (p_b * r.tank_diameter_m / 4.0), 1.0, 1e-14);
  EXPECT_EQ(r.tank_liner_thickness_m, t.liner_thickness_m);
  EXPECT_NEAR(r.tank_wall_thickness_m, r.tank_liner_thickness_m + r.tank_overwrap_thickness_m, 1e-18);
  const double rho_c = t.fibre_volume_fraction * t.fibre_density_kg_per_m3 + (1 - t.fibre_volume_fraction) * t.matrix_density_kg_per_m3;
  EXPECT_NEAR(r.tank_liner_mass_kg / (t.liner_density_kg_per_m3 * ShellVolume(r.tank_diameter_m, t.liner_thickness_m)), 1.0, 1e-14);
  EXPECT_NEAR(r.tank_overwrap_mass_kg /
                  (rho_c * ShellVolume(r.tank_diameter_m + 2 * t.liner_thickness_m, r.tank_overwrap_thickness_m)),
              1.0, 1e-14);
  EXPECT_NEAR(r.tank_mass_kg, r.tank_liner_mass_kg + r.tank_overwrap_mass_kg, 1e-15);
  EXPECT_NEAR(r.total_mass_kg, r.initial_gas_mass_kg + r.tank_mass_kg, 1e-14);
  // C_T, eq. 3.23 with the COPV's masses and eq. 4.49's time term (b = 2 I_s dpsi/(N_b F_e R_a), eq. 2.13)
  const double b = 2.0 * s.satellite.inertia_kgm2 * s.mission.correction_angle_rad /
                   (s.thrusters.count * r.thrust_N * s.satellite.thruster_arm_m);
  const double time_factor = s.model.time_cost_doubled ? 2.0 : 1.0;
  const double cost = s.costs.gas_per_kg * r.initial_gas_mass_kg + s.costs.tank_fixed +
                      s.costs.tank_per_kg * (r.tank_liner_mass_kg + r.tank_overwrap_mass_kg) +
                      s.mission.corrections * s.mission.cost / s.mission.duration_s *
                          (r.firing_time_s + time_factor * b / r.firing_time_s);
  EXPECT_NEAR(r.total_cost / cost, 1.0, 1e-13);
  // min_burst_factor in place of D_r/e_p
  ASSERT_EQ(r.criteria.size(), 5u);
  EXPECT_EQ(r.criteria[3].name, "min_burst_factor");
  EXPECT_DOUBLE_EQ(r.criteria[3].value, 1.5);
  EXPECT_TRUE(r.passes_all());
  // costs.overwrap_per_kg prices the overwrap alone
  const SizingResult dear =
      SizeDesign(LoadScenario(SourcePath("scenarios/examples/copv_default.toml"), {"costs.overwrap_per_kg=100"}));
  EXPECT_NEAR(dear.total_cost - r.total_cost, (100.0 - s.costs.tank_per_kg) * r.tank_overwrap_mass_kg, 1e-9);
  // A burst factor below S-081's 1.5 fails the criterion
  const SizingResult low = SizeDesign(LoadScenario(SourcePath("scenarios/examples/copv_default.toml"), {"tank.burst_factor=1.4"}));
  EXPECT_FALSE(low.criteria[3].pass);
  EXPECT_NEAR(low.tank_overwrap_thickness_m / r.tank_overwrap_thickness_m, 1.4 / 1.5, 1e-14);
}

TEST(Copv, TheExampleIsTheSteelDesignsGasInALighterShell) {
  const SizingResult steel = SizeDesign(LoadScenario(SourcePath("scenarios/default.toml")));
  const SizingResult copv = SizeDesign(LoadScenario(SourcePath("scenarios/examples/copv_default.toml")));
  // p_i and t_1 given as the steel's (to their printed digits): the same gas in the same sphere.
  EXPECT_NEAR(copv.initial_gas_mass_kg / steel.initial_gas_mass_kg, 1.0, 1e-4);
  EXPECT_NEAR(copv.tank_diameter_m / steel.tank_diameter_m, 1.0, 1e-4);
  // The README's figures: steel m_r = 5.236 kg, the COPV 0.999 kg (to their printed digits).
  EXPECT_NEAR(steel.tank_mass_kg, 5.236, 5e-4);
  EXPECT_NEAR(copv.tank_mass_kg, 0.999, 5e-4);
  EXPECT_NEAR(copv.total_mass_kg, 3.019, 5e-4);
  EXPECT_NEAR(copv.total_cost, 347.89, 5e-3);
}

TEST(Copv, OptimalFiringTimeAndFractionAreTheCostsMinimum) {
  // t_1 "optimal" at the example's p_i, then x_m and t_1 both "optimal".
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{"design.firing_time_s=optimal"},
        std::vector<std::string>{"design.firing_time_s=optimal", "design.residual_fraction=optimal"}}) {
    const Scenario s = LoadScenario(SourcePath("scenarios/examples/copv_default.toml"), overrides);
    const SizingResult best = SizeDesign(s);
    EXPECT_TRUE(best.firing_time_optimised);
    for (const double factor : {0.999, 1.001}) {
      Scenario moved = s;
      moved.design.firing_time = FiringTimeChoice::kGivenFiringTime;
      moved.design.firing_time_s = best.firing_time_s * factor;
      if (best.residual_fraction_optimised) moved.design.residual_fraction = best.residual_fraction;
      moved.design.initial_pressure_Pa.reset();
      if (!best.residual_fraction_optimised) moved.design.initial_pressure_Pa = s.design.initial_pressure_Pa;
      try {
        EXPECT_GE(SizeDesign(moved).total_cost, best.total_cost - 1e-9) << "t_1 x " << factor;
      } catch (const std::exception&) {
        // beyond the coast's zero (t_d < 0): no design there, the optimum is at that bound
      }
      if (best.residual_fraction_optimised) {
        Scenario shifted = s;
        shifted.design.firing_time = FiringTimeChoice::kGivenFiringTime;
        shifted.design.firing_time_s = best.firing_time_s;
        shifted.design.residual_fraction = best.residual_fraction * factor;
        EXPECT_GE(SizeDesign(shifted).total_cost, best.total_cost - 1e-9) << "x_m x " << factor;
      }
    }
  }
}

}  // namespace
}  // namespace coldgas
