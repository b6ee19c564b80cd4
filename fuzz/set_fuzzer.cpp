// libFuzzer harness: any bytes as `--set KEY=VALUE` overrides (one per line) of the default
// scenario, as `coldgas size scenarios/default.toml --set ...` applies them
// (coldgas::ParseScenario with overrides, scenario/scenario.hpp). Accepted or ScenarioError only;
// and what was accepted reads back: Scenario::text, the TOML with the --set values written in (the
// root attribute scenario_text of the result files), is a valid scenario too. Seeds: fuzz/corpus/set/.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace {

const std::string& DefaultScenarioText() {
  static const std::string text = [] {
    std::ifstream file(COLDGAS_SOURCE_DIR "/scenarios/default.toml", std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(file), {});
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  coldgas::Scenario scenario;
  try {
    scenario = coldgas::ParseScenario(DefaultScenarioText(), "default.toml", overrides);
  } catch (const coldgas::ScenarioError&) {
    return 0;
  }
  try {
    coldgas::ParseScenario(scenario.text, "default.toml");
  } catch (const coldgas::ScenarioError& error) {
    std::fprintf(stderr, "accepted overrides, but their scenario text is refused: %s\n", error.what());
    std::abort();
  }
  return 0;
}
