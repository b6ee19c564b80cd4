#pragma once
/// The exports of `coldgas export gmat|basilisk` and the Python module's export: the sized design
/// as another tool's thruster model (docs/results-format.md, "Exports"): GMAT's ChemicalThruster
/// coefficients (coldgas's laws are of its form), Basilisk's blow-down polynomials (fitted).

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "models/polynomial_fit.hpp"
#include "models/sizing.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// What to export: the target, the scenario and its --set overrides, where to (empty: the text
/// alone) and in which form.
struct ExportRequest {
  std::string target;                  // "gmat" or "basilisk"
  std::string scenario_path;           // the scenario file
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order
  std::string output_path;             // empty: none (the caller prints the text); the caller writes it (io/output_file.hpp WriteWholeTextFile)
  std::string format;                  // basilisk: "json" or "python"; empty: python for -o *.py, else json
};

/// The form of the export: "script" (gmat), "json" or "python" (basilisk: --format, else by the
/// -o extension). Throws ScenarioError for --format with gmat.
std::string ExportFormat(const ExportRequest& request);

inline constexpr double kStandardGravity_m_per_s2 = 9.80665;  // g0 of Isp, as GMAT and Basilisk take it
/// The Basilisk fits and the ranges stated stop where the thrust has fallen to this fraction of
/// F_e: below it a jet no longer makes a usable correction, and the relative error of any fit
/// grows without bound towards F = 0.
inline constexpr double kLowestThrustFraction = 0.1;

/// GMAT's ChemicalThruster coefficients of coldgas's unregulated jet: c[0] = C1 ... c[15] = C16,
/// k likewise (no fit: the laws are of GMAT's form).
struct GmatCoefficients {
  std::array<double, 16> c{};
  std::array<double, 16> k{};
};

/// What the GMAT script states: the tank below the dropout, the jets' coefficients, the ranges.
struct GmatModel {
  double line_ratio = 0.0;       // p_f/p_0b
  double temperature_K = 0.0;    // T_i
  double temperature_C = 0.0;
  bool reference_valid = false;  // |T_i| above GMAT's zero-reference threshold, in C
  double reference_C = 0.0;      // RefTemperature
  double final_kPa = 0.0;        // p_f
  double cutoff_kPa = 0.0;       // the tank pressure where F = 0
  GmatCoefficients jet;
  double loaded_kg = 0.0;        // m_i as the replay loads it
  double density = 0.0;          // FuelDensity, m_i/V rounded up
  double dropout_kg = 0.0;       // m_d: p_f at T_i in V
  double kPa_per_kg = 0.0;       // the pressure line below m_d
  double lowest_kg = 0.0;        // the tank mass at the lowest fitted thrust
  double line_error = 0.0;       // its worst relative error against the equation of state
  int per_jet = 0;
  double design_isp_s = 0.0;     // regulated
};

/// One nozzle as Basilisk's thrusterFactory().create takes it.
struct BasiliskNozzle {
  std::string label;  // at most 5 characters (the factory refuses longer)
  std::string name;   // the JSON's longer name
  std::string jet;    // "+" or "-"
  std::array<double, 3> location_m{};
  std::array<double, 3> direction{};
};

/// The design as Basilisk thrusters and fuel tank: every number both the JSON and the Python
/// module write.
struct BasiliskModel {
  double max_thrust_N = 0.0;
  double steady_isp_s = 0.0;
  double area_nozzle_m2 = 0.0;
  double min_on_time_s = 0.0;  // the scenario has no valve timing: any command fires
  std::vector<double> thrust_descending, isp_descending;
  PolynomialFit thrust_fit, isp_fit;
  std::size_t samples = 0;
  int corrections_replayed = 0;
  double prop_mass_init_kg = 0.0;
  double tank_radius_m = 0.0;
  std::vector<BasiliskNozzle> nozzles;
};

/// An export: the loaded scenario, its sizing and the model of the target, in ExportFormat's
/// form ("script": gmat, else basilisk). io/export_text.hpp ExportText writes its text.
struct ExportOutcome {
  std::string format;
  Scenario scenario;
  SizingResult design;
  GmatModel gmat;          // format "script"
  BasiliskModel basilisk;  // format "json" or "python"
};

/// Throws ScenarioError (bad input, --format with gmat), NoSolutionError (the sizing, too few jet
/// steps to fit), NumericalError.
ExportOutcome RunExport(const ExportRequest& request);

/// One nozzle of the sized design fed from the tank at (p, T) as the replay feeds it (models/feed.hpp):
/// regulated at p >= p_f, from the tank below, nothing once the thrust would vanish. Isp = F/(mdot g0).
struct JetPerformance {
  double thrust_N = 0.0;
  double mass_flow_kg_per_s = 0.0;
  double isp_s = 0.0;  // 0 where no gas flows
};
JetPerformance JetPerformanceAt(const Scenario& scenario, const SizingResult& design, double tank_pressure_Pa,
                                double temperature_K);

/// Python's jet_flow(): refuse a timeline (RequireNoTimeline: ScenarioError), size the design
/// (SizeDesign: NoSolutionError), then JetPerformanceAt each (tank_pressure_Pa[i],
/// tank_temperature_K[i]) (the spans of one length). Not SizeScenario: that also refuses
/// thrusters.min_on_time_s above t_1, which the jet's steady flow does not depend on.
std::vector<JetPerformance> SizedJetFlow(const Scenario& scenario, std::span<const double> tank_pressure_Pa,
                                         std::span<const double> tank_temperature_K);

}  // namespace coldgas
