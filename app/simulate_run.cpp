// The replay pipeline of every front end (app/simulate_run.hpp).
#include "app/simulate_run.hpp"

#include <chrono>
#include <utility>

#include <fmt/format.h>

#include "studies/montecarlo.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {

Scenario LoadScenarioFrom(const ScenarioSource& source) {
  return source.text ? ParseScenario(*source.text, source.path, source.overrides)
                     : LoadScenario(source.path, source.overrides);
}

namespace {

/// Run `run` of the Monte Carlo of `scenario`: its drawn values set as the run sets them, and
/// written at the head of the scenario's text (which the result file keeps) as TOML comments.
Scenario MonteCarloRunScenario(const Scenario& scenario, const MonteCarloRun& run, std::vector<double>& values) {
  if (scenario.dispersions.empty()) {
    throw ScenarioError(fmt::format("{}: --run {}: the scenario has no [[dispersion]] entries to draw", scenario.path,
                                    run.run));
  }
  values = studies::DrawRun(scenario, run.seed, run.run).values;
  Scenario flown = studies::ScenarioWith(scenario, values);
  std::string header = fmt::format("# coldgas montecarlo --seed {} --run {}: this run's [[dispersion]] keys, set on the "
                                   "scenario below (the sizing is the nominal scenario's):\n",
                                   run.seed, run.run);
  for (std::size_t i = 0; i < values.size(); ++i) {
    header += fmt::format("#   {} = {:.17g}\n", scenario.dispersions[i].key, values[i]);
  }
  flown.text = header + flown.text;
  return flown;
}

}  // namespace

ReplayDesign SizeForReplay(const Scenario& scenario) {
  ReplayDesign out;
  if (scenario.timeline.empty()) {
    out.design = SizeDesign(scenario);  // the nominal scenario's sizing
  } else {
    // A timeline: the design sized for its budget, as `coldgas size` sizes it; its entries checked
    // against that design before any work.
    TimelineSizing sized = SizeTimeline(scenario, scenario.simulation.inertia_tensor_kgm2);
    RequireReplayable(scenario, sized.design);  // what the replay flies not yet comes first
    RequireTimelineFits(scenario, sized);
    RequireSlewsApart(scenario, sized);
    out.design = std::move(sized.design);
    out.budget = std::move(sized.budget);
  }
  RequireReplayable(scenario, out.design);  // bad input, found before any work
  return out;
}

SimulateOutcome SimulateScenario(const SimulateRequest& request, const RecorderFor& recorder_for) {
  SimulateOutcome outcome;
  outcome.scenario = LoadScenarioFrom(request.source);
  // A Monte Carlo run of a timeline flies the nominal sizing's budget, as the run does.
  ReplayDesign sized = SizeForReplay(outcome.scenario);
  outcome.design = std::move(sized.design);
  outcome.budget = std::move(sized.budget);
  if (request.run) outcome.scenario = MonteCarloRunScenario(outcome.scenario, *request.run, outcome.run_values);
  sim::MissionRecorder& recorder = recorder_for(outcome.scenario, outcome.design);
  const auto start = std::chrono::steady_clock::now();
  // The replay flies the as-built hardware ([as_built]; the design itself when left out).
  outcome.result = studies::ReplayAsBuilt(outcome.scenario, outcome.design, recorder,
                                          outcome.budget.empty() ? nullptr : &outcome.budget);
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

int ScheduledCorrectionsOf(const Scenario& scenario) { return sim::ScheduledCorrections(scenario, scenario.simulation); }

ClosedFormStart ClosedFormStartOf(const Scenario& scenario, const SizingResult& design) {
  return {design.initial_gas_mass_kg, design.gas_per_correction_kg, design.initial_pressure_Pa,
          scenario.satellite.temperature_K, scenario.gas.heat_capacity_ratio};
}

sim::ClosedFormRecord ClosedFormStart::Row(int index) const {
  return sim::ClosedFormRow(index, initial_mass_kg, mass_per_correction_kg, initial_pressure_Pa, initial_temperature_K,
                            heat_capacity_ratio);
}

EndOfLifeComparison CompareEndOfLife(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result) {
  EndOfLifeComparison c{};
  // A timeline: its slews' closed-form gas (sum of N m_s, eq. 4.50) spread evenly over its slews
  // (the end's temperature is then an average slew's isentropic drop, eq. 2.38).
  double per_correction_kg = design.gas_per_correction_kg;
  if (!result.timeline.empty() && result.end_of_life_correction > 0) {
    double slews_kg = 0.0;
    for (const sim::EntryLedger& line : result.timeline) {
      if (line.kind == ManeuverKind::kSlew) slews_kg += line.closed_form_gas_kg;
    }
    per_correction_kg = slews_kg / result.end_of_life_correction;
  }
  c.closed_form = TankAfterCorrections(result.end_of_life_correction, design.initial_gas_mass_kg, per_correction_kg,
                                       design.initial_pressure_Pa, scenario.satellite.temperature_K,
                                       scenario.gas.heat_capacity_ratio);
  c.simulated_residual_fraction = result.end_of_life.gas_mass_kg / design.initial_gas_mass_kg;
  c.closed_form_residual_fraction = c.closed_form.end_gas_mass_kg / design.initial_gas_mass_kg;
  return c;
}

}  // namespace coldgas
