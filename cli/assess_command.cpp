// coldgas assess: what each of the report's assumptions costs, printed (app/assess_run.hpp
// computes it).
#include <iostream>

#include <spdlog/spdlog.h>

#include "app/assess_run.hpp"
#include "io/assess_report.hpp"
#include "cli/commands.hpp"
#include "io/json_text.hpp"

namespace coldgas {

int RunAssess(const ScenarioArgs& args) {
  spdlog::info("assessing {}: {} physics", args.path, AssessedRowCount());
  const AssessOutcome outcome = AssessScenario({args.path, std::nullopt, args.overrides});
  if (args.json) {
    std::cout << JsonText(AssessJson(outcome), 2) << "\n";
  } else {
    std::cout << AssessReport(outcome);
  }
  return 0;
}

}  // namespace coldgas
