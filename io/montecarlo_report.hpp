#pragma once
/// The readable report `coldgas montecarlo` prints of a Monte Carlo (app/montecarlo_run.hpp
/// MonteCarloScenario): the dispersions, each outcome's statistics beside the nominal run, what
/// the outcomes measure, the probability that the as-built system supports the mission, and the
/// runs' wall time. Its JSON object: io/montecarlo_json.hpp.

#include <string>

#include "app/montecarlo_run.hpp"

namespace coldgas {

/// The report of an outcome with its summary (the process that summarised); `output_path`: the
/// Monte Carlo file written (empty: none).
std::string MonteCarloReport(const MonteCarloOutcome& outcome, const std::string& output_path);

}  // namespace coldgas
