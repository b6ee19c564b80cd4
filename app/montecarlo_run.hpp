#pragma once
/// `coldgas montecarlo --runs N` as a pipeline the command line and the Python module share
/// (issue 25): load the scenario, refuse a normal dispersion without a mean up front, size the
/// nominal design (a timeline's budget too, which every run flies), fly the nominal run (its
/// failure is the study's), then every run of studies/montecarlo.hpp a batch at a time into the
/// summary (studies::SummaryTally: 28 bytes a run stay) and into the consumer the caller hands in
/// (the Monte Carlo file, Python's run table). It prints nothing and writes no file.
///
/// The runs are flown in this process, unless the caller hands in a split over processes
/// (MonteCarloSplit: the command line under mpirun, cli/montecarlo_command.cpp, which alone knows
/// MPI); a run's numbers come from (seed, run) alone, so the split changes nothing.
/// The outcome's JSON object: io/montecarlo_json.hpp; its readable report: io/montecarlo_report.hpp.
/// The runs' outcomes and the summary are studies/montecarlo.hpp's types, which the front ends
/// take from here as data (studies::RunOutcome, studies::MonteCarloSummary).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "models/budget.hpp"
#include "models/sizing.hpp"
#include "studies/montecarlo.hpp"
#include "app/simulate_run.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// Takes a batch of runs, in run order (at most studies::kBatchRuns runs a process at once).
using RunBatchConsumer = std::function<void(const std::vector<studies::RunOutcome>& batch)>;

struct MonteCarloRequest {
  ScenarioSource source;
  std::size_t runs = 0;    // at least 1 (the front ends check kRunsArgument, app/arguments.hpp)
  std::uint64_t seed = 1;
  int threads = 0;         // 0: all cores
  /// Called on the calling thread while the runs fly, with the runs done of all (a progress bar;
  /// Python's ^C check, whose throw stops the runs). Empty: none.
  std::function<void(std::size_t done, std::size_t total)> progress = {};
  /// Called once the scenario is read and its dispersions checked, before the sizing (the command
  /// line logs what it is about to do). Empty: none.
  std::function<void(const Scenario& scenario)> on_loaded = {};
  /// Called on the process that summarises once the nominal run has flown, before the first run:
  /// what every batch of runs is handed to before the summary takes it (the Monte Carlo file is
  /// made here, so a study whose nominal run fails leaves none). Empty, or returning empty: none.
  std::function<RunBatchConsumer(const Scenario& scenario)> consumer_for = {};
};

/// What every run flies, as a split over processes is handed it.
struct MonteCarloStudy {
  const Scenario& scenario;
  const SizingResult& design;          // the nominal sizing, flown as built
  studies::MonteCarloOptions options;  // seed, threads, a timeline's budget, the request's progress
  std::size_t runs = 0;
};

/// Runs [first, first + count) of `study` in parallel, in run order (studies::RunRange);
/// `progress` (empty: none) in place of the study's, with the runs done of these `count`.
std::vector<studies::RunOutcome> FlyMonteCarloRuns(const MonteCarloStudy& study, std::size_t first, std::size_t count,
                                                   const std::function<void(std::size_t, std::size_t)>& progress);

/// How the runs are flown. The default: every run in this process, a batch at a time
/// (studies::RunInBatches).
struct MonteCarloSplit {
  int processes = 1;      // the processes the runs are split over (the report's and the JSON's count)
  bool summarizes = true; // this process receives every run and summarises them (rank 0); the others fly theirs
  /// The runs of `runs` this process flies itself (its threads are ThreadsFor them). Empty: all.
  std::function<std::size_t(std::size_t runs)> own_runs = {};
  /// Flies every run of `study`, handing each batch in run order to `consume` on the process that
  /// summarises; false when the study was abandoned (another process failed and this one did not:
  /// it ends silently). Empty: the default.
  std::function<bool(const MonteCarloStudy& study, const RunBatchConsumer& consume)> run_all = {};
};

struct MonteCarloOutcome {
  Scenario scenario;               // as loaded (no dispersion set)
  SizingResult design;             // the nominal sizing every run flies as built
  std::vector<BudgetLine> budget;  // a timeline ([[maneuver]]): the nominal sizing's budget; empty without
  studies::RunOutcome nominal;     // the nominal run: the scenario as given, no dispersion drawn
  std::uint64_t seed = 1;
  std::size_t runs = 0;
  /// The summary of every run, on the process that summarises; empty on the others and when abandoned.
  std::optional<studies::MonteCarloSummary> summary;
  bool abandoned = false;          // MonteCarloSplit::run_all said so
  double wall_time_s = 0.0;        // of the runs (not the sizing nor the nominal run)
  int processes = 1;               // MonteCarloSplit::processes
  int threads = 1;                 // this process's threads (studies::ThreadsFor its runs)
};

/// Throws what the loader, the sizing and the nominal run throw (ScenarioError, NoSolutionError,
/// NumericalError), what a run's draw throws (ScenarioError) and what the callbacks throw.
MonteCarloOutcome MonteCarloScenario(const MonteCarloRequest& request, const MonteCarloSplit& split = {});

}  // namespace coldgas
