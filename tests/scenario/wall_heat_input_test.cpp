// The wall keys of the loader (issue 9, sec. 3): tank.heat_transfer and its three numbers. Each
// refusal names the file, the line, the key, the value and what was expected (exit 2).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"
#include "tests/scenario/loader_support.hpp"

namespace coldgas {
namespace wall_heat_input_test {

using test_scenario::kPath;
using test_scenario::DefaultText;

/// The default scenario with `line` right after `[section]`, and the line number it lands on.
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

TEST(WallHeatKeys, DefaultsAreTheReportsAndTheDocumentedValues) {
  const Scenario scenario = ParseScenario(DefaultText(), kPath);
  EXPECT_EQ(scenario.tank.heat_transfer, TankHeatTransfer::kAdiabatic);
  EXPECT_EQ(scenario.tank.wall_specific_heat_J_per_kgK, 500.0);
  EXPECT_EQ(scenario.tank.wall_to_structure_W_per_K, 0.5);
  EXPECT_EQ(scenario.tank.inner_coefficient_scale, 1.0);
}

TEST(WallHeatKeys, EveryKeyIsRead) {
  const Scenario scenario = ParseScenario(DefaultText(), kPath,
                                          {"tank.heat_transfer=\"wall\"", "tank.wall_specific_heat_J_per_kgK=460",
                                           "tank.wall_to_structure_W_per_K=2", "tank.inner_coefficient_scale=0.25"});
  EXPECT_EQ(scenario.tank.heat_transfer, TankHeatTransfer::kWall);
  EXPECT_EQ(scenario.tank.wall_specific_heat_J_per_kgK, 460.0);
  EXPECT_EQ(scenario.tank.wall_to_structure_W_per_K, 2.0);
  EXPECT_EQ(scenario.tank.inner_coefficient_scale, 0.25);
  EXPECT_FALSE(ValidateScenario(scenario).has_value());
}

TEST(WallHeatKeys, AnUnknownChoiceNamesFileLineKeyValueAndTheChoices) {
  const Edited e = WithLine("tank", "heat_transfer = \"radiative\"");
  const std::string message = ErrorOf(e.text);
  EXPECT_NE(message.find(kPath + ":" + std::to_string(e.line)), std::string::npos) << message;
  EXPECT_NE(message.find("tank.heat_transfer"), std::string::npos) << message;
  EXPECT_NE(message.find("radiative"), std::string::npos) << message;
  EXPECT_NE(message.find("adiabatic"), std::string::npos) << message;
  EXPECT_NE(message.find("wall"), std::string::npos) << message;
}

TEST(WallHeatKeys, NumbersOutOfRangeNameFileLineKeyValueAndTheRange) {
  for (const std::string line : {"wall_specific_heat_J_per_kgK = 0.0", "wall_to_structure_W_per_K = -1.0",
                                 "inner_coefficient_scale = -0.5",
                                 // issue 20 item 1: past 1e6 only the stiffness grows (docs/scenario-format.md)
                                 "inner_coefficient_scale = 1e9"}) {
    const Edited e = WithLine("tank", line);
    const std::string message = ErrorOf(e.text);
    const std::string key = "tank." + line.substr(0, line.find(' '));
    EXPECT_NE(message.find(kPath + ":" + std::to_string(e.line)), std::string::npos) << message;
    EXPECT_NE(message.find(key), std::string::npos) << message;
    EXPECT_NE(message.find("expected"), std::string::npos) << message;
  }
}

TEST(WallHeatKeys, TheWallRefusesAPrescribedRelaxationAndAGasWithoutTransportProperties) {
  Edited e = WithLine("tank", "heat_transfer = \"wall\"");
  std::string text = e.text;
  const std::size_t rewarming = text.find("\nrewarming = \"equilibrium\"");
  ASSERT_NE(rewarming, std::string::npos);
  text.replace(rewarming + 1, std::string("rewarming = \"equilibrium\"").size(), "rewarming = \"relaxation\"");
  int rewarming_line = 2;
  for (std::size_t i = 0; i < rewarming; ++i) rewarming_line += text[i] == '\n';
  std::string message = ErrorOf(text);
  EXPECT_NE(message.find(kPath + ":" + std::to_string(rewarming_line)), std::string::npos) << message;
  EXPECT_NE(message.find("simulation.rewarming"), std::string::npos) << message;
  EXPECT_NE(message.find("relaxation"), std::string::npos) << message;

  message = ErrorOf(e.text, {"gas.name=\"xenon\""});
  EXPECT_NE(message.find(kPath + ":" + std::to_string(e.line)), std::string::npos) << message;
  EXPECT_NE(message.find("tank.heat_transfer"), std::string::npos) << message;
  EXPECT_NE(message.find("xenon"), std::string::npos) << message;
  EXPECT_NE(message.find("nitrogen"), std::string::npos) << message;

  Scenario scenario = ParseScenario(DefaultText(), kPath, {"tank.heat_transfer=\"wall\""});
  scenario.simulation.rewarming = RewarmingModel::kRelaxation;
  EXPECT_TRUE(ValidateScenario(scenario).has_value());
}

}  // namespace
}  // namespace coldgas
