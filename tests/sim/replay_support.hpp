#pragma once
// What the replay suites share: a scenario of the checkout, a recorder that keeps everything the
// replay streams, and a scenario file sized and replayed.
#include <cmath>
#include <string>
#include <vector>

#include "models/real_gas.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim::replay_support {

using sim::MemoryRecorder;

inline std::string ScenarioPath(const std::string& name) {
  return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/" + name;
}

struct Replayed {
  Scenario scenario;
  SizingResult design;
  MemoryRecorder recorder;
  MissionResult result;
};

/// scenarios/NAME with the overrides, sized and replayed.
inline Replayed Replay(const std::string& name, const std::vector<std::string>& overrides = {},
                       const ReplayOptions& options = {}) {
  Replayed r;
  r.scenario = LoadScenario(ScenarioPath(name), overrides);
  r.design = SizeDesign(r.scenario);
  r.result = ReplayMission(r.scenario, r.scenario.simulation, r.design, r.recorder, options);
  return r;
}

/// m u of the tank's gas: the perfect gas's c_v T, or the reference equation's u(rho, T).
inline double GasInternalEnergy_J(const Replayed& r, const TankState& tank) {
  if (r.scenario.gas.model == GasModel::kIdeal) {
    const double cv = r.scenario.gas.gas_constant_J_per_kgK / (r.scenario.gas.heat_capacity_ratio - 1.0);
    return tank.gas_mass_kg * cv * tank.temperature_K;
  }
  const FluidState s = StateFromDensityTemperature(FluidOf(*GasFromName(r.scenario.gas.name)),
                                                   tank.gas_mass_kg / r.design.tank_volume_m3, tank.temperature_K);
  return tank.gas_mass_kg * s.internal_energy_J_per_kg;
}

/// The energy ledger of a replay with the wall (lumped or conducting): the gas's m u + the wall's
/// C_w T_w (the conducting wall's capacity-weighted mean) + the enthalpy the jets carried out - the
/// heat the structure gave, at the end against the start, relative to the energy scale (the
/// load's m_i c_p T_i plus the wall's C_w T_i).
struct EnergyLedger {
  double imbalance = 0.0;  // |final - initial| / scale
  double scale_J = 0.0;
};
inline EnergyLedger WallEnergyLedger(const Replayed& r) {
  const WallLedger& w = r.result.wall;
  const TankState& start = r.result.initial;
  const TankState& end = w.final_state;
  const double initial_J = GasInternalEnergy_J(r, start) + w.wall_heat_capacity_J_per_K * start.temperature_K;
  const double final_J = GasInternalEnergy_J(r, end) + w.wall_heat_capacity_J_per_K * end.wall_temperature_K +
                         w.enthalpy_out_J - w.heat_from_structure_J;
  const double scale_J = r.design.initial_gas_mass_kg * r.scenario.gas.cp_J_per_kgK * start.temperature_K +
                         w.wall_heat_capacity_J_per_K * start.temperature_K;
  return {std::abs(final_J - initial_J) / scale_J, scale_J};
}

}  // namespace coldgas::sim::replay_support
