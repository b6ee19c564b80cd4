// The rules joining keys (scenario/scenario_rules.hpp): each rule once, in the order the loader
// has always reported them, its wording the loader's.
#include "scenario/scenario_rules.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

#include <fmt/format.h>

#include "models/fluids/fluid.hpp"

namespace coldgas {

std::string BrokenRule::Text() const {
  if (value.empty()) return message;
  return fmt::format("key '{}' = {}: {}", keys.front(), value, message);
}

std::optional<BrokenRule> BrokenScenarioRule(const Scenario& scenario) {
  // Half of the thrusters fire each way, as couples (report fig. 2.1), so the count is even.
  if (scenario.thrusters.count % 2 != 0) {
    return BrokenRule{{"thrusters.count"},
                      fmt::format("{}", scenario.thrusters.count),
                      "expected an even integer in [2, 64] (half of the thrusters fire each way, as couples)"};
  }
  if (scenario.thrusters.axes == 2) {
    return BrokenRule{{"thrusters.axes"},
                      "2",
                      "expected 1 (the couples about the maneuver axis, the report) or 3 (repeated about each body "
                      "axis)"};
  }
  // gas.model = "reference" needs a gas the reference equations know (gas.name nitrogen, helium or
  // argon; also N2, He, Ar), and a gas constant R within 1 % of that fluid's (the nozzles and the
  // sizing use R: a helium equation with nitrogen's R would be two gases at once).
  if (scenario.gas.model == GasModel::kReference) {
    const std::optional<Gas> known = GasFromName(scenario.gas.name);
    if (!known) {
      return BrokenRule{{"gas.model", "gas.name"},
                        "",
                        fmt::format("key 'gas.model' = \"reference\" needs a gas with a reference equation of state: "
                                    "'gas.name' = \"{}\", expected \"nitrogen\", \"helium\" or \"argon\"",
                                    scenario.gas.name)};
    }
    const Fluid& fluid = FluidOf(*known);
    const double r = fluid.SpecificGasConstant_J_per_kgK();
    if (std::fabs(scenario.gas.gas_constant_J_per_kgK - r) > 0.01 * r) {
      return BrokenRule{{"gas.gas_constant_J_per_kgK", "gas.model", "gas.name"},
                        fmt::format("{}", scenario.gas.gas_constant_J_per_kgK),
                        fmt::format("expected a number within 1 % of {}'s R = {:.6g} J/(kg K) (gas.model = "
                                    "\"reference\")",
                                    fluid.name, r)};
    }
  }
  // tank.heat_transfer = "wall": a gas with transport correlations (the convection needs its
  // viscosity and conductivity: nitrogen, helium or argon), and the rests re-warm by the wall's
  // physics, so the prescribed Newton relaxation is refused (the default "equilibrium" is replaced).
  if (scenario.tank.heat_transfer == TankHeatTransfer::kWall) {
    if (!GasFromName(scenario.gas.name)) {
      return BrokenRule{{"tank.heat_transfer", "gas.name"},
                        "",
                        fmt::format("key 'tank.heat_transfer' = \"wall\" needs a gas with transport correlations (the "
                                    "inner convection uses its viscosity and conductivity): 'gas.name' = \"{}\", "
                                    "expected \"nitrogen\", \"helium\" or \"argon\"",
                                    scenario.gas.name)};
    }
    if (scenario.simulation.rewarming == RewarmingModel::kRelaxation) {
      return BrokenRule{{"simulation.rewarming", "tank.heat_transfer"},
                        "",
                        "key 'simulation.rewarming' = \"relaxation\" with 'tank.heat_transfer' = \"wall\": the wall "
                        "re-warms the rests by its own physics; leave simulation.rewarming out (or \"equilibrium\", "
                        "which the wall replaces) or set tank.heat_transfer = \"adiabatic\""};
    }
  }
  // satellite.max_temperature_K (the criterion max_operating_pressure) needs a gas with a
  // reference equation.
  if (scenario.satellite.max_temperature_K && !GasFromName(scenario.gas.name)) {
    return BrokenRule{{"satellite.max_temperature_K", "gas.name"},
                      "",
                      fmt::format("key 'satellite.max_temperature_K' needs a gas with a reference equation of state "
                                  "(the criterion max_operating_pressure: the real gas's pressure of the load at that "
                                  "temperature): 'gas.name' = \"{}\", expected \"nitrogen\", \"helium\" or \"argon\"",
                                  scenario.gas.name)};
  }
  // Two of the nozzle variables (the exit Mach number optimised, eq. 4.1) or three.
  const DesignVariables& design = scenario.design;
  const std::pair<const char*, bool> nozzle[] = {
      {"design.thrust_N", design.thrust_N.has_value()},
      {"design.stagnation_pressure_Pa", design.stagnation_pressure_Pa.has_value()},
      {"design.throat_diameter_m", design.throat_diameter_m.has_value()},
      {"design.exit_diameter_m", design.exit_diameter_m.has_value()},
  };
  const auto given = std::count_if(std::begin(nozzle), std::end(nozzle), [](const auto& n) { return n.second; });
  if (given != 2 && given != 3) {
    std::string listed;
    for (const auto& [name, has] : nozzle) {
      if (has) listed += fmt::format("{}'{}'", listed.empty() ? "" : ", ", name);
    }
    return BrokenRule{{"design", "design.thrust_N", "design.stagnation_pressure_Pa", "design.throat_diameter_m",
                       "design.exit_diameter_m"},
                      "",
                      fmt::format("[design] gives {} of the nozzle variables 'design.thrust_N', "
                                  "'design.stagnation_pressure_Pa', 'design.throat_diameter_m', "
                                  "'design.exit_diameter_m'{}: give 2 (the exit Mach number is then optimised, "
                                  "eq. 4.1) or 3 (it is not)",
                                  given, listed.empty() ? "" : " (" + listed + ")")};
  }
  if (!(scenario.limits.min_throat_diameter_m < scenario.limits.max_throat_diameter_m)) {
    return BrokenRule{{"limits.min_throat_diameter_m", "limits.max_throat_diameter_m"},
                      fmt::format("{}", scenario.limits.min_throat_diameter_m),
                      fmt::format("expected less than 'limits.max_throat_diameter_m' = {}",
                                  scenario.limits.max_throat_diameter_m)};
  }
  return std::nullopt;
}

}  // namespace coldgas
