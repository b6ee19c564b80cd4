// The Monte Carlo pipeline of every front end (app/montecarlo_run.hpp).
#include "app/montecarlo_run.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "studies/parallel_map.hpp"

namespace coldgas {

std::vector<studies::RunOutcome> FlyMonteCarloRuns(const MonteCarloStudy& study, std::size_t first, std::size_t count,
                                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  studies::MonteCarloOptions options = study.options;
  options.progress = progress;
  return studies::RunRange(study.scenario, study.design, options, first, count);
}

MonteCarloOutcome MonteCarloScenario(const MonteCarloRequest& request, const MonteCarloSplit& split) {
  MonteCarloOutcome outcome;
  outcome.scenario = LoadScenarioFrom(request.source);
  const Scenario& scenario = outcome.scenario;
  for (const DispersionSpec& spec : scenario.dispersions) {
    if (spec.distribution == Distribution::kNormal) (void)studies::DispersionMean(scenario, spec);  // refused up front
  }
  if (request.on_loaded) request.on_loaded(scenario);
  // The nominal sizing (a timeline's: its budget too) and its checks, bad input found before any run.
  ReplayDesign sized = SizeForReplay(scenario);
  outcome.design = std::move(sized.design);
  outcome.budget = std::move(sized.budget);
  const std::vector<BudgetLine>* budget = outcome.budget.empty() ? nullptr : &outcome.budget;
  // The nominal run: the scenario as given, no dispersion drawn; its failure is the study's.
  outcome.nominal = studies::RunNominal(scenario, outcome.design, budget);
  outcome.seed = request.seed;
  outcome.runs = request.runs;
  outcome.processes = split.processes;

  MonteCarloStudy study{scenario, outcome.design, {}, request.runs};
  study.options.timeline_budget = budget;
  study.options.seed = request.seed;
  study.options.threads = request.threads;
  study.options.progress = request.progress;
  outcome.threads = studies::ThreadsFor(std::max<std::size_t>(split.own_runs ? split.own_runs(request.runs) : request.runs, 1), request.threads);
  // The process that summarises streams the runs into the consumer and the summary as they come
  // (memory flat in the runs but for the summary's 28 bytes a run, studies::SummaryTally).
  RunBatchConsumer consumer;
  std::optional<studies::SummaryTally> tally;
  if (split.summarizes) {
    if (request.consumer_for) consumer = request.consumer_for(scenario);
    tally.emplace(scenario, request.runs);
  }
  const RunBatchConsumer consume = [&](const std::vector<studies::RunOutcome>& batch) {
    if (consumer) consumer(batch);
    if (tally) {
      for (const studies::RunOutcome& run : batch) tally->Add(run);
    }
  };
  const auto start = std::chrono::steady_clock::now();
  if (split.run_all) {
    if (!split.run_all(study, consume)) {
      outcome.abandoned = true;
      return outcome;
    }
  } else {
    studies::RunInBatches(scenario, outcome.design, study.options, 0, request.runs,
                          [&consume](std::vector<studies::RunOutcome>& batch) { consume(batch); });
  }
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (tally) outcome.summary = tally->Finish();
  return outcome;
}

}  // namespace coldgas
