// coldgas montecarlo: the as-built system under dispersions (cli/montecarlo_command.hpp).
#include "cli/montecarlo_command.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <iostream>
#include <type_traits>
#include <vector>

#include "app/arguments.hpp"
#include "app/montecarlo_run.hpp"
#include "app/simulate_run.hpp"
#include "cli/processes.hpp"
#include "io/json_text.hpp"
#include "io/montecarlo_file.hpp"
#include "io/montecarlo_json.hpp"
#include "io/montecarlo_report.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace {

using Clock = std::chrono::steady_clock;

/// A progress bar on stderr, drawn once the runs have taken a second, and closed at the end. Its
/// clock starts at its first call, the runs' first tick (made before the job sizes the design and
/// flies the nominal run, it must not count them).
std::function<void(std::size_t, std::size_t)> MonteCarloProgressBar(int processes) {
  return [start = std::optional<Clock::time_point>(), processes, drawn = false](std::size_t done,
                                                                                std::size_t total) mutable {
    if (!start) start = Clock::now();
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - *start).count();
    if (elapsed_s > 1.0 || (drawn && done == total)) {
      constexpr int kWidth = 40;
      const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
      std::cerr << fmt::format("\rmontecarlo [{}{}] {}/{} runs{}, {:.1f} s", std::string(filled, '#'),
                               std::string(kWidth - filled, '.'), done, total,
                               processes > 1 ? " of rank 0" : "", elapsed_s)
                << std::flush;
      drawn = true;
    }
    if (drawn && done == total) std::cerr << '\n';
  };
}

/// Every field of a run that travels between ranks, after its dispersed values, in one order:
/// Pack and Unpack both walk it, so they cannot disagree (each is a double or an int or enum a
/// double holds exactly; `error` stays on its rank).
template <typename Run, typename Visit>
void ForEachSentField(Run& run, Visit&& visit) {
  visit(run.redraws);
  visit(run.corrections_supported);
  visit(run.residual_gas_kg);
  visit(run.end_pressure_Pa);
  visit(run.max_correction_error_deg);
  visit(run.dropout_correction);
  visit(run.termination);
  visit(run.max_supported_correction_error_deg);
  visit(run.failed_entry);
  visit(run.end_gas_kg);
  visit(run.slew_gas_kg);
  visit(run.hold_gas_kg);
  visit(run.detumble_gas_kg);
}

std::size_t SentFieldCount() {
  studies::RunOutcome run;
  std::size_t count = 0;
  ForEachSentField(run, [&](auto&) { ++count; });
  return count;
}

void Pack(const studies::RunOutcome& run, std::vector<double>& out) {
  out.insert(out.end(), run.values.begin(), run.values.end());
  ForEachSentField(run, [&](const auto& field) { out.push_back(static_cast<double>(field)); });
}

studies::RunOutcome Unpack(const double* in, std::size_t values) {
  studies::RunOutcome run;
  run.values.assign(in, in + values);
  in += values;
  ForEachSentField(run, [&](auto& field) {
    using Field = std::remove_reference_t<decltype(field)>;
    if constexpr (std::is_enum_v<Field>) {
      field = static_cast<Field>(static_cast<int>(*in++));
    } else {
      field = static_cast<Field>(*in++);
    }
  });
  return run;
}

/// Rank 0 receives every rank's part of a batch of `runs` runs, in rank order (so in run order);
/// the others get nothing.
std::vector<studies::RunOutcome> Gather(const std::vector<studies::RunOutcome>& mine, std::size_t values,
                                        std::size_t runs, const Processes& processes) {
  const std::size_t width = values + SentFieldCount();
  std::vector<double> send;
  send.reserve(mine.size() * width);
  for (const auto& run : mine) Pack(run, send);
  std::vector<std::size_t> counts;
  for (int r = 0; r < processes.size; ++r) {
    counts.push_back((BlockStart(runs, r + 1, processes.size) - BlockStart(runs, r, processes.size)) * width);
  }
  const std::vector<double> received = GatherDoubles(send, counts, processes);
  std::vector<studies::RunOutcome> all;
  if (processes.rank != 0) return all;
  all.reserve(runs);
  for (std::size_t i = 0; i < runs; ++i) all.push_back(Unpack(received.data() + i * width, values));
  return all;
}

/// Every run of `study` over several processes (MonteCarloSplit::run_all), a batch at a time,
/// each batch handed in run order to `consume` on rank 0: each batch of studies::kBatchRuns runs a
/// process is split over the processes as evenly as it goes, and gathered on rank 0 before the
/// next; a run's numbers come from (seed, run) alone, so the split changes nothing (one process
/// flies the runs in app/montecarlo_run.cpp). A rank whose part fails (a dispersion that cannot be
/// drawn in its key's range) must not leave the others waiting in the gather: every rank learns
/// whether any failed first. The failing rank rethrows its error; the others return false (exit
/// status 2, silently).
bool RunOverProcesses(const MonteCarloStudy& study, const Processes& processes, const RunBatchConsumer& consume) {
  const std::size_t runs = study.runs;
  const auto& progress = study.options.progress;
  const std::size_t batch_runs = studies::kBatchRuns * static_cast<std::size_t>(processes.size);
  const auto rank0_share = [&](std::size_t n) {  // rank 0's part of the first n runs
    return n / batch_runs * studies::kBatchRuns + BlockStart(n % batch_runs, 1, processes.size);
  };
  for (std::size_t start = 0; start < runs; start += batch_runs) {
    const std::size_t size = std::min(batch_runs, runs - start);
    const std::size_t first = start + BlockStart(size, processes.rank, processes.size);
    const std::size_t count = start + BlockStart(size, processes.rank + 1, processes.size) - first;
    std::function<void(std::size_t, std::size_t)> mine;
    if (progress) {  // rank 0's own runs, of its share of all
      const std::size_t before = rank0_share(start), total = rank0_share(runs);
      mine = [&progress, before, total](std::size_t done, std::size_t) { progress(before + done, total); };
    }
    std::vector<studies::RunOutcome> outcomes;
    std::exception_ptr failure;
    try {
      outcomes = FlyMonteCarloRuns(study, first, count, mine);
    } catch (...) {
      failure = std::current_exception();
    }
    const bool any_failed = AnyProcessFailed(failure != nullptr, processes);
    if (failure) std::rethrow_exception(failure);
    if (any_failed) return false;
    outcomes = Gather(outcomes, study.scenario.dispersions.size(), size, processes);
    if (processes.rank == 0) consume(outcomes);
  }
  return true;
}

}  // namespace

int RunMonteCarlo(const MonteCarloArgs& args) {
  if (args.run >= 0) {
    // One run, replayed as `coldgas simulate` replays a scenario (app/simulate_run.hpp): the
    // run's [[dispersion]] values set, the nominal sizing flown as built; its report or JSON, and
    // with -o the simulate result file.
    if (args.runs != 0) throw ScenarioError(fmt::format("--run {} and --runs {}: give one of them", args.run, args.runs));
    return RunSimulate(args.scenario, args.output_path, MonteCarloRun{args.seed, static_cast<std::uint64_t>(args.run)});
  }
  const MpiSession mpi;
  const Processes& processes = mpi.processes();
  if (args.runs == 0) throw ScenarioError("coldgas montecarlo: give --runs N (or --run I to replay one run)");
  CheckIntegerArgument(kRunsArgument, ArgumentSource::kCommandLine, args.runs);  // as Python's montecarlo()
  CheckIntegerArgument(kThreadsArgument, ArgumentSource::kCommandLine, args.threads);
  const auto runs = static_cast<std::size_t>(args.runs);
  // The pipeline Python's montecarlo() calls (app/montecarlo_run.hpp); here its log line, its
  // progress bar and its file on rank 0, and the split of the runs over the processes.
  MonteCarloRequest request{{args.scenario.path, std::nullopt, args.scenario.overrides}, runs, args.seed, args.threads};
  if (args.progress && processes.rank == 0 && isatty(STDERR_FILENO)) request.progress = MonteCarloProgressBar(processes.size);
  request.on_loaded = [&](const Scenario& scenario) {
    if (processes.rank != 0) return;
    spdlog::info("sizing {} (Table 4.2 case {}), then {} runs of its as-built replay{}", args.scenario.path,
                 SolveCase(scenario.design), runs,
                 processes.size > 1 ? fmt::format(" on {} processes", processes.size) : "");
  };
  // Rank 0 streams the runs into the file as they come (memory flat in --runs).
  std::optional<MonteCarloFileWriter> file;
  if (!args.output_path.empty()) {
    request.consumer_for = [&](const Scenario& scenario) -> RunBatchConsumer {
      file.emplace(args.output_path, scenario, args.seed, runs);
      return [&file](const std::vector<studies::RunOutcome>& batch) { file->Append(batch); };
    };
  }
  MonteCarloSplit split;
  split.processes = processes.size;
  split.summarizes = processes.rank == 0;
  split.own_runs = [&processes](std::size_t all) {
    return BlockStart(all, processes.rank + 1, processes.size) - BlockStart(all, processes.rank, processes.size);
  };
  if (processes.size > 1) {
    split.run_all = [&processes](const MonteCarloStudy& study, const RunBatchConsumer& consume) {
      return RunOverProcesses(study, processes, consume);
    };
  }
  const MonteCarloOutcome outcome = MonteCarloScenario(request, split);
  if (outcome.abandoned) return 2;
  if (!outcome.summary) return 0;  // a rank above 0: its runs are in rank 0's summary

  if (file) {
    file->Commit(*outcome.summary, &outcome.nominal);
    spdlog::info("wrote {}", args.output_path);
  }
  if (args.scenario.json) {
    std::cout << JsonText(MonteCarloJson(outcome, args.output_path), 2) << "\n";
  } else {
    std::cout << MonteCarloReport(outcome, args.output_path);
  }
  return 0;
}

}  // namespace coldgas
