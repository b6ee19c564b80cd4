// What the sizing tells a user beyond its numbers (issue 14): the warnings for likely unit slips
// and for the physics behind the numbers, and the drivers of a failing criterion. A driver's
// advice is checked by taking it: the input it names, set to the value it says, makes the
// criterion pass (or land on its limit).

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"
#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "tools/io/input_hints.hpp"
#include "tools/io/scenario.hpp"
#include "tools/io/sizing_report.hpp"

namespace coldgas {
namespace {

const std::string kDefault = COLDGAS_SOURCE_DIR "/scenarios/default.toml";
const std::string kMicrosat = COLDGAS_SOURCE_DIR "/scenarios/examples/microsat60.toml";

/// The warnings that contain `part`.
std::vector<std::string> Matching(const std::vector<std::string>& warnings, const std::string& part) {
  std::vector<std::string> found;
  for (const std::string& w : warnings) {
    if (w.find(part) != std::string::npos) found.push_back(w);
  }
  return found;
}

std::vector<std::string> WarningsFor(const std::string& path, const std::vector<std::string>& overrides) {
  const Scenario scenario = LoadScenario(path, overrides);
  return SizingWarnings(scenario, SizeDesign(scenario));
}

const Criterion& CriterionNamed(const SizingResult& design, const std::string& name) {
  for (const Criterion& c : design.criteria) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no criterion " + name);
}

TEST(UnitSlipWarnings, TheReportsCaseHasNone) {
  EXPECT_TRUE(UnitSlipWarnings(LoadScenario(kDefault)).empty());
  EXPECT_TRUE(UnitSlipWarnings(LoadScenario(kMicrosat)).empty());
}

// The slips of issue 14: each named by its key, its value and the likely unit.
TEST(UnitSlipWarnings, NameTheKeyTheValueAndTheLikelySlip) {
  const auto yield = UnitSlipWarnings(LoadScenario(kDefault, {"tank.yield_strength_Pa=8.8e5"}));
  ASSERT_EQ(yield.size(), 1u);
  EXPECT_NE(yield[0].find("tank.yield_strength_Pa = 880000 Pa: MPa given?"), std::string::npos) << yield[0];
  const auto celsius = UnitSlipWarnings(LoadScenario(kDefault, {"satellite.temperature_K=20"}));
  ASSERT_EQ(celsius.size(), 1u);
  EXPECT_NE(celsius[0].find("satellite.temperature_K = 20 K: Celsius given?"), std::string::npos) << celsius[0];
  const auto bar = UnitSlipWarnings(LoadScenario(kDefault, {"design.stagnation_pressure_Pa=3"}));
  ASSERT_EQ(bar.size(), 1u);
  EXPECT_NE(bar[0].find("design.stagnation_pressure_Pa = 3 Pa: bar given?"), std::string::npos) << bar[0];
  const auto mm = UnitSlipWarnings(LoadScenario(kDefault, {"limits.max_tank_diameter_m=50"}));
  ASSERT_EQ(mm.size(), 1u);
  EXPECT_NE(mm[0].find("mm given?"), std::string::npos) << mm[0];
  // At the thresholds themselves: no warning (strictly beyond them only).
  EXPECT_TRUE(UnitSlipWarnings(LoadScenario(kDefault, {"satellite.temperature_K=100"})).empty());
}

// The ideal-gas note comes from the actual gas and state: for the report's nitrogen at 159 bar
// and 273 K, Z is within 1 % of 1 (no note); for helium at 221 bar and 293 K (x_m = 1.5 %), Z is
// about 1.1 (issue 14), as its second virial coefficient alone says, B = 11.8 cm3/mol:
// 1 + B p/(R T) = 1.107; the bounds [1.09, 1.12] hold that estimate and the reference value, which
// the note gives to 4 decimals.
TEST(SizingWarnings, IdealGasNoteFromTheActualGasAndState) {
  EXPECT_TRUE(Matching(WarningsFor(kDefault, {}), "compressibility").empty());
  const std::vector<std::string> helium = {"gas.name=helium", "gas.gas_constant_J_per_kgK=2077.1",
                                           "gas.heat_capacity_ratio=1.667", "satellite.temperature_K=293",
                                           "limits.max_initial_pressure_Pa=3e7", "design.residual_fraction=0.015"};
  const Scenario scenario = LoadScenario(kDefault, helium);
  const SizingResult design = SizeDesign(scenario);
  const auto notes = Matching(SizingWarnings(scenario, design), "real helium there has a compressibility");
  ASSERT_EQ(notes.size(), 1u);
  const double density = DensityFromPressureTemperature(Helium(), design.initial_pressure_Pa, 293.0);
  const double z = StateFromDensityTemperature(Helium(), density, 293.0).compressibility;
  EXPECT_GT(z, 1.09);
  EXPECT_LT(z, 1.12);
  EXPECT_NE(notes[0].find(fmt::format("Z = {:.4f}", z)), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("less gas"), std::string::npos) << notes[0];
}

// The gas is found by any name the loader accepts ("N2", "Nitrogen": models/fluids GasFromName),
// not only "nitrogen": the same warnings for the same gas.
TEST(SizingWarnings, TheGasIsFoundByAnyOfItsNames) {
  const std::vector<std::string> cold = {"satellite.temperature_K=20"};
  const auto by_name = WarningsFor(kDefault, cold);
  for (const char* name : {"N2", "Nitrogen"}) {
    std::vector<std::string> overrides = cold;
    overrides.push_back(std::string("gas.name=") + name);
    EXPECT_EQ(WarningsFor(kDefault, overrides), by_name) << name;
  }
  EXPECT_EQ(Matching(by_name, "below the triple point (63.151 K)").size(), 2u);
}

TEST(SizingWarnings, GasBelowTheTriplePointAndThickWallsAreNamed) {
  const auto cold = WarningsFor(kDefault, {"satellite.temperature_K=20"});
  EXPECT_EQ(Matching(cold, "the loaded tank (p_i, T_i) is not a gas state").size(), 1u);
  EXPECT_EQ(Matching(cold, "below the triple point (63.151 K)").size(), 2u);  // loaded and end of life
  // A yield strength in MPa given as Pa: a wall of e_p/D_r = 0.4, far outside the thin shell.
  const auto thick = WarningsFor(kDefault, {"tank.yield_strength_Pa=8.8e5"});
  EXPECT_EQ(Matching(thick, "the tank wall is thick").size(), 1u);
  EXPECT_TRUE(Matching(WarningsFor(kDefault, {}), "the tank wall is thick").empty());
}

// D_r/e_p of a thin sphere is 4 sigma_e/(s p_i), so its limit 0.2 E/sigma_ad is a minimum p_i =
// 20 sigma_ad^2 / E: for Ti-6Al-4V (880 MPa, 114 GPa, s = 1.4) 693.16 bar, above the 200 bar MEOP
// of the microsatellite: the driver says no design meets both.
TEST(CriterionDriver, DiameterToThicknessIsAMinimumPressure) {
  const Scenario scenario = LoadScenario(kMicrosat);
  const SizingResult design = SizeDesign(scenario);
  const Criterion& c = CriterionNamed(design, "max_diameter_to_thickness");
  ASSERT_FALSE(c.pass);
  const double sigma_ad = 8.8e8 / 1.4;
  const double minimum_p_i = 20.0 * sigma_ad * sigma_ad / 1.14e11;  // by hand, from the limit's definition
  const std::string driver = CriterionDriver(scenario, design, c);
  EXPECT_NE(driver.find(fmt::format("= {:.2f} bar", minimum_p_i / 1e5)), std::string::npos) << driver;
  EXPECT_NE(driver.find("no design meets both"), std::string::npos) << driver;
  // For the report's steel and its limit 102: 4 sigma_e / (s 102) = 145.66 bar, which case 8
  // (159 bar) clears and a p_0b of 2 bar (133 bar) does not.
  const Scenario steel = LoadScenario(kDefault, {"design.stagnation_pressure_Pa=2e5"});
  const SizingResult low = SizeDesign(steel);
  const std::string steel_driver = CriterionDriver(steel, low, CriterionNamed(low, "max_diameter_to_thickness"));
  EXPECT_NE(steel_driver.find("= 145.66 bar, and this design stores its gas at"), std::string::npos) << steel_driver;
}

// The driver of max_initial_pressure gives the x_m at which eq. 4.18 puts p_i on the limit; given
// that x_m (design.residual_fraction), the sizing's p_i is the limit to the root's tolerance
// (1e-12 relative in x_m; p_i moves about as much, so 1e-9 of the limit is ample and still fails
// for the naive p_f / limit, which is 1.7 % off here).
TEST(CriterionDriver, InitialPressureAdviceLandsOnTheLimit) {
  const Scenario scenario = LoadScenario(kMicrosat);
  const SizingResult design = SizeDesign(scenario);
  const Criterion& c = CriterionNamed(design, "max_initial_pressure");
  ASSERT_FALSE(c.pass);
  const std::optional<double> x_m =
      ResidualFractionForInitialPressure(design.final_pressure_Pa, c.limit, 1500, scenario.gas.heat_capacity_ratio);
  ASSERT_TRUE(x_m.has_value());
  EXPECT_NE(CriterionDriver(scenario, design, c).find(fmt::format("x_m >= {:.2f} %", *x_m * 100)), std::string::npos);
  const SizingResult after = SizeDesign(LoadScenario(kMicrosat, {fmt::format("design.residual_fraction={:.17g}", *x_m)}));
  EXPECT_NEAR(after.initial_pressure_Pa, c.limit, 1e-9 * c.limit);
  const SizingResult naive = SizeDesign(
      LoadScenario(kMicrosat, {fmt::format("design.residual_fraction={:.17g}", design.final_pressure_Pa / c.limit)}));
  EXPECT_GT(std::abs(naive.initial_pressure_Pa - c.limit), 0.01 * c.limit);
}

// The throat driver: D_g ~ sqrt(F_e / p_0b), so the thrust scaled by the factor it gives puts D_g
// on the limit. Not exactly: the optimal exit Mach, lambda and C_F move with the design; within 1 %
// of the limit is what the square-root rule promises here.
TEST(CriterionDriver, ThroatAdviceMovesTheThroatToItsLimit) {
  const Scenario scenario = LoadScenario(kMicrosat);
  const SizingResult design = SizeDesign(scenario);
  const Criterion& c = CriterionNamed(design, "throat_diameter");
  ASSERT_FALSE(c.pass);
  ASSERT_LT(design.throat_diameter_m, c.lower_limit);
  const double factor = std::pow(c.lower_limit / design.throat_diameter_m, 2);
  const std::string driver = CriterionDriver(scenario, design, c);
  EXPECT_NE(driver.find(fmt::format("{:.3g} times", factor)), std::string::npos) << driver;
  const SizingResult after =
      SizeDesign(LoadScenario(kMicrosat, {fmt::format("design.thrust_N={:.17g}", design.thrust_N * factor)}));
  EXPECT_NEAR(after.throat_diameter_m, c.lower_limit, 0.01 * c.lower_limit);
}

TEST(CriterionDriver, PassingCriteriaHaveNone) {
  const Scenario scenario = LoadScenario(kDefault);
  const SizingResult design = SizeDesign(scenario);
  for (const Criterion& c : design.criteria) EXPECT_EQ(CriterionDriver(scenario, design, c), "") << c.name;
  const nlohmann::json json = SizingJson(scenario, design);  // kept alive while the loop reads it
  for (const auto& c : json.at("criteria")) EXPECT_TRUE(c.at("driver").is_null());
}

}  // namespace
}  // namespace coldgas
