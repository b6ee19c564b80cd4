#pragma once
/// coldgas export gmat|basilisk SCENARIO [-o FILE] [--format json|python]: the sized design as
/// another tool's thruster model (docs/results-format.md, "Exports"), made by app/exports.hpp.

#include <string>

#include "app/exports.hpp"
#include "cli/commands.hpp"

namespace coldgas {

struct ExportArgs {
  std::string target;       // "gmat" or "basilisk"
  ScenarioArgs scenario;    // the scenario and its --set overrides (json unused)
  std::string output_path;  // empty: standard output
  std::string format;       // basilisk: "json" or "python"; empty: python for -o *.py, else json
};

int RunExport(const ExportArgs& args);

}  // namespace coldgas
