#pragma once
/// The subcommands of the coldgas command line. Each returns the process exit status and lets
/// the three kinds of error through (ScenarioError, NoSolutionError, NumericalError); main()
/// turns them into messages and exit codes 2, 3 and 4 (docs/results-format.md).

#include <optional>
#include <string>
#include <vector>

#include "app/simulate_run.hpp"

namespace coldgas {

struct ScenarioArgs {
  std::string path;                    // the scenario file
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order
  bool json = false;                   // one JSON object on stdout instead of the readable report
  bool progress = true;                // simulate, blowdown: a progress bar where stderr is a terminal
};

int RunSize(const ScenarioArgs& args);                                     // tools/size_command.cpp
int RunSelect(const std::vector<std::string>& paths, const std::vector<std::string>& overrides, bool json,
              const std::string& objective = "total_cost");                 // tools/size_command.cpp
/// `run`: `coldgas montecarlo --seed S --run I`, the simulate of that run (app/simulate_run.hpp).
int RunSimulate(const ScenarioArgs& args, const std::string& output_path,
                const std::optional<MonteCarloRun>& run = std::nullopt);  // tools/simulate_command.cpp
int RunAssess(const ScenarioArgs& args);                                   // cli/assess_command.cpp

struct SweepArgs {
  ScenarioArgs scenario;
  std::vector<std::string> vary;       // KEY=LO:HI:N, one or two
  std::string output_path;             // .h5 or .csv; empty: none
  int threads = 0;                     // 0: all cores
  bool progress = true;                // a progress bar where stderr is a terminal
  std::string objective = "total_cost";  // --objective: what ranks the feasible points
};
int RunSweep(const SweepArgs& args);                                       // tools/sweep_command.cpp

}  // namespace coldgas
