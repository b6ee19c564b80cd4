// Sweep points as bytes (sweep_wire.hpp).
#include "cli/sweep_wire.hpp"

#include <nlohmann/json.hpp>

namespace coldgas {

// Every member, in declaration order (models/sizing.hpp, studies/sweep.hpp through app/sweep_run.hpp). A member left out
// here is lost between processes: tests/cli/cli_test.cpp compares the sweep files and JSON
// summaries of 1 and 2 processes bit for bit (and fails with total_cost left out, tried).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Station, mach, velocity_m_per_s, sound_speed_m_per_s, diameter_m, pressure_Pa,
                                   temperature_K, density_kg_per_m3, stagnation_pressure_Pa, stagnation_temperature_K,
                                   stagnation_density_kg_per_m3)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Criterion, id, name, value, limit, pass, margin, lower_limit, upper_limit)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SizingResult, solve_case, given, thrust_N, stagnation_pressure_Pa,
                                   throat_diameter_m, exit_diameter_m, throat_area_m2, exit_area_m2, inlet_area_m2,
                                   exit_mach, inlet_mach, pipe_inlet_mach, divergent_length_m,
                                   thrust_coefficient_factor, nozzle_inertia_kgm2, total_inertia_kgm2,
                                   exit_mach_optimised, tank, tank_outlet, nozzle_inlet, throat, exit,
                                   feed_line_stagnation_ratio, mass_flow_kg_per_s, firing_time_s, coast_time_s,
                                   correction_time_s, residual_fraction, gas_per_correction_kg, initial_gas_mass_kg,
                                   residual_gas_mass_kg, initial_pressure_Pa, final_pressure_Pa, final_temperature_K,
                                   tank_volume_m3, tank_diameter_m, tank_wall_thickness_m, tank_mass_kg,
                                   total_mass_kg, total_cost, residual_fraction_optimised,
                                   residual_fraction_from_initial_pressure, firing_time_optimised,
                                   firing_time_least_cost, criteria)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SweepPoint, values, solved, feasible, refused, error, design)

std::vector<std::uint8_t> SweepPointsToBytes(std::span<const SweepPoint> points) {
  nlohmann::json array = nlohmann::json::array();
  for (const SweepPoint& point : points) array.push_back(point);
  return nlohmann::json::to_cbor(array);
}

std::vector<SweepPoint> SweepPointsFromBytes(std::span<const std::uint8_t> bytes) {
  return nlohmann::json::from_cbor(bytes.begin(), bytes.end()).get<std::vector<SweepPoint>>();
}

}  // namespace coldgas
