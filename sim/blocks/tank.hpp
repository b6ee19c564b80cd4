#pragma once
/// The tank block: the gas in the rigid sphere, states m and T (report sec. 2.2; models/tank.hpp's
/// first law for any equation of state, models/equation_of_state.hpp and reference_gas.hpp).
///   dm/dt = -outflow,  m c_v dT/dt = (h - u - rho (du/drho)_T) dm/dt + Q_wall
/// Pressure and the rest are derived from (m, T) when asked, never integrated.

#include <optional>
#include <string>

#include "models/equation_of_state.hpp"
#include "models/reference_gas.hpp"
#include "models/tank.hpp"
#include "sim/block.hpp"

namespace coldgas::sim {

template <TankEquationOfState Gas>
struct TankBlock {
  Gas gas;
  double volume_m3 = 0.0;              // V, eq. 4.53
  double initial_temperature_K = 0.0;  // T_i: the thermal control's, the rests' target
  double initial_gas_mass_kg = 0.0;    // m_i as loaded (tank.fill)
  double exhausted_mass_kg = 0.0;      // the mass floor: below it the tank counts as empty
  int mass = -1;                       // m [kg]
  int temperature = -1;                // T [K]

  /// m and T, their absolute tolerances the given scales times the scenario's factor.
  void Declare(StateLayout& layout, double mass_scale_kg, double temperature_scale_K) {
    mass = layout.Add("m", mass_scale_kg);
    temperature = layout.Add("T", temperature_scale_K);
  }

  double Pressure(const double* x) const { return TankPressure(gas, x[mass], x[temperature], volume_m3); }
  /// A trial state the first law cannot take (a step too far past an exhaustion): retry smaller.
  bool Outside(const double* x) const { return !(x[mass] > 0.0) || !(x[temperature] > 0.0); }
  /// dm/dt and dT/dt for the outflow [kg/s] and the wall's heating q = Q_wall/(m c_v) [K/s].
  TankRates Rates(const double* x, double outflow_kg_per_s, double heating_K_per_s) const {
    return TankBalance(gas, volume_m3, x[mass], x[temperature], outflow_kg_per_s, heating_K_per_s);
  }
  /// Why the equation of state refuses the state x, if it does.
  std::optional<std::string> Problem(const double* x) const {
    return TankStateProblem(gas, x[mass], x[temperature], volume_m3);
  }
  /// Whether the state x is inside the equation's two-phase dome (the reference gas only).
  bool InDome(const double* x) const { return TankStateInDome(gas, x[mass], x[temperature], volume_m3); }
};

}  // namespace coldgas::sim
