// Requirements as inputs (issue 14, section 3): a fill pressure given instead of x_m (eq. 4.18
// solved for x_m), a correction-time requirement as a sixth criterion, and a propellant margin.
// Each is checked against the sizing without it: the same design where it must be the same, and
// the scaling the equations give where it changes.

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas {
namespace {

const std::string kDefault = COLDGAS_SOURCE_DIR "/scenarios/default.toml";

SizingResult Size(const std::vector<std::string>& overrides) { return SizeDesign(LoadScenario(kDefault, overrides)); }

// p_i given: x_m is the root of eq. 4.18, and the design is the one sized with that x_m given
// (the same equations downstream of x_m): every number equal to 1e-9 relative, the root's
// tolerance (1e-12 in x_m) propagated through t_1 and C_T with room to spare.
TEST(InitialPressureGiven, GivesTheDesignOfTheResidualFractionItImplies) {
  const SizingResult by_pressure = Size({"design.initial_pressure_Pa=180e5"});
  EXPECT_EQ(by_pressure.initial_pressure_Pa, 180e5);
  EXPECT_TRUE(by_pressure.residual_fraction_from_initial_pressure);
  EXPECT_FALSE(by_pressure.residual_fraction_optimised);
  EXPECT_NEAR(InitialPressure(by_pressure.final_pressure_Pa, by_pressure.residual_fraction, 1000, 1.4), 180e5,
              1e-9 * 180e5);
  const SizingResult by_fraction = Size({fmt::format("design.residual_fraction={:.17g}", by_pressure.residual_fraction)});
  for (const auto& [name, a, b] : {std::tuple{"m_i", by_pressure.initial_gas_mass_kg, by_fraction.initial_gas_mass_kg},
                                   std::tuple{"t_1", by_pressure.firing_time_s, by_fraction.firing_time_s},
                                   std::tuple{"V", by_pressure.tank_volume_m3, by_fraction.tank_volume_m3},
                                   std::tuple{"C_T", by_pressure.total_cost, by_fraction.total_cost},
                                   std::tuple{"p_i", by_pressure.initial_pressure_Pa, by_fraction.initial_pressure_Pa}}) {
    EXPECT_NEAR(a, b, 1e-9 * std::abs(b)) << name;
  }
  // A higher MEOP leaves less gas unused: x_m falls as p_i rises (eq. 4.18).
  EXPECT_LT(Size({"design.initial_pressure_Pa=190e5"}).residual_fraction, by_pressure.residual_fraction);
}

TEST(InitialPressureGiven, AtOrBelowTheRegulatorsNeedHasNoSolution) {
  try {
    Size({"design.initial_pressure_Pa=3e5"});  // p_f of case 8 is 3.1256 bar
    FAIL() << "no NoSolutionError";
  } catch (const NoSolutionError& error) {
    EXPECT_NE(std::string(error.what()).find("eq. 4.18"), std::string::npos) << error.what();
  }
}

TEST(InitialPressureGiven, OneOfTheTwoKeysAndASetReplacesTheFilesOther) {
  // scenarios/default.toml gives residual_fraction = "optimal": a --set of initial_pressure_Pa replaces it.
  EXPECT_EQ(LoadScenario(kDefault, {"design.initial_pressure_Pa=180e5"}).design.residual_fraction, std::nullopt);
  // Both by --set: refused, naming both keys.
  try {
    LoadScenario(kDefault, {"design.initial_pressure_Pa=180e5", "design.residual_fraction=0.02"});
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("'design.residual_fraction' and 'design.initial_pressure_Pa' are both given"),
              std::string::npos) << error.what();
  }
}

// mission.max_correction_time_s: only when given, a sixth criterion on t_f = 2 t_1 + t_d
// (case 8: t_f = 0.9204 s).
TEST(MaxCorrectionTime, ASixthCriterionOnlyWhenGiven) {
  const SizingResult plain = Size({});
  ASSERT_EQ(plain.criteria.size(), 5u);
  const SizingResult strict = Size({"mission.max_correction_time_s=0.5"});
  ASSERT_EQ(strict.criteria.size(), 6u);
  const Criterion& c = strict.criteria.back();
  EXPECT_EQ(c.name, "max_correction_time");
  EXPECT_EQ(c.value, strict.correction_time_s);
  EXPECT_FALSE(c.pass);
  EXPECT_FALSE(strict.passes_all());
  EXPECT_TRUE(Size({"mission.max_correction_time_s=1.0"}).passes_all());
  EXPECT_EQ(strict.total_cost, plain.total_cost);  // a check, not a change of design
}

// mission.gas_margin_fraction g: the load is (1 + g) times eq. 4.51's, the tank holds it at the
// same p_i, so V scales by (1 + g) and D_r by (1 + g)^(1/3) (eq. 4.53-4.54; to rounding, 1e-14);
// the gas left after N_c corrections grows by the margin's gas; C_T by C_g1 and C_r2 of the extra
// gas and shell (eq. 3.23). g = 0 is the report bit for bit.
TEST(GasMargin, ScalesTheLoadAndTheTankAndCostsItsGasAndShell) {
  const SizingResult plain = Size({});
  EXPECT_EQ(Size({"mission.gas_margin_fraction=0"}).total_cost, plain.total_cost);
  const double g = 0.1;
  const SizingResult margin = Size({fmt::format("mission.gas_margin_fraction={}", g)});
  EXPECT_NEAR(margin.initial_gas_mass_kg, (1 + g) * plain.initial_gas_mass_kg, 1e-14 * plain.initial_gas_mass_kg);
  EXPECT_NEAR(margin.tank_volume_m3, (1 + g) * plain.tank_volume_m3, 1e-14 * plain.tank_volume_m3);
  EXPECT_NEAR(margin.tank_diameter_m, std::cbrt(1 + g) * plain.tank_diameter_m, 1e-14 * plain.tank_diameter_m);
  EXPECT_EQ(margin.initial_pressure_Pa, plain.initial_pressure_Pa);
  EXPECT_EQ(margin.residual_fraction, plain.residual_fraction);
  EXPECT_NEAR(margin.residual_gas_mass_kg, plain.residual_gas_mass_kg + g * plain.initial_gas_mass_kg, 1e-14);
  const double extra = 1.728 * g * plain.initial_gas_mass_kg + 13.566 * (margin.tank_mass_kg - plain.tank_mass_kg);
  EXPECT_NEAR(margin.total_cost, plain.total_cost + extra, 1e-12 * plain.total_cost);
  EXPECT_GT(margin.tank_mass_kg, plain.tank_mass_kg);
}

}  // namespace
}  // namespace coldgas
