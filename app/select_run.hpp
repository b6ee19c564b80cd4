#pragma once
/// `coldgas select` as a job (issue 25): load each scenario (no [[maneuver]] timeline), size it,
/// rank the designs passing every criterion in force by the objective, and name the best and the
/// cheapest of them. Its JSON object and its table: io/select_report.hpp.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "app/optimize_study.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// One scenario of the selection and its sizing.
struct SelectRow {
  std::string path;                    // the scenario file as given
  Scenario scenario;                   // as loaded, with the overrides
  std::optional<SizingResult> design;  // empty: the model has no solution (error says why)
  std::string error;                   // the model's reason (NoSolutionError) where it has no solution
  int rank = 0;                        // among the passing designs by the objective, from 1; 0: not passing
};

struct SelectOutcome {
  OptimizeObjective objective = OptimizeObjective::kTotalCost;
  std::vector<SelectRow> rows;            // in the order of the paths
  std::optional<std::size_t> best;        // the row ranked first; empty when none passes
  std::optional<std::size_t> cheapest;    // the passing row of least total cost (the first of equals)
};

/// Load (LoadScenario with the overrides), refuse a timeline (RequireNoTimeline: ScenarioError),
/// size (SizeDesign; NoSolutionError kept as the row's error), one path after the other; then rank
/// the passing designs by ObjectiveOf (the first of equals ranks first).
SelectOutcome SelectDesigns(const std::vector<std::string>& paths, const std::vector<std::string>& overrides,
                            OptimizeObjective objective);

}  // namespace coldgas
