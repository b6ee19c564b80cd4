#pragma once
/// coldgas report: the design report of one scenario as one self-contained HTML file
/// (io/html_report.hpp writes the page; this computes what it shows).

#include <cstdint>
#include <string>
#include <vector>

#include "app/report_run.hpp"
#include "cli/commands.hpp"

namespace coldgas {

struct ReportArgs {
  ScenarioArgs scenario;     // json unused
  std::string output_path;   // -o REPORT.html; empty: DefaultReportPath(scenario)
  long long runs = 200;      // --runs: Monte Carlo runs when the scenario has [[dispersion]] entries; 0: none
  std::uint64_t seed = 1;    // --seed of the Monte Carlo
  int threads = 0;           // 0: all cores
  bool studies = true;       // false (--no-studies): no assessment, optimum or Monte Carlo
  std::vector<std::string> free;  // --free KEY=LO:HI, the optimum's box as optimize's; empty: its default box
};

/// Without -o: NAME_report.html in the current directory, NAME the scenario file's name without
/// its extension (scenarios/default.toml -> default_report.html).
std::string DefaultReportPath(const std::string& scenario_path);

int RunReport(const ReportArgs& args);

}  // namespace coldgas
