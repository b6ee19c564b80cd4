// The schema (scenario/scenario_schema.*) against the loader and against docs/scenario-format.md:
// the key tables of the document, the loader's --set and the schema's typed setters must agree,
// so that a sweep or a Monte Carlo that sets a key on a typed scenario does what --set does.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <vector>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {
namespace scenario_schema_test {

std::string SourcePath(const std::string& relative) { return std::string(COLDGAS_SOURCE_DIR) + "/" + relative; }

struct DocumentedKey {
  std::string type, unit, default_text, range;
  int line = 0;
};

std::string Trim(std::string text) {
  while (!text.empty() && text.back() == ' ') text.pop_back();
  while (!text.empty() && text.front() == ' ') text.erase(0, 1);
  return text;
}

/// The cells of a Markdown table row "| a | b | c |": {"a", "b", "c"}.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 1;
  for (std::size_t bar = line.find('|', start); bar != std::string::npos; bar = line.find('|', start)) {
    cells.push_back(Trim(line.substr(start, bar - start)));
    start = bar + 1;
  }
  return cells;
}

/// Every row `| `key` | type | unit | default | range | meaning |` of docs/scenario-format.md.
/// (Plain string handling: GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.)
std::map<std::string, DocumentedKey> DocumentedKeys() {
  std::ifstream file(SourcePath("docs/scenario-format.md"));
  std::map<std::string, DocumentedKey> keys;
  int line_number = 0;
  for (std::string line; std::getline(file, line);) {
    ++line_number;
    if (!line.starts_with("| `")) continue;
    const std::vector<std::string> cells = Cells(line);
    if (cells.size() < 6 || cells[0].size() < 3 || cells[0].back() != '`') continue;
    keys[cells[0].substr(1, cells[0].size() - 2)] = {cells[1], cells[2], cells[3], cells[4], line_number};
  }
  return keys;
}

/// The type column of a key: its KeyType's name; for a number-or-word key with more words than
/// "optimal", `number, "optimal" or "least_cost"`.
std::string TypeName(KeyType type);
std::string TypeName(const ScenarioKey& key) {
  const std::vector<std::string_view> words = key.Words();
  if (key.type != KeyType::kOptimalOrNumber || words.size() < 2) return TypeName(key.type);
  std::string name = "number";
  for (std::size_t i = 0; i < words.size(); ++i) {
    name += fmt::format("{}\"{}\"", i + 1 == words.size() ? " or " : ", ", words[i]);
  }
  return name;
}

std::string TypeName(KeyType type) {
  switch (type) {
    case KeyType::kNumber: return "number";
    case KeyType::kInteger: return "integer";
    case KeyType::kBoolean: return "boolean";
    case KeyType::kString: return "string";
    case KeyType::kChoice: return "choice";
    case KeyType::kOptimalOrNumber: return "number or \"optimal\"";
    case KeyType::kVector3: return "array 3";
    case KeyType::kMatrix3: return "array 3x3";
    case KeyType::kNumberOrVector3: return "number or array 3";
  }
  return "";
}

/// "[1e-4, 1e7]" (with an optional ", even" or ", < other" after it) read back as Bounds.
Bounds ParseRange(std::string range) {
  // '"optimal" or [a, b]', '"optimal", "least_cost" or [a, b]': the words before the last " or ".
  if (range.starts_with("\"")) {
    const std::size_t words_end = range.rfind(" or ");
    if (words_end != std::string::npos) range.erase(0, words_end + 4);
  }
  if (range.empty() || (range[0] != '[' && range[0] != '(')) return {};
  const std::size_t comma = range.find(',');
  const std::size_t close = range.find_first_of("])", comma);
  if (comma == std::string::npos || close == std::string::npos) return {};
  return {std::stod(range.substr(1, comma - 1)), std::stod(range.substr(comma + 1, close - comma - 1)), range[0] == '(',
          range[close] == ')'};
}

TEST(ScenarioSchema, TheDocumentListsEveryKeyAsTheSchemaHasIt) {
  const std::map<std::string, DocumentedKey> documented = DocumentedKeys();
  ASSERT_GT(documented.size(), 50u) << "docs/scenario-format.md: no key table found";
  std::set<std::string> schema_keys;
  for (const ScenarioKey& key : ScenarioKeys()) {
    schema_keys.emplace(key.key);
    const auto found = documented.find(std::string(key.key));
    if (found == documented.end()) {
      ADD_FAILURE() << "docs/scenario-format.md has no row for " << key.key;
      continue;
    }
    const DocumentedKey& doc = found->second;
    const std::string where = fmt::format("docs/scenario-format.md:{} ({})", doc.line, key.key);
    EXPECT_EQ(doc.type, TypeName(key)) << where;
    EXPECT_EQ(doc.unit, std::string(key.unit)) << where;
    const std::string expected_default = key.presence == Presence::kRequired ? "required"
                                         : key.default_text.empty()          ? "not given"
                                                                             : std::string(key.default_text);
    EXPECT_EQ(doc.default_text, expected_default) << where;
    if (key.numeric()) {
      const Bounds bounds = ParseRange(doc.range);
      EXPECT_EQ(bounds.low, key.bounds.low) << where << ": range " << doc.range;
      EXPECT_EQ(bounds.high, key.bounds.high) << where << ": range " << doc.range;
      EXPECT_EQ(bounds.low_open, key.bounds.low_open) << where;
      EXPECT_EQ(bounds.high_open, key.bounds.high_open) << where;
    }
  }
  for (const auto& [name, doc] : documented) {
    EXPECT_TRUE(schema_keys.contains(name)) << "docs/scenario-format.md:" << doc.line << " documents " << name
                                            << ", which the loader does not know";
  }
}

/// A value inside the key's range, different from the default scenario's, in the file's unit.
double InsideValue(const ScenarioKey& key, const Scenario& scenario) {
  const std::optional<double> current = key.get(scenario);
  double value = current ? *current / key.si_per_file_unit * 1.25 : 0.5 * (key.bounds.low + key.bounds.high);
  if (key.type == KeyType::kInteger) value = current ? *current + 2.0 : std::round(value);  // thrusters.count stays even
  if (!key.bounds.Contains(value)) value = key.bounds.low;
  return value;
}

// A --set through the loader and the schema's typed setter give the same scenario: every numeric
// key reads back the value set, in SI, bit for bit, and no other key moves.
// (A key only a timeline takes, simulation.hold_trace_day, is set on the shipped timeline example,
// at a day its hold covers.)
TEST(ScenarioSchema, TypedSetEqualsSetOnTheCommandLine) {
  const std::string report_path = SourcePath("scenarios/default.toml");
  const std::string timeline_path = SourcePath("scenarios/examples/timeline.toml");
  const Scenario report_base = LoadScenario(report_path);
  const Scenario timeline_base = LoadScenario(timeline_path);
  for (const ScenarioKey& key : ScenarioKeys()) {
    if (!key.numeric()) continue;
    const bool timeline_key = key.key == "simulation.hold_trace_day";
    const std::string& path = timeline_key ? timeline_path : report_path;
    const Scenario& base = timeline_key ? timeline_base : report_base;
    const double value = timeline_key ? 100.0 : InsideValue(key, base);
    const std::string text = fmt::format("{}={}", key.key, value);
    const Scenario loaded = LoadScenario(path, {text});
    Scenario typed = base;
    key.set(typed, value * key.si_per_file_unit);
    for (const ScenarioKey& other : ScenarioKeys()) {
      if (!other.numeric()) continue;
      EXPECT_EQ(other.get(loaded), other.get(typed)) << "--set " << text << ": " << other.key;
    }
    EXPECT_EQ(loaded.design.firing_time, typed.design.firing_time) << text;
    ASSERT_TRUE(key.get(typed).has_value()) << text;
    EXPECT_EQ(*key.get(typed), value * key.si_per_file_unit) << text;
  }
}

TEST(ScenarioSchema, ValidateScenarioAcceptsWhatTheLoaderReadsAndNamesWhatItWouldRefuse) {
  Scenario scenario = LoadScenario(SourcePath("scenarios/default.toml"));
  EXPECT_EQ(ValidateScenario(scenario), std::nullopt);
  scenario.satellite.inertia_kgm2 = 5e-324;  // issue 8, item 6: a NaN in a success once
  EXPECT_EQ(ValidateScenario(scenario), "key 'satellite.inertia_kgm2' = 5e-324: expected a number in [0.0001, 1e+07]");
  scenario = LoadScenario(SourcePath("scenarios/default.toml"));
  scenario.thrusters.count = 3;
  EXPECT_NE(ValidateScenario(scenario).value_or("").find("'thrusters.count' = 3: expected an even integer"), std::string::npos);
}

TEST(ScenarioSchema, CheckKeyValueNamesKeyValueAndRange) {
  const ScenarioKey* corrections = FindScenarioKey("mission.corrections");
  ASSERT_NE(corrections, nullptr);
  EXPECT_EQ(CheckKeyValue(*corrections, 500.5), "key 'mission.corrections' = 500.5: expected an integer in [1, 1e+06]");
  EXPECT_EQ(CheckKeyValue(*corrections, 500.0), std::nullopt);
  EXPECT_TRUE(CheckKeyValue(*corrections, std::nan("")).has_value());
  EXPECT_EQ(FindScenarioKey("design.thrust"), nullptr);
}

}  // namespace
}  // namespace coldgas

namespace coldgas {
namespace scenario_schema_test {

// The criteria table (models/criteria.hpp) against the loader's key table: every limit key is a
// numeric key the loader reads, in the criterion's unit (issue 26 item 3: optimize named
// "limits.max_correction_time", unit "1", for a key that is mission.max_correction_time_s in s).
TEST(CriteriaTable, EveryLimitKeyIsALoaderKeyInTheCriterionsUnit) {
  std::set<std::string_view> names;
  for (const CriterionSpec& spec : CriterionSpecs()) {
    EXPECT_TRUE(names.insert(spec.name).second) << spec.name;
    EXPECT_EQ(&SpecOf(spec.id), &spec) << spec.name;  // in CriterionId order
    EXPECT_EQ(FindCriterionSpec(spec.name), &spec);
    std::vector<std::string_view> keys = {spec.limit_key};
    if (spec.sense == CriterionSense::kRange) keys.push_back(spec.lower_limit_key);
    EXPECT_EQ(spec.lower_limit_key.empty(), spec.sense != CriterionSense::kRange) << spec.name;
    for (const std::string_view key : keys) {
      const ScenarioKey* row = FindScenarioKey(key);
      ASSERT_NE(row, nullptr) << spec.name << ": " << key;
      EXPECT_TRUE(row->numeric()) << key;
      EXPECT_EQ(row->unit, spec.unit) << key;
      EXPECT_EQ(row->si_per_file_unit, 1.0) << key;  // the limit in the file is the limit inside
    }
  }
  EXPECT_EQ(SpecOf(CriterionId::kMaxCorrectionTime).limit_key, "mission.max_correction_time_s");
}

// Every criterion a sizing evaluates is its table row, and the optional ones are in force exactly
// when their key is given: 5 for the default, 7 with both keys (every row but min_burst_factor,
// which stands in max_diameter_to_thickness's place for a COPV: one more case below).
TEST(CriteriaTable, TheSizingNamesEachCriterionByItsRow) {
  const std::string path = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml";
  EXPECT_EQ(SizeDesign(LoadScenario(path)).criteria.size(), 5u);
  const SizingResult all = SizeDesign(
      LoadScenario(path, {"mission.max_correction_time_s=1", "satellite.max_temperature_K=303"}));
  ASSERT_EQ(all.criteria.size(), CriterionSpecs().size() - 1);
  for (std::size_t i = 0; i < all.criteria.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(all.criteria[i].id), i);
    EXPECT_EQ(all.criteria[i].name, SpecOf(all.criteria[i].id).name);
  }
  const SizingResult copv = SizeDesign(LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/examples/copv_default.toml"));
  ASSERT_EQ(copv.criteria.size(), 5u);
  EXPECT_EQ(copv.criteria[3].id, CriterionId::kMinBurstFactor);
  EXPECT_EQ(copv.criteria[3].name, SpecOf(CriterionId::kMinBurstFactor).name);
}

}  // namespace
}  // namespace coldgas
