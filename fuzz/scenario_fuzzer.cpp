// libFuzzer harness: any bytes as the text of a scenario file, through the loader as
// `coldgas size FILE` reads it (coldgas::ParseScenario, scenario/scenario.hpp). The loader may
// only accept the text or throw ScenarioError (exit 2); anything else -- another exception, a
// crash, a leak, a sanitizer report -- is a finding. Seeds: scenarios/ (fuzz/run.sh).
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    coldgas::ParseScenario(text, "fuzz.toml");
  } catch (const coldgas::ScenarioError&) {
  }
  return 0;
}
