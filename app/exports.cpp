// coldgas export gmat|basilisk: the sized design as a GMAT script fragment, or as a Basilisk Python
// module / JSON thruster description (docs/results-format.md, "Exports").
//
// What coldgas's model says after the regulator drops out (the tank below p_f): the nozzles are
// fed from the tank through the line, p_0 = p_tank/(p_f/p_0b) (models/feed.hpp), the thrust is
// F = a p_0 - b (eq. 4.2, independent of the gas temperature) and the mass flow is the sized mdot
// scaled by p_0/p_0b, or eq. 4.45 at the tank temperature (simulation.mass_flow = "stagnation"):
// mdot = q p_0 either way. Isp = F/(mdot g0) = a/(q g0) - b/(q g0 p_0). Above p_f the regulator
// holds p_0b: F = F_e, Isp = F_e/(mdot g0).
//
// GMAT (nasa/GMAT, src/base/hardware/ChemicalThruster.cpp, CalculateThrustAndIsp) takes the tank
// pressure P in kPa: F = C1 + C2 P + {C3 + C4 P + C5 P^2 + C6 P^C7 + C8 P^C9 + C10 P^C11 +
// C12 C13^(C14 P)} (T/T_ref)^(1 + C15 + C16 P), the Isp the same with K. coldgas's laws are of that
// form exactly: C1 = -b, C2 = a/(p_f/p_0b) per kPa; K3 = a/(q g0), K6 P^K7 with K7 = -1.
//
// Basilisk (AVSLab/basilisk, ThrusterDynamicEffector::computeBlowDownDecay) takes polynomials in
// the tank's fuel mass: those are fitted to the replay's jet steps after the dropout.
#include "app/exports.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "models/equation_of_state.hpp"
#include "models/errors.hpp"
#include "models/feed.hpp"
#include "models/fluids/fluid.hpp"
#include "models/nozzle.hpp"
#include "models/polynomial_fit.hpp"
#include "models/reference_gas.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorder.hpp"
#include "scenario/choices.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {

namespace {

constexpr double kCelsiusOffset_K = 273.15;
/// GMAT's ChemicalTank refuses a RefTemperature of magnitude at or below this, in degrees C
/// (ChemicalTank.cpp, ZERO_REFERENCE_TEMPERATURE_THRESHOLD).
constexpr double kGmatZeroReferenceTemperature_C = 0.01;
constexpr int kFitDegree = 2;          // quadratic: three Basilisk coefficients
constexpr int kSecantCheckPoints = 201;  // tank masses checked against the pressure line (GMAT)

/// The nozzle law the replay uses (sim/mission.cpp MakePlant), from the scenario and its sizing.
NozzleFlowLaw FlowLaw(const Scenario& s, const SizingResult& d) {
  return MakeNozzleFlowLaw(d.throat_area_m2, d.exit_mach, s.satellite.ambient_pressure_Pa, d.thrust_coefficient_factor,
                           s.gas.heat_capacity_ratio, s.gas.gas_constant_J_per_kgK, s.satellite.temperature_K,
                           d.stagnation_pressure_Pa, d.thrust_N, d.mass_flow_kg_per_s,
                           s.simulation.mass_flow == MassFlowModel::kStagnation);
}

/// Thrust and Isp of one nozzle fed from the tank at p_tank < p_f (unregulated), gas at T.
struct Performance {
  double thrust_N;
  double isp_s;
};
Performance Unregulated(const NozzleFlowLaw& law, double line_ratio, double tank_pressure_Pa, double temperature_K) {
  const NozzleFlow flow = OffDesignFlow(law, tank_pressure_Pa / line_ratio, temperature_K);
  return {flow.thrust_N, flow.thrust_N / (flow.mass_flow_kg_per_s * kStandardGravity_m_per_s2)};
}

double DesignIsp(const NozzleFlowLaw& law, double temperature_K) {
  const NozzleFlow flow = DesignPointFlow(law, temperature_K);
  return flow.thrust_N / (flow.mass_flow_kg_per_s * kStandardGravity_m_per_s2);
}

/// The lowest tank pressure of the stated ranges: F = a p_0 - b = kLowestThrustFraction F_e.
double LowestFitPressure(const NozzleFlowLaw& law, double line_ratio) {
  return (kLowestThrustFraction * law.design_thrust_N + law.thrust_offset_N) / law.thrust_per_pressure_m2 * line_ratio;
}

/// The tank's gas mass at (p, T) in V under the replay's equation of state (gas.model).
double TankMass(const Scenario& s, double pressure_Pa, double temperature_K, double volume_m3) {
  if (s.gas.model == GasModel::kReference) {
    const std::optional<Gas> gas = GasFromName(s.gas.name);
    if (!gas) {
      throw NoSolutionError("gas.model", fmt::format("no reference equation of state for the gas '{}' (nitrogen, "
                                                     "helium or argon)", s.gas.name));
    }
    return TankMassAtPressure(ReferenceGas{&FluidOf(*gas)}, pressure_Pa, temperature_K, volume_m3);
  }
  return TankMassAtPressure(IdealGas{s.gas.gas_constant_J_per_kgK, s.gas.heat_capacity_ratio}, pressure_Pa,
                            temperature_K, volume_m3);
}

/// The tank's pressure of m at T in V under the replay's equation of state.
double TankPressureOf(const Scenario& s, double mass_kg, double temperature_K, double volume_m3) {
  if (s.gas.model == GasModel::kReference) {
    return TankPressure(ReferenceGas{&FluidOf(*GasFromName(s.gas.name))}, mass_kg, temperature_K, volume_m3);
  }
  return TankPressure(IdealGas{s.gas.gas_constant_J_per_kgK, s.gas.heat_capacity_ratio}, mass_kg, temperature_K,
                      volume_m3);
}

/// The gas the replay loads (tank.fill): the sized m_i, or the equation of state's mass at p_i, T_i.
double LoadedGasMass(const Scenario& s, const SizingResult& d) {
  if (s.tank.fill == TankFill::kMass) return d.initial_gas_mass_kg;
  return TankMass(s, d.initial_pressure_Pa, s.satellite.temperature_K, d.tank_volume_m3);
}

GmatCoefficients GmatJet(const NozzleFlowLaw& law, double line_ratio, double temperature_K) {
  // q: the mass flow per unit nozzle inlet pressure (linear in p_0 in both mass-flow models).
  const double q_kg_per_sPa = OffDesignFlow(law, law.design_pressure_Pa, temperature_K).mass_flow_kg_per_s /
                              law.design_pressure_Pa;
  const double q_g0 = q_kg_per_sPa * kStandardGravity_m_per_s2;
  const double a = law.thrust_per_pressure_m2;
  const double b = law.thrust_offset_N;
  GmatCoefficients g;
  g.c[0] = -b;                      // C1 [N]
  g.c[1] = a / line_ratio * 1e3;    // C2 [N/kPa]: p_0 = P/(p_f/p_0b), P in kPa
  g.k[2] = a / q_g0;                // K3 [s]
  if (b != 0.0) {
    g.k[5] = -b * line_ratio / (q_g0 * 1e3);  // K6 [s kPa]
    g.k[6] = -1.0;                            // K7: P^-1
  }
  g.k[14] = -1.0;  // K15: the bracket's temperature factor is (T/T_ref)^(1 + K15) = 1
  return g;
}

/// The FuelDensity that puts m in V exactly, rounded up until GMAT's Volume - FuelMass/FuelDensity
/// is not negative in double arithmetic (ChemicalTank::Validate refuses it below 0).
double GasDensityFilling(double mass_kg, double volume_m3) {
  double density = mass_kg / volume_m3;
  while (volume_m3 - mass_kg / density < 0.0) density = std::nextafter(density, std::numeric_limits<double>::infinity());
  return density;
}

}  // namespace

JetPerformance JetPerformanceAt(const Scenario& scenario, const SizingResult& design, double tank_pressure_Pa,
                                double temperature_K) {
  const NozzleFlowLaw law = FlowLaw(scenario, design);
  const FeedSystem feed{design.stagnation_pressure_Pa, design.final_pressure_Pa, design.feed_line_stagnation_ratio};
  NozzleFlow flow;
  switch (FeedFor(feed, tank_pressure_Pa, false, CutoffPressure(law))) {
    case Feed::kRegulated: flow = DesignPointFlow(law, temperature_K); break;
    case Feed::kUnregulated: flow = OffDesignFlow(law, NozzleInletPressure(feed, Feed::kUnregulated, tank_pressure_Pa), temperature_K); break;
    case Feed::kExhausted: return {};
  }
  return {flow.thrust_N, flow.mass_flow_kg_per_s, flow.thrust_N / (flow.mass_flow_kg_per_s * kStandardGravity_m_per_s2)};
}

std::vector<JetPerformance> SizedJetFlow(const Scenario& scenario, std::span<const double> tank_pressure_Pa,
                                         std::span<const double> tank_temperature_K) {
  RequireNoTimeline(scenario, "jet_flow");
  const SizingResult design = SizeDesign(scenario);
  std::vector<JetPerformance> jets;
  jets.reserve(tank_pressure_Pa.size());
  for (std::size_t i = 0; i < tank_pressure_Pa.size(); ++i) {
    jets.push_back(JetPerformanceAt(scenario, design, tank_pressure_Pa[i], tank_temperature_K[i]));
  }
  return jets;
}

namespace {

/// The replay's jet samples after the regulator dropped out, while the thrust is above the
/// fit's floor: (remaining gas mass, tank pressure, tank temperature, thrust).
class BlowdownSamples final : public sim::MissionRecorder {
 public:
  BlowdownSamples(double final_pressure_Pa, double lowest_thrust_N)
      : final_pressure_Pa_(final_pressure_Pa), lowest_thrust_N_(lowest_thrust_N) {}
  void OnCorrection(const sim::CorrectionRecord&) override {}
  void OnSample(const sim::Sample& s) override {
    const bool jet = s.phase == sim::Phase::kFirstJet || s.phase == sim::Phase::kSecondJet;
    if (jet && s.tank.pressure_Pa < final_pressure_Pa_ && s.thrust_N >= lowest_thrust_N_) samples.push_back(s);
  }
  std::vector<sim::Sample> samples;

 private:
  double final_pressure_Pa_;
  double lowest_thrust_N_;
};

GmatModel MakeGmatModel(const Scenario& scenario, const SizingResult& design) {
  const NozzleFlowLaw law = FlowLaw(scenario, design);
  const double line_ratio = design.feed_line_stagnation_ratio;
  const double temperature_K = scenario.satellite.temperature_K;
  const double temperature_C = temperature_K - kCelsiusOffset_K;
  const bool reference_valid = std::abs(temperature_C) > kGmatZeroReferenceTemperature_C;
  const double reference_C = reference_valid ? temperature_C : 1.0;
  const double final_kPa = design.final_pressure_Pa / 1e3;
  const double cutoff_kPa = CutoffPressure(law) * line_ratio / 1e3;
  const GmatCoefficients jet = GmatJet(law, line_ratio, temperature_K);
  const double loaded_kg = LoadedGasMass(scenario, design);
  const double density = GasDensityFilling(loaded_kg, design.tank_volume_m3);
  // Below the dropout mass m_d (p_f at T_i in V) the tank pressure is the gas's: the line
  // P = p_f m/m_d, exact for the perfect gas at T_i, checked against the reference equation's.
  const double dropout_kg = TankMass(scenario, design.final_pressure_Pa, temperature_K, design.tank_volume_m3);
  const double kPa_per_kg = final_kPa / dropout_kg;
  const double lowest_kg = TankMass(scenario, LowestFitPressure(law, line_ratio), temperature_K, design.tank_volume_m3);
  double line_error = 0.0;
  for (int i = 0; i < kSecantCheckPoints; ++i) {
    const double m = std::lerp(lowest_kg, dropout_kg, static_cast<double>(i) / (kSecantCheckPoints - 1));
    const double p_kPa = TankPressureOf(scenario, m, temperature_K, design.tank_volume_m3) / 1e3;
    line_error = std::max(line_error, std::abs(kPa_per_kg * m / p_kPa - 1.0));
  }
  const int per_jet = scenario.thrusters.count / 2;

  GmatModel m;
  m.line_ratio = line_ratio;
  m.temperature_K = temperature_K;
  m.temperature_C = temperature_C;
  m.reference_valid = reference_valid;
  m.reference_C = reference_C;
  m.final_kPa = final_kPa;
  m.cutoff_kPa = cutoff_kPa;
  m.jet = jet;
  m.loaded_kg = loaded_kg;
  m.density = density;
  m.dropout_kg = dropout_kg;
  m.kPa_per_kg = kPa_per_kg;
  m.lowest_kg = lowest_kg;
  m.line_error = line_error;
  m.per_jet = per_jet;
  m.design_isp_s = DesignIsp(law, temperature_K);
  return m;
}

BasiliskModel MakeBasiliskModel(const Scenario& scenario, const SizingResult& design) {
  const NozzleFlowLaw law = FlowLaw(scenario, design);
  const double line_ratio = design.feed_line_stagnation_ratio;
  // The replay past the end of life: three times the designed corrections, every integrator step.
  SimulationParams replay = scenario.simulation;
  replay.output = OutputLevel::kFull;
  replay.corrections = 3 * scenario.mission.corrections;
  replay.continue_until_depleted = false;
  BlowdownSamples recorder(design.final_pressure_Pa, kLowestThrustFraction * design.thrust_N);
  const sim::MissionResult result = sim::ReplayMission(scenario, replay, design, recorder);
  if (recorder.samples.size() < 2 * (kFitDegree + 1)) {
    throw NoSolutionError("export basilisk",
                          fmt::format("{}: the replay of {} corrections has {} jet steps after the regulator dropout "
                                      "(thrust above {:.0f}% of F_e): too few to fit",
                                      scenario.path, *replay.corrections, recorder.samples.size(), kLowestThrustFraction * 100));
  }
  std::vector<double> mass_kg, thrust_N, isp_s;
  for (const sim::Sample& s : recorder.samples) {
    mass_kg.push_back(s.tank.gas_mass_kg);
    thrust_N.push_back(s.thrust_N);
    isp_s.push_back(Unregulated(law, line_ratio, s.tank.pressure_Pa, s.tank.temperature_K).isp_s);
  }
  BasiliskModel model;
  model.thrust_fit = FitPolynomial(mass_kg, thrust_N, kFitDegree);
  model.isp_fit = FitPolynomial(mass_kg, isp_s, kFitDegree);
  model.thrust_descending.assign(model.thrust_fit.coefficients.rbegin(), model.thrust_fit.coefficients.rend());
  model.isp_descending.assign(model.isp_fit.coefficients.rbegin(), model.isp_fit.coefficients.rend());
  model.max_thrust_N = design.thrust_N;
  model.steady_isp_s = DesignIsp(law, scenario.satellite.temperature_K);
  model.area_nozzle_m2 = design.exit_area_m2;
  model.samples = recorder.samples.size();
  model.corrections_replayed = *replay.corrections;
  model.prop_mass_init_kg = result.initial.gas_mass_kg;
  model.tank_radius_m = design.tank_diameter_m / 2.0;
  // The couples (the report's layout): the maneuver axis is body z, the arm R_a along x. Jet "+"
  // turns the satellite about +z: a nozzle at (+R_a, 0, 0) pushing +y and one at (-R_a, 0, 0)
  // pushing -y (r x F = +R_a F z for both); jet "-" is the same with the forces reversed.
  const int per_jet = scenario.thrusters.count / 2;
  const double arm_m = scenario.satellite.thruster_arm_m;
  for (const int sign : {+1, -1}) {
    for (int j = 0; j < per_jet; ++j) {
      const double side = j % 2 == 0 ? 1.0 : -1.0;
      model.nozzles.push_back({fmt::format("CG{}{}", sign > 0 ? "P" : "M", j + 1),
                               fmt::format("jet{}_{}", sign > 0 ? "plus" : "minus", j + 1), sign > 0 ? "+" : "-",
                               {side * arm_m, 0.0, 0.0}, {0.0, sign * side, 0.0}});
    }
  }
  return model;
}


}  // namespace

std::string ExportFormat(const ExportRequest& request) {
  if (request.target == "gmat") {
    if (!request.format.empty()) {
      throw ScenarioError(fmt::format("export gmat: --format {} is for basilisk only (gmat writes a GMAT script)",
                                      request.format));
    }
    return "script";
  }
  if (!request.format.empty()) return request.format;
  const std::string& path = request.output_path;
  return path.size() >= 3 && path.compare(path.size() - 3, 3, ".py") == 0 ? "python" : "json";
}

ExportOutcome RunExport(const ExportRequest& request) {
  ExportOutcome outcome;
  outcome.format = ExportFormat(request);
  outcome.scenario = LoadScenario(request.scenario_path, request.overrides);
  RequireNoTimeline(outcome.scenario, "coldgas export");
  outcome.design = SizeDesign(outcome.scenario);
  if (outcome.format == "script") {
    outcome.gmat = MakeGmatModel(outcome.scenario, outcome.design);
  } else {
    outcome.basilisk = MakeBasiliskModel(outcome.scenario, outcome.design);
  }
  return outcome;
}

}  // namespace coldgas
