// The `coldgas simulate` summary, as JSON and as the readable report (io/simulate_json.hpp),
// for the command and the Python module.
#include "io/simulate_json.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "models/budget.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "app/simulate_run.hpp"
#include "scenario/scenario.hpp"
#include "scenario/choices.hpp"
#include "scenario/scenario_schema.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {

const char* MassFlowName(MassFlowModel model) { return ChoiceWord(model).data(); }
const char* RewarmingName(RewarmingModel model) { return ChoiceWord(model).data(); }

namespace {

constexpr std::size_t kListedEvents = kSimulateListedEvents;

std::string IntegratorDescription(IntegratorMethod method) {
  switch (method) {
    case IntegratorMethod::kArkodeErk: return "ARKODE ERK, Dormand-Prince 5(4)";
    case IntegratorMethod::kCvodeAdams: return "CVODE Adams-Moulton, fixed-point iteration";
    case IntegratorMethod::kCvodeBdf: return "CVODE BDF, Newton with dense direct solver";
    case IntegratorMethod::kArkodeImex: return "ARKODE ImEx additive Runge-Kutta";
  }
  return "unknown";
}

const char* GasModelWord(GasModel model) { return ChoiceWord(model).data(); }
const char* RegulatorName(RegulatorModel model) { return ChoiceWord(model).data(); }
const char* FillName(TankFill fill) { return ChoiceWord(fill).data(); }

double RelativeDifference(double simulated, double reference) { return (simulated - reference) / reference; }

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

nlohmann::json OptionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

/// A field's value as JSON: integers (counts, codes) as integers, as the files store them.
template <typename Record>
nlohmann::json FieldJson(const sim::RecordField<Record>& field, const Record& record) {
  const double value = field.value(record);
  if (field.type == sim::ColumnType::kReal) return value;
  return static_cast<std::int64_t>(value);
}

/// The value of the field `name` of a record, in the unit of its table (sim/records.hpp).
template <typename Record>
double FieldValue(std::span<const sim::RecordField<Record>> fields, std::string_view name, const Record& record) {
  for (const auto& field : fields) {
    if (field.name == name) return field.value(record);
  }
  throw std::logic_error(fmt::format("no record field '{}'", name));
}

/// One event as the simulate JSON lists it, from the event field table (sim::EventFields()): the
/// kind and phase by name, every other field by its name, and the fields before_X and after_X as
/// X in the objects "before" and "after".
nlohmann::json EventJson(const sim::EventRecord& e) {
  nlohmann::json json{{"before", nlohmann::json::object()}, {"after", nlohmann::json::object()}};
  for (const auto& field : sim::EventFields()) {
    const std::string_view name = field.name;
    if (name == "kind") {
      json["name"] = sim::EventName(e.kind);
    } else if (name == "phase") {
      json["phase"] = sim::PhaseName(e.phase);
    } else if (name.starts_with("before_")) {
      json["before"][std::string(name.substr(7))] = FieldJson(field, e);
    } else if (name.starts_with("after_")) {
      json["after"][std::string(name.substr(6))] = FieldJson(field, e);
    } else {
      json[std::string(name)] = FieldJson(field, e);
    }
  }
  return json;
}

}  // namespace

nlohmann::json SimulateJson(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result,
                            const std::vector<sim::EventRecord>& events, double wall_time_s, const std::string& output_path) {
  const EndOfLifeComparison eol = CompareEndOfLife(scenario, design, result);
  const auto& sim = result.end_of_life;
  nlohmann::json listed = nlohmann::json::array();
  for (const auto& e : events) listed.push_back(EventJson(e));
  nlohmann::json json = {
      {"scenario", scenario.path},
      {"mass_flow", MassFlowName(scenario.simulation.mass_flow)},
      {"rewarming", RewarmingName(scenario.simulation.rewarming)},
      {"gas_model", GasModelWord(scenario.gas.model)},
      {"regulator", RegulatorName(scenario.feed_line.regulator)},
      {"tank_fill", FillName(scenario.tank.fill)},
      {"heat_transfer", ChoiceWord(scenario.tank.heat_transfer)},
      {"initial",
       {{"pressure_Pa", result.initial.pressure_Pa},
        {"temperature_K", result.initial.temperature_K},
        {"gas_mass_kg", result.initial.gas_mass_kg}}},
      {"correction_interval_s", result.correction_interval_s},
      {"corrections_simulated", result.corrections_simulated},
      {"corrections_supported", result.corrections_supported},
      {"termination", static_cast<int>(result.termination)},
      {"termination_message", result.termination_message},
      {"corrections_designed", scenario.mission.corrections},
      {"regulator_dropout_time_s", OptionalNumber(result.regulator_dropout_time_s)},
      {"tank_exhausted_time_s", OptionalNumber(result.tank_exhausted_time_s)},
      {"end_of_life",
       {{"correction", result.end_of_life_correction},
        {"simulated",
         {{"pressure_Pa", sim.pressure_Pa},
          {"temperature_K", sim.temperature_K},
          {"gas_mass_kg", sim.gas_mass_kg},
          {"residual_fraction", eol.simulated_residual_fraction}}},
        {"closed_form",
         {{"pressure_Pa", eol.closed_form.end_pressure_Pa},
          {"temperature_K", eol.closed_form.end_temperature_K},
          {"gas_mass_kg", eol.closed_form.end_gas_mass_kg},
          {"residual_fraction", eol.closed_form_residual_fraction}}},
        {"relative_difference",
         {{"pressure", RelativeDifference(sim.pressure_Pa, eol.closed_form.end_pressure_Pa)},
          {"temperature", RelativeDifference(sim.temperature_K, eol.closed_form.end_temperature_K)},
          {"gas_mass", RelativeDifference(sim.gas_mass_kg, eol.closed_form.end_gas_mass_kg)},
          {"residual_fraction", RelativeDifference(eol.simulated_residual_fraction, eol.closed_form_residual_fraction)}}}}},
      {"attitude",
       {{"max_correction_error_deg", result.max_correction_error_deg},
        {"max_supported_correction_error_deg", result.max_supported_correction_error_deg},
        {"final_angle_deg", result.final_angle_deg},
        {"max_cross_axis_error_deg", result.max_cross_axis_error_deg},
        {"max_delta_v_m_per_s",
         result.max_delta_v_m_per_s ? nlohmann::json(*result.max_delta_v_m_per_s) : nlohmann::json(nullptr)}}},
      {"integrator",
       {{"steps", result.counters.steps},
        {"rhs_evaluations", result.counters.rhs_evaluations},
        {"root_evaluations", result.counters.root_evaluations},
        {"events", result.events},
        {"reinitialisations", result.counters.reinitialisations},
        {"stiff_phases", result.wall.stiff_phases},
        {"method", IntegratorDescription(scenario.simulation.integrator)},
        {"relative_tolerance", scenario.simulation.relative_tolerance},
        {"absolute_tolerance_scale", scenario.simulation.absolute_tolerance_scale}}},
      {"events", listed},
      {"events_listed_max", kListedEvents},
      {"wall_time_s", wall_time_s},
      {"output", output_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(output_path)},
  };
  // With a leak (tank.leak_rate_scc_per_s > 0) only: the gas it took by the end of life.
  if (scenario.tank.leak_rate_scc_per_s > 0.0) json["leaked_gas_kg"] = result.leaked_gas_kg;
  // Only where a correction was not supported: the first, and why (sim::MissionResult::Unsupported).
  if (const auto& first = result.first_unsupported) {
    json["first_unsupported"] = {{"correction", first->correction},
                                 {"achieved_angle_deg", first->achieved_angle_deg},
                                 {"angle_error_deg", first->angle_error_deg},
                                 {"reason", first->reason}};
  }
  // With a timeline ([[maneuver]]) only: each entry's replay beside its closed form (models/budget.hpp).
  if (!result.timeline.empty()) {
    nlohmann::json budget = nlohmann::json::array();
    for (const sim::EntryLedger& line : result.timeline) {
      nlohmann::json item({{"kind", ManeuverKindName(line.kind)},
                        {"entry", line.entry},
                        {"count", line.count},
                        {"closed_form_gas_kg", line.closed_form_gas_kg},
                        {"replay_gas_kg", line.replay_gas_kg},
                        {"relative_difference", RelativeDifference(line.replay_gas_kg, line.closed_form_gas_kg)},
                        {"pulses", line.pulses},
                        {"worst_pointing_error_deg", line.worst_pointing_error_rad * kDegreesPerRadian},
                        {"time_outside_deadband_s", line.time_outside_deadband_s}});
      if (line.kind == ManeuverKind::kHold) {
        item["worst_pointing_error_after_acquisition_deg"] = line.worst_pointing_error_acquired_rad * kDegreesPerRadian;
      }
      budget.push_back(item);
    }
    json["budget"] = budget;
  }
  if (result.timeline_end) {
    const sim::MissionResult::TimelineEnd& end = *result.timeline_end;
    const double left_kg = result.end_state.gas_mass_kg;
    json["timeline_end"] = {{"time_s", end.time_s},
                            {"gas_mass_kg", left_kg},
                            {"closed_form_gas_mass_kg", end.closed_form_gas_mass_kg},
                            {"relative_difference", RelativeDifference(left_kg, end.closed_form_gas_mass_kg)},
                            {"residual_at_final_pressure_kg", design.residual_fraction * design.initial_gas_mass_kg}};
  }
  return json;
}

std::string SimulateReport(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result,
                           const std::vector<sim::EventRecord>& events, double wall_time_s, const std::string& output_path) {
  std::string out;
  const auto line = [&out](const std::string& text) { out += text + "\n"; };
  const int designed = scenario.mission.corrections;
  const double per_correction = 1.0 / std::max(1, result.corrections_simulated);
  line(fmt::format("coldgas simulate: {}", scenario.title));
  line(fmt::format("  scenario {}", scenario.path));
  line(fmt::format("  mass flow \"{}\", re-warming \"{}\", one correction every {:.1f} s ({:.3f} days)",
                   MassFlowName(scenario.simulation.mass_flow),
                   scenario.tank.heat_transfer == TankHeatTransfer::kWall ? "by the tank wall"
                                                                          : RewarmingName(scenario.simulation.rewarming),
                   result.correction_interval_s, result.correction_interval_s / 86400.0));
  line(fmt::format("  t_1 = {:.4f} s, t_d = {:.4f} s, p_i = {:.4f} bar, p_f = {:.4f} bar, m_i = {:.5f} kg",
                   design.firing_time_s, design.coast_time_s, design.initial_pressure_Pa / 1e5,
                   design.final_pressure_Pa / 1e5, design.initial_gas_mass_kg));
  line(fmt::format("  tank at t = 0: p = {:.4f} bar, m = {:.5f} kg, T = {:.2f} K (gas model \"{}\" {}, fill \"{}\", "
                   "regulator \"{}\")",
                   result.initial.pressure_Pa / 1e5, result.initial.gas_mass_kg, result.initial.temperature_K,
                   GasModelWord(scenario.gas.model), scenario.gas.name, FillName(scenario.tank.fill),
                   RegulatorName(scenario.feed_line.regulator)));
  line("");
  line("REPLAY");
  line(fmt::format("  corrections simulated          {}", result.corrections_simulated));
  line(fmt::format("  ended                          {}", result.termination_message));
  const bool closed_loop = scenario.simulation.control == ControlMode::kClosedLoop;
  line(fmt::format("  corrections supported          {} ({}; designed N_c = {})", result.corrections_supported,
                   closed_loop ? "closed loop: each turn stopped on its angle" : "regulator holding p_0b through both jets",
                   designed));
  if (const auto& first = result.first_unsupported) {
    line(fmt::format("  first not supported            {}", first->reason));
  }
  line(result.regulator_dropout_time_s
           ? fmt::format("  regulator dropout              t = {:.9g} s (day {:.3f})", *result.regulator_dropout_time_s,
                         *result.regulator_dropout_time_s / 86400.0)
           : std::string("  regulator dropout              none"));
  line(result.tank_exhausted_time_s
           ? fmt::format("  tank exhausted                 t = {:.9g} s (day {:.3f})", *result.tank_exhausted_time_s,
                         *result.tank_exhausted_time_s / 86400.0)
           : std::string("  tank exhausted                 never"));
  if (scenario.tank.leak_rate_scc_per_s > 0.0) {
    line(fmt::format("  leak                           {:.6g} kg by the {} ({:.3f} % of the load; the sizing "
                     "budgets {:.6g} kg)",
                     result.leaked_gas_kg, result.timeline_end ? "timeline's end" : "end of life",
                     100.0 * result.leaked_gas_kg / result.initial.gas_mass_kg, design.leaked_gas_kg));
  }
  line(fmt::format("  correction error               max {:.3e} deg (supported corrections: {:.3e} deg), last "
                   "correction {:.9f} deg",
                   result.max_correction_error_deg, result.max_supported_correction_error_deg, result.final_angle_deg));
  if (scenario.simulation.attitude == AttitudeModel::kThreeAxis) {
    line(fmt::format("  three axes                     worst cross-axis error {:.3e} deg, largest delta-v {}",
                     result.max_cross_axis_error_deg,
                     result.max_delta_v_m_per_s ? fmt::format("{:.3e} m/s", *result.max_delta_v_m_per_s)
                                                : std::string("(no satellite.mass_kg)")));
  }
  line(fmt::format("  integrator                     {}: {} steps, {} RHS, {} root evaluations ({:.1f} / {:.1f} / {:.1f} per "
                   "correction), {} events",
                   IntegratorDescription(scenario.simulation.integrator),
                   result.counters.steps, result.counters.rhs_evaluations, result.counters.root_evaluations,
                   result.counters.steps * per_correction, result.counters.rhs_evaluations * per_correction,
                   result.counters.root_evaluations * per_correction, result.events));
  line(fmt::format("  wall time                      {:.3f} ms", wall_time_s * 1e3));
  if (!events.empty()) {
    line("");
    line(fmt::format("EVENTS{}", events.size() == kListedEvents ? fmt::format(" (first {})", kListedEvents) : ""));
    const auto fields = sim::EventFields();
    for (const auto& e : events) {
      // At a regulator dropout the thrust is continuous (p_0 = p_0b on both sides); what changes is
      // that it falls with the tank from then on: say that, not "0.15 N -> 0.15 N" (issue 14).
      const double before = FieldValue(fields, "before_thrust_N", e), after = FieldValue(fields, "after_thrust_N", e);
      const std::string thrust =
          e.kind == sim::EventKind::kRegulatorDropout && std::abs(before - after) <= 1e-9 * std::abs(before)
              ? fmt::format("thrust {:.6g} N, from here falling with the tank pressure", before)
              : fmt::format("thrust {:.6g} N -> {:.6g} N", before, after);
      line(fmt::format("  {:<18} correction {:>6} {:<10} t = {:.9g} s (local {:.9f} s): p {:.6g} Pa, {}",
                       sim::EventName(e.kind), e.correction, sim::PhaseName(e.phase), FieldValue(fields, "time_s", e),
                       FieldValue(fields, "local_time_s", e), FieldValue(fields, "before_pressure_Pa", e), thrust));
    }
  }
  if (!result.timeline.empty()) {
    line("");
    line("TIMELINE: each [[maneuver]] entry's replay against its closed form (models/budget.hpp)");
    line(fmt::format("  {:<9} {:>5} {:>7} {:>16} {:>16} {:>11} {:>9} {:>16}", "kind", "entry", "count",
                     "closed form [kg]", "replay [kg]", "rel. diff.", "pulses", "worst error [deg]"));
    for (const sim::EntryLedger& entry : result.timeline) {
      line(fmt::format("  {:<9} {:>5} {:>7} {:>16.9g} {:>16.9g} {:>11.3e} {:>9} {:>16.3e}", ManeuverKindName(entry.kind),
                       entry.entry, entry.count, entry.closed_form_gas_kg, entry.replay_gas_kg,
                       RelativeDifference(entry.replay_gas_kg, entry.closed_form_gas_kg), entry.pulses,
                       entry.worst_pointing_error_rad * kDegreesPerRadian));
    }
  }
  if (result.timeline_end) {  // a timeline: its budget against the tank where it ended
    const sim::MissionResult::TimelineEnd& end = *result.timeline_end;
    const double left_kg = result.end_state.gas_mass_kg;
    line("");
    line(fmt::format("TIMELINE END (day {:.3f}{}): the tank's gas, replay vs closed form (the gas loaded less the "
                     "budget's closed forms of what was flown)",
                     end.time_s / 86400.0, result.termination == sim::Termination::kDesignFailed ? ", where it stopped" : ""));
    line(fmt::format("  {:<18} {:>20} {:>20} {:>14}", "", "closed form", "replay", "relative diff."));
    line(fmt::format("  {:<18} {:>20.12g} {:>20.12g} {:>14.3e}", "gas mass [kg]", end.closed_form_gas_mass_kg,
                     left_kg, RelativeDifference(left_kg, end.closed_form_gas_mass_kg)));
    const double residual_kg = design.residual_fraction * design.initial_gas_mass_kg;  // at p_f, without the margin
    line(fmt::format("  {:<18} {:>20.12g}   (x_m m_i, the gas at p_f: the replay leaves {:.4g} times it; the "
                     "margin, {:.6g} kg, is in the closed form's)",
                     "x_m m_i [kg]", residual_kg, left_kg / residual_kg,
                     design.residual_gas_mass_kg - residual_kg));
    line("");
    line(result.termination == sim::Termination::kDesignFailed
             ? fmt::format("The design does not fly the timeline: {}.", result.termination_message)
             : fmt::format("The design flies the timeline: {} slews supported of {}, every hold and detumble finished.",
                           result.corrections_supported, designed));
    if (!output_path.empty()) line(fmt::format("Result file: {}", output_path));
    return out;
  }
  const EndOfLifeComparison eol = CompareEndOfLife(scenario, design, result);
  const auto& s = result.end_of_life;
  line("");
  line(fmt::format("END OF LIFE (end of the last jet of correction {}): closed form (eq. 2.37-2.39) vs replay",
                   result.end_of_life_correction));
  line(fmt::format("  {:<18} {:>20} {:>20} {:>14}", "", "closed form", "replay", "relative diff."));
  const auto row = [&](const char* name, double closed, double replayed) {
    line(fmt::format("  {:<18} {:>20.12g} {:>20.12g} {:>14.3e}", name, closed, replayed, RelativeDifference(replayed, closed)));
  };
  row("pressure [Pa]", eol.closed_form.end_pressure_Pa, s.pressure_Pa);
  row("temperature [K]", eol.closed_form.end_temperature_K, s.temperature_K);
  row("gas mass [kg]", eol.closed_form.end_gas_mass_kg, s.gas_mass_kg);
  row("residual fraction", eol.closed_form_residual_fraction, eol.simulated_residual_fraction);
  if (scenario.tank.leak_rate_scc_per_s > 0.0) {
    line("  (the closed form carries no leak: it loads m_i and takes N_c m_s; the sizing's leak budget is the rest)");
  }
  line("");
  const bool depleted = scenario.simulation.continue_until_depleted;
  if (depleted || result.corrections_supported < result.corrections_simulated) {
    line(fmt::format("The design supports {} corrections (designed for N_c = {}).", result.corrections_supported, designed));
  } else {
    line(fmt::format("The design supports at least {} corrections (designed for N_c = {}; "
                     "set simulation.continue_until_depleted = true to find how many).",
                     result.corrections_supported, designed));
  }
  if (!output_path.empty()) line(fmt::format("Result file: {}", output_path));
  return out;
}

}  // namespace coldgas
