#pragma once
// The report's perfect gas written as a Helmholtz fluid (tests only): no residual terms, and the
// ideal part alpha0 = ln(delta) + c ln(tau) with c = 1/(k-1), so that p = rho R T,
// u = R T/(k-1) = c_v T, h = k R T/(k-1) = c_p T, (du/drho)_T = 0: the perfect gas of k and R
// (molar mass 1 kg/mol, so R_molar = R). Its range is wide and its critical point at 1 K, so no
// state of a tank is refused and no saturation curve is ever consulted.

#include "models/fluids/fluid.hpp"

// (coldgas::test_fluids, not coldgas::testing: that would hide GoogleTest's ::testing in every
// file of namespace coldgas compiled after it, in a unity batch of the suite)
namespace coldgas::test_fluids {

inline Fluid IdealGasFluid(double gas_constant_J_per_kgK, double heat_capacity_ratio) {
  return Fluid{
      .name = "ideal gas",
      .equation = "perfect gas as a Helmholtz equation (test)",
      .molar_mass_kg_per_mol = 1.0,
      .gas_constant_J_per_molK = gas_constant_J_per_kgK,
      .reducing_temperature_K = 100.0,
      .reducing_density_mol_per_m3 = 1.0,
      .critical_temperature_K = 1.0,
      .critical_pressure_Pa = 1.0,
      .critical_density_mol_per_m3 = 1.0,
      .minimum_temperature_K = 0.5,
      .minimum_temperature_name = "lower limit",
      .maximum_temperature_K = 1.0e5,
      .maximum_pressure_Pa = 1.0e12,
      .ideal = {.lead_a1 = 0.0, .lead_a2 = 0.0, .log_tau_a = 1.0 / (heat_capacity_ratio - 1.0)},
      .residual = ResidualPart({}, {}),
      .saturation_pressure = {},
      .saturated_liquid_density = {},
      .saturated_vapour_density = {},
      .transport = nullptr,
      .helium_transport = nullptr,
      .reference_state = "u = c_v T",
  };
}

}  // namespace coldgas::test_fluids
