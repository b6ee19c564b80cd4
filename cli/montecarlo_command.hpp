#pragma once
/// coldgas montecarlo: the as-built system under the scenario's [[dispersion]] entries
/// (app/montecarlo_run.hpp), its report or JSON summary (io/montecarlo_report.hpp,
/// io/montecarlo_json.hpp) and its file (io/montecarlo_file.hpp).
/// Built with MPI (COLDGAS_HAVE_MPI) and launched by mpirun, the runs are split over the
/// processes a batch at a time (studies::kBatchRuns runs a process, threads within each); rank 0
/// gathers each batch raw (bit for bit) and streams it into the file and the summary: the file is
/// the one a single process writes.

#include <cstdint>
#include <optional>
#include <string>

#include "app/arguments.hpp"
#include "cli/commands.hpp"

namespace coldgas {

struct MonteCarloArgs {
  ScenarioArgs scenario;
  long long runs = 0;        // --runs N, at least 1 (0: not given)
  long long run = -1;        // --run I: replay run I alone as simulate does (then no --runs); -1: not given
  std::uint64_t seed = 1;    // --seed S
  std::string output_path;   // -o MC.h5; empty: none
  int threads = 0;           // 0: all cores
  bool progress = true;      // a progress bar where stderr is a terminal
};

/// The most runs one command takes (kRunsArgument): 28 bytes a run stay in memory, 2.8 GB then.
inline constexpr long long kMaxMonteCarloRuns = static_cast<long long>(kRunsArgument.max);

int RunMonteCarlo(const MonteCarloArgs& args);

}  // namespace coldgas
