// coldgas simulate: size the scenario, replay its mission in time, compare the end of life with
// the closed forms (eq. 2.40-2.42), optionally write the HDF5 result file.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "models/sizing.hpp"
#include "models/tank.hpp"
#include "sim/mission.hpp"
#include "tools/cli/commands.hpp"
#include "tools/io/result_file.hpp"
#include "tools/io/scenario.hpp"
#include "tools/io/sizing_report.hpp"

namespace coldgas {

namespace {

constexpr std::size_t kListedEvents = 100;  // events listed in the JSON / report; all go to the file

std::string IntegratorDescription(IntegratorMethod method) {
  switch (method) {
    case IntegratorMethod::kArkodeErk: return "ARKODE ERK, Dormand-Prince 5(4)";
    case IntegratorMethod::kCvodeAdams: return "CVODE Adams-Moulton, fixed-point iteration";
    case IntegratorMethod::kCvodeBdf: return "CVODE BDF, Newton with dense direct solver";
  }
  return "unknown";
}

/// Keeps the first events for the report and passes every row on to the file, if any.
class SimulateRecorder final : public sim::MissionRecorder {
 public:
  explicit SimulateRecorder(sim::MissionRecorder* file) : file_(file) {}
  void OnCorrection(const sim::CorrectionRecord& row) override {
    if (file_) file_->OnCorrection(row);
  }
  void OnEvent(const sim::EventRecord& event) override {
    if (events.size() < kListedEvents) events.push_back(event);
    if (file_) file_->OnEvent(event);
  }
  void OnSample(const sim::Sample& sample) override {
    if (file_) file_->OnSample(sample);
  }
  std::vector<sim::EventRecord> events;

 private:
  sim::MissionRecorder* file_;
};

const char* MassFlowName(MassFlowModel model) { return model == MassFlowModel::kDesign ? "design" : "stagnation"; }
const char* RewarmingName(RewarmingModel model) {
  return model == RewarmingModel::kEquilibrium ? "equilibrium" : "relaxation";
}

double RelativeDifference(double simulated, double reference) { return (simulated - reference) / reference; }

nlohmann::json OptionalNumber(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json EventStateJson(const sim::EventState& s) {
  constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
  return {{"pressure_Pa", s.tank.pressure_Pa},
          {"temperature_K", s.tank.temperature_K},
          {"gas_mass_kg", s.tank.gas_mass_kg},
          {"angle_deg", s.angle_rad * kDegreesPerRadian},
          {"rate_deg_per_s", s.rate_rad_per_s * kDegreesPerRadian},
          {"thrust_N", s.thrust_N},
          {"mass_flow_kg_per_s", s.mass_flow_kg_per_s}};
}

/// The end of life the closed forms give: eq. 2.37-2.39 at n = N_c (= 2.40-2.42).
struct EndOfLifeComparison {
  TankClosedForm closed_form;
  double simulated_residual_fraction;
  double closed_form_residual_fraction;
};

EndOfLifeComparison CompareEndOfLife(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result) {
  EndOfLifeComparison c{};
  c.closed_form = TankAfterCorrections(result.end_of_life_correction, design.initial_gas_mass_kg, design.gas_per_correction_kg,
                                       design.initial_pressure_Pa, scenario.satellite.temperature_K,
                                       scenario.gas.heat_capacity_ratio);
  c.simulated_residual_fraction = result.end_of_life.gas_mass_kg / design.initial_gas_mass_kg;
  c.closed_form_residual_fraction = c.closed_form.end_gas_mass_kg / design.initial_gas_mass_kg;
  return c;
}

nlohmann::json SimulateJson(const Scenario& scenario, const SizingResult& design, const sim::MissionResult& result,
                            const std::vector<sim::EventRecord>& events, double wall_time_s, const std::string& output_path) {
  const EndOfLifeComparison eol = CompareEndOfLife(scenario, design, result);
  const auto& sim = result.end_of_life;
  nlohmann::json listed = nlohmann::json::array();
  for (const auto& e : events) {
    listed.push_back({{"name", sim::EventName(e.kind)},
                      {"correction", e.correction},
                      {"phase", sim::PhaseName(e.phase)},
                      {"time_s", e.time_s},
                      {"local_time_s", e.local_time_s},
                      {"before", EventStateJson(e.before)},
                      {"after", EventStateJson(e.after)}});
  }
  return {
      {"scenario", scenario.path},
      {"mass_flow", MassFlowName(scenario.simulation.mass_flow)},
      {"rewarming", RewarmingName(scenario.simulation.rewarming)},
      {"correction_interval_s", result.correction_interval_s},
      {"corrections_simulated", result.corrections_simulated},
      {"corrections_supported", result.corrections_supported},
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
        {"final_angle_deg", result.final_angle_deg}}},
      {"integrator",
       {{"steps", result.counters.steps},
        {"rhs_evaluations", result.counters.rhs_evaluations},
        {"root_evaluations", result.counters.root_evaluations},
        {"events", result.events},
        {"reinitialisations", result.counters.reinitialisations},
        {"method", IntegratorDescription(scenario.simulation.integrator)},
        {"relative_tolerance", scenario.simulation.relative_tolerance},
        {"absolute_tolerance_scale", scenario.simulation.absolute_tolerance_scale}}},
      {"events", listed},
      {"events_listed_max", kListedEvents},
      {"wall_time_s", wall_time_s},
      {"output", output_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(output_path)},
  };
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
                   MassFlowName(scenario.simulation.mass_flow), RewarmingName(scenario.simulation.rewarming),
                   result.correction_interval_s, result.correction_interval_s / 86400.0));
  line(fmt::format("  t_1 = {:.4f} s, t_d = {:.4f} s, p_i = {:.4f} bar, p_f = {:.4f} bar, m_i = {:.5f} kg",
                   design.firing_time_s, design.coast_time_s, design.initial_pressure_Pa / 1e5,
                   design.final_pressure_Pa / 1e5, design.initial_gas_mass_kg));
  line("");
  line("REPLAY");
  line(fmt::format("  corrections simulated          {}", result.corrections_simulated));
  line(fmt::format("  corrections supported          {} (regulator holding p_0b through both jets; designed N_c = {})",
                   result.corrections_supported, designed));
  line(result.regulator_dropout_time_s
           ? fmt::format("  regulator dropout              t = {:.9g} s (day {:.3f})", *result.regulator_dropout_time_s,
                         *result.regulator_dropout_time_s / 86400.0)
           : std::string("  regulator dropout              none"));
  line(result.tank_exhausted_time_s
           ? fmt::format("  tank exhausted                 t = {:.9g} s (day {:.3f})", *result.tank_exhausted_time_s,
                         *result.tank_exhausted_time_s / 86400.0)
           : std::string("  tank exhausted                 never"));
  line(fmt::format("  correction error               max {:.3e} deg (supported corrections: {:.3e} deg), last "
                   "correction {:.9f} deg",
                   result.max_correction_error_deg, result.max_supported_correction_error_deg, result.final_angle_deg));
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
    for (const auto& e : events) {
      line(fmt::format("  {:<18} correction {:>6} {:<10} t = {:.9g} s (local {:.9f} s): p {:.6g} -> thrust {:.6g} N -> {:.6g} N",
                       sim::EventName(e.kind), e.correction, sim::PhaseName(e.phase), e.time_s, e.local_time_s,
                       e.before.tank.pressure_Pa, e.before.thrust_N, e.after.thrust_N));
    }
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

}  // namespace

int RunSimulate(const ScenarioArgs& args, const std::string& output_path) {
  const Scenario scenario = LoadScenario(args.path, args.overrides);
  spdlog::info("sizing {} (Table 4.2 case {})", args.path, SolveCase(scenario.design));
  const SizingResult design = SizeDesign(scenario);
  std::unique_ptr<ResultFileWriter> file;
  if (!output_path.empty()) file = std::make_unique<ResultFileWriter>(output_path, scenario, design, SizingJson(scenario, design));
  SimulateRecorder recorder(file.get());
  spdlog::info("replaying {} corrections ({} mass flow, {} re-warming){}", sim::ScheduledCorrections(scenario, scenario.simulation),
               MassFlowName(scenario.simulation.mass_flow), RewarmingName(scenario.simulation.rewarming),
               scenario.simulation.continue_until_depleted ? ", then on until the design fails" : "");
  const auto start = std::chrono::steady_clock::now();
  const sim::MissionResult result = sim::ReplayMission(scenario, scenario.simulation, design, recorder);
  const double wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info("{} corrections replayed in {:.3f} ms, {} supported, {} events", result.corrections_simulated,
               wall_time_s * 1e3, result.corrections_supported, result.events);
  const nlohmann::json summary = SimulateJson(scenario, design, result, recorder.events, wall_time_s, output_path);
  if (file) {
    file->Commit(summary);
    spdlog::info("wrote {}", output_path);
  }
  if (args.json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << SimulateReport(scenario, design, result, recorder.events, wall_time_s, output_path);
  }
  return 0;
}

}  // namespace coldgas
