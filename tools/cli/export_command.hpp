#pragma once
/// coldgas export gmat|basilisk SCENARIO [-o FILE]: the sized design as another tool's thruster
/// model, with polynomials fitted to coldgas's thrust and Isp (docs/results-format.md, "Exports").

#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "tools/cli/commands.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas {

struct ExportArgs {
  std::string target;       // "gmat" or "basilisk"
  ScenarioArgs scenario;    // the scenario and its --set overrides (json unused)
  std::string output_path;  // empty: standard output
};

int RunExport(const ExportArgs& args);

/// The GMAT script fragment and the Basilisk JSON text of a scenario, as RunExport writes them.
std::string GmatExport(const std::string& scenario_path, const std::vector<std::string>& overrides);
std::string BasiliskExport(const std::string& scenario_path, const std::vector<std::string>& overrides);

/// One nozzle of the sized design fed from the tank at (p, T) as the replay feeds it (models/feed.hpp):
/// regulated at p >= p_f, from the tank below, nothing once the thrust would vanish. Isp = F/(mdot g0).
struct JetPerformance {
  double thrust_N = 0.0;
  double mass_flow_kg_per_s = 0.0;
  double isp_s = 0.0;  // 0 where no gas flows
};
JetPerformance JetPerformanceAt(const Scenario& scenario, const SizingResult& design, double tank_pressure_Pa,
                                double temperature_K);

}  // namespace coldgas
