#pragma once
/// The Monte Carlo file of `coldgas montecarlo -o` (docs/results-format.md, "Monte Carlo file"):
/// /runs/ one row per run (the run index, one dataset per dispersed key named by the full key,
/// the outcomes), /summary/ the statistics of each outcome and the probability that the as-built
/// system supports the mission. Written under a temporary name and renamed, so the file is
/// complete or absent. Throws FileWriteError.

#include <cstdint>
#include <string>
#include <vector>

#include "studies/montecarlo.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas {

/// What the file holds beside the runs: the summary and the nominal run (no dispersion).
struct MonteCarloFileContents {
  const Scenario* scenario = nullptr;
  std::uint64_t seed = 0;
  const std::vector<studies::RunOutcome>* runs = nullptr;
  const studies::MonteCarloSummary* summary = nullptr;
  const studies::RunOutcome* nominal = nullptr;
};

void WriteMonteCarloHdf5(const MonteCarloFileContents& contents, const std::string& path);

}  // namespace coldgas
