// The readable report of a Monte Carlo (io/montecarlo_report.hpp) of app/montecarlo_run.hpp.
#include "io/montecarlo_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "sim/mission.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {

namespace {

/// What corrections_supported measures: capped at the corrections scheduled, unless each run goes
/// on until it fails (simulation.continue_until_depleted), when it gives the margin beyond N_c.
std::string MonteCarloCapNote(const Scenario& scenario, int required) {
  if (scenario.simulation.continue_until_depleted) {
    return fmt::format("  corrections_supported: each run replayed until it fails (simulation.continue_until_depleted"
                       " = true): the corrections beyond N_c = {} are its margin", required);
  }
  const int scheduled = sim::ScheduledCorrections(scenario, scenario.simulation);
  return fmt::format("  corrections_supported is capped at the {} corrections scheduled: a run that would support "
                     "more counts {}, so its spread says nothing of the margin beyond N_c; --set "
                     "simulation.continue_until_depleted=true replays each run until it fails",
                     scheduled, scheduled);
}

/// A timeline's lines of the printout: what a run must do, and the entries the runs failed in.
std::string MonteCarloTimelineNote(const Scenario& scenario, const studies::MonteCarloSummary& summary,
                                   const SizingResult& design) {
  std::string text = fmt::format("  a timeline ([[maneuver]]): each run flies every entry with the nominal sizing's "
                                 "budget; it supports the timeline when its {} slews are supported and no hold or "
                                 "detumble ran out (the tank could not finish it: the run ends there, termination "
                                 "timeline_ended)\n",
                                 summary.required_corrections);
  text += fmt::format("  end_gas_kg: the gas when the timeline ended, against the design's residual m_f = {:.6g} kg; "
                      "slew_, hold_, detumble_gas_kg: the replay's gas of each kind\n",
                      design.residual_gas_mass_kg);
  for (std::size_t e = 0; e < summary.failed_by_entry.size(); ++e) {
    if (summary.failed_by_entry[e] == 0) continue;
    text += fmt::format("  entry {} ({}) failed first in {} runs{}\n", e, ManeuverKindName(scenario.timeline[e].kind),
                        summary.failed_by_entry[e],
                        scenario.timeline[e].kind == ManeuverKind::kSlew ? " (a slew not supported)"
                                                                         : " (the tank could not finish it)");
  }
  return text;
}

}  // namespace

std::string MonteCarloReport(const MonteCarloOutcome& outcome, const std::string& output_path) {
  const Scenario& scenario = outcome.scenario;
  const studies::MonteCarloSummary& summary = *outcome.summary;
  const studies::RunOutcome& nominal = outcome.nominal;
  const std::size_t runs = outcome.runs;
  const SizingResult& design = outcome.design;
  const std::uint64_t seed = outcome.seed;
  const double wall_time_s = outcome.wall_time_s;
  const int processes = outcome.processes, threads = outcome.threads;
  const bool timeline = !scenario.timeline.empty();
  std::string text = fmt::format("Monte Carlo of the as-built {} ({})\n", scenario.title, scenario.path);
  text += fmt::format("  {} runs, seed {}; the sizing is the nominal design, each run replays the as-built system\n",
                      runs, seed);
  text += "dispersions:\n";
  if (scenario.dispersions.empty()) text += "  none: every run is the nominal system\n";
  for (const DispersionSpec& spec : scenario.dispersions) {
    const ScenarioKey& key = *FindScenarioKey(spec.key);
    if (spec.distribution == Distribution::kNormal) {
      text += fmt::format("  {:<40} normal   mean {:.6g}, sigma {:.6g} [{}]\n", spec.key,
                          studies::DispersionMean(scenario, spec), spec.sigma, key.unit);
    } else if (spec.distribution == Distribution::kUniform) {
      text += fmt::format("  {:<40} uniform  {:.6g} to {:.6g} [{}]\n", spec.key, spec.low, spec.high, key.unit);
    } else {
      text += fmt::format("  {:<40} lognormal median {:.6g} [{}], sigma_ln {:.6g}\n", spec.key, spec.median, key.unit,
                          spec.sigma_ln);
    }
  }
  if (summary.redraws > 0) {
    text += fmt::format("  {} draws fell outside their key's range (or broke a rule joining keys) and were drawn again\n",
                        summary.redraws);
  }
  text += "outcomes:\n";
  text += fmt::format("  {:<34} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n", "", "nominal", "mean", "std",
                      "p01", "p05", "p50", "p95");
  std::vector<double> nominal_values = studies::OutcomeValues(nominal);
  if (timeline) {
    const std::vector<double> more = studies::TimelineOutcomeValues(nominal);
    nominal_values.insert(nominal_values.end(), more.begin(), more.end());
  }
  for (std::size_t i = 0; i < summary.outputs.size(); ++i) {
    const studies::OutputSummary& o = summary.outputs[i];
    text += fmt::format("  {:<34} {:>12.6g} {:>12.6g} {:>12.4g} {:>12.6g} {:>12.6g} {:>12.6g} {:>12.6g}\n", o.name,
                        nominal_values[i], o.mean, o.std, o.p01, o.p05, o.p50, o.p95);
  }
  text += timeline ? MonteCarloTimelineNote(scenario, summary, design) : MonteCarloCapNote(scenario, summary.required_corrections) + "\n";
  text += "  max_correction_error_deg: over every correction replayed, the failing ones included (the file's /runs/ "
          "also has max_supported_correction_error_deg, over the supported ones)\n";
  if (summary.refused_runs > 0) {
    text += fmt::format("  {} runs refused (the as-built hardware cannot work, or the replay failed): left out of "
                        "the statistics, counted as not supported\n",
                        summary.refused_runs);
  }
  const studies::Proportion& p = summary.probability_supported;
  const std::string what = timeline ? fmt::format("flies the timeline ({} slews supported, every hold and detumble "
                                                  "finished)", summary.required_corrections)
                                    : fmt::format("supports {} corrections", summary.required_corrections);
  text += fmt::format("probability that the as-built system {}: {:.4f} ({} of {} runs), "
                      "95 % interval [{:.4f}, {:.4f}] (Wilson)\n",
                      what, p.estimate, summary.supported_runs, runs, p.low, p.high);
  if (!output_path.empty()) text += fmt::format("written to {}\n", output_path);
  const double cores = static_cast<double>(processes) * threads;
  text += fmt::format("{} runs in {:.2f} s on {} process{} x {} thread{} ({:.1f} runs/s, {:.1f} runs/s per core)\n",
                      runs, wall_time_s, processes, processes == 1 ? "" : "es", threads, threads == 1 ? "" : "s",
                      runs / std::max(wall_time_s, 1e-9), runs / std::max(wall_time_s, 1e-9) / cores);
  return text;
}

}  // namespace coldgas
