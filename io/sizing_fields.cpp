// The numeric fields of the sizing (sizing_fields.hpp).
#include "io/sizing_fields.hpp"

namespace coldgas {

namespace {

using R = SizingResult;
#define COLDGAS_FIELD(member, design) {#member, design, [](const R& r) { return double(r.member); }}
constexpr SizingField kFields[] = {
    COLDGAS_FIELD(solve_case, false),
    COLDGAS_FIELD(thrust_N, true),
    COLDGAS_FIELD(stagnation_pressure_Pa, true),
    COLDGAS_FIELD(throat_diameter_m, true),
    COLDGAS_FIELD(exit_diameter_m, true),
    COLDGAS_FIELD(throat_area_m2, true),
    COLDGAS_FIELD(exit_area_m2, true),
    COLDGAS_FIELD(inlet_area_m2, true),
    COLDGAS_FIELD(exit_mach, true),
    COLDGAS_FIELD(divergent_length_m, true),
    COLDGAS_FIELD(thrust_coefficient_factor, true),
    COLDGAS_FIELD(nozzle_inertia_kgm2, true),
    COLDGAS_FIELD(total_inertia_kgm2, true),
    COLDGAS_FIELD(feed_line_stagnation_ratio, false),
    COLDGAS_FIELD(mass_flow_kg_per_s, false),
    COLDGAS_FIELD(firing_time_s, false),
    COLDGAS_FIELD(coast_time_s, false),
    COLDGAS_FIELD(correction_time_s, false),
    COLDGAS_FIELD(residual_fraction, false),
    COLDGAS_FIELD(gas_per_correction_kg, false),
    COLDGAS_FIELD(initial_gas_mass_kg, false),
    COLDGAS_FIELD(residual_gas_mass_kg, false),
    COLDGAS_FIELD(initial_pressure_Pa, false),
    COLDGAS_FIELD(final_pressure_Pa, false),
    COLDGAS_FIELD(final_temperature_K, false),
    COLDGAS_FIELD(tank_volume_m3, false),
    COLDGAS_FIELD(tank_diameter_m, false),
    COLDGAS_FIELD(tank_wall_thickness_m, false),
    COLDGAS_FIELD(tank_mass_kg, false),
    COLDGAS_FIELD(total_mass_kg, false),
    COLDGAS_FIELD(total_cost, false),
};
#undef COLDGAS_FIELD

}  // namespace

std::span<const SizingField> SizingFields() { return kFields; }

}  // namespace coldgas
