#pragma once
/// The Monte Carlo file of `coldgas montecarlo -o` (docs/results-format.md, "Monte Carlo file"):
/// /runs/ one row per run (the run index, one dataset per dispersed key named by the full key,
/// the outcomes), /summary/ the statistics of each outcome and the probability that the as-built
/// system supports the mission. Written under a temporary name and renamed, so the file is
/// complete or absent. Throws FileWriteError.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "studies/montecarlo.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// The file written as the runs come (`coldgas montecarlo -o`): the constructor creates the
/// temporary, the root attributes and every /runs/ dataset at its full size (--runs is known);
/// Append writes the next runs in place, so nothing of a run stays in memory; Commit writes
/// /summary/ and renames the file into place. The bytes are those WriteMonteCarloHdf5 writes of the
/// same runs all at once: the datasets are made in the same order, each one's storage allocated
/// (by writing its first element) before its attributes, as a whole write allocates it. A
/// writer destroyed before Commit leaves no file. Throws FileWriteError naming the file.
class MonteCarloFileWriter {
 public:
  MonteCarloFileWriter(const std::string& path, const Scenario& scenario, std::uint64_t seed, std::size_t runs);
  ~MonteCarloFileWriter();
  MonteCarloFileWriter(const MonteCarloFileWriter&) = delete;
  MonteCarloFileWriter& operator=(const MonteCarloFileWriter&) = delete;
  /// The next runs, in run order.
  void Append(const std::vector<studies::RunOutcome>& runs);
  /// After every run: /summary/ (with the nominal run's, when given), then the file is closed and renamed.
  void Commit(const studies::MonteCarloSummary& summary, const studies::RunOutcome* nominal);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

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
