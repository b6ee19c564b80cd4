#pragma once
/// coldgas blowdown SCENARIO [-o FILE.h5] [--json] [--calibrate MEASURED.csv]: a vessel of gas
/// discharging through an orifice (docs/scenario-format.md "[blowdown]", docs/results-format.md
/// "The blowdown file"); with --calibrate, the discharge coefficient that fits a measured pressure
/// series first (golden section, deterministic), then the run with it.

#include <string>

#include "app/blowdown_run.hpp"
#include "cli/commands.hpp"

namespace coldgas {

struct BlowdownArgs {
  ScenarioArgs scenario;          // the scenario, --set overrides, --json
  std::string output_path;        // empty: no file
  std::string calibrate_path;     // empty: no calibration
};

int RunBlowdownCommand(const BlowdownArgs& args);

}  // namespace coldgas
