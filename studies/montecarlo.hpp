#pragma once
/// Monte Carlo of the as-built system (`coldgas montecarlo`). The sizing sizes the nominal
/// scenario once; every run draws the [[dispersion]] keys, sets them on a copy of the scenario
/// through the schema (as --set would), builds the as-built design (models/as_built.hpp) and
/// replays the mission. A run's numbers come from (seed, run index) alone: a counter-based
/// generator hashes (seed, run, dispersion, draw) to each uniform number, so the results do not
/// depend on the thread count, the order the runs finish in, or how runs are split over processes.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::studies {

/// A uniform number in (0, 1) from the counter (seed, run, stream, draw): SplitMix64's finaliser
/// chained over the four words, the top 53 bits centred in their interval.
double CounterUniform(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t draw);
/// A standard normal from the counter: Box-Muller on the uniforms (draw 2i, 2i+1), cosine branch.
double CounterNormal(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t draw);

/// A normal draw outside its key's range is drawn again, at most this many times in all.
inline constexpr int kMaxDraws = 1000;

/// The mean of a normal dispersion: the scenario's value of the key in its file unit (an
/// as_built.initial_temperature_K left out is T_i); throws ScenarioError when the scenario has none.
double DispersionMean(const Scenario& scenario, const DispersionSpec& spec);

/// The values of run `run` (one per dispersion, in the key's file unit) and how many draws were
/// refused and drawn again (out of the key's range, or breaking a rule joining keys).
struct RunInputs {
  std::vector<double> values;
  int redraws = 0;
};
RunInputs DrawRun(const Scenario& scenario, std::uint64_t seed, std::uint64_t run);

/// `scenario` with the dispersed keys set to `values`, as --set KEY=value would set them.
Scenario ScenarioWith(const Scenario& scenario, const std::vector<double>& values);

/// How a run ended. The codes are never renumbered.
enum class Termination : std::int8_t {
  kScheduleCompleted = 0,  // every scheduled correction was replayed
  kTankExhausted = 1,      // the tank ran out
  kRefused = 2,            // the as-built hardware cannot work, or the replay failed: outputs NaN
  kTimelineEnded = 3,      // a timeline ([[maneuver]]): a hold or a detumble the tank could not finish ended it there
};
const char* TerminationName(Termination termination);

/// The replay of the as-built system: `nominal_design` (the sizing of the nominal scenario) with
/// the scenario's [as_built] hardware, replayed with the scenario's physics. `coldgas simulate`
/// and every Monte Carlo run go through here. A timeline ([[maneuver]]): `timeline_budget` is the
/// nominal sizing's budget (models/budget.hpp SizeTimeline: its slews' commanded timings, its
/// closed forms); null, the scenario's own.
sim::MissionResult ReplayAsBuilt(const Scenario& scenario, const SizingResult& nominal_design,
                                 sim::MissionRecorder& recorder,
                                 const std::vector<BudgetLine>* timeline_budget = nullptr);

/// One run's outcome.
struct RunOutcome {
  std::vector<double> values;              // the dispersed keys, file units
  int redraws = 0;
  int corrections_supported = 0;
  double residual_gas_kg = 0.0;            // at the end of correction N_c, or of the last one
  double end_pressure_Pa = 0.0;            // the tank then
  double max_correction_error_deg = 0.0;   // max |achieved - delta psi| over every correction replayed,
                                           // the failing ones included (sim::MissionResult)
  int dropout_correction = -1;             // the correction of the first regulator dropout; -1: none
  Termination termination = Termination::kScheduleCompleted;
  std::string error;                       // kRefused: why
  double max_supported_correction_error_deg = 0.0;  // the same over the supported corrections only
  // A timeline ([[maneuver]]) only (the Monte Carlo file's and JSON's timeline fields):
  int failed_entry = -1;         // the entry that failed first (sim::MissionResult::first_failed_entry); -1: none
  double end_gas_kg = 0.0;       // the gas in the tank when the timeline ended (the mission's end, or where it stopped)
  double slew_gas_kg = 0.0;      // the replay's gas of every slew entry, summed (sim::EntryLedger::replay_gas_kg)
  double hold_gas_kg = 0.0;      // of every hold entry
  double detumble_gas_kg = 0.0;  // of every detumble entry
};

/// A run supports the mission: corrections_supported >= required, and (a timeline) no entry failed.
bool Supported(const RunOutcome& run, int required_corrections);

/// A run's outputs in the order of MonteCarloSummary::outputs (OutputNames()).
std::vector<double> OutcomeValues(const RunOutcome& run);
/// corrections_supported, residual_gas_kg, end_pressure_Pa, max_correction_error_deg (a run's
/// max_supported_correction_error_deg is in the file's /runs/, not summarised: the summary keeps
/// each output of every run, 28 bytes a run for these four).
const std::vector<std::string>& OutputNames();
/// A timeline's outputs summarised after those (end_gas_kg, slew_gas_kg, hold_gas_kg, detumble_gas_kg)
/// and a run's values of them: 32 bytes a run more.
const std::vector<std::string>& TimelineOutputNames();
std::vector<double> TimelineOutcomeValues(const RunOutcome& run);

/// Run `run` of the Monte Carlo of `scenario` sized as `nominal_design`; a timeline's runs fly
/// `timeline_budget`, the nominal sizing's budget (ReplayAsBuilt).
RunOutcome RunOne(const Scenario& scenario, const SizingResult& nominal_design, std::uint64_t seed, std::uint64_t run,
                  const std::vector<BudgetLine>* timeline_budget = nullptr);

/// The nominal run: `scenario` as given, no dispersion drawn. A dispersed run that fails is that
/// run's verdict (Termination::kRefused); the nominal's failure is the study's, thrown as the
/// replay throws it (NoSolutionError: exit 3, NumericalError: exit 4, as `simulate` says of the
/// same scenario; issue 20 item 11).
RunOutcome RunNominal(const Scenario& scenario, const SizingResult& nominal_design,
                      const std::vector<BudgetLine>* timeline_budget = nullptr);

struct MonteCarloOptions {
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all cores
  const std::vector<BudgetLine>* timeline_budget = nullptr;  // a timeline: the nominal sizing's budget (RunOne)
  std::function<void(std::size_t done, std::size_t total)> progress = {};
};

/// Runs [first, first + count) in parallel (studies/parallel_map.hpp), in run order.
std::vector<RunOutcome> RunRange(const Scenario& scenario, const SizingResult& nominal_design,
                                 const MonteCarloOptions& options, std::size_t first, std::size_t count);

/// The runs a process holds at once when they are streamed (RunInBatches, `coldgas montecarlo`):
/// about 150 bytes each, so 0.3 MB, whatever --runs is. With 64 threads each takes 32 runs of a
/// batch, and the batch waits at its end for the last of them (about 1.5 % idle).
inline constexpr std::size_t kBatchRuns = 2048;

/// Runs [first, first + count) a batch of kBatchRuns at a time (each in parallel, as RunRange),
/// handing each batch to `consume` in run order before the next starts; options.progress sees
/// the runs done of all `count`.
void RunInBatches(const Scenario& scenario, const SizingResult& nominal_design, const MonteCarloOptions& options,
                  std::size_t first, std::size_t count, const std::function<void(std::vector<RunOutcome>&)>& consume);

/// The statistics of one output over the runs (NaN of refused runs left out).
struct OutputSummary {
  std::string name;
  double mean = 0.0, std = 0.0;  // std: sample standard deviation (n - 1)
  double p01 = 0.0, p05 = 0.0, p50 = 0.0, p95 = 0.0, p99 = 0.0;  // linear interpolation (type 7)
  std::size_t count = 0;         // runs with a value
};

/// The Wilson score interval of a proportion k/n at 95 % (z = 1.959963984540054).
struct Proportion {
  double estimate = 0.0, low = 0.0, high = 0.0;
};
Proportion WilsonInterval(std::size_t successes, std::size_t trials);

struct MonteCarloSummary {
  int required_corrections = 0;        // N_c, or fewer when simulation.corrections schedules fewer
  std::size_t supported_runs = 0;      // runs with corrections_supported >= required_corrections
  std::size_t refused_runs = 0;
  std::size_t redraws = 0;             // in all runs
  Proportion probability_supported;
  std::vector<OutputSummary> outputs;  // one per OutputNames(), in its order (a timeline: then TimelineOutputNames())
  std::vector<std::size_t> failed_by_entry;  // a timeline: per [[maneuver]] entry, the runs it failed first in (empty without)
};

/// The corrections a run must support: N_c, or the corrections scheduled when fewer.
int RequiredCorrections(const Scenario& scenario);
OutputSummary Summarize(std::string name, std::vector<double> values);

/// The summary of runs given one at a time, in run order. The counts are kept as they come; the
/// outputs' exact quantiles need every value, so it keeps the four outputs of each run and
/// nothing else: 28 bytes a run (corrections_supported as int32, the other three as float64).
/// The numbers are SummarizeRuns's, bit for bit (the same sums in the same order).
class SummaryTally {
 public:
  /// `expected_runs`: reserved up front, so memory grows by exactly 28 bytes a run.
  SummaryTally(const Scenario& scenario, std::size_t expected_runs);
  void Add(const RunOutcome& run);
  /// The summary; the tally is empty afterwards.
  MonteCarloSummary Finish();

 private:
  MonteCarloSummary summary_;
  std::size_t runs_ = 0;
  std::vector<int> supported_;
  std::vector<double> residual_, pressure_, error_;
  bool timeline_ = false;
  std::vector<double> end_gas_, slew_gas_, hold_gas_, detumble_gas_;  // a timeline only
};

MonteCarloSummary SummarizeRuns(const Scenario& scenario, const std::vector<RunOutcome>& runs);

}  // namespace coldgas::studies
