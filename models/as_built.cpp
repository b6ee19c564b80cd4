// The as-built hardware carried into the design the replay flies (models/as_built.hpp).
#include "models/as_built.hpp"

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/gas.hpp"
#include "models/nozzle.hpp"

namespace coldgas {

SizingResult AsBuiltDesign(const SizingResult& design, const SystemParams& params, const AsBuiltParams& as_built) {
  SizingResult built = design;
  const double k = params.gas.heat_capacity_ratio;
  const double R = params.gas.gas_constant_J_per_kgK;

  // Regulator set point and throat: the nozzle away from its design point.
  if (as_built.regulated_pressure_scale != 1.0 || as_built.throat_diameter_scale != 1.0) {
    const double scale = as_built.throat_diameter_scale;
    built.stagnation_pressure_Pa = as_built.regulated_pressure_scale * design.stagnation_pressure_Pa;  // p_0b'
    built.throat_diameter_m = scale * design.throat_diameter_m;                                       // D_g'
    built.throat_area_m2 = scale * scale * design.throat_area_m2;                                     // A_g'
    const double area_ratio = design.exit_area_m2 / built.throat_area_m2;  // A_s / A_g', D_s as designed
    if (!(area_ratio > 1.0)) {
      throw NoSolutionError("eq. 4.3", fmt::format("the as-built throat ({:.4g} mm) is not narrower than the exit "
                                                   "({:.4g} mm): no supersonic exit",
                                                   built.throat_diameter_m * 1e3, design.exit_diameter_m * 1e3));
    }
    built.exit_mach = MachFromAreaRatio(area_ratio, k, /*supersonic=*/true, "eq. 4.3");
    built.thrust_N = NozzleThrust(built.throat_area_m2, built.exit_mach, built.stagnation_pressure_Pa,
                                  params.satellite.ambient_pressure_Pa, design.thrust_coefficient_factor, k);  // eq. 4.2
    built.mass_flow_kg_per_s = ChokedMassFlow(built.throat_area_m2, built.stagnation_pressure_Pa,
                                              design.final_temperature_K, k, R);  // eq. 4.45 at T_f, as sized
    built.final_pressure_Pa = built.stagnation_pressure_Pa * design.feed_line_stagnation_ratio;  // eq. 4.9-4.11
    if (!(built.thrust_N > 0.0)) {
      throw NoSolutionError("eq. 4.2", fmt::format("the as-built nozzle makes no thrust ({:.4g} N) at p_0b = {:.6g} Pa",
                                                   built.thrust_N, built.stagnation_pressure_Pa));
    }
  }

  // The load and the tank at the start of the mission.
  const double start_temperature_K = as_built.initial_temperature_K.value_or(params.satellite.temperature_K);
  if (as_built.initial_gas_mass_scale != 1.0 || as_built.initial_temperature_K.has_value()) {
    built.initial_gas_mass_kg = as_built.initial_gas_mass_scale * design.initial_gas_mass_kg;         // m_i'
    built.initial_pressure_Pa = built.initial_gas_mass_kg * R * start_temperature_K / design.tank_volume_m3;  // p_i'
  }

  // Valve timing, open loop: each jet lasts t_1 + error, the coast as scheduled.
  if (as_built.firing_time_error_s != 0.0) {
    built.firing_time_s = design.firing_time_s + as_built.firing_time_error_s;
    if (!(built.firing_time_s > 0.0)) {
      throw NoSolutionError("as_built.firing_time_error_s",
                            fmt::format("each jet would last t_1 + error = {:.6g} s: no jet", built.firing_time_s));
    }
    built.correction_time_s = 2.0 * built.firing_time_s + design.coast_time_s;  // t_f' (eq. 2.12)
  }
  return built;
}

}  // namespace coldgas
