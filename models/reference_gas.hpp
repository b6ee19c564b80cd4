#pragma once
/// The reference real gas in the replay (issue 9, sec. 2): the tank's equation of state
/// (models/equation_of_state.hpp) and the regulator's throttling, from the Helmholtz equations of
/// models/real_gas.hpp.
///
/// Tank (state m, T in the rigid volume V, rho = m/V), the first law as equation_of_state.hpp
/// writes it:
///   p = p(rho, T)
///   m c_v dT/dt = (h - u - rho (du/drho)_T) dm/dt + Q_wall,   h - u = p/rho,
/// with c_v, (du/drho)_T and p from one evaluation at (rho, T). Adiabatic (Q_wall = 0) this is
/// the isentropic expansion of the gas left in the tank: ds/dt = 0 (tests/models/reference_gas_test.cpp).
///
/// Regulator ("isenthalpic"): the gas is throttled from the tank to the nozzle inlet at constant
/// enthalpy (and the Fanno line is adiabatic too), so the nozzles' stagnation temperature is
/// T_0 = T(p_0, h_tank): the Joule-Thomson cooling, T_0 - T = integral of mu_JT dp along the isenthalp.
///
/// Validity: a tank state or an outlet state outside the equation's range (below the triple point,
/// inside the two-phase dome, above the pressure or temperature limit) gives NaN from the rate and
/// outlet functions (they run inside the integrator's right-hand side, which must not throw), and
/// the *Problem functions say what is wrong with it, naming the state. The replay turns that into
/// a NumericalError (exit status 4): never a silent number; the tank gas reaching the dome
/// (TankStateInDome), the model's limit, into a NoSolutionError (exit 3, sim/simulator.hpp InTheDome).

#include <memory>
#include <optional>
#include <string>

#include "models/equation_of_state.hpp"
#include "models/real_gas.hpp"
#include "models/reference_table.hpp"

namespace coldgas {

/// The last tank state evaluated: within one right-hand side the throttle (for h_tank) and then
/// the first law evaluate the same (rho, T); the second reuses the first's evaluation (the same
/// numbers, bit for bit: the same function of the same arguments).
/// (Its state's entropy is not evaluated: NaN.)
struct TankStateCache {
  double density_kg_per_m3 = -1.0;
  double temperature_K = -1.0;
  FluidState state;
};

/// A reference fluid (nitrogen, helium, argon) as the tank's gas. Each replay holds its own copy
/// (the cache is per copy): not to be shared between threads. With a table
/// (gas.reference_evaluation = "tabulated", models/reference_table.hpp) the states inside its box
/// and the outlet at its pressure are interpolated, everything else evaluated directly; without
/// one (the default) every state is the direct equation's.
struct ReferenceGas {
  const Fluid* fluid = nullptr;
  mutable TankStateCache last{};
  std::shared_ptr<const ReferenceTable> table{};  // immutable once built: shared by the copies
};

/// p(rho, T) of the Helmholtz equation, rho = m/V (no checks: any m, T > 0 gives a number).
double TankPressure(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3);

/// dT/dt = [(p/rho - rho (du/drho)_T) dm/dt]/(m c_v) + q; NaN when (rho, T) is outside validity.
double TankTemperatureRate(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3,
                           double mass_rate_kg_per_s, double wall_heating_K_per_s);

/// The tank's gas energy terms the wall heat exchange needs (tank.heat_transfer = "wall"), from
/// the same evaluation at (rho, T) as TankTemperatureRate: its heat capacity m c_v [J/K] (the
/// heating q = Q_wall/(m c_v)), its internal energy m u [J] and specific enthalpy h [J/kg] (the
/// energy ledger; u and h in the fluid's reference state). NaN outside validity.
struct TankEnergy {
  double heat_capacity_J_per_K = 0.0;
  double internal_energy_J = 0.0;
  double enthalpy_J_per_kg = 0.0;
};
TankEnergy TankEnergyTerms(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3);

/// The gas's temperature after it took the heat Q at constant volume (a closed rest): T' with
/// m u(rho, T') = m u(rho, T) + Q, rho = m/V (the reference equation's inversion, from guess_K);
/// T itself for Q = 0. Throws NoSolutionError when no such state is valid.
double TankTemperatureAfterHeat(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3,
                                double heat_J, double guess_K);

/// The tank's mass at p and T in V: V rho(p, T) (the gas root). Throws NoSolutionError naming
/// the state when (p, T) is not a valid gas state.
double TankMassAtPressure(const ReferenceGas& gas, double pressure_Pa, double temperature_K, double volume_m3);

/// What is wrong with the tank state (m, T) in V, naming it, or nothing.
std::optional<std::string> TankStateProblem(const ReferenceGas& gas, double mass_kg, double temperature_K,
                                            double volume_m3);
/// Whether the tank state (m, T) in V is inside the equation's two-phase dome (Validity::kTwoPhase
/// of CheckDensityTemperature): a gas expanded there would condense.
bool TankStateInDome(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3);

/// The state at (p, h): 2-D Newton on p(rho, T) = p, h(rho, T) = h from the guess (T, rho) (an
/// ideal-gas density p/(R T) when rho_guess <= 0), each step one evaluation, until both steps
/// are below 1e-9 relative (Newton's error after such a step is ~1e-18). Nothing when it does not
/// converge in 50 steps or the state found is not a valid single-phase state (CheckDensityTemperature).
std::optional<FluidState> StateFromPressureEnthalpy(const Fluid& fluid, double pressure_Pa, double enthalpy_J_per_kg,
                                                    double temperature_guess_K, double density_guess_kg_per_m3 = 0.0);

/// T(p, h), the same solve; throws NoSolutionError naming the state when there is no valid gas
/// state at (p, h).
double TemperatureFromPressureEnthalpy(const Fluid& fluid, double pressure_Pa, double enthalpy_J_per_kg,
                                       double temperature_guess_K);

/// The outlet of an isenthalpic throttle from the tank state (m, T) in V to p_out: the state at
/// (p_out, h_tank). `guess` (T and rho of the last outlet state, or 0) saves Newton steps.
struct OutletGuess {
  double temperature_K = 0.0;
  double density_kg_per_m3 = 0.0;
};
/// T_0 = T(p_out, h(m/V, T)); NaN when the tank or the outlet state is outside validity.
double IsenthalpicOutletTemperature(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3,
                                    double outlet_pressure_Pa, OutletGuess* guess = nullptr);
/// What is wrong with that throttling (the tank state, or no valid outlet state), or nothing.
std::optional<std::string> OutletStateProblem(const ReferenceGas& gas, double mass_kg, double temperature_K,
                                              double volume_m3, double outlet_pressure_Pa);

/// Gamma = (d ln p / d ln rho)_s = rho c^2 / p of the tank's gas (NaN outside validity): how fast p
/// falls as gas leaves an adiabatic tank, d ln p = Gamma d ln m.
double TankIsentropicExponent(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3);

/// The same overloads for the report's perfect gas, so the replay takes either: h = c_p T, so
/// isenthalpic is isothermal (T_0 = T); the mass at p is p V/(R T); every state is valid.
inline double TankMassAtPressure(const IdealGas& gas, double pressure_Pa, double temperature_K, double volume_m3) {
  return pressure_Pa * volume_m3 / (gas.gas_constant_J_per_kgK * temperature_K);  // eq. 4.53 read for m
}
/// The perfect gas: m c_v, m c_v T and c_p T, c_v = R/(k-1), c_p = k R/(k-1) (u = 0 at 0 K).
inline TankEnergy TankEnergyTerms(const IdealGas& gas, double mass_kg, double temperature_K, double) {
  const double cv = gas.gas_constant_J_per_kgK / (gas.heat_capacity_ratio - 1.0);
  return {mass_kg * cv, mass_kg * cv * temperature_K, gas.heat_capacity_ratio * cv * temperature_K};
}
/// The perfect gas: T + Q/(m c_v).
inline double TankTemperatureAfterHeat(const IdealGas& gas, double mass_kg, double temperature_K, double, double heat_J,
                                       double) {
  return temperature_K + heat_J / (mass_kg * gas.gas_constant_J_per_kgK / (gas.heat_capacity_ratio - 1.0));
}
/// The perfect gas: Gamma = k.
inline double TankIsentropicExponent(const IdealGas& gas, double, double, double) { return gas.heat_capacity_ratio; }
inline std::optional<std::string> TankStateProblem(const IdealGas&, double, double, double) { return std::nullopt; }
inline bool TankStateInDome(const IdealGas&, double, double, double) { return false; }
inline double IsenthalpicOutletTemperature(const IdealGas&, double, double temperature_K, double, double,
                                           OutletGuess* = nullptr) {
  return temperature_K;
}
inline std::optional<std::string> OutletStateProblem(const IdealGas&, double, double, double, double) {
  return std::nullopt;
}

}  // namespace coldgas
