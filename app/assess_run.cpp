// coldgas assess as a pipeline (app/assess_run.hpp): what each of the report's assumptions
// costs (studies/assess.hpp), one row per physics, the report's sizing replayed under it.
#include "app/assess_run.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "models/budget.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {

AssessOutcome AssessScenario(const ScenarioSource& source) {
  AssessOutcome outcome;
  outcome.scenario = LoadScenarioFrom(source);
  // The nominal sizing (a timeline's: its budget too, which every row flies), checked as `simulate` checks it.
  ReplayDesign sized = SizeForReplay(outcome.scenario);
  outcome.design = std::move(sized.design);
  outcome.budget = std::move(sized.budget);
  const auto start = std::chrono::steady_clock::now();
  outcome.assessment =
      studies::Assess(outcome.scenario, outcome.design, outcome.budget.empty() ? nullptr : &outcome.budget);
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

std::size_t AssessedRowCount() { return studies::AssessedDepartures().size(); }

std::string AssessRowsText() {
  std::string rows;
  for (const studies::Departure& departure : studies::AssessedDepartures()) {
    const std::string row = *departure.keys == '\0' ? std::string(departure.name)
                            : std::string(departure.name) == "all together"
                                ? std::string("all together (every departure above)")
                                : fmt::format("{} ({})", departure.name, departure.keys);
    rows += (rows.empty() ? "" : "; ") + row;
  }
  return rows;
}

}  // namespace coldgas
