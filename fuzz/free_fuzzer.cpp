// libFuzzer harness: any bytes as the `--free KEY=LO:HI` of `coldgas optimize`, one per line, over
// the default scenario (coldgas::ParseFreeKey and coldgas::ScenarioStudy,
// app/optimize_study.hpp), as `coldgas optimize scenarios/default.toml --free ...` reads
// them before any sizing. Accepted or ScenarioError only; an accepted box has finite bounds
// LO < HI inside each key's range, and its middle reads back: the --set text of the middle
// (ScenarioStudy::OverridesAt, the overrides optimize prints to reproduce a point) loads, and gives
// the free keys the middle's values exactly. Seeds: fuzz/corpus/free/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "app/optimize_study.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"

namespace {

const char* const kScenario = COLDGAS_SOURCE_DIR "/scenarios/default.toml";

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "free_fuzzer: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> specs;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) specs.push_back(line);
  try {
    std::vector<coldgas::FreeKey> free;
    for (const std::string& spec : specs) free.push_back(coldgas::ParseFreeKey(spec));
    const coldgas::ScenarioStudy study(kScenario, {}, free, coldgas::OptimizeObjective::kTotalCost);
    std::vector<double> middle;
    for (const coldgas::FreeKey& f : study.free()) {
      const coldgas::ScenarioKey* key = coldgas::FindScenarioKey(f.key);
      if (key == nullptr) Finding("accepted an unknown key " + f.key);
      if (!(std::isfinite(f.low) && std::isfinite(f.high) && f.low < f.high)) Finding("accepted the bounds of " + f.key);
      if (coldgas::CheckKeyValue(*key, f.low) || coldgas::CheckKeyValue(*key, f.high)) {
        Finding("accepted a bound outside the range of " + f.key);
      }
      middle.push_back(0.5 * (f.low + f.high));
    }
    const coldgas::Scenario at_middle = study.ScenarioAt(middle);
    coldgas::Scenario loaded;
    try {
      loaded = coldgas::LoadScenario(kScenario, study.OverridesAt(middle));
    } catch (const coldgas::ScenarioError& error) {
      Finding(std::string("the middle of an accepted box does not load back: ") + error.what());
    }
    for (const coldgas::FreeKey& f : study.free()) {
      const coldgas::ScenarioKey& key = *coldgas::FindScenarioKey(f.key);
      if (key.get(at_middle) != key.get(loaded)) Finding("the middle's --set text changes the value of " + f.key);
    }
  } catch (const coldgas::ScenarioError&) {
  }
  return 0;
}
