// The real-gas keys of the loader (issue 9, sec. 2): gas.model, feed_line.regulator, tank.fill.
// Each refusal names the file, the line, the key, the value and what was expected (exit 2).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"
#include "tests/scenario/loader_support.hpp"

namespace coldgas {
namespace real_gas_input_test {

using test_scenario::kPath;
using test_scenario::DefaultText;

/// The default scenario with `line` added right after the section header `[section]`, and the
/// 1-based line number it lands on.
struct Edited {
  std::string text;
  int line;
};
Edited WithLine(const std::string& section, const std::string& line) {
  std::string text = DefaultText();
  const std::size_t header = text.find("[" + section + "]");
  EXPECT_NE(header, std::string::npos) << section;
  const std::size_t end = text.find('\n', header) + 1;
  text.insert(end, line + "\n");
  int number = 1;
  for (std::size_t i = 0; i < end; ++i) number += text[i] == '\n';
  return {text, number};
}

using test_scenario::ErrorOf;

TEST(RealGasKeys, DefaultsAreTheReports) {
  const Scenario scenario = ParseScenario(DefaultText(), kPath);
  EXPECT_EQ(scenario.gas.model, GasModel::kIdeal);
  EXPECT_EQ(scenario.feed_line.regulator, RegulatorModel::kIsothermal);
  EXPECT_EQ(scenario.tank.fill, TankFill::kMass);
}

TEST(RealGasKeys, EveryChoiceIsRead) {
  const Scenario scenario = ParseScenario(DefaultText(), kPath,
                                          {"gas.model=reference", "feed_line.regulator=isenthalpic", "tank.fill=pressure"});
  EXPECT_EQ(scenario.gas.model, GasModel::kReference);
  EXPECT_EQ(scenario.feed_line.regulator, RegulatorModel::kIsenthalpic);
  EXPECT_EQ(scenario.tank.fill, TankFill::kPressure);
  for (const char* name : {"N2", "Nitrogen", "nitrogen"}) {
    EXPECT_EQ(ParseScenario(DefaultText(), kPath, {"gas.model=reference", fmt::format("gas.name={}", name)}).gas.model,
              GasModel::kReference);
  }
}

TEST(RealGasKeys, UnknownChoicesAreRefusedWithTheirLine) {
  struct Case { const char* section; const char* line; const char* message; };
  for (const Case c : {Case{"gas", "model = \"real\"", "key 'gas.model' = \"real\": expected one of \"ideal\", \"reference\""},
                       Case{"feed_line", "regulator = \"adiabatic\"",
                            "key 'feed_line.regulator' = \"adiabatic\": expected one of \"isothermal\", \"isenthalpic\""},
                       Case{"tank", "fill = 1.0", "key 'tank.fill' = 1.0: expected one of \"mass\", \"pressure\""}}) {
    const Edited edited = WithLine(c.section, c.line);
    EXPECT_EQ(ErrorOf(edited.text), fmt::format("{}:{}: {}", kPath, edited.line, c.message));
  }
}

TEST(RealGasKeys, ReferenceNeedsAGasTheEquationsKnow) {
  std::string text = DefaultText();
  text.replace(text.find("name = \"nitrogen\""), 17, "name = \"xenon\"   ");
  const Edited edited = [&] {
    const std::size_t header = text.find("[gas]");
    const std::size_t end = text.find('\n', header) + 1;
    std::string t = text;
    t.insert(end, "model = \"reference\"\n");
    int number = 1;
    for (std::size_t i = 0; i < end; ++i) number += t[i] == '\n';
    return Edited{t, number};
  }();
  EXPECT_EQ(ErrorOf(edited.text),
            fmt::format("{}:{}: key 'gas.model' = \"reference\" needs a gas with a reference equation of state: "
                        "'gas.name' = \"xenon\", expected \"nitrogen\", \"helium\" or \"argon\"",
                        kPath, edited.line));
  // With --set, the message says so instead of a line.
  EXPECT_EQ(ErrorOf(DefaultText(), {"gas.model=reference", "gas.name=neon"}),
            fmt::format("{}: --set gas.model=reference: key 'gas.model' = \"reference\" needs a gas with a reference "
                        "equation of state: 'gas.name' = \"neon\", expected \"nitrogen\", \"helium\" or \"argon\"",
                        kPath));
  // "ideal" takes any name.
  EXPECT_EQ(ParseScenario(DefaultText(), kPath, {"gas.name=neon"}).gas.model, GasModel::kIdeal);
}

TEST(RealGasKeys, ReferenceNeedsTheFluidsGasConstant) {
  const std::string text = DefaultText();
  int line = 1;
  for (std::size_t i = 0; i < text.find("gas_constant_J_per_kgK = 296.76"); ++i) line += text[i] == '\n';
  EXPECT_EQ(ErrorOf(text, {"gas.model=reference", "gas.name=helium"}),
            fmt::format("{}:{}: key 'gas.gas_constant_J_per_kgK' = 296.76: expected a number within 1 % of helium's "
                        "R = 2077.26 J/(kg K) (gas.model = \"reference\")",
                        kPath, line));
  // Nitrogen's R of the report (296.76) is within 0.02 % of the equation's 296.80.
  EXPECT_NO_THROW(ParseScenario(text, kPath, {"gas.model=reference"}));
}

// A typed scenario (a sweep point, a Monte Carlo run) is checked by the same rule.
TEST(RealGasKeys, ValidateScenarioKeepsTheReferenceGasRule) {
  Scenario scenario = ParseScenario(DefaultText(), kPath, {"gas.model=reference"});
  EXPECT_EQ(ValidateScenario(scenario), std::nullopt);
  scenario.gas.gas_constant_J_per_kgK = 310.0;
  EXPECT_EQ(ValidateScenario(scenario).value_or(""),
            "key 'gas.gas_constant_J_per_kgK' = 310: expected a number within 1 % of nitrogen's R = 296.804 J/(kg K) "
            "(gas.model = \"reference\")");
  scenario.gas.gas_constant_J_per_kgK = 296.76;
  scenario.gas.name = "neon";
  EXPECT_NE(ValidateScenario(scenario).value_or("").find("'gas.name' = \"neon\""), std::string::npos);
}

}  // namespace
}  // namespace coldgas
