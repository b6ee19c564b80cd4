// Requirements as inputs (issue 14, section 3): a fill pressure given instead of x_m (eq. 4.18
// solved for x_m), a correction-time requirement as a sixth criterion, and a propellant margin.
// Each is checked against the sizing without it: the same design where it must be the same, and
// the scaling the equations give where it changes.

#include <cmath>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace requirements_test {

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

// A --set of one key of a pair replaces the file's other key with the value set (issue 26 item 2):
// a file that gives p_i, --set design.residual_fraction=0.02 sizes with x_m = 0.02, as the sweep's
// points do (they set the key through the schema, studies/sweep.cpp). Before the fix the --set value
// was dropped and x_m came out "optimal" (1.373 %) for 0.02 and for 0.05 alike.
TEST(InitialPressureGiven, ASetResidualFractionReplacesTheFilesPressureWithItsValue) {
  const std::string text = [] {
    std::string t = LoadScenario(kDefault).text;
    const std::size_t at = t.find("residual_fraction = \"optimal\"");
    EXPECT_NE(at, std::string::npos);
    return t.replace(at, std::string("residual_fraction = \"optimal\"").size(), "initial_pressure_Pa = 180e5");
  }();
  for (const double x_m : {0.02, 0.05}) {
    const Scenario set = ParseScenario(text, "p_i.toml", {fmt::format("design.residual_fraction={}", x_m)});
    EXPECT_EQ(set.design.residual_fraction, x_m);
    EXPECT_EQ(set.design.initial_pressure_Pa, std::nullopt);
    const SizingResult design = SizeDesign(set);
    EXPECT_EQ(design.residual_fraction, x_m);
    EXPECT_FALSE(design.residual_fraction_optimised);
    EXPECT_FALSE(design.residual_fraction_from_initial_pressure);
  }
  // "optimal" set over the file's p_i: the cost optimum of eq. 4.17.
  const Scenario optimal = ParseScenario(text, "p_i.toml", {"design.residual_fraction=optimal"});
  EXPECT_EQ(optimal.design.residual_fraction, std::nullopt);
  EXPECT_EQ(optimal.design.initial_pressure_Pa, std::nullopt);
  // The other way round, p_i set over the file's x_m, as before.
  EXPECT_EQ(ParseScenario(text, "p_i.toml", {"design.initial_pressure_Pa=170e5"}).design.initial_pressure_Pa, 170e5);
}

// The same for t_1 and t_d: a file that gives the coast, --set design.firing_time_s=0.45 fires 0.45 s
// (before the fix, the "optimal" t_1 of eq. 4.46).
TEST(FiringTimeGiven, ASetFiringTimeReplacesTheFilesCoastWithItsValue) {
  const std::string text = [] {
    std::string t = LoadScenario(kDefault).text;
    const std::size_t at = t.find("firing_time_s = \"optimal\"");
    EXPECT_NE(at, std::string::npos);
    return t.replace(at, std::string("firing_time_s = \"optimal\"").size(), "coast_time_s = 0.03");
  }();
  const Scenario set = ParseScenario(text, "t_d.toml", {"design.firing_time_s=0.45"});
  EXPECT_EQ(set.design.firing_time, FiringTimeChoice::kGivenFiringTime);
  EXPECT_EQ(set.design.firing_time_s, 0.45);
  EXPECT_EQ(SizeDesign(set).firing_time_s, 0.45);
  EXPECT_EQ(ParseScenario(text, "t_d.toml", {"design.firing_time_s=optimal"}).design.firing_time,
            FiringTimeChoice::kOptimal);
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

namespace coldgas {
namespace requirements_test {

// design.firing_time_s = "least_cost" (issue 26): the least C_T over t_1 in [limits.min_firing_time_s,
// sqrt(b)]. The default equation set ("report-program") solves eq. 4.46 without its "1 +" and prices
// the time as t_1 + 2b/t_1 (digest items 2, 3), so its "optimal" t_1 = 0.448 s is not the least of
// its own C_T: 406.892 there, 406.324 at t_1 = 0.46 s (the numbers), and least at sqrt(b) =
// 0.460023 s, the longest t_1 that reaches the angle (no coast): 406.3228.
TEST(LeastCostFiringTime, TheDefaultDesignIsCheapestWithNoCoast) {
  const SizingResult optimal = Size({});
  const SizingResult least = Size({"design.firing_time_s=least_cost"});
  EXPECT_TRUE(least.firing_time_least_cost);
  EXPECT_FALSE(least.firing_time_optimised);
  EXPECT_NEAR(optimal.total_cost, 406.892, 0.0005);
  EXPECT_NEAR(Size({"design.firing_time_s=0.46"}).total_cost, 406.324, 0.0005);
  EXPECT_NEAR(least.total_cost, 406.3228, 0.00005);
  EXPECT_NEAR(least.firing_time_s, 0.460023, 5e-7);
  // On the bracket's upper end exactly: t_d = 0 (eq. 4.48), as t_1 = sqrt(b) given.
  EXPECT_EQ(least.coast_time_s, 0.0);
  const SizingResult given = Size({fmt::format("design.firing_time_s={:.17g}", least.firing_time_s)});
  EXPECT_EQ(given.total_cost, least.total_cost);
  // Nothing else of the design moves with the choice of t_1's rule.
  EXPECT_EQ(least.residual_fraction, optimal.residual_fraction);
  EXPECT_EQ(least.mass_flow_kg_per_s, optimal.mass_flow_kg_per_s);
}

// With the printed equations ("report-text") eq. 4.46 is dC_T/dt_1 = 0 of eq. 4.49 exactly, so the
// least C_T over t_1, its limit lowered out of the way, is eq. 4.46's t_1: to 1e-6 relative (a
// golden-section minimum of a smooth function is found to about sqrt(machine epsilon) of its
// curvature scale; a wrong stationary point, e.g. the program's 2b/t_1, is 40 % away).
TEST(LeastCostFiringTime, WithThePrintedEquationsItIsEquation446) {
  const SizingResult optimal = Size({"model.equations=report-text"});
  const SizingResult least = Size({"model.equations=report-text", "limits.min_firing_time_s=0.01",
                                   "design.firing_time_s=least_cost"});
  EXPECT_NEAR(least.firing_time_s, optimal.firing_time_s, 1e-6 * optimal.firing_time_s);
  EXPECT_LE(least.total_cost, optimal.total_cost);
  // Its limit in force (0.4 s, above eq. 4.46's 0.341 s): the least C_T on the bracket is on that bound.
  EXPECT_EQ(Size({"model.equations=report-text", "design.firing_time_s=least_cost"}).firing_time_s, 0.4);
}

// A bracket that is empty (the limit above sqrt(b)) has no least-cost t_1: no solution, eq. 4.48.
TEST(LeastCostFiringTime, NoFiringTimeBetweenItsLimitsIsNoSolution) {
  try {
    Size({"design.firing_time_s=least_cost", "limits.min_firing_time_s=0.5"});
    FAIL() << "no NoSolutionError";
  } catch (const NoSolutionError& error) {
    EXPECT_NE(std::string(error.what()).find("eq. 4.48"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace coldgas

namespace coldgas {
namespace requirements_test {

// residual_fraction is x_m, not m_f / m_i, once a gas margin g is carried (issue 26): the margin's
// gas is left too, so m_f / m_i = (x_m + g) / (1 + g) exactly (eq. 4.51-4.52 with the margin's load;
// to rounding, 1e-14); for the default design with g = 0.1, 2.00 % against 10.9 %.
// docs/results-format.md must say so: before, it gave residual_fraction as "x_m = m_f / m_i".
TEST(GasMargin, ResidualFractionIsXmAndTheDocumentSaysWhatMfOverMiIs) {
  const double g = 0.1;
  const SizingResult margin = Size({fmt::format("mission.gas_margin_fraction={}", g)});
  const double x_m = margin.residual_fraction;
  const double left = margin.residual_gas_mass_kg / margin.initial_gas_mass_kg;
  EXPECT_NEAR(left, (x_m + g) / (1.0 + g), 1e-14);
  EXPECT_NEAR(x_m, 0.0200, 0.00005);
  EXPECT_NEAR(left, 0.109, 0.0005);
  std::ifstream file(COLDGAS_SOURCE_DIR "/docs/results-format.md");
  std::string row;
  for (std::string line; std::getline(file, line);) {
    if (line.starts_with("| `residual_fraction` |")) row = line;
  }
  ASSERT_FALSE(row.empty()) << "docs/results-format.md: no residual_fraction row";
  EXPECT_NE(row.find("(x_m + g) / (1 + g)"), std::string::npos) << row;
  EXPECT_NE(row.find("mission.gas_margin_fraction"), std::string::npos) << row;
}

}  // namespace
}  // namespace coldgas
