#pragma once
/// The summary of a sweep (`coldgas sweep --json`): what was varied, the counts, the cheapest
/// feasible point with its size JSON.

#include <string>

#include <nlohmann/json.hpp>

#include "studies/sweep.hpp"

namespace coldgas {

nlohmann::json SweepSummaryJson(const Sweep& sweep, const std::string& output_path);

}  // namespace coldgas
