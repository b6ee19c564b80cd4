// coldgas simulate: size the scenario, replay its mission in time (app/simulate_run.hpp),
// print the comparison of the end of life with the closed forms (eq. 2.40-2.42, the summary of
// io/simulate_json.hpp), optionally write the HDF5 result file.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "models/sizing.hpp"
#include "io/simulate_json.hpp"
#include "app/simulate_run.hpp"
#include "cli/commands.hpp"
#include "cli/progress_bar.hpp"
#include "io/result_file.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"
#include "io/json_text.hpp"

namespace coldgas {

namespace {

constexpr std::size_t kListedEvents = kSimulateListedEvents;  // events listed in the JSON / report; all go to the file

/// Keeps the first events for the report and passes every row on to the file, if any.
class SimulateRecorder final : public sim::MissionRecorder {
 public:
  /// With `progress`, the corrections replayed against the `scheduled` ones on a progress bar.
  SimulateRecorder(sim::MissionRecorder* file, ProgressBar* progress = nullptr, int scheduled = 0)
      : file_(file), progress_(progress), scheduled_(scheduled) {}
  void OnCorrection(const sim::CorrectionRecord& row) override {
    if (file_) file_->OnCorrection(row);
    if (progress_) progress_->Update(row.index, std::max(scheduled_, row.index));
  }
  void OnEvent(const sim::EventRecord& event) override {
    if (events.size() < kListedEvents) events.push_back(event);
    if (file_) file_->OnEvent(event);
  }
  void OnSample(const sim::Sample& sample) override {
    if (file_) file_->OnSample(sample);
  }
  void OnActivity(const sim::ActivityOutcome& outcome) override {
    if (file_) file_->OnActivity(outcome);
  }
  std::vector<sim::EventRecord> events;

 private:
  sim::MissionRecorder* file_;
  ProgressBar* progress_;
  int scheduled_;
};

}  // namespace

int RunSimulate(const ScenarioArgs& args, const std::string& output_path, const std::optional<MonteCarloRun>& run) {
  std::unique_ptr<ResultFileWriter> file;
  std::optional<ProgressBar> bar;
  if (args.progress && StderrIsTerminal()) bar.emplace("simulate", "corrections");
  std::optional<SimulateRecorder> recorder;
  const SimulateOutcome outcome = SimulateScenario(
      {{args.path, std::nullopt, args.overrides}, run}, [&](const Scenario& scenario, const SizingResult& design) -> sim::MissionRecorder& {
        const int scheduled = ScheduledCorrectionsOf(scenario);
        spdlog::info("sized {} (Table 4.2 case {}); replaying {} corrections ({} mass flow, {} re-warming){}", args.path,
                     design.solve_case, scheduled, MassFlowName(scenario.simulation.mass_flow),
                     RewarmingName(scenario.simulation.rewarming),
                     scenario.simulation.continue_until_depleted ? ", then on until the design fails" : "");
        if (!output_path.empty()) {
          file = std::make_unique<ResultFileWriter>(output_path, scenario, design, SizingJson(scenario, design));
        }
        return recorder.emplace(file.get(), bar ? &*bar : nullptr, scheduled);
      });
  if (bar) bar->Finish();
  const sim::MissionResult& result = outcome.result;
  spdlog::info("{} corrections replayed in {:.3f} ms, {} supported, {} events", result.corrections_simulated,
               outcome.wall_time_s * 1e3, result.corrections_supported, result.events);
  const nlohmann::json summary =
      SimulateJson(outcome.scenario, outcome.design, result, recorder->events, outcome.wall_time_s, output_path);
  if (file) {
    file->Commit(summary);
    spdlog::info("wrote {}", output_path);
  }
  if (args.json) {
    std::cout << JsonText(summary, 2) << "\n";
  } else {
    std::cout << SimulateReport(outcome.scenario, outcome.design, result, recorder->events, outcome.wall_time_s,
                                output_path);
  }
  return 0;
}

}  // namespace coldgas
