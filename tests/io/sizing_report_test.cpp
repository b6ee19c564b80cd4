// What the sizing tells a user beyond its numbers (issue 14): the warnings for likely unit slips
// and for the physics behind the numbers, and the drivers of a failing criterion. A driver's
// advice is checked by taking it: the input it names, set to the value it says, makes the
// criterion pass (or land on its limit).

#include <cmath>
#include <numbers>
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
#include "scenario/input_hints.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {
namespace sizing_report_test {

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

namespace coldgas {
namespace sizing_report_test {

// The tank-diameter driver when the fill pressure is given (issue 26): it must not advise x_m
// (a --set of x_m replaces the given p_i) nor p_0b (with p_i given, p_0b moves x_m and m_i, and
// D_r by about 0.1 %); it names design.initial_pressure_Pa and the p_i that fits this load in a
// sphere on the limit. Taken, the advice passes: a higher p_i also lowers x_m (eq. 4.18), so m_i
// (eq. 4.51) falls a little and D_r lands just inside the limit, within 1e-3 of it (4e-4 here).
TEST(CriterionDriver, TankDiameterWithTheFillGivenAdvisesTheFill) {
  const Scenario scenario = LoadScenario(kDefault, {"design.initial_pressure_Pa=150e5", "limits.max_tank_diameter_m=0.27"});
  const SizingResult design = SizeDesign(scenario);
  const Criterion& c = CriterionNamed(design, "max_tank_diameter");
  ASSERT_FALSE(c.pass);
  const std::string driver = CriterionDriver(scenario, design, c);
  EXPECT_NE(driver.find("design.initial_pressure_Pa"), std::string::npos) << driver;
  EXPECT_EQ(driver.find("design.residual_fraction"), std::string::npos) << driver;
  EXPECT_EQ(driver.find("design.stagnation_pressure_Pa"), std::string::npos) << driver;
  const double volume = std::numbers::pi * std::pow(0.27, 3) / 6.0;
  const double needed = design.initial_gas_mass_kg * scenario.gas.gas_constant_J_per_kgK * 273.0 / volume;
  const std::string advice = fmt::format("give design.initial_pressure_Pa = {:.6g} or more", needed);
  ASSERT_NE(driver.find(advice), std::string::npos) << driver;
  const SizingResult after =
      SizeDesign(LoadScenario(kDefault, {fmt::format("design.initial_pressure_Pa={:.6g}", needed),
                                         "limits.max_tank_diameter_m=0.27"}));
  EXPECT_NEAR(after.tank_diameter_m, 0.27, 1e-3 * 0.27);
  EXPECT_TRUE(CriterionNamed(after, "max_tank_diameter").pass);
}

// "(by default 0.2 E / sigma_ad)" only when the limit is the default: given, the driver names the key.
TEST(CriterionDriver, DiameterToThicknessNamesTheLimitsSource) {
  const Scenario by_default = LoadScenario(kMicrosat);
  const SizingResult d = SizeDesign(by_default);
  EXPECT_NE(CriterionDriver(by_default, d, CriterionNamed(d, "max_diameter_to_thickness")).find("by default 0.2 E"),
            std::string::npos);
  const Scenario given = LoadScenario(kMicrosat, {"limits.max_diameter_to_thickness=36.27"});
  const SizingResult g = SizeDesign(given);
  const std::string driver = CriterionDriver(given, g, CriterionNamed(g, "max_diameter_to_thickness"));
  EXPECT_EQ(driver.find("by default"), std::string::npos) << driver;
  EXPECT_NE(driver.find("given, limits.max_diameter_to_thickness"), std::string::npos) << driver;
}

// satellite.max_temperature_K: the criterion max_operating_pressure, the reference equation's
// pressure of the load (its density m_i / V = p_i / (R T_i), the ideal fill) at the hottest
// temperature. Issue 26's check: a 180-bar ideal fill at 288 K (210.57 kg/m3) is 200.6 bar of
// nitrogen at 303 K (Span et al. 2000, Z = 1.0593 there); to 0.05 bar, the digits. The
// report's own criterion and every number of the sizing stay as they are; the driver's fill, given
// as p_i, puts the real pressure on the limit (the driver prints p_i to 4 digits, 5e-5 relative, and
// the real pressure moves about 1.1 times as fast as the fill: 5e-4 of margin is ample and still
// fails for the 180 bar fill, 5.6 % over).
TEST(MaxOperatingPressure, TheRealGasOfTheLoadAtTheHottestTemperature) {
  const std::vector<std::string> base = {"satellite.temperature_K=288", "design.initial_pressure_Pa=180e5"};
  std::vector<std::string> hot_overrides = base;
  hot_overrides.push_back("satellite.max_temperature_K=303");
  const Scenario plain_scenario = LoadScenario(kDefault, base);
  const Scenario hot_scenario = LoadScenario(kDefault, hot_overrides);
  const SizingResult plain = SizeDesign(plain_scenario);
  const SizingResult hot = SizeDesign(hot_scenario);
  ASSERT_EQ(plain.criteria.size(), 5u);
  ASSERT_EQ(hot.criteria.size(), 6u);
  const Criterion& c = CriterionNamed(hot, "max_operating_pressure");
  EXPECT_NEAR(c.value, 200.6e5, 0.05e5);
  EXPECT_EQ(c.limit, 190e5);
  EXPECT_FALSE(c.pass);
  EXPECT_TRUE(CriterionNamed(hot, "max_initial_pressure").pass);  // 180 bar ideal: the report's check passes
  for (std::size_t i = 0; i < plain.criteria.size(); ++i) {
    EXPECT_EQ(hot.criteria[i].value, plain.criteria[i].value) << plain.criteria[i].name;
  }
  nlohmann::json a = SizingJson(plain_scenario, plain), b = SizingJson(hot_scenario, hot);
  a.erase("criteria"), b.erase("criteria"), a.erase("passes_all"), b.erase("passes_all");
  EXPECT_EQ(a, b);  // every other number the same
  const std::string driver = CriterionDriver(hot_scenario, hot, c);
  const std::string marker = "give design.initial_pressure_Pa = ";
  const std::size_t at = driver.find(marker);
  ASSERT_NE(at, std::string::npos) << driver;
  const double fill = std::stod(driver.substr(at + marker.size()));
  std::vector<std::string> advised = hot_overrides;
  advised.push_back(fmt::format("design.initial_pressure_Pa={}", fill));
  const SizingResult after = SizeDesign(LoadScenario(kDefault, advised));
  EXPECT_NEAR(CriterionNamed(after, "max_operating_pressure").margin, 0.0, 5e-4);
  EXPECT_NE(driver.find("the fill must drop to p_i <= "), std::string::npos) << driver;
}

// A gas without a reference equation cannot say its real pressure: refused at loading.
TEST(MaxOperatingPressure, NeedsAGasWithAReferenceEquation) {
  try {
    LoadScenario(kDefault, {"satellite.max_temperature_K=303", "gas.name=xenon"});
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("'satellite.max_temperature_K' needs a gas with a reference equation"),
              std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace coldgas
