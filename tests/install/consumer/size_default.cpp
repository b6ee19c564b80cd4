// Sizes the installed default scenario through the installed coldgas package and prints the
// `coldgas size --json` object, so the test can compare it with the installed command line.
#include <iostream>

#include "models/sizing.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"

int main() {
  const coldgas::Scenario scenario = coldgas::LoadScenario(COLDGAS_SCENARIOS_DIR "/default.toml");
  const coldgas::SizingResult design = coldgas::SizeDesign(scenario);
  std::cout << coldgas::SizingJson(scenario, design).dump(2) << "\n";
  return design.total_cost > 0.0 ? 0 : 1;
}
