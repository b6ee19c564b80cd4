// The rules joining keys, once (scenario/scenario_rules.hpp): the loader's message for each rule
// is the file's place of the rule's first key followed by the rule's own text, the text a sweep
// point, a Monte Carlo run or an optimiser's point prints of the same typed scenario. And the
// choice tables (scenario/choices.hpp): the loader reads every choice key through its table, and
// the key table's `choices` text lists exactly the table's words.
#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenario/choices.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_rules.hpp"
#include "scenario/scenario_schema.hpp"
#include "tests/scenario/loader_support.hpp"

namespace coldgas {
namespace scenario_rules_test {

using test_scenario::kPath;
using test_scenario::DefaultText;

using test_scenario::ErrorOf;

struct RuleCase {
  std::vector<std::string> overrides;  // through the loader; the first sets the rule's first key
  std::function<void(Scenario&)> change;  // the same on a typed scenario
  std::vector<std::string> keys;
};

// Each rule: the loader cites the --set of its first key, then the rule's text; the typed scenario
// changed the same way breaks the same rule with the same keys. (Values chosen so that the file's
// text of the number and fmt's shortest form agree: 3, 310.5, 0.003.)
// A rule's first key left out of the file (its default in force): the message shows the typed
// value, not the text of the section it would be in ("= a table" before), and cites the section.
TEST(ScenarioRules, AFirstKeyLeftOutShowsItsValueNotItsSection) {
  std::string text = DefaultText();
  const std::string line = "min_throat_diameter_m = 0.8e-3       # 0.8 mm <= D_g\n";
  ASSERT_NE(text.find(line), std::string::npos);
  text.erase(text.find(line), line.size());
  const std::string error = ErrorOf(text, {"limits.max_throat_diameter_m=5e-4"});
  EXPECT_EQ(error.find("a table"), std::string::npos) << error;
  Scenario typed = ParseScenario(text, kPath, {});
  typed.limits.max_throat_diameter_m = 5e-4;
  const std::optional<BrokenRule> broken = BrokenScenarioRule(typed);
  ASSERT_TRUE(broken);
  EXPECT_NE(error.find(broken->Text()), std::string::npos) << error << "\n" << broken->Text();
}

TEST(ScenarioRules, TheLoaderCitesTheFirstKeyOfTheRulesOwnText) {
  const std::vector<RuleCase> cases = {
      {{"thrusters.count=3"}, [](Scenario& s) { s.thrusters.count = 3; }, {"thrusters.count"}},
      {{"thrusters.axes=2"}, [](Scenario& s) { s.thrusters.axes = 2; }, {"thrusters.axes"}},
      {{"gas.model=reference", "gas.name=xenon"},
       [](Scenario& s) {
         s.gas.model = GasModel::kReference;
         s.gas.name = "xenon";
       },
       {"gas.model", "gas.name"}},
      {{"gas.gas_constant_J_per_kgK=310.5", "gas.model=reference"},
       [](Scenario& s) {
         s.gas.model = GasModel::kReference;
         s.gas.gas_constant_J_per_kgK = 310.5;
       },
       {"gas.gas_constant_J_per_kgK", "gas.model", "gas.name"}},
      {{"tank.heat_transfer=wall", "gas.name=xenon"},
       [](Scenario& s) {
         s.tank.heat_transfer = TankHeatTransfer::kWall;
         s.gas.name = "xenon";
       },
       {"tank.heat_transfer", "gas.name"}},
      {{"simulation.rewarming=relaxation", "tank.heat_transfer=wall"},
       [](Scenario& s) {
         s.tank.heat_transfer = TankHeatTransfer::kWall;
         s.simulation.rewarming = RewarmingModel::kRelaxation;
       },
       {"simulation.rewarming", "tank.heat_transfer"}},
      {{"satellite.max_temperature_K=300", "gas.name=xenon"},
       [](Scenario& s) {
         s.satellite.max_temperature_K = 300.0;
         s.gas.name = "xenon";
       },
       {"satellite.max_temperature_K", "gas.name"}},
      {{"limits.min_throat_diameter_m=0.003"},
       [](Scenario& s) { s.limits.min_throat_diameter_m = 0.003; },
       {"limits.min_throat_diameter_m", "limits.max_throat_diameter_m"}},
  };
  const std::string text = DefaultText();
  const Scenario valid = ParseScenario(text, kPath);
  ASSERT_FALSE(BrokenScenarioRule(valid).has_value());
  for (const RuleCase& c : cases) {
    Scenario typed = valid;
    c.change(typed);
    const std::optional<BrokenRule> broken = BrokenScenarioRule(typed);
    ASSERT_TRUE(broken.has_value()) << c.overrides.front();
    EXPECT_EQ(broken->keys, c.keys) << c.overrides.front();
    EXPECT_EQ(ErrorOf(text, c.overrides), kPath + ": --set " + c.overrides.front() + ": " + broken->Text());
    EXPECT_EQ(ValidateScenario(typed), broken->Text());
  }
}

// The nozzle variables' rule names the section: the loader cites the [design] header's line, and
// the text lists the variables given.
TEST(ScenarioRules, TheNozzleVariablesRuleCitesTheDesignHeader) {
  const std::string text = DefaultText();
  int line = 1;
  for (std::size_t i = 0; i < text.find("\n[design]") + 1; ++i) line += text[i] == '\n';
  Scenario typed = ParseScenario(text, kPath);
  typed.design.throat_diameter_m = 1.39e-3;
  typed.design.exit_diameter_m = 46.61e-3;
  const std::optional<BrokenRule> broken = BrokenScenarioRule(typed);
  ASSERT_TRUE(broken.has_value());
  EXPECT_EQ(broken->keys.front(), "design");
  EXPECT_EQ(broken->Text(),
            "[design] gives 4 of the nozzle variables 'design.thrust_N', 'design.stagnation_pressure_Pa', "
            "'design.throat_diameter_m', 'design.exit_diameter_m' ('design.thrust_N', "
            "'design.stagnation_pressure_Pa', 'design.throat_diameter_m', 'design.exit_diameter_m'): give 2 (the "
            "exit Mach number is then optimised, eq. 4.1) or 3 (it is not)");
  EXPECT_EQ(ErrorOf(text, {"design.throat_diameter_m=1.39e-3", "design.exit_diameter_m=46.61e-3"}),
            kPath + ":" + std::to_string(line) + ": " + broken->Text());
}

// WithValues sets each key (in its file unit) as --set sets it: the same typed values, the day
// and the degree converted to SI by the key table.
TEST(WithValues, SetsEachKeyAsSetWould) {
  const std::string text = DefaultText();
  const Scenario set = ParseScenario(text, kPath, {"mission.duration_days=100", "mission.correction_angle_deg=30",
                                                   "thrusters.count=6", "design.thrust_N=0.5"});
  const KeyValue values[] = {{"mission.duration_days", 100.0},
                             {"mission.correction_angle_deg", 30.0},
                             {"thrusters.count", 6.0},
                             {"design.thrust_N", 0.5}};
  const Scenario with = WithValues(ParseScenario(text, kPath), values);
  for (const KeyValue& value : values) {
    const ScenarioKey& key = *FindScenarioKey(value.key);
    EXPECT_EQ(key.get(with), key.get(set)) << value.key;
  }
  EXPECT_EQ(with.mission.duration_s, 100.0 * 86400.0);
  EXPECT_EQ(with.thrusters.count, 6);
}

std::vector<std::string_view> Split(std::string_view text) {
  std::vector<std::string_view> words;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(", ", start), text.size());
    words.push_back(text.substr(start, comma - start));
    start = comma + 2;
  }
  return words;
}

// Every choice key of the key table has a table, and its `choices` text (what
// docs/scenario-format.md shows) lists exactly the table's words, each once.
TEST(ChoiceTables, EveryChoiceKeysSchemaTextListsItsTablesWords) {
  std::set<std::string_view> schema_keys, table_keys;
  for (const ScenarioKey& key : ScenarioKeys()) {
    if (key.type == KeyType::kChoice) schema_keys.insert(key.key);
  }
  for (const ChoiceKey& choice : ChoiceKeys()) {
    table_keys.insert(choice.key);
    const ScenarioKey* key = FindScenarioKey(choice.key);
    ASSERT_NE(key, nullptr) << choice.key;
    std::vector<std::string_view> listed = Split(key->choices), words = choice.words;
    std::sort(listed.begin(), listed.end());
    std::sort(words.begin(), words.end());
    EXPECT_EQ(listed, words) << choice.key << ": \"" << key->choices << "\"";
    EXPECT_EQ(std::adjacent_find(words.begin(), words.end()), words.end()) << choice.key;
  }
  EXPECT_EQ(schema_keys, table_keys);
}

// The loader reads each choice key through its table: a word not in it is refused with the
// table's words, in the table's order.
TEST(ChoiceTables, TheLoaderRefusesAWordNotInTheTableWithTheTablesWords) {
  const std::string text = DefaultText();
  for (const ChoiceKey& choice : ChoiceKeys()) {
    std::string expected = "one of ";
    for (std::size_t i = 0; i < choice.words.size(); ++i) {
      expected += (i == 0 ? "\"" : ", \"") + std::string(choice.words[i]) + "\"";
    }
    const std::string set = std::string(choice.key) + "=\"nonsense\"";
    EXPECT_EQ(ErrorOf(text, {set}),
              kPath + ": --set " + set + ": key '" + std::string(choice.key) + "' = \"nonsense\": expected " + expected);
  }
}

// A writer spells a value as its table does (the words are C strings: `.data()` ends at the word).
TEST(ChoiceTables, ChoiceWordIsTheTablesWord) {
  for (const Choice<VesselShape>& choice : Choices<VesselShape>()) {
    EXPECT_EQ(ChoiceWord(choice.value), choice.word);
    EXPECT_EQ(std::string(ChoiceWord(choice.value).data()), choice.word);
  }
  EXPECT_EQ(ChoiceWord(IntegratorMethod::kArkodeImex), "");  // no choice key takes it
}

}  // namespace scenario_rules_test
}  // namespace coldgas
