#pragma once
/// The pipeline every front end replays a scenario through (issue 26 item 1): load the scenario,
/// size it, check the correction interval, replay the as-built system ([as_built]; the design
/// itself when left out). `coldgas simulate`, `coldgas montecarlo --run` and the Python module's
/// simulate() call SimulateScenario, so they fly the same system to the bit. It prints nothing and
/// writes no file: the caller's recorder receives every row (a result file is a recorder).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "models/budget.hpp"
#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "sim/mission.hpp"
#include "sim/recorder.hpp"
#include "sim/records.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// Where a scenario comes from: a file, or TOML text, with its --set overrides.
struct ScenarioSource {
  std::string path;                    // the file; for text, the name messages and Scenario::path carry
  std::optional<std::string> text;     // TOML text, read instead of the file
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order
};

/// The scenario of `source`, read and checked by the loader (scenario/scenario.hpp).
Scenario LoadScenarioFrom(const ScenarioSource& source);

/// The nominal sizing a replay flies, and every study of the scenario's replays (`simulate`,
/// `montecarlo`, `assess`, Python's): SizeDesign; a timeline ([[maneuver]]) sized for its budget
/// as `coldgas size` sizes it (SizeTimeline), its entries checked against that design
/// (RequireTimelineFits, RequireSlewsApart). RequireReplayable either way: bad input (exit 2)
/// found before any replay.
struct ReplayDesign {
  SizingResult design;
  std::vector<BudgetLine> budget;  // a timeline's budget (models/budget.hpp); empty without
  /// What the replays take (studies::ReplayAsBuilt): the budget, or null without a timeline.
  const std::vector<BudgetLine>* timeline_budget() const { return budget.empty() ? nullptr : &budget; }
};
ReplayDesign SizeForReplay(const Scenario& scenario);

/// One run of a Monte Carlo (studies/montecarlo.hpp): the scenario with its [[dispersion]] keys
/// drawn for (seed, run), flown with the sizing of the nominal scenario, as the run is.
struct MonteCarloRun {
  std::uint64_t seed = 1;
  std::uint64_t run = 0;
};

struct SimulateRequest {
  ScenarioSource source;
  std::optional<MonteCarloRun> run;  // empty: the scenario as given
};

/// What a replay gave.
struct SimulateOutcome {
  Scenario scenario;          // the scenario flown (a Monte Carlo run's: its drawn values set, and
                              // named in the header comment of its text)
  SizingResult design;        // the sizing of the nominal scenario, which the as-built system departs from
  std::vector<BudgetLine> budget;  // a timeline ([[maneuver]]): the nominal sizing's budget (models/budget.hpp); empty without
  sim::MissionResult result;  // the replay
  double wall_time_s = 0.0;   // of the replay alone
  std::vector<double> run_values;  // a Monte Carlo run's drawn values, in [[dispersion]] order
};

/// Called once the design is sized and checked, just before the replay: the recorder it streams
/// every row into (the caller owns it; a result file needs the scenario and the sizing first).
using RecorderFor = std::function<sim::MissionRecorder&(const Scenario& flown, const SizingResult& design)>;

/// Load, size, check the interval (bad input, ScenarioError), replay the as-built system.
/// Throws what the loader and the models throw: ScenarioError, NoSolutionError, NumericalError.
SimulateOutcome SimulateScenario(const SimulateRequest& request, const RecorderFor& recorder_for);

/// The number of corrections the replay of `scenario` schedules (simulation.corrections or N_c,
/// sim::ScheduledCorrections): the length of `coldgas simulate`'s progress bar and its log line.
int ScheduledCorrectionsOf(const Scenario& scenario);

/// What the closed forms beside a replay's corrections start from (eq. 2.35-2.39): the sizing's
/// m_i, m_s and p_i, the scenario's T_i and k. The result file's /closed_form/ rows
/// (io/result_file.cpp), Python's closed_form arrays and the report's pressure plots
/// (io/html_report.cpp) are its rows.
struct ClosedFormStart {
  double initial_mass_kg = 0.0, mass_per_correction_kg = 0.0, initial_pressure_Pa = 0.0, initial_temperature_K = 0.0,
         heat_capacity_ratio = 0.0;
  /// The closed-form row of correction `index` (sim::ClosedFormRow).
  sim::ClosedFormRecord Row(int index) const;
};
ClosedFormStart ClosedFormStartOf(const Scenario& scenario, const SizingResult& design);

/// The end of life the closed forms give: eq. 2.37-2.39 at n = N_c (= 2.40-2.42).
struct EndOfLifeComparison {
  TankClosedForm closed_form;
  double simulated_residual_fraction;
  double closed_form_residual_fraction;
};

EndOfLifeComparison CompareEndOfLife(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result);

}  // namespace coldgas
