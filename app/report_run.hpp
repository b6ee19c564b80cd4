#pragma once
/// `coldgas report` as a pipeline the command line and the Python module share (issue 26): load,
/// size, check the interval, replay the as-built system with two corrections' time series, assess,
/// find the optimum of the box (the default box of `coldgas optimize`, or --free's), run the Monte
/// Carlo, and write the page (io/html_report.hpp). It writes no file: the caller does.

#include <cstdint>
#include <string>
#include <vector>

#include "app/simulate_run.hpp"

namespace coldgas {

struct ReportRequest {
  ScenarioSource source;
  long long runs = 200;            // Monte Carlo runs with [[dispersion]] entries; 0: none
  std::uint64_t seed = 1;          // of the Monte Carlo
  int threads = 0;                 // 0: all cores
  bool studies = true;             // false: no assessment, optimum or Monte Carlo
  std::vector<std::string> free;   // the optimum's box, KEY=LO:HI as optimize's --free; empty: its default box
};

/// The page. Throws ScenarioError for bad input (a --free spec or --runs out of range included),
/// NoSolutionError / NumericalError from the sizing and the replay; a study that fails says why in
/// its section instead.
std::string ReportHtml(const ReportRequest& request);

}  // namespace coldgas
