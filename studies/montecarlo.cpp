// Monte Carlo of the as-built system (studies/montecarlo.hpp).
#include "studies/montecarlo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "models/as_built.hpp"
#include "models/errors.hpp"
#include "studies/parallel_map.hpp"
#include "scenario/scenario_rules.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas::studies {

namespace {

/// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijection of 64-bit words that mixes
/// every input bit into every output bit.
constexpr std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Records the first regulator dropout; keeps nothing else.
class OutcomeRecorder final : public sim::MissionRecorder {
 public:
  void OnCorrection(const sim::CorrectionRecord&) override {}
  void OnEvent(const sim::EventRecord& event) override {
    if (event.kind == sim::EventKind::kRegulatorDropout && dropout_correction < 0) dropout_correction = event.correction;
  }
  int dropout_correction = -1;
};

/// The replay's start temperature, where sim::ReplayOptions has it (helper H5's addition);
/// without it a given as_built.initial_temperature_K is refused rather than ignored.
template <typename Options>
void SetStartTemperature(Options& options, const Scenario& scenario) {
  if (!scenario.as_built.initial_temperature_K) return;
  if constexpr (requires { options.initial_temperature_K = scenario.as_built.initial_temperature_K; }) {
    options.initial_temperature_K = scenario.as_built.initial_temperature_K;
  } else {
    throw ScenarioError(fmt::format("{}: key 'as_built.initial_temperature_K': this build's replay cannot start "
                                    "from a temperature other than T_i (satellite.temperature_K)",
                                    scenario.path));
  }
}

}  // namespace

double CounterUniform(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t draw) {
  const std::uint64_t h = Mix(Mix(Mix(Mix(seed) ^ run) ^ stream) ^ draw);
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1), never 0 or 1
}

double CounterNormal(std::uint64_t seed, std::uint64_t run, std::uint64_t stream, std::uint64_t draw) {
  const double u1 = CounterUniform(seed, run, stream, 2 * draw);
  const double u2 = CounterUniform(seed, run, stream, 2 * draw + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);  // Box-Muller
}

double DispersionMean(const Scenario& scenario, const DispersionSpec& spec) {
  const ScenarioKey& key = *FindScenarioKey(spec.key);
  std::optional<double> value = key.get(scenario);
  if (!value && spec.key == "as_built.initial_temperature_K") value = scenario.satellite.temperature_K;
  if (!value) {
    throw ScenarioError(fmt::format("{}:{}: [[dispersion]] of '{}': a normal dispersion is about the scenario's "
                                    "value, and the scenario gives none: give the key, or a uniform dispersion",
                                    scenario.path, spec.line, spec.key));
  }
  return *value / key.si_per_file_unit;
}

Scenario ScenarioWith(const Scenario& scenario, const std::vector<double>& values) {
  std::vector<KeyValue> set;
  for (std::size_t i = 0; i < values.size(); ++i) set.push_back({scenario.dispersions[i].key, values[i]});
  return WithValues(scenario, set);
}

RunInputs DrawRun(const Scenario& scenario, std::uint64_t seed, std::uint64_t run) {
  RunInputs inputs;
  const std::size_t n = scenario.dispersions.size();
  inputs.values.resize(n);
  std::vector<int> attempt(n, 0);
  // Each call draws the entry from its next attempts (the counter goes on across calls) until one
  // is in the key's range: kMaxDraws misses in a row are a dispersion that does not fit it.
  const auto draw = [&](std::size_t i) {
    const DispersionSpec& spec = scenario.dispersions[i];
    const ScenarioKey& key = *FindScenarioKey(spec.key);
    for (int misses = 0;; ++attempt[i], ++misses) {
      if (misses >= kMaxDraws) {
        throw ScenarioError(fmt::format("{}:{}: [[dispersion]] of '{}': {} draws of run {} all outside {}: the "
                                        "dispersion does not fit the key's range",
                                        scenario.path, spec.line, spec.key, kMaxDraws, run, key.Expectation()));
      }
      const auto a = static_cast<std::uint64_t>(attempt[i]);
      double x = 0.0;
      switch (spec.distribution) {
        case Distribution::kNormal: x = DispersionMean(scenario, spec) + spec.sigma * CounterNormal(seed, run, i, a); break;
        case Distribution::kUniform: x = std::lerp(spec.low, spec.high, CounterUniform(seed, run, i, a)); break;
        case Distribution::kLognormal: x = spec.median * std::exp(spec.sigma_ln * CounterNormal(seed, run, i, a)); break;
      }
      if (key.type == KeyType::kInteger) x = std::round(x);
      if (!CheckKeyValue(key, x)) {
        inputs.values[i] = x;
        return;
      }
      ++inputs.redraws;
    }
  };
  for (std::size_t i = 0; i < n; ++i) draw(i);
  // A rule joining keys (an even thruster count, the throat limits in order) broken: draw the
  // whole run again from the next attempts.
  // The message names the rule, at the line of the first entry whose key it joins.
  for (int round = 0; BrokenScenarioRule(ScenarioWith(scenario, inputs.values)); ++round) {
    if (round >= kMaxDraws) {
      const BrokenRule rule = *BrokenScenarioRule(ScenarioWith(scenario, inputs.values));
      const auto names = [&](const DispersionSpec& spec) {
        return std::find(rule.keys.begin(), rule.keys.end(), spec.key) != rule.keys.end();
      };
      const auto named = std::find_if(scenario.dispersions.begin(), scenario.dispersions.end(), names);
      const std::string where = named == scenario.dispersions.end()
                                    ? fmt::format("{}: [[dispersion]] entries", scenario.path)
                                    : fmt::format("{}:{}: [[dispersion]] of '{}'", scenario.path, named->line, named->key);
      throw ScenarioError(fmt::format("{}: {} draws of run {} all break a rule joining the keys: {}", where, kMaxDraws,
                                      run, rule.Text()));
    }
    ++inputs.redraws;
    for (std::size_t i = 0; i < n; ++i) {
      ++attempt[i];
      draw(i);
    }
  }
  return inputs;
}

const char* TerminationName(Termination termination) {
  switch (termination) {
    case Termination::kScheduleCompleted: return "schedule_completed";
    case Termination::kTankExhausted: return "tank_exhausted";
    case Termination::kRefused: return "refused";
    case Termination::kTimelineEnded: return "timeline_ended";
  }
  return "";
}

sim::MissionResult ReplayAsBuilt(const Scenario& scenario, const SizingResult& nominal_design,
                                 sim::MissionRecorder& recorder, const std::vector<BudgetLine>* timeline_budget) {
  sim::ReplayOptions options;
  SetStartTemperature(options, scenario);
  options.timeline_budget = timeline_budget;
  if (scenario.as_built.as_designed()) return sim::ReplayMission(scenario, scenario.simulation, nominal_design, recorder, options);
  const SizingResult built = AsBuiltDesign(nominal_design, scenario, scenario.as_built);
  if (scenario.as_built.leak_rate_scale == 1.0) return sim::ReplayMission(scenario, scenario.simulation, built, recorder, options);
  // The leak as built: the replay flies the scaled leak; the design budgets tank.leak_rate_scc_per_s.
  SystemParams flown = scenario;
  flown.tank.leak_rate_scc_per_s *= scenario.as_built.leak_rate_scale;
  return sim::ReplayMission(flown, scenario.simulation, built, recorder, options);
}

namespace {

/// The replay of one run's scenario into `outcome` (its values already drawn); a failure is thrown.
void FlyRun(const Scenario& s, const SizingResult& nominal_design, const std::vector<BudgetLine>* timeline_budget,
            RunOutcome& outcome) {
  OutcomeRecorder recorder;
  const sim::MissionResult result = ReplayAsBuilt(s, nominal_design, recorder, timeline_budget);
  outcome.corrections_supported = result.corrections_supported;
  outcome.residual_gas_kg = result.end_of_life.gas_mass_kg;
  outcome.end_pressure_Pa = result.end_of_life.pressure_Pa;
  outcome.max_correction_error_deg = result.max_correction_error_deg;
  outcome.max_supported_correction_error_deg = result.max_supported_correction_error_deg;
  outcome.dropout_correction = recorder.dropout_correction;
  outcome.termination = result.tank_exhausted_time_s ? Termination::kTankExhausted : Termination::kScheduleCompleted;
  if (result.timeline.empty()) return;
  // A timeline: a hold or a detumble not finished ended it (sim::Termination::kDesignFailed).
  if (result.termination == sim::Termination::kDesignFailed) outcome.termination = Termination::kTimelineEnded;
  outcome.failed_entry = result.first_failed_entry;
  outcome.end_gas_kg = result.end_state.gas_mass_kg;
  for (const sim::EntryLedger& line : result.timeline) {
    switch (line.kind) {
      case ManeuverKind::kSlew: outcome.slew_gas_kg += line.replay_gas_kg; break;
      case ManeuverKind::kHold: outcome.hold_gas_kg += line.replay_gas_kg; break;
      case ManeuverKind::kDetumble: outcome.detumble_gas_kg += line.replay_gas_kg; break;
    }
  }
}

/// A refused run: its values and redraws kept, every output NaN, none supported.
RunOutcome Refused(const RunOutcome& drawn, const char* why) {
  RunOutcome outcome;
  outcome.values = drawn.values;
  outcome.redraws = drawn.redraws;
  outcome.residual_gas_kg = outcome.end_pressure_Pa = outcome.max_correction_error_deg = NAN;
  outcome.max_supported_correction_error_deg = NAN;
  outcome.termination = Termination::kRefused;
  outcome.error = why;
  outcome.end_gas_kg = outcome.slew_gas_kg = outcome.hold_gas_kg = outcome.detumble_gas_kg = NAN;
  return outcome;
}

}  // namespace

RunOutcome RunOne(const Scenario& scenario, const SizingResult& nominal_design, std::uint64_t seed, std::uint64_t run,
                  const std::vector<BudgetLine>* timeline_budget) {
  RunOutcome outcome;
  RunInputs inputs = DrawRun(scenario, seed, run);
  outcome.values = std::move(inputs.values);
  outcome.redraws = inputs.redraws;
  try {
    FlyRun(ScenarioWith(scenario, outcome.values), nominal_design, timeline_budget, outcome);
  } catch (const NoSolutionError& error) {
    outcome = Refused(outcome, error.what());
  } catch (const NumericalError& error) {
    outcome = Refused(outcome, error.what());
  }
  return outcome;
}

RunOutcome RunNominal(const Scenario& scenario, const SizingResult& nominal_design,
                      const std::vector<BudgetLine>* timeline_budget) {
  Scenario nominal = scenario;
  nominal.dispersions.clear();
  RunOutcome outcome;
  FlyRun(nominal, nominal_design, timeline_budget, outcome);
  return outcome;
}

std::vector<RunOutcome> RunRange(const Scenario& scenario, const SizingResult& nominal_design,
                                 const MonteCarloOptions& options, std::size_t first, std::size_t count) {
  ParallelOptions parallel;
  parallel.threads = options.threads;
  parallel.progress = options.progress;
  return ParallelMap(count, parallel, [&](std::size_t i) {
    return RunOne(scenario, nominal_design, options.seed, first + i, options.timeline_budget);
  });
}

void RunInBatches(const Scenario& scenario, const SizingResult& nominal_design, const MonteCarloOptions& options,
                  std::size_t first, std::size_t count, const std::function<void(std::vector<RunOutcome>&)>& consume) {
  for (std::size_t start = 0; start < count; start += kBatchRuns) {
    const std::size_t size = std::min(kBatchRuns, count - start);
    MonteCarloOptions batch = options;
    if (options.progress) {
      batch.progress = [&options, start, count](std::size_t done, std::size_t) { options.progress(start + done, count); };
    }
    std::vector<RunOutcome> runs = RunRange(scenario, nominal_design, batch, first + start, size);
    consume(runs);
  }
}

Proportion WilsonInterval(std::size_t successes, std::size_t trials) {
  if (trials == 0) return {NAN, 0.0, 1.0};
  constexpr double z = 1.959963984540054;  // the 97.5 % quantile of the standard normal
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n));
  return {p, std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

/// The statistics of `values` (sorted here, in place); T is double, or int for the counts (each
/// exactly a double, so the numbers are those of the same values as doubles).
template <typename T>
OutputSummary SummarizeInPlace(std::string name, std::vector<T>& values) {
  OutputSummary summary;
  summary.name = std::move(name);
  if constexpr (std::is_floating_point_v<T>) std::erase_if(values, [](T x) { return std::isnan(x); });
  summary.count = values.size();
  if (values.empty()) {
    summary.mean = summary.std = summary.p01 = summary.p05 = summary.p50 = summary.p95 = summary.p99 = NAN;
    return summary;
  }
  const double n = static_cast<double>(values.size());
  double sum = 0.0;
  for (T x : values) sum += static_cast<double>(x);
  summary.mean = sum / n;
  double squares = 0.0;
  for (T x : values) squares += (static_cast<double>(x) - summary.mean) * (static_cast<double>(x) - summary.mean);
  summary.std = values.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  std::sort(values.begin(), values.end());
  const auto quantile = [&](double q) {  // type 7: x[(n-1) q], interpolated
    const double h = (n - 1.0) * q;
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    const double low = static_cast<double>(values[lo]), high = static_cast<double>(values[hi]);
    return low + (h - std::floor(h)) * (high - low);
  };
  summary.p01 = quantile(0.01);
  summary.p05 = quantile(0.05);
  summary.p50 = quantile(0.50);
  summary.p95 = quantile(0.95);
  summary.p99 = quantile(0.99);
  return summary;
}

}  // namespace

OutputSummary Summarize(std::string name, std::vector<double> values) {
  return SummarizeInPlace(std::move(name), values);
}

int RequiredCorrections(const Scenario& scenario) {
  return std::min(scenario.mission.corrections, sim::ScheduledCorrections(scenario, scenario.simulation));
}

const std::vector<std::string>& OutputNames() {
  static const std::vector<std::string> names = {"corrections_supported", "residual_gas_kg", "end_pressure_Pa",
                                                 "max_correction_error_deg"};
  return names;
}

const std::vector<std::string>& TimelineOutputNames() {
  static const std::vector<std::string> names = {"end_gas_kg", "slew_gas_kg", "hold_gas_kg", "detumble_gas_kg"};
  return names;
}

std::vector<double> TimelineOutcomeValues(const RunOutcome& run) {
  return {run.end_gas_kg, run.slew_gas_kg, run.hold_gas_kg, run.detumble_gas_kg};
}

bool Supported(const RunOutcome& run, int required_corrections) {
  return run.corrections_supported >= required_corrections && run.failed_entry < 0;
}

std::vector<double> OutcomeValues(const RunOutcome& run) {
  return {double(run.corrections_supported), run.residual_gas_kg, run.end_pressure_Pa, run.max_correction_error_deg};
}

SummaryTally::SummaryTally(const Scenario& scenario, std::size_t expected_runs) {
  summary_.required_corrections = RequiredCorrections(scenario);
  supported_.reserve(expected_runs);
  residual_.reserve(expected_runs);
  pressure_.reserve(expected_runs);
  error_.reserve(expected_runs);
  timeline_ = !scenario.timeline.empty();
  if (!timeline_) return;
  summary_.failed_by_entry.assign(scenario.timeline.size(), 0);
  for (auto* column : {&end_gas_, &slew_gas_, &hold_gas_, &detumble_gas_}) column->reserve(expected_runs);
}

void SummaryTally::Add(const RunOutcome& run) {
  ++runs_;
  if (Supported(run, summary_.required_corrections)) ++summary_.supported_runs;
  if (run.termination == Termination::kRefused) ++summary_.refused_runs;
  summary_.redraws += static_cast<std::size_t>(run.redraws);
  supported_.push_back(run.corrections_supported);
  residual_.push_back(run.residual_gas_kg);
  pressure_.push_back(run.end_pressure_Pa);
  error_.push_back(run.max_correction_error_deg);
  if (!timeline_) return;
  if (run.failed_entry >= 0) ++summary_.failed_by_entry.at(static_cast<std::size_t>(run.failed_entry));
  end_gas_.push_back(run.end_gas_kg);
  slew_gas_.push_back(run.slew_gas_kg);
  hold_gas_.push_back(run.hold_gas_kg);
  detumble_gas_.push_back(run.detumble_gas_kg);
}

MonteCarloSummary SummaryTally::Finish() {
  MonteCarloSummary summary = std::move(summary_);
  summary.probability_supported = WilsonInterval(summary.supported_runs, runs_);
  // Each column is freed once summarised: the peak stays at the 28 bytes a run. In OutputNames()'s order.
  const auto take = [&summary](const char* name, auto& column) {
    summary.outputs.push_back(SummarizeInPlace(name, column));
    std::remove_reference_t<decltype(column)>().swap(column);
  };
  take("corrections_supported", supported_);
  take("residual_gas_kg", residual_);
  take("end_pressure_Pa", pressure_);
  take("max_correction_error_deg", error_);
  if (timeline_) {  // in TimelineOutputNames()'s order
    take("end_gas_kg", end_gas_);
    take("slew_gas_kg", slew_gas_);
    take("hold_gas_kg", hold_gas_);
    take("detumble_gas_kg", detumble_gas_);
  }
  summary_ = {};
  runs_ = 0;
  return summary;
}

MonteCarloSummary SummarizeRuns(const Scenario& scenario, const std::vector<RunOutcome>& runs) {
  SummaryTally tally(scenario, runs.size());
  for (const RunOutcome& run : runs) tally.Add(run);
  return tally.Finish();
}

}  // namespace coldgas::studies
