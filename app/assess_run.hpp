#pragma once
/// `coldgas assess` as a pipeline the command line and the Python module share (issue 26): load,
/// size, check the interval, replay the sized design under each of the report's departures
/// (studies/assess.hpp). Its JSON object and its table: io/assess_report.hpp.

#include <cstddef>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "studies/assess.hpp"
#include "app/simulate_run.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

struct AssessOutcome {
  Scenario scenario;
  SizingResult design;
  std::vector<BudgetLine> budget;  // a timeline's nominal budget (models/budget.hpp), which each row flies; empty without
  studies::Assessment assessment;
  double wall_time_s = 0.0;  // of the assessment alone
};

/// Throws what the loader, the sizing and the replays throw (ScenarioError, NoSolutionError, NumericalError).
AssessOutcome AssessScenario(const ScenarioSource& source);

/// The rows of the table, for `assess --help`: "the report; gas.model = \"reference\"; ...", from
/// studies::AssessedDepartures(), so the help names every row the command replays.
std::string AssessRowsText();

/// The number of rows the assessment replays (studies::AssessedDepartures()), for `coldgas assess`'s log line.
std::size_t AssessedRowCount();

}  // namespace coldgas
