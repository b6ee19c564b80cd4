#include "tools/io/blowdown_scenario.hpp"

#include "models/sizing.hpp"

namespace coldgas {

BlowdownParams ResolveBlowdown(const Scenario& scenario) {
  const BlowdownInputs& in = scenario.blowdown;
  BlowdownParams params;
  params.gas = in.gas;
  params.gas_model = in.gas_model;
  params.heat_transfer = in.heat_transfer;
  params.wall_specific_heat_J_per_kgK = in.wall_specific_heat_J_per_kgK;
  params.outer_heat_transfer_coefficient_W_per_m2K = in.outer_heat_transfer_coefficient_W_per_m2K;
  params.orifice_diameter_m = in.orifice_diameter_m.value_or(0.0);
  params.discharge_coefficient = in.discharge_coefficient;
  params.back_pressure_Pa = in.back_pressure_Pa;
  params.end_time_s = in.end_time_s;
  params.output_interval_s = in.output_interval_s;
  params.relative_tolerance = in.relative_tolerance;
  if (in.vessel == VesselShape::kSizedSphere) {
    const SizingResult design = SizeDesign(scenario);
    params.vessel = SphereGeometry(design.tank_diameter_m, design.tank_wall_thickness_m);
    params.wall_density_kg_per_m3 = in.wall_density_kg_per_m3.value_or(scenario.tank.density_kg_per_m3);
    params.initial_pressure_Pa = in.initial_pressure_Pa.value_or(design.initial_pressure_Pa);
    params.initial_temperature_K = in.initial_temperature_K.value_or(scenario.satellite.temperature_K);
  } else {
    const double wall_thickness_m = in.wall_thickness_m.value_or(0.0);
    params.vessel = in.vessel == VesselShape::kCylinder
                        ? CylinderGeometry(*in.length_m, *in.inner_diameter_m, wall_thickness_m, in.orientation)
                        : SphereGeometry(*in.inner_diameter_m, wall_thickness_m);
    params.wall_density_kg_per_m3 = in.wall_density_kg_per_m3.value_or(7800.0);
    params.initial_pressure_Pa = *in.initial_pressure_Pa;
    params.initial_temperature_K = *in.initial_temperature_K;
  }
  params.ambient_temperature_K = in.ambient_temperature_K.value_or(params.initial_temperature_K);
  return params;
}

}  // namespace coldgas
