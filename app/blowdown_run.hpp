#pragma once
/// A blowdown of a [blowdown] scenario (docs/scenario-format.md "[blowdown]"): with a measured
/// pressure series, the discharge coefficient fitted to it first (golden section, deterministic),
/// then the run with it; and its JSON (docs/results-format.md, "blowdown --json"). The command
/// (cli/blowdown_command.cpp) and the Python module's blowdown both call it.

#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/blowdown.hpp"
#include "io/blowdown_file.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// A display of a long job's progress, as the caller makes it: `update(done, total)` as it goes,
/// `finish()` once at the end.
struct Progress {
  std::function<void(double done, double total)> update;
  std::function<void()> finish;
};
/// Makes the display of one stage: its label ("blowdown"), the unit of the counts ("s") and
/// their decimals.
using ProgressFor = std::function<Progress(std::string label, std::string unit, int decimals)>;

/// A blowdown of a loaded [blowdown] scenario: with a measured pressure series (calibrate_path,
/// columns time_s,pressure_Pa), the discharge coefficient fitted to it first, then the run with it.
/// The command and the Python module (coldgas.blowdown) both run it.
struct BlowdownRun {
  BlowdownParams params;
  sim::BlowdownResult result;
  std::optional<BlowdownCalibrationRecord> calibration;
};
/// With `progress_for`, the calibration's runs and the run's time are shown on what it makes (the
/// command's progress bars on a terminal); without, nothing is shown.
BlowdownRun RunScenarioBlowdown(const Scenario& scenario, const std::string& calibrate_path,
                                const ProgressFor& progress_for = nullptr);
/// The `coldgas blowdown --json` object (docs/results-format.md); output_path "" for no file.
nlohmann::json BlowdownJson(const Scenario& scenario, const BlowdownRun& run, const std::string& output_path);

/// The words of the [blowdown] choices, as the JSON and the command's report name them.
const char* BlowdownIntegratorName(BlowdownIntegrator integrator);  // "arkode-erk", "cvode-bdf", "arkode-imex"
const char* VesselName(VesselShape shape);                          // "sized-sphere", "sphere", "cylinder"

}  // namespace coldgas
