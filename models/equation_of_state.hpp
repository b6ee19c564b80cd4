#pragma once
/// The tank's gas as the time-domain replay asks for it: its pressure, and how its temperature
/// moves while the tank, a rigid volume V, loses gas and takes heat from its wall.
///
/// The first law for the rigid tank, the gas leaving at the tank's own enthalpy h:
///   d(m u)/dt = h dm/dt + Q_wall                          (dm/dt <= 0 while a jet flows)
/// written for the temperature, with u = u(rho, T) and rho = m/V:
///   m c_v dT/dt = (h - u - rho (du/drho)_T) dm/dt + Q_wall.
/// The wall's heat enters as the heating it alone would give the gas, q = Q_wall / (m c_v) [K/s]:
/// Newton re-warming with time constant tau is q = (T_i - T)/tau whatever the gas.
///
/// An equation of state is a plain struct with the two overloads TankPressure and
/// TankTemperatureRate (the TankEquationOfState concept below); the replay takes any of them.
/// Today: the report's perfect gas. A reference real gas (models/real_gas.hpp, state (m, T) as
/// here) plugs in as a struct holding its Fluid, with
///   TankPressure:        p(rho, T) of the Helmholtz equation,
///   TankTemperatureRate: [(h - u - rho (du/drho)_T) dm/dt]/(m c_v) + q, from the FluidState at (rho, T).

#include <concepts>

namespace coldgas {

/// The report's perfect gas (sec. 2.2, 2.4): p = rho R T, u = c_v T, h = c_p T, c_v = R/(k-1).
struct IdealGas {
  double gas_constant_J_per_kgK = 0.0;  // R
  double heat_capacity_ratio = 0.0;     // k
};

/// p = m R T / V (eq. 4.53 read for p).
inline double TankPressure(const IdealGas& gas, double mass_kg, double temperature_K, double volume_m3) {
  return mass_kg * gas.gas_constant_J_per_kgK * temperature_K / volume_m3;
}

/// dT/dt of the perfect gas: h - u = R T and (du/drho)_T = 0, so
///   dT/dt = (k-1) T (dm/dt)/m + q,
/// the isentropic expansion T ~ m^(k-1) while a jet flows (fig. 2.5, 1-2 and 3-4; eq. 2.38) and
/// the wall's heating alone at rest.
inline double TankTemperatureRate(const IdealGas& gas, double mass_kg, double temperature_K, double /*volume_m3*/,
                                  double mass_rate_kg_per_s, double wall_heating_K_per_s) {
  return (gas.heat_capacity_ratio - 1.0) * temperature_K * mass_rate_kg_per_s / mass_kg + wall_heating_K_per_s;
}

/// What the tank needs of an equation of state.
template <typename Gas>
concept TankEquationOfState = requires(const Gas& gas, double m, double t, double v, double mdot, double q) {
  { TankPressure(gas, m, t, v) } -> std::convertible_to<double>;
  { TankTemperatureRate(gas, m, t, v, mdot, q) } -> std::convertible_to<double>;
};

}  // namespace coldgas
