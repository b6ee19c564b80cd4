// coldgas size / select: one design's sizing report or JSON, or several designs compared
// (app/size_run.hpp, app/select_run.hpp; their outputs io/sizing_report.hpp, io/select_report.hpp).

#include <iostream>
#include <utility>

#include <spdlog/spdlog.h>

#include "cli/commands.hpp"
#include "app/optimize_study.hpp"
#include "app/select_run.hpp"
#include "app/size_run.hpp"
#include "scenario/scenario.hpp"
#include "io/select_report.hpp"
#include "io/sizing_report.hpp"
#include "io/json_text.hpp"

namespace coldgas {

int RunSize(const ScenarioArgs& args) {
  Scenario scenario = LoadScenario(args.path, args.overrides);
  spdlog::info("sizing {} (Table 4.2 case {})", args.path, SolveCase(scenario.design));
  const SizeOutcome outcome = SizeScenario(std::move(scenario));
  for (const std::string& warning : outcome.warnings) spdlog::warn("{}", warning);
  if (args.json) {
    std::cout << JsonText(SizeJson(outcome), 2) << "\n";
  } else {
    std::cout << SizeReport(outcome);
  }
  return 0;
}

int RunSelect(const std::vector<std::string>& paths, const std::vector<std::string>& overrides, bool json,
              const std::string& objective_name) {
  const SelectOutcome outcome = SelectDesigns(paths, overrides, ParseObjective(objective_name));
  if (json) {
    std::cout << JsonText(SelectJson(outcome), 2) << "\n";
  } else {
    std::cout << SelectReport(outcome);
  }
  return 0;
}

}  // namespace coldgas
