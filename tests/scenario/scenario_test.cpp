// The scenario loader (scenario/scenario.cpp) against the rules of docs/scenario-format.md:
// one test per rejection rule, each asserting the message names the key (and the file, line and
// value where there are ones), then the shipped scenario files and the --set overrides.

#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

namespace coldgas {
namespace scenario_test {

/// EXPECT_CONTAINS(text, part): `part` is a substring of `text` (shows both when it is not).
::testing::AssertionResult Contains(const char* text_expression, const char* part_expression,
                                    const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << text_expression << " does not contain " << part_expression
                                       << "\n  text: " << text << "\n  part: " << part;
}
#define EXPECT_CONTAINS(text, part) EXPECT_PRED_FORMAT2(Contains, text, part)
#define EXPECT_NOT_CONTAINS(text, part) EXPECT_EQ(std::string(text).find(part), std::string::npos) << (text)

constexpr double kDegree = std::numbers::pi / 180.0;

// A complete scenario with only the required keys (the optional sections left out).
const std::string kMinimal = R"(title = "minimal"

[gas]
heat_capacity_ratio = 1.4
gas_constant_J_per_kgK = 296.76

[satellite]
inertia_kgm2 = 9.7
thruster_arm_m = 0.5
temperature_K = 273.0
ambient_pressure_Pa = 0.0

[thrusters]
count = 4
half_angle_deg = 15.0
wall_thickness_m = 0.001
base_mass_kg = 0.0195
density_kg_per_m3 = 7920.0

[feed_line]
diameter_m = 0.004
length_m = 2.0
friction_factor = 0.025

[tank]
density_kg_per_m3 = 7920.0
yield_strength_Pa = 5.2e8
youngs_modulus_Pa = 1.894e11
safety_factor = 1.4

[mission]
corrections = 1000
correction_angle_deg = 1.0
duration_days = 730.0
cost = 13.0e6

[costs]
gas_per_kg = 1.728
tank_fixed = 43.785
tank_per_kg = 13.566

[design]
thrust_N = 0.8
stagnation_pressure_Pa = 3.0e5
)";

const std::string kPath = "scenarios/x.toml";

/// `text` with its first occurrence of `from` replaced by `to` (which must be there).
std::string Replace(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test text lacks '" << from << "'";
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

/// The 1-based line of the first occurrence of `needle`.
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "test text lacks '" << needle << "'";
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

/// "scenarios/x.toml:LINE" of the line holding `needle`.
std::string At(const std::string& text, const std::string& needle) {
  return fmt::format("{}:{}", kPath, LineOf(text, needle));
}

/// The message of the ScenarioError that parsing `text` throws; "" (and a failure) if none.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(text, kPath, overrides);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ScenarioError for:\n" << text;
  return "";
}

std::string SourcePath(const std::string& relative) {
  return std::string(COLDGAS_SOURCE_DIR) + "/" + relative;
}

/// scenarios/inpe3638/caseNN.toml, NN = 01 ... 10.
std::string CasePath(int number) {
  return SourcePath(fmt::format("scenarios/inpe3638/case{:02}.toml", number));
}

// ---------------------------------------------------------------------------------------------
// Rejections: unknown keys and sections.

TEST(ScenarioRejects, UnknownKeyWithDidYouMean) {
  const std::string text = Replace(kMinimal, "heat_capacity_ratio", "heat_capacity_rato");
  EXPECT_EQ(ErrorOf(text), At(text, "heat_capacity_rato") +
                               ": unknown key 'gas.heat_capacity_rato': did you mean "
                               "'gas.heat_capacity_ratio'?");
}

TEST(ScenarioRejects, UnknownKeyWithoutItsUnitSuggestsTheUnit) {
  const std::string text = Replace(kMinimal, "length_m = 2.0", "length = 2.0");
  EXPECT_CONTAINS(ErrorOf(text), "unknown key 'feed_line.length': did you mean 'feed_line.length_m'?");
}

TEST(ScenarioRejects, UnknownKeyInTheWrongSectionSuggestsItsSection) {
  const std::string text = Replace(kMinimal, "count = 4\n", "count = 4\nthrust_N = 0.8\n");
  const std::string error = ErrorOf(text);
  EXPECT_CONTAINS(error, At(text, "thrust_N = 0.8\nhalf_angle_deg") + ": unknown key 'thrusters.thrust_N'");
  EXPECT_CONTAINS(error, "did you mean 'design.thrust_N'?");
}

TEST(ScenarioRejects, UnknownTopLevelKey) {
  const std::string text = Replace(kMinimal, "title = ", "titel = ");
  EXPECT_EQ(ErrorOf(text), kPath + ":1: unknown key 'titel': did you mean 'title'?");
}

TEST(ScenarioRejects, UnknownSectionWithDidYouMean) {
  const std::string text = Replace(kMinimal, "[satellite]", "[satelite]");
  EXPECT_EQ(ErrorOf(text), At(text, "[satelite]") + ": unknown section [satelite]: did you mean [satellite]?");
}

TEST(ScenarioRejects, UnknownKeyIsReportedBeforeTheMissingKeyItExplains) {
  // The misspelt key leaves 'gas.gas_constant_J_per_kgK' missing; the typo is the useful message.
  const std::string text = Replace(kMinimal, "gas_constant_J_per_kgK", "gas_constant");
  EXPECT_CONTAINS(ErrorOf(text), "unknown key 'gas.gas_constant': did you mean 'gas.gas_constant_J_per_kgK'?");
}

TEST(ScenarioRejects, UnknownKeyFarFromAnyKnownOneHasNoSuggestion) {
  const std::string text = Replace(kMinimal, "[gas]\n", "[gas]\nflux_capacitor = 1\n");
  const std::string error = ErrorOf(text);
  EXPECT_CONTAINS(error, "unknown key 'gas.flux_capacitor'");
  EXPECT_NOT_CONTAINS(error, "did you mean");
}

/// "expected ..." as the schema states the key's type and range (scenario_schema.cpp).
std::string Expected(const std::string& key) {
  const ScenarioKey* found = FindScenarioKey(key);
  return found != nullptr ? "expected " + found->Expectation() : "(no key " + key + ")";
}

// ---------------------------------------------------------------------------------------------
// Rejections: missing keys and wrong types.

TEST(ScenarioRejects, MissingRequiredKey) {
  const std::string text = Replace(kMinimal, "heat_capacity_ratio = 1.4\n", "");
  EXPECT_EQ(ErrorOf(text), At(text, "[gas]") +
                               ": missing required key 'gas.heat_capacity_ratio': expected a number in [1.01, 1.7]");
}

TEST(ScenarioRejects, MissingRequiredSection) {
  const std::string text =
      Replace(kMinimal, "[costs]\ngas_per_kg = 1.728\ntank_fixed = 43.785\ntank_per_kg = 13.566\n", "");
  EXPECT_EQ(ErrorOf(text),
            kPath + ": missing required section [costs] with 'costs.gas_per_kg', 'costs.tank_fixed', "
                    "'costs.tank_per_kg'");
}

// A ground-test blowdown file given to a mission command: the missing sections, and which command
// the file is for.
TEST(ScenarioRejects, ABlowdownFileNamesItsCommand) {
  std::ifstream file(COLDGAS_SOURCE_DIR "/scenarios/validation/haque1992_I1.toml");
  std::ostringstream text;
  text << file.rdbuf();
  ASSERT_FALSE(text.str().empty());
  EXPECT_EQ(ErrorOf(text.str()), kPath + ": missing required section [gas] with 'gas.heat_capacity_ratio', "
                                         "'gas.gas_constant_J_per_kgK' (this file is a ground-test blowdown: run it "
                                         "with `coldgas blowdown`)");
}

TEST(ScenarioRejects, WrongTypeStringForNumber) {
  const std::string text = Replace(kMinimal, "heat_capacity_ratio = 1.4", "heat_capacity_ratio = \"1.4\"");
  EXPECT_EQ(ErrorOf(text), At(text, "heat_capacity_ratio") +
                               ": key 'gas.heat_capacity_ratio' = \"1.4\": expected a number in [1.01, 1.7]");
}

TEST(ScenarioRejects, WrongTypeFloatForInteger) {
  const std::string text = Replace(kMinimal, "count = 4", "count = 4.5");
  EXPECT_EQ(ErrorOf(text), At(text, "count = 4.5") + ": key 'thrusters.count' = 4.5: expected an integer in [2, 64]");
}

TEST(ScenarioRejects, WrongTypeNumberForBoolean) {
  const std::string text = kMinimal + "\n[simulation]\ncontinue_until_depleted = 1\n";
  EXPECT_CONTAINS(ErrorOf(text), At(text, "continue_until_depleted") +
                                       ": key 'simulation.continue_until_depleted' = 1: expected true or false");
}

TEST(ScenarioRejects, WrongTypeSectionThatIsNotATable) {
  const std::string text = "limits = 3\n" + kMinimal;
  EXPECT_EQ(ErrorOf(text), kPath + ":1: key 'limits' = 3: expected a table [limits]");
}

TEST(ScenarioRejects, TomlSyntaxErrorNamesFileAndLine) {
  const std::string text = Replace(kMinimal, "length_m = 2.0", "length_m = = 2.0");
  EXPECT_CONTAINS(ErrorOf(text), At(text, "length_m") + ":");
  EXPECT_CONTAINS(ErrorOf(text), "TOML syntax error");
}

TEST(ScenarioRejects, MissingFileNamesThePath) {
  try {
    LoadScenario("/nonexistent/dir/case.toml");
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& error) {
    EXPECT_CONTAINS(std::string(error.what()), "/nonexistent/dir/case.toml");
    EXPECT_CONTAINS(std::string(error.what()), "no such file");
  }
}

// ---------------------------------------------------------------------------------------------
// Rejections: ranges, one test per class of check. The exact message is asserted once; the others
// assert the key, the value and the allowed range.

TEST(ScenarioRejects, RangeGreaterThanOne) {
  const std::string text = Replace(kMinimal, "heat_capacity_ratio = 1.4", "heat_capacity_ratio = 0.9");
  EXPECT_EQ(ErrorOf(text), At(text, "heat_capacity_ratio") +
                               ": key 'gas.heat_capacity_ratio' = 0.9: expected a number in [1.01, 1.7]");
}

TEST(ScenarioRejects, RangePositive) {
  const std::string cases[][2] = {
      {"gas_constant_J_per_kgK = 296.76", "gas.gas_constant_J_per_kgK"},
      {"inertia_kgm2 = 9.7", "satellite.inertia_kgm2"},
      {"thruster_arm_m = 0.5", "satellite.thruster_arm_m"},
      {"temperature_K = 273.0", "satellite.temperature_K"},
      {"wall_thickness_m = 0.001", "thrusters.wall_thickness_m"},
      {"diameter_m = 0.004", "feed_line.diameter_m"},
      {"length_m = 2.0", "feed_line.length_m"},
      {"yield_strength_Pa = 5.2e8", "tank.yield_strength_Pa"},
      {"duration_days = 730.0", "mission.duration_days"},
      {"thrust_N = 0.8", "design.thrust_N"},
  };
  for (const auto& [line, key] : cases) {
    const std::string name = line.substr(0, line.find(' '));
    const std::string text = Replace(kMinimal, line, name + " = 0.0");
    EXPECT_EQ(ErrorOf(text), At(text, name + " = 0.0") + ": key '" + key + "' = 0.0: " + Expected(key));
  }
}

TEST(ScenarioRejects, RangeNonNegative) {
  const std::string cases[][2] = {
      {"ambient_pressure_Pa = 0.0", "satellite.ambient_pressure_Pa"},
      {"friction_factor = 0.025", "feed_line.friction_factor"},
      {"base_mass_kg = 0.0195", "thrusters.base_mass_kg"},
      {"tank_fixed = 43.785", "costs.tank_fixed"},
  };
  for (const auto& [line, key] : cases) {
    const std::string name = line.substr(0, line.find(' '));
    const std::string text = Replace(kMinimal, line, name + " = -1.0");
    EXPECT_EQ(ErrorOf(text), At(text, name + " = -1.0") + ": key '" + key + "' = -1.0: " + Expected(key));
  }
}

TEST(ScenarioRejects, RangeOpenInterval) {
  for (const std::string angle : {"0.0", "90.0", "-5.0", "0.5", "45.5"}) {
    const std::string text = Replace(kMinimal, "half_angle_deg = 15.0", "half_angle_deg = " + angle);
    EXPECT_EQ(ErrorOf(text), At(text, "half_angle_deg") + ": key 'thrusters.half_angle_deg' = " + angle +
                                 ": expected a number in [1, 45]");
  }
}

TEST(ScenarioRejects, RangeAtLeastOne) {
  const std::string text = Replace(kMinimal, "safety_factor = 1.4", "safety_factor = 0.9");
  EXPECT_EQ(ErrorOf(text), At(text, "safety_factor") + ": key 'tank.safety_factor' = 0.9: expected a number in [1, 10]");
}

TEST(ScenarioRejects, RangeIntegerAtLeastOne) {
  const std::string text = Replace(kMinimal, "corrections = 1000", "corrections = 0");
  EXPECT_EQ(ErrorOf(text), At(text, "corrections = 0") + ": key 'mission.corrections' = 0: expected an integer in [1, 1e+06]");
}

TEST(ScenarioRejects, RangeIntegerBeyondInt) {
  const std::string text = Replace(kMinimal, "corrections = 1000", "corrections = 10000000000");
  EXPECT_CONTAINS(ErrorOf(text), "key 'mission.corrections' = 10000000000: expected an integer in [1, 1e+06]");
}

TEST(ScenarioRejects, ThrusterCountOdd) {
  const std::string text = Replace(kMinimal, "count = 4", "count = 3");
  EXPECT_CONTAINS(ErrorOf(text), At(text, "count = 3") + ": key 'thrusters.count' = 3: expected an even integer in [2, 64]");
}

TEST(ScenarioRejects, ThrusterCountBelowTwo) {
  const std::string text = Replace(kMinimal, "count = 4", "count = 0");
  EXPECT_CONTAINS(ErrorOf(text), "key 'thrusters.count' = 0: expected an integer in [2, 64]");
}

TEST(ScenarioRejects, NotFinite) {
  for (const std::string value : {"nan", "inf", "-inf"}) {
    const std::string text = Replace(kMinimal, "inertia_kgm2 = 9.7", "inertia_kgm2 = " + value);
    EXPECT_CONTAINS(ErrorOf(text), "key 'satellite.inertia_kgm2' = ");
    EXPECT_CONTAINS(ErrorOf(text), ": " + Expected("satellite.inertia_kgm2"));
  }
  const std::string torque = kMinimal + "[simulation]\ndisturbance_torque_Nm = nan\n";
  EXPECT_CONTAINS(ErrorOf(torque), "key 'simulation.disturbance_torque_Nm' = nan: expected a number in [-100, 100]");
}

TEST(ScenarioRejects, RangeClosedInterval) {
  const std::string text = kMinimal + "[simulation]\nrelative_tolerance = 0.01\n";
  EXPECT_EQ(ErrorOf(text), At(text, "relative_tolerance") +
                               ": key 'simulation.relative_tolerance' = 0.01: expected a number in [1e-15, 0.001]");
}

TEST(ScenarioRejects, ResidualFractionOutsideZeroOne) {
  const std::string text = kMinimal + "residual_fraction = 1.5\n";
  EXPECT_EQ(ErrorOf(text), At(text, "residual_fraction") +
                               ": key 'design.residual_fraction' = 1.5: expected \"optimal\" or a number in [1e-06, 0.999]");
}

TEST(ScenarioRejects, OptimalMisspelt) {
  const std::string text = kMinimal + "firing_time_s = \"optimum\"\n";
  EXPECT_EQ(ErrorOf(text), At(text, "firing_time_s") +
                               ": key 'design.firing_time_s' = \"optimum\": expected \"optimal\", \"least_cost\" or a number in "
                               "[0.0001, 100000]");
}

TEST(ScenarioRejects, CoastTimeNegative) {
  const std::string text = kMinimal + "coast_time_s = -0.1\n";
  EXPECT_CONTAINS(ErrorOf(text), "key 'design.coast_time_s' = -0.1: expected a number in [0, 1e+07]");
}

TEST(ScenarioRejects, LimitNotPositive) {
  const std::string text = kMinimal + "[limits]\nmax_tank_diameter_m = -0.28\n";
  EXPECT_CONTAINS(ErrorOf(text), At(text, "max_tank_diameter_m") +
                                       ": key 'limits.max_tank_diameter_m' = -0.28: expected a number in [0.001, 100]");
}

TEST(ScenarioRejects, LimitMinimumNotBelowMaximum) {
  const std::string text = kMinimal + "[limits]\nmin_throat_diameter_m = 3e-3\nmax_throat_diameter_m = 2e-3\n";
  EXPECT_EQ(ErrorOf(text), At(text, "min_throat_diameter_m") +
                               ": key 'limits.min_throat_diameter_m' = 0.003: expected less than "
                               "'limits.max_throat_diameter_m' = 0.002");
}

TEST(ScenarioRejects, BadEnumString) {
  const std::string text = kMinimal + "[simulation]\nmass_flow = \"fast\"\n";
  EXPECT_EQ(ErrorOf(text), At(text, "mass_flow") +
                               ": key 'simulation.mass_flow' = \"fast\": expected one of \"design\", \"stagnation\"");
  const std::string model = kMinimal + "[model]\nequations = \"report\"\n";
  EXPECT_CONTAINS(ErrorOf(model), "key 'model.equations' = \"report\": expected one of \"report-text\", "
                                        "\"report-program\"");
}

// ---------------------------------------------------------------------------------------------
// Rejections: the rules that join several [design] keys.

TEST(ScenarioRejects, BothFiringAndCoastTime) {
  const std::string text = kMinimal + "firing_time_s = \"optimal\"\ncoast_time_s = 0.02\n";
  const std::string error = ErrorOf(text);
  EXPECT_CONTAINS(error, At(text, "coast_time_s") + ":");
  EXPECT_CONTAINS(error, "'design.firing_time_s' and 'design.coast_time_s' are both given");
}

TEST(ScenarioRejects, OneDesignVariable) {
  const std::string text = Replace(kMinimal, "stagnation_pressure_Pa = 3.0e5\n", "");
  const std::string error = ErrorOf(text);
  EXPECT_CONTAINS(error, At(text, "[design]") + ": [design] gives 1 of the nozzle variables");
  EXPECT_CONTAINS(error, "'design.thrust_N', 'design.stagnation_pressure_Pa', 'design.throat_diameter_m', "
                               "'design.exit_diameter_m' ('design.thrust_N'): give 2");
}

TEST(ScenarioRejects, FourDesignVariables) {
  const std::string text = kMinimal + "throat_diameter_m = 1.39e-3\nexit_diameter_m = 46.6e-3\n";
  EXPECT_CONTAINS(ErrorOf(text), "[design] gives 4 of the nozzle variables");
}

TEST(ScenarioRejects, NoDesignSection) {
  const std::string text = Replace(kMinimal, "[design]\nthrust_N = 0.8\nstagnation_pressure_Pa = 3.0e5\n", "");
  EXPECT_CONTAINS(ErrorOf(text), kPath + ": [design] gives 0 of the nozzle variables 'design.thrust_N'");
}

// ---------------------------------------------------------------------------------------------
// Rejections: --set.

TEST(ScenarioRejects, SetUnknownKey) {
  EXPECT_EQ(ErrorOf(kMinimal, {"design.trust_N=1"}),
            kPath + ": --set design.trust_N=1: unknown key 'design.trust_N': did you mean 'design.thrust_N'?");
}

TEST(ScenarioRejects, SetUnknownKeyWithoutSection) {
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"thrust_N=1"}), "--set thrust_N=1: unknown key 'thrust_N': did you mean 'design.thrust_N'?");
}

// An array of tables ([[tank.wall_layer]], [[maneuver]]) is not a key --set can give: say so,
// not "did you mean" the same name.
TEST(ScenarioRejects, SetOfAnArrayOfTablesSaysToWriteItInTheFile) {
  const std::string error = ErrorOf(kMinimal, {"tank.wall_layer=[{thickness_m = 0.001}]"});
  EXPECT_EQ(error.find("did you mean 'tank.wall_layer'"), std::string::npos) << error;
  EXPECT_CONTAINS(error, kPath + ": --set tank.wall_layer=[{thickness_m = 0.001}]: key 'tank.wall_layer' is an array "
                         "of tables ([[tank.wall_layer]]), which --set cannot give: write its entries in the file");
}

TEST(ScenarioRejects, SetValueOfTheWrongType) {
  EXPECT_EQ(ErrorOf(kMinimal, {"design.thrust_N=fast"}),
            kPath + ": --set design.thrust_N=fast: key 'design.thrust_N' = fast: expected a number in [1e-06, 10000]");
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"mission.corrections=500.5"}), "--set mission.corrections=500.5: key 'mission.corrections' = 500.5: expected an integer in [1, 1e+06]");
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"simulation.continue_until_depleted=yes"}), "key 'simulation.continue_until_depleted' = yes: expected true or false");
}

TEST(ScenarioRejects, SetValueOutOfRange) {
  EXPECT_EQ(ErrorOf(kMinimal, {"gas.heat_capacity_ratio=0.9"}),
            kPath + ": --set gas.heat_capacity_ratio=0.9: key 'gas.heat_capacity_ratio' = 0.9: expected a number in [1.01, 1.7]");
}

TEST(ScenarioRejects, SetBadEnumString) {
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"simulation.mass_flow=fast"}), "--set simulation.mass_flow=fast: key 'simulation.mass_flow' = \"fast\": expected one of");
}

TEST(ScenarioRejects, SetWithoutEquals) {
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"design.thrust_N"}), "--set design.thrust_N: expected KEY=VALUE");
}

// ---------------------------------------------------------------------------------------------
// What a valid file gives.

TEST(ScenarioReads, MinimalFileWithDefaults) {
  const Scenario scenario = ParseScenario(kMinimal, kPath);
  EXPECT_EQ(scenario.path, kPath);
  EXPECT_EQ(scenario.text, kMinimal);
  EXPECT_EQ(scenario.title, "minimal");
  EXPECT_EQ(scenario.gas.name, "nitrogen");
  EXPECT_DOUBLE_EQ(scenario.gas.heat_capacity_ratio, 1.4);
  EXPECT_NEAR(scenario.gas.cp_J_per_kgK, 1038.66, 1e-9);  // k R / (k - 1) when not given
  EXPECT_EQ(scenario.thrusters.count, 4);
  EXPECT_EQ(scenario.mission.corrections, 1000);
  // Degrees and days in the file, radians and seconds inside.
  EXPECT_DOUBLE_EQ(scenario.thrusters.half_angle_rad, 15.0 * kDegree);
  EXPECT_DOUBLE_EQ(scenario.mission.correction_angle_rad, 1.0 * kDegree);
  EXPECT_DOUBLE_EQ(scenario.mission.duration_s, 730.0 * 86400.0);
  EXPECT_EQ(scenario.design.thrust_N, 0.8);
  EXPECT_EQ(scenario.design.stagnation_pressure_Pa, 3.0e5);
  EXPECT_FALSE(scenario.design.throat_diameter_m);
  EXPECT_FALSE(scenario.design.exit_diameter_m);
  EXPECT_FALSE(scenario.design.residual_fraction);
  EXPECT_EQ(scenario.design.firing_time, FiringTimeChoice::kOptimal);
  // [model] left out: the printed equations.
  EXPECT_EQ(scenario.model.equations, EquationSet::kReportText);
  EXPECT_FALSE(scenario.model.fanno_log_coefficient_half || scenario.model.firing_time_without_one ||
               scenario.model.time_cost_doubled || scenario.model.tank_mass_first_order ||
               scenario.model.fanno_stagnation_exponent_printed);
  const LimitParams limits;
  EXPECT_EQ(scenario.limits.max_initial_pressure_Pa, limits.max_initial_pressure_Pa);
  EXPECT_FALSE(scenario.limits.max_diameter_to_thickness);
  EXPECT_EQ(scenario.simulation.mass_flow, MassFlowModel::kDesign);
  EXPECT_EQ(scenario.simulation.inertia, InertiaModel::kSatellite);
  EXPECT_EQ(scenario.simulation.integrator, SimulationParams{}.integrator);
  EXPECT_FALSE(scenario.simulation.corrections);
  EXPECT_FALSE(scenario.simulation.correction_interval_s);
}

TEST(ScenarioReads, TitleDefaultsToTheFileStem) {
  const std::string text = Replace(kMinimal, "title = \"minimal\"\n", "");
  EXPECT_EQ(ParseScenario(text, "scenarios/my_case.toml").title, "my_case");
}

TEST(ScenarioReads, IntegerAcceptedForANumber) {
  const Scenario scenario = ParseScenario(Replace(kMinimal, "thrust_N = 0.8", "thrust_N = 1"), kPath);
  EXPECT_EQ(scenario.design.thrust_N, 1.0);
}

TEST(ScenarioReads, ModelSwitchOverridesItsEquationSet) {
  const std::string text = kMinimal + "[model]\nequations = \"report-program\"\ntime_cost_doubled = false\n";
  const ModelOptions model = ParseScenario(text, kPath).model;
  EXPECT_EQ(model.equations, EquationSet::kReportProgram);
  EXPECT_TRUE(model.fanno_log_coefficient_half);
  EXPECT_TRUE(model.firing_time_without_one);
  EXPECT_FALSE(model.time_cost_doubled);
  EXPECT_TRUE(model.tank_mass_first_order);
  EXPECT_TRUE(model.fanno_stagnation_exponent_printed);

  const ModelOptions text_one = ParseScenario(kMinimal + "[model]\ntank_mass_first_order = true\n", kPath).model;
  EXPECT_EQ(text_one.equations, EquationSet::kReportText);
  EXPECT_TRUE(text_one.tank_mass_first_order);
  EXPECT_FALSE(text_one.time_cost_doubled);
}

TEST(ScenarioReads, FiringTimeChoices) {
  const DesignVariables given_t1 = ParseScenario(kMinimal + "firing_time_s = 0.5\n", kPath).design;
  EXPECT_EQ(given_t1.firing_time, FiringTimeChoice::kGivenFiringTime);
  EXPECT_DOUBLE_EQ(given_t1.firing_time_s, 0.5);

  const DesignVariables given_td = ParseScenario(kMinimal + "coast_time_s = 0.024\n", kPath).design;
  EXPECT_EQ(given_td.firing_time, FiringTimeChoice::kGivenCoastTime);
  EXPECT_DOUBLE_EQ(given_td.coast_time_s, 0.024);

  const DesignVariables zero_td = ParseScenario(kMinimal + "coast_time_s = 0\n", kPath).design;
  EXPECT_EQ(zero_td.firing_time, FiringTimeChoice::kGivenCoastTime);

  const DesignVariables optimal = ParseScenario(kMinimal + "firing_time_s = \"optimal\"\n", kPath).design;
  EXPECT_EQ(optimal.firing_time, FiringTimeChoice::kOptimal);
}

TEST(ScenarioReads, ResidualFractionGiven) {
  EXPECT_EQ(ParseScenario(kMinimal + "residual_fraction = 0.02\n", kPath).design.residual_fraction, 0.02);
  EXPECT_FALSE(ParseScenario(kMinimal + "residual_fraction = \"optimal\"\n", kPath).design.residual_fraction);
}

TEST(ScenarioReads, ThreeDesignVariables) {
  const Scenario scenario = ParseScenario(kMinimal + "throat_diameter_m = 1.39e-3\n", kPath);
  EXPECT_EQ(scenario.design.throat_diameter_m, 1.39e-3);
}

// ---------------------------------------------------------------------------------------------
// --set.

TEST(ScenarioOverrides, ChangeTheValueAndTheText) {
  const Scenario scenario = ParseScenario(kMinimal, kPath, {"design.thrust_N=1.2"});
  EXPECT_EQ(scenario.design.thrust_N, 1.2);
  EXPECT_NE(scenario.text, kMinimal);
  // The text is the TOML as read after the override: it parses back to the same scenario.
  const toml::table table = toml::parse(scenario.text);
  EXPECT_EQ(table["design"]["thrust_N"].value<double>(), 1.2);
  const Scenario again = ParseScenario(scenario.text, kPath);
  EXPECT_EQ(again.design.thrust_N, 1.2);
  EXPECT_EQ(again.design.stagnation_pressure_Pa, 3.0e5);
  EXPECT_EQ(again.tank.yield_strength_Pa, 5.2e8);
  EXPECT_EQ(again.title, "minimal");
}

TEST(ScenarioOverrides, TextKeepsTheFileAndItsComments) {
  const std::string text = Replace(kMinimal, "thrust_N = 0.8", "thrust_N = 0.8  # F_e");
  const Scenario scenario = ParseScenario(text, kPath, {"design.thrust_N=1.25", "simulation.output=full"});
  EXPECT_EQ(scenario.text, "# coldgas: read with --set design.thrust_N=1.25 --set simulation.output=full\n" +
                               Replace(text, "thrust_N = 0.8  # F_e", "thrust_N = 1.25  # F_e") +
                               "\n[simulation]\noutput = \"full\"\n");
}

TEST(ScenarioOverrides, TextOfAnInlineTableIsWrittenAfresh) {
  // A layout the in-place edit does not handle: the text is the table written out, still exact.
  const std::string text = Replace(
      Replace(kMinimal, "[satellite]\ninertia_kgm2 = 9.7\nthruster_arm_m = 0.5\ntemperature_K = 273.0\n"
                        "ambient_pressure_Pa = 0.0\n", ""),
      "title = \"minimal\"\n",
      "title = \"minimal\"\nsatellite = { inertia_kgm2 = 9.7, thruster_arm_m = 0.5, temperature_K = 273.0 }\n");
  const Scenario scenario = ParseScenario(text, kPath, {"satellite.ambient_pressure_Pa=10"});
  EXPECT_EQ(scenario.satellite.ambient_pressure_Pa, 10.0);
  EXPECT_EQ(ParseScenario(scenario.text, kPath).satellite.ambient_pressure_Pa, 10.0);
  EXPECT_EQ(ParseScenario(scenario.text, kPath).satellite.inertia_kgm2, 9.7);
}

TEST(ScenarioOverrides, CoastTimeReplacesTheFilesFiringTime) {
  // The two keys are one choice: --set of one takes the other out of the file.
  const std::string text = kMinimal + "firing_time_s = \"optimal\"\n";
  const Scenario scenario = ParseScenario(text, kPath, {"design.coast_time_s=0.03"});
  EXPECT_EQ(scenario.design.firing_time, FiringTimeChoice::kGivenCoastTime);
  EXPECT_DOUBLE_EQ(scenario.design.coast_time_s, 0.03);
  EXPECT_CONTAINS(scenario.text, "# firing_time_s = \"optimal\"\n");
  EXPECT_EQ(ParseScenario(scenario.text, kPath).design.firing_time, FiringTimeChoice::kGivenCoastTime);

  const Scenario back = ParseScenario(kMinimal + "coast_time_s = 0.02\n", kPath, {"design.firing_time_s=optimal"});
  EXPECT_EQ(back.design.firing_time, FiringTimeChoice::kOptimal);
  // Both on the command line is still an error.
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"design.firing_time_s=0.5", "design.coast_time_s=0.02"}), "are both given");
}

TEST(ScenarioOverrides, IntegerKey) {
  const Scenario scenario = ParseScenario(kMinimal, kPath, {"mission.corrections=500"});
  EXPECT_EQ(scenario.mission.corrections, 500);
  EXPECT_EQ(toml::parse(scenario.text)["mission"]["corrections"].value<int64_t>(), 500);
}

TEST(ScenarioOverrides, BooleanKey) {
  const Scenario scenario = ParseScenario(kMinimal, kPath, {"simulation.continue_until_depleted=true"});
  EXPECT_TRUE(scenario.simulation.continue_until_depleted);
}

TEST(ScenarioOverrides, BareAndQuotedStrings) {
  const Scenario scenario = ParseScenario(
      kMinimal, kPath, {"simulation.output=full", "title=\"case 8, \\\"tweaked\\\"\"", "gas.name='N2'"});
  EXPECT_EQ(scenario.simulation.output, OutputLevel::kFull);
  EXPECT_EQ(scenario.title, "case 8, \"tweaked\"");
  EXPECT_EQ(scenario.gas.name, "N2");
}

TEST(ScenarioOverrides, OptimalOrNumber) {
  EXPECT_EQ(ParseScenario(kMinimal, kPath, {"design.residual_fraction=0.05"}).design.residual_fraction, 0.05);
  EXPECT_FALSE(ParseScenario(kMinimal, kPath, {"design.residual_fraction=optimal"}).design.residual_fraction);
  const DesignVariables design = ParseScenario(kMinimal, kPath, {"design.firing_time_s=0.6"}).design;
  EXPECT_EQ(design.firing_time, FiringTimeChoice::kGivenFiringTime);
  EXPECT_DOUBLE_EQ(design.firing_time_s, 0.6);
}

TEST(ScenarioOverrides, IntoASectionTheFileLeavesOut) {
  const Scenario scenario = ParseScenario(kMinimal, kPath, {"simulation.mass_flow=stagnation"});
  EXPECT_EQ(scenario.simulation.mass_flow, MassFlowModel::kStagnation);
  EXPECT_EQ(toml::parse(scenario.text)["simulation"]["mass_flow"].value<std::string>(), "stagnation");
}

TEST(ScenarioOverrides, ReplaceABadFileValue) {
  const std::string text = Replace(kMinimal, "thrust_N = 0.8", "thrust_N = -1.0");
  EXPECT_EQ(ParseScenario(text, kPath, {"design.thrust_N=0.8"}).design.thrust_N, 0.8);
}

TEST(ScenarioOverrides, LaterOneWins) {
  EXPECT_EQ(ParseScenario(kMinimal, kPath, {"design.thrust_N=1.0", "design.thrust_N=1.5"}).design.thrust_N, 1.5);
}

TEST(ScenarioOverrides, MoveTheDesignToOtherVariables) {
  // Swap p_0b for D_g: the rule of two or three variables applies to the result.
  const Scenario scenario = ParseScenario(kMinimal, kPath, {"design.throat_diameter_m=1.0e-3"});
  EXPECT_EQ(scenario.design.throat_diameter_m, 1.0e-3);
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"design.throat_diameter_m=1e-3", "design.exit_diameter_m=4e-2"}), "[design] gives 4");
}

// ---------------------------------------------------------------------------------------------
// The shipped scenario files.

TEST(ScenarioFiles, TheTenCasesOfTable51) {
  // What each case of the report's Table 5.1 gives (F_e in N, p_0b in daN/cm2, D_g in mm; 0: not
  // given), as tests/data/table53_printed.json records it (each case's `given` and `table51`),
  // written out here so that a change to the scenario files is caught independently of the JSON.
  struct Given {
    double thrust_N, pressure_daN_per_cm2, throat_mm;
  };
  const Given table51[] = {
      {1.0, 0, 1.00}, {0.5, 3.0, 0}, {1.0, 3.0, 0}, {1.0, 5.0, 0}, {1.5, 0, 1.50},
      {2.0, 0, 1.50}, {0, 4.0, 1.50}, {0.8, 3.0, 0}, {0.7, 0, 1.00}, {0.6, 0, 1.00},
  };
  for (int number = 1; number <= 10; ++number) {
    SCOPED_TRACE(fmt::format("case {}", number));
    const Scenario scenario = LoadScenario(CasePath(number));
    const Given& given = table51[number - 1];
    ASSERT_EQ(scenario.design.thrust_N.has_value(), given.thrust_N > 0);
    ASSERT_EQ(scenario.design.stagnation_pressure_Pa.has_value(), given.pressure_daN_per_cm2 > 0);
    ASSERT_EQ(scenario.design.throat_diameter_m.has_value(), given.throat_mm > 0);
    EXPECT_FALSE(scenario.design.exit_diameter_m);
    if (given.thrust_N > 0) {
      EXPECT_DOUBLE_EQ(*scenario.design.thrust_N, given.thrust_N);
    }
    if (given.pressure_daN_per_cm2 > 0) {
      EXPECT_DOUBLE_EQ(*scenario.design.stagnation_pressure_Pa, given.pressure_daN_per_cm2 * 1e5);
    }
    if (given.throat_mm > 0) {
      EXPECT_DOUBLE_EQ(*scenario.design.throat_diameter_m, given.throat_mm * 1e-3);
    }
    EXPECT_FALSE(scenario.design.residual_fraction);
    EXPECT_EQ(scenario.design.firing_time, FiringTimeChoice::kOptimal);
    EXPECT_EQ(scenario.model.equations, EquationSet::kReportProgram);
    EXPECT_TRUE(scenario.model.time_cost_doubled);
    EXPECT_CONTAINS(scenario.title, fmt::format("Table 5.1 case {}:", number));
    // The inputs common to the ten cases (report ch. 5, digest section 8).
    EXPECT_EQ(scenario.gas.gas_constant_J_per_kgK, 296.76);
    EXPECT_EQ(scenario.satellite.inertia_kgm2, 9.7);
    EXPECT_EQ(scenario.thrusters.count, 4);
    EXPECT_EQ(scenario.thrusters.base_mass_kg, 0.0195);
    EXPECT_EQ(scenario.tank.safety_factor, 1.4);
    EXPECT_EQ(scenario.mission.corrections, 1000);
    EXPECT_EQ(scenario.mission.cost, 13.0e6);
    EXPECT_EQ(scenario.costs.tank_per_kg, 13.566);
    EXPECT_EQ(scenario.limits.max_diameter_to_thickness, 102.0);
  }
}

TEST(ScenarioFiles, DefaultIsCase8) {
  const Scenario scenario = LoadScenario(SourcePath("scenarios/default.toml"));
  EXPECT_CONTAINS(scenario.title, "case 8");
  // The same keys and values as case08.toml (comments aside).
  EXPECT_EQ(toml::parse_file(SourcePath("scenarios/default.toml")),
            toml::parse_file(CasePath(8)));
}

TEST(ScenarioFiles, LoadKeepsPathAndText) {
  const std::string path = SourcePath("scenarios/default.toml");
  const Scenario scenario = LoadScenario(path);
  std::ifstream file(path);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(scenario.path, path);
  EXPECT_EQ(scenario.text, text);
}

// Found by fuzz/set_fuzzer.cpp: a --set string that is not UTF-8 was accepted, and the
// Scenario::text written into result files was then no longer TOML. It is bad input.
TEST(ScenarioOverrides, StringThatIsNotUtf8IsRefused) {
  // Named with its bytes escaped, so that the message itself is printable text.
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"gas.name=\xad"}), "--set gas.name=\\xAD: not UTF-8 text");
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"gas.name=\xc0\x80"}), "--set gas.name=\\xC0\\x80: not UTF-8");  // overlong NUL
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"gas.name=\xed\xa0\x80"}), "not UTF-8");  // a surrogate
  EXPECT_EQ(ParseScenario(kMinimal, kPath, {"gas.name=stickstoff \xc3\xa9"}).gas.name, "stickstoff \xc3\xa9");
}

// Found by fuzz/set_fuzzer.cpp in CI: a --set that is not UTF-8 was only checked when its value
// was used, so a later --set of the same key hid it, and it went as given into the header comment
// of Scenario::text ("invalid utf-8 sequence" on reading it back). Every --set is checked as given.
TEST(ScenarioOverrides, TextThatIsNotUtf8IsRefusedEvenWhenALaterSetWins) {
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"gas.name=n\xf7" "b", "gas.name=n2"}),
                  "--set gas.name=n\\xF7b: not UTF-8 text");
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"no.such\xff=1", "title=a"}), "not UTF-8 text");  // in the key too
}

// Found by fuzz/set_fuzzer.cpp: a control character in a --set text went verbatim into the
// "# coldgas: read with --set ..." comment of Scenario::text, which TOML then refused. Escaped.
TEST(ScenarioOverrides, ControlCharactersInSetTextKeepTheScenarioTextValidToml) {
  const Scenario scenario = ParseScenario(kMinimal, kPath, {"title=a\x01" "b", "gas.name=n\x7f" "2"});
  EXPECT_EQ(scenario.title, "a\x01" "b");  // the value itself is kept, escaped as TOML in the text
  EXPECT_CONTAINS(scenario.text, "# coldgas: read with --set title=a\\x01b --set gas.name=n\\x7F2\n");
  EXPECT_EQ(ParseScenario(scenario.text, kPath).title, "a\x01" "b");
}

// Issue 8: "--set design.thrust_N=1_000" is valid TOML for a number and was refused as "expected
// a number". A --set value is read as TOML reads it, underscores between digits included.
TEST(ScenarioOverrides, TomlUnderscoresInNumbers) {
  EXPECT_EQ(ParseScenario(kMinimal, kPath, {"design.thrust_N=1_0.2_5"}).design.thrust_N, 10.25);
  EXPECT_EQ(ParseScenario(kMinimal, kPath, {"mission.corrections=1_000"}).mission.corrections, 1000);
  // Not TOML either: still refused, with the key's range.
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"design.thrust_N=1__0"}), "key 'design.thrust_N' = 1__0: expected a number");
  EXPECT_CONTAINS(ErrorOf(kMinimal, {"mission.corrections=_1"}), "key 'mission.corrections' = _1: expected an integer");
}

}  // namespace
}  // namespace coldgas
