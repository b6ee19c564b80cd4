#pragma once
/// The summary of a sweep (`coldgas sweep --json`): what was varied, the counts, the cheapest
/// feasible point with its size JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "studies/sweep.hpp"
#include "tools/cli/optimize_command.hpp"

namespace coldgas {

/// `cheapest_feasible` is always by total_cost; `best_feasible` by `objective` (--objective).
nlohmann::json SweepSummaryJson(const Sweep& sweep, const std::string& output_path,
                                OptimizeObjective objective = OptimizeObjective::kTotalCost);

}  // namespace coldgas
