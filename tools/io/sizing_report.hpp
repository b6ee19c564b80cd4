#pragma once
/// The sizing as the outside world sees it: the `coldgas size --json` object of
/// docs/results-format.md, and the readable printout modelled on the report's.

#include <string>

#include <nlohmann/json.hpp>

#include "tools/io/scenario.hpp"
#include "models/sizing.hpp"

namespace coldgas {

/// The size JSON object exactly as results-format.md names its fields (SI, units in the names).
nlohmann::json SizingJson(const Scenario& scenario, const SizingResult& design);

/// The readable report: given data, global values, timings, the station table and the criteria.
std::string SizingReport(const Scenario& scenario, const SizingResult& design);

}  // namespace coldgas
