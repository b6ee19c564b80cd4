// The `coldgas montecarlo --json` summary (io/montecarlo_json.hpp), for the command and the
// Python module.
#include "io/montecarlo_json.hpp"

#include <cmath>

#include "sim/mission.hpp"
#include "studies/montecarlo.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

nlohmann::json MonteCarloJson(const Scenario& scenario, const studies::MonteCarloSummary& summary,
                              const studies::RunOutcome& nominal, std::uint64_t seed, std::size_t runs,
                              const std::string& output_path, double wall_time_s, int processes, int threads,
                              double residual_gas_mass_kg) {
  nlohmann::json json;
  json["scenario"] = scenario.path;
  json["seed"] = seed;
  json["runs"] = runs;
  json["dispersions"] = nlohmann::json::array();
  for (const DispersionSpec& spec : scenario.dispersions) {
    nlohmann::json d{{"key", spec.key}};
    if (spec.distribution == Distribution::kNormal) {
      d["distribution"] = "normal";
      d["mean"] = studies::DispersionMean(scenario, spec);
      d["sigma"] = spec.sigma;
    } else if (spec.distribution == Distribution::kUniform) {
      d["distribution"] = "uniform";
      d["low"] = spec.low;
      d["high"] = spec.high;
    } else {
      d["distribution"] = "lognormal";
      d["median"] = spec.median;
      d["sigma_ln"] = spec.sigma_ln;
    }
    json["dispersions"].push_back(d);
  }
  json["redraws"] = summary.redraws;
  json["refused_runs"] = summary.refused_runs;
  json["required_corrections"] = summary.required_corrections;
  json["supported_runs"] = summary.supported_runs;
  json["probability_supported"] = {{"estimate", summary.probability_supported.estimate},
                                   {"low", summary.probability_supported.low},
                                   {"high", summary.probability_supported.high},
                                   {"interval", "Wilson, 95 %"}};
  const auto number = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  json["nominal"] = {{"corrections_supported", nominal.corrections_supported},
                     {"residual_gas_kg", number(nominal.residual_gas_kg)},
                     {"end_pressure_Pa", number(nominal.end_pressure_Pa)},
                     {"max_correction_error_deg", number(nominal.max_correction_error_deg)},
                     {"max_supported_correction_error_deg", number(nominal.max_supported_correction_error_deg)}};
  // corrections_supported is capped at the corrections scheduled unless every run goes on until it
  // fails: then the cap is null and corrections_supported - required_corrections is the margin.
  json["corrections_supported_cap"] = scenario.simulation.continue_until_depleted
                                          ? nlohmann::json(nullptr)
                                          : nlohmann::json(sim::ScheduledCorrections(scenario, scenario.simulation));
  json["outputs"] = nlohmann::json::object();
  for (const studies::OutputSummary& o : summary.outputs) {
    json["outputs"][o.name] = {{"mean", number(o.mean)}, {"std", number(o.std)}, {"p01", number(o.p01)},
                               {"p05", number(o.p05)},   {"p50", number(o.p50)}, {"p95", number(o.p95)},
                               {"p99", number(o.p99)},   {"count", o.count}};
  }
  // A timeline ([[maneuver]]) only: the nominal run's timeline outcomes, and the entries the runs failed in.
  if (!scenario.timeline.empty()) {
    json["nominal"]["failed_entry"] = nominal.failed_entry;
    json["nominal"]["termination"] = studies::TerminationName(nominal.termination);
    for (std::size_t i = 0; i < studies::TimelineOutputNames().size(); ++i) {
      json["nominal"][studies::TimelineOutputNames()[i]] = number(studies::TimelineOutcomeValues(nominal)[i]);
    }
    nlohmann::json failed = nlohmann::json::array();
    for (std::size_t e = 0; e < summary.failed_by_entry.size(); ++e) {
      failed.push_back({{"entry", e}, {"kind", ManeuverKindName(scenario.timeline[e].kind)},
                        {"runs", summary.failed_by_entry[e]}});
    }
    json["timeline"] = {{"failed_first", failed}, {"residual_gas_mass_kg", residual_gas_mass_kg}};
  }
  json["output_file"] = output_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(output_path);
  json["wall_time_s"] = wall_time_s;
  json["processes"] = processes;
  json["threads"] = threads;
  return json;
}

nlohmann::json MonteCarloJson(const MonteCarloOutcome& outcome, const std::string& output_path) {
  return MonteCarloJson(outcome.scenario, *outcome.summary, outcome.nominal, outcome.seed, outcome.runs, output_path,
                        outcome.wall_time_s, outcome.processes, outcome.threads, outcome.design.residual_gas_mass_kg);
}

}  // namespace coldgas
