#pragma once
/// The leak block (issue 22, tank.leak_rate_scc_per_s; models/leak.hpp): the system's choked leak,
/// proportional to the tank pressure,
///   mdot_leak = mdot_0 p / p_0
/// (mdot_0 the key's standard cm^3/s at the standard density of the replay's equation of state,
/// p_0 the tank's pressure as loaded at t = 0), out of the tank in every phase: jets, coasts and
/// rests. The gas it takes is the tank's outflow beside the jets' (dm/dt, the first law's
/// expansion, the wall's enthalpy ledger); its state is the gas leaked since t = 0. Where a closed
/// form holds the tank (a rest, sim/rests.hpp), it takes the closed form's leak instead
/// (IsothermalLeakOver at the rest's temperature); in a coast of the perfect gas without the
/// wall the tank's isentropic discharge (sim/plant.hpp LeakCoastInClosedForm), on a ramp the
/// ramp's trapezoid (RampInClosedForm).

#include "models/equation_of_state.hpp"
#include "models/leak.hpp"
#include "sim/block.hpp"

namespace coldgas::sim {

struct LeakBlock {
  double reference_mass_flow_kg_per_s = 0.0;  // mdot_0
  double reference_pressure_Pa = 0.0;         // p_0
  /// The perfect gas: mdot_0 R / (V p_0) [1/(s K)], so that the leak is it times m T (sim/plant.hpp
  /// Plant::Leak), worked out once (MakePlant): no division in the right-hand sides.
  double per_kg_kelvin = 0.0;
  int leaked = -1;                            // the gas leaked since t = 0 [kg]

  void Declare(StateLayout& layout, double mass_scale_kg) { leaked = layout.Add("m_leak", mass_scale_kg); }

  /// mdot_0 / p_0 [kg/(s Pa)].
  double PerPascal() const { return reference_mass_flow_kg_per_s / reference_pressure_Pa; }
  /// The leak at tank pressure p [kg/s].
  double Flow(double pressure_Pa) const { return reference_mass_flow_kg_per_s * (pressure_Pa / reference_pressure_Pa); }
};

}  // namespace coldgas::sim
