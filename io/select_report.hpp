#pragma once
/// `coldgas select`'s outputs (app/select_run.hpp): the JSON object of docs/results-format.md and
/// the comparison table modelled on the report's Table 5.1.

#include <string>

#include <nlohmann/json.hpp>

#include "app/select_run.hpp"

namespace coldgas {

/// `coldgas select --json`: designs (one object each, in the paths' order), cheapest_passing,
/// objective, best_passing.
nlohmann::json SelectJson(const SelectOutcome& outcome);

/// `coldgas select`'s printout: the table, the best passing design, and why each failing one fails.
std::string SelectReport(const SelectOutcome& outcome);

}  // namespace coldgas
