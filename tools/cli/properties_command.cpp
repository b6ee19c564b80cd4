// coldgas properties (tools/cli/properties_command.hpp).
#include "tools/cli/properties_command.hpp"

#include <cmath>
#include <iostream>
#include <utility>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "models/errors.hpp"
#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas {

int RunProperties(const PropertiesArgs& args) {
  const std::optional<Gas> gas = GasFromName(args.gas);
  if (!gas) {
    throw ScenarioError(fmt::format("properties: gas '{}': expected nitrogen, helium or argon", args.gas));
  }
  for (const auto& [option, value] : {std::pair{"--pressure-Pa", args.pressure_Pa}, {"--temperature-K", args.temperature_K}}) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw ScenarioError(fmt::format("properties: {} {}: expected a number > 0", option, value));
    }
  }
  const Fluid& fluid = FluidOf(*gas);
  if (const auto violation = CheckPressureTemperature(fluid, args.pressure_Pa, args.temperature_K)) {
    throw NoSolutionError(std::string(fluid.equation), violation->message);
  }
  const double density = DensityFromPressureTemperature(fluid, args.pressure_Pa, args.temperature_K);
  const FluidState state = StateFromDensityTemperature(fluid, density, args.temperature_K);
  std::optional<TransportProperties> transport;
  if (fluid.transport != nullptr) transport = TransportFromDensityTemperature(fluid, density, args.temperature_K);

  const std::pair<const char*, double> fields[] = {
      {"density_kg_per_m3", state.density_kg_per_m3},
      {"compressibility", state.compressibility},
      {"internal_energy_J_per_kg", state.internal_energy_J_per_kg},
      {"enthalpy_J_per_kg", state.enthalpy_J_per_kg},
      {"entropy_J_per_kgK", state.entropy_J_per_kgK},
      {"cv_J_per_kgK", state.cv_J_per_kgK},
      {"cp_J_per_kgK", state.cp_J_per_kgK},
      {"speed_of_sound_m_per_s", state.speed_of_sound_m_per_s},
      {"joule_thomson_K_per_Pa", state.joule_thomson_K_per_Pa},
  };
  if (args.json) {
    nlohmann::json json{{"gas", std::string(fluid.name)},
                        {"equation", std::string(fluid.equation)},
                        {"reference_state", std::string(fluid.reference_state)},
                        {"pressure_Pa", args.pressure_Pa},
                        {"temperature_K", args.temperature_K},
                        {"viscosity_Pa_s", transport ? nlohmann::json(transport->viscosity_Pa_s) : nlohmann::json(nullptr)},
                        {"thermal_conductivity_W_per_mK",
                         transport ? nlohmann::json(transport->thermal_conductivity_W_per_mK) : nlohmann::json(nullptr)}};
    for (const auto& [name, value] : fields) json[name] = value;
    std::cout << json.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("{} at {:.6g} Pa ({:.6g} bar) and {:.6g} K ({})\n", fluid.name, args.pressure_Pa,
                           args.pressure_Pa * 1e-5, args.temperature_K, fluid.equation);
  for (const auto& [name, value] : fields) std::cout << fmt::format("  {:<32} {:.10g}\n", name, value);
  if (transport) {
    std::cout << fmt::format("  {:<32} {:.10g}\n", "viscosity_Pa_s", transport->viscosity_Pa_s);
    std::cout << fmt::format("  {:<32} {:.10g}\n", "thermal_conductivity_W_per_mK", transport->thermal_conductivity_W_per_mK);
  }
  std::cout << fmt::format("  u, h and s: reference state {}\n", fluid.reference_state);
  return 0;
}

}  // namespace coldgas
