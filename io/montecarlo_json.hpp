#pragma once
/// The `coldgas montecarlo --json` summary (docs/results-format.md, "montecarlo --json"): the
/// command (cli/montecarlo_command.cpp) and the Python module's montecarlo build it here, of the
/// outcome of app/montecarlo_run.hpp.

#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "app/montecarlo_run.hpp"
#include "studies/montecarlo.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// The JSON summary (--json; docs/results-format.md, "montecarlo --json").
nlohmann::json MonteCarloJson(const Scenario& scenario, const studies::MonteCarloSummary& summary,
                              const studies::RunOutcome& nominal, std::uint64_t seed, std::size_t runs,
                              const std::string& output_path, double wall_time_s, int processes, int threads,
                              double residual_gas_mass_kg);  // the design's m_f (a timeline's JSON `timeline`)

/// The same of an outcome with its summary (the process that summarised); `output_path`: the
/// Monte Carlo file written (empty: none).
nlohmann::json MonteCarloJson(const MonteCarloOutcome& outcome, const std::string& output_path);

}  // namespace coldgas
