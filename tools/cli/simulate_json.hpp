#pragma once
/// The `coldgas simulate --json` object (docs/results-format.md), for the command and the Python
/// module (python/coldgas_module.cpp). Built in tools/cli/simulate_command.cpp.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas {

/// The summary of one replay; `events` are those to list (the command keeps the first
/// events_listed_max of them), `output_path` the result file or empty.
nlohmann::json SimulateJson(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result,
                            const std::vector<sim::EventRecord>& events, double wall_time_s, const std::string& output_path);

}  // namespace coldgas
