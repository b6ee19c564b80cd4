#pragma once
/// coldgas optimize: the cheapest design of a box of scenario keys that passes the five design
/// criteria. The study, its report and its JSON are app/optimize_study.hpp (shared with
/// `coldgas report` and the Python module); this is the command.

#include <string>
#include <vector>

#include "app/optimize_study.hpp"
#include "cli/commands.hpp"

namespace coldgas {

struct OptimizeArgs {
  ScenarioArgs scenario;
  std::vector<std::string> free;       // KEY=LO:HI, repeatable; empty: DefaultFreeKeys
  std::string objective = "total_cost";
  int threads = 0;                     // 0: all cores
  int grid_points = 0;                 // per axis; 0: by dimension
  int starts = 4;
};

/// The command: optimise (app/optimize_run.hpp), then print the report or the JSON. No
/// passing design in the box is a NoSolutionError naming the least violated point and criterion (exit 3).
int RunOptimize(const OptimizeArgs& args);

}  // namespace coldgas
