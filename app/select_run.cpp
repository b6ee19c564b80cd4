#include "app/select_run.hpp"

#include <algorithm>
#include <utility>

#include "models/errors.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {

SelectOutcome SelectDesigns(const std::vector<std::string>& paths, const std::vector<std::string>& overrides,
                            OptimizeObjective objective) {
  SelectOutcome outcome;
  outcome.objective = objective;
  for (const std::string& path : paths) {
    SelectRow row{path, LoadScenario(path, overrides), std::nullopt, "", 0};
    RequireNoTimeline(row.scenario, "coldgas select");
    try {
      row.design = SizeDesign(row.scenario);
    } catch (const NoSolutionError& e) {
      row.error = e.what();
    }
    outcome.rows.push_back(std::move(row));
  }
  std::vector<SelectRow*> passing;
  for (SelectRow& row : outcome.rows) {
    if (row.design && row.design->passes_all()) passing.push_back(&row);
  }
  std::stable_sort(passing.begin(), passing.end(), [&](const SelectRow* a, const SelectRow* b) {
    return ObjectiveOf(objective, *a->design) < ObjectiveOf(objective, *b->design);
  });
  for (std::size_t i = 0; i < passing.size(); ++i) passing[i]->rank = static_cast<int>(i) + 1;
  const auto index_of = [&](const SelectRow* row) { return static_cast<std::size_t>(row - outcome.rows.data()); };
  if (!passing.empty()) outcome.best = index_of(passing.front());
  const SelectRow* cheapest = nullptr;
  for (const SelectRow* row : passing) {
    if (!cheapest || row->design->total_cost < cheapest->design->total_cost) cheapest = row;
  }
  if (cheapest) outcome.cheapest = index_of(cheapest);
  return outcome;
}

}  // namespace coldgas
