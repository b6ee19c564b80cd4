// coldgas report as a pipeline (app/report_run.hpp): size, replay and study one scenario, the
// results the page shows (io/html_report.hpp writes it).
#include "app/report_run.hpp"

#include <chrono>
#include <ctime>
#include <map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "studies/assess.hpp"
#include "studies/montecarlo.hpp"
#include "studies/optimize.hpp"
#include "app/optimize_study.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"
#include "scenario/input_hints.hpp"

namespace coldgas {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// Keeps every correction's row, and the samples of the first correction and of the last one.
class ReportRecorder final : public sim::MissionRecorder {
 public:
  explicit ReportRecorder(ReportReplay& replay) : replay_(replay) {}
  void OnCorrection(const sim::CorrectionRecord& row) override { replay_.corrections.push_back(row); }
  void OnSample(const sim::Sample& sample) override {
    if (sample.correction == 1) {
      replay_.first_correction.push_back(sample);
      return;
    }
    if (replay_.last_correction.empty() || replay_.last_correction.front().correction != sample.correction) {
      replay_.last_correction.clear();
    }
    replay_.last_correction.push_back(sample);
  }

 private:
  ReportReplay& replay_;
};

std::string NowUtc() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

ReportStudy<ReportMonteCarlo> MonteCarloOfReport(const ReportRequest& args, const Scenario& scenario, const SizingResult& design) {
  ReportStudy<ReportMonteCarlo> study;
  const std::string command = fmt::format("coldgas montecarlo {} --runs N", scenario.path);
  if (scenario.dispersions.empty()) {
    study.note = fmt::format("Not run: the scenario has no [[dispersion]] entries. With [as_built] and [[dispersion]] "
                             "(docs/scenario-format.md) the report includes a Monte Carlo of the as-built system; "
                             "`{}` gives it for any number of runs.",
                             command);
    return study;
  }
  if (!args.studies || args.runs == 0) {
    study.note = fmt::format("Left out ({}): `{}` gives it.", args.studies ? "--runs 0" : "--no-studies", command);
    return study;
  }
  ReportMonteCarlo mc;
  mc.runs = static_cast<std::size_t>(args.runs);
  mc.seed = args.seed;
  mc.nominal = studies::RunNominal(scenario, design);
  studies::MonteCarloOptions options;
  options.seed = args.seed;
  options.threads = args.threads;
  const auto start = Clock::now();
  studies::SummaryTally tally(scenario, mc.runs);  // the runs streamed: 28 bytes a run stay
  studies::RunInBatches(scenario, design, options, 0, mc.runs, [&tally](std::vector<studies::RunOutcome>& batch) {
    for (const studies::RunOutcome& run : batch) tally.Add(run);
  });
  mc.wall_time_s = SecondsSince(start);
  mc.summary = tally.Finish();
  study.result = mc;
  study.note = fmt::format("More runs, the file of every run and the histograms: `{} -o mc.h5` and "
                           "tools/plot_montecarlo.py.", command);
  return study;
}

ReportStudy<ReportOptimum> OptimumStudy(const ReportRequest& args, const Scenario& scenario) {
  ReportStudy<ReportOptimum> study;
  const std::string command = fmt::format("coldgas optimize {}", scenario.path);
  if (!args.studies) {
    study.note = fmt::format("Left out (--no-studies): `{}` gives it.", command);
    return study;
  }
  std::vector<FreeKey> free;
  for (const std::string& spec : args.free) free.push_back(ParseFreeKey(spec));  // bad input: exit 2
  if (free.empty() && DefaultFreeKeys(scenario).empty()) {
    study.note = fmt::format("Not run: the scenario gives no nozzle variable to free; `{} --free KEY=LO:HI` gives the "
                             "optimum over any box (and `coldgas report --free` the same here).", command);
    return study;
  }
  const auto start = Clock::now();
  try {
    const ScenarioStudy box(scenario, args.source.overrides, free, OptimizeObjective::kTotalCost);
    OptimizeOptions options;
    options.threads = args.threads;
    const OptimizeResult result =
        Optimize(box.box(), [&box](const std::vector<double>& x) { return box.Evaluate(x); }, options);
    if (!result.feasible) {
      study.note = fmt::format("No design of the default box passes every criterion; `{}` names the least violated "
                               "point and the criteria it fails.", command);
      return study;
    }
    // The values optimize --json gives (io/optimize_report.cpp OptimizeJson), from the same functions.
    Scenario at_optimum;
    const SizingResult optimum = SizeAt(box, result.optimum.x, at_optimum);
    ReportOptimum o;
    o.objective_name = ObjectiveName(box.objective());
    o.objective = result.optimum.evaluation.objective;
    if (const OwnDesign own = SizeOwnDesign(box.scenario()); own.solved) {
      o.scenario_objective = ObjectiveOf(box.objective(), own.design);
    }
    o.default_box = args.free.empty();
    for (std::size_t j = 0; j < box.free().size(); ++j) {
      const FreeKey& f = box.free()[j];
      o.free_values.emplace_back(f.key, result.optimum.x[j]);
      o.box.push_back(fmt::format("{} in [{:g}, {:g}]", f.key, f.low, f.high));
      // The scenario's own value of a free key outside the box: the box excludes its design.
      const ScenarioKey& key = *FindScenarioKey(f.key);
      if (const auto own = key.get(scenario)) {
        const double value = *own / key.si_per_file_unit;
        if (value < f.low || value > f.high) o.outside_box.push_back(fmt::format("{} = {:g}", f.key, value));
      }
    }
    o.active = result.active;
    std::map<std::string, LimitPrice> by_criterion;  // by name, as the JSON object's keys
    for (const LimitPrice& p : LimitPrices(result, optimum)) by_criterion.insert_or_assign(p.criterion, p);
    for (const auto& [name, price] : by_criterion) {
      o.prices.push_back({name, price.limit.key, price.limit.unit.empty() ? "1" : price.limit.unit,
                          price.d_objective_d_limit});
    }
    o.wall_time_s = SecondsSince(start);
    study.result = o;
    study.note = fmt::format("Other boxes, the mass as objective, the shadow prices in detail: `{} --free KEY=LO:HI "
                             "--objective total_cost|total_mass_kg`.", command);
  } catch (const NoSolutionError& error) {
    study.note = fmt::format("No optimum: {}", error.what());
  } catch (const NumericalError& error) {
    study.note = fmt::format("No optimum: {}", error.what());
  }
  return study;
}

}  // namespace

ReportOutcome RunReport(const ReportRequest& args) {
  // --runs and --threads are checked by the caller, as it names them (app/arguments.hpp).
  for (const std::string& spec : args.free) (void)ParseFreeKey(spec);  // bad input, found before any work
  ReportOutcome in;
  in.scenario = LoadScenarioFrom(args.source);
  const Scenario& scenario = in.scenario;
  spdlog::info("sizing {} (Table 4.2 case {})", args.source.path, SolveCase(scenario.design));
  RequireNoTimeline(scenario, "coldgas report");
  in.design = SizeDesign(scenario);
  const SizingResult& design = in.design;
  RequireReplayable(scenario, design);  // bad input, found before any work

  in.warnings = SizingWarnings(scenario, design);
  for (const std::string& warning : in.warnings) spdlog::warn("{}", warning);
  in.version = COLDGAS_VERSION;
  in.created_utc = NowUtc();

  // The replay as `coldgas simulate` flies it, with the time series kept for two corrections.
  Scenario replayed = scenario;
  replayed.simulation.output = OutputLevel::kFull;
  ReportRecorder recorder(in.replay);
  const auto replay_start = Clock::now();
  in.replay.result = studies::ReplayAsBuilt(replayed, design, recorder);
  in.replay.wall_time_s = SecondsSince(replay_start);
  spdlog::info("replayed {} corrections in {:.3f} s, {} supported", in.replay.result.corrections_simulated,
               in.replay.wall_time_s, in.replay.result.corrections_supported);

  const std::string assess_command = fmt::format("coldgas assess {}", scenario.path);
  if (args.studies) {
    const auto assess_start = Clock::now();
    try {
      in.assessment.result = studies::Assess(scenario, design);
    } catch (const ScenarioError& error) {
      in.assessment.note = fmt::format("Not available: {}", error.what());
    } catch (const NoSolutionError& error) {
      in.assessment.note = fmt::format("Not available: {}", error.what());
    } catch (const NumericalError& error) {
      in.assessment.note = fmt::format("Not available: {}", error.what());
    }
    in.assessment_wall_time_s = SecondsSince(assess_start);
  } else {
    in.assessment.note = fmt::format("Left out (--no-studies): `{}` gives it.", assess_command);
  }
  in.montecarlo = MonteCarloOfReport(args, scenario, design);
  in.optimum = OptimumStudy(args, scenario);

  return in;
}

}  // namespace coldgas
