// The reference real gas in the replay: tank first law, isenthalpic throttling (models/reference_gas.hpp).
#include "models/reference_gas.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "models/errors.hpp"

namespace coldgas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The validity limits with the relative slack of models/real_gas.cpp (1e-9), so that the fast
// checks here refuse exactly what CheckDensityTemperature refuses.
constexpr double kValidityRangeSlack = 1e-9;
// Newton on (rho, T) at (p, h): converged when both steps are below this, relative.
constexpr double kStepTolerance = 1e-9;
constexpr int kMaxNewtonSteps = 50;

/// The usual case, with no formatting and no saturation solve: T above T_c and in range, p in range.
bool InFastRange(const Fluid& fluid, double temperature_K, double pressure_Pa) {
  return temperature_K >= fluid.critical_temperature_K && temperature_K <= fluid.maximum_temperature_K * (1.0 + kValidityRangeSlack) &&
         pressure_Pa <= fluid.maximum_pressure_Pa * (1.0 + kValidityRangeSlack) && pressure_Pa > 0.0;
}

bool Valid(const Fluid& fluid, double density_kg_per_m3, double temperature_K, double pressure_Pa) {
  if (InFastRange(fluid, temperature_K, pressure_Pa)) return true;
  return !CheckDensityTemperature(fluid, density_kg_per_m3, temperature_K).has_value();
}

/// The state at (rho, T) without its entropy (no one here reads s): the table's inside its box,
/// else the direct equation's.
FluidState StateAt(const ReferenceGas& gas, double density_kg_per_m3, double temperature_K) {
  ReducedDerivatives reduced;
  if (gas.table != nullptr && InterpolateReduced(*gas.table, *gas.fluid, density_kg_per_m3, temperature_K, reduced)) {
    return StateFromReducedDerivatives(*gas.fluid, density_kg_per_m3, temperature_K, reduced);
  }
  return StateWithoutEntropy(*gas.fluid, density_kg_per_m3, temperature_K);
}

/// The tank's state at (rho, T), from the gas's cache when it holds that (rho, T).
const FluidState& TankState(const ReferenceGas& gas, double density_kg_per_m3, double temperature_K) {
  TankStateCache& last = gas.last;
  if (last.density_kg_per_m3 != density_kg_per_m3 || last.temperature_K != temperature_K) {
    last.state = StateAt(gas, density_kg_per_m3, temperature_K);
    last.density_kg_per_m3 = density_kg_per_m3;
    last.temperature_K = temperature_K;
  }
  return last.state;
}

/// The tank's state at m/V and T (TankState), or nullptr where it is not one: m or T not positive,
/// or (rho, T) outside the equation's validity.
const FluidState* ValidTankState(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3) {
  const double density = mass_kg / volume_m3;
  if (!(density > 0.0) || !(temperature_K > 0.0)) return nullptr;
  const FluidState& s = TankState(gas, density, temperature_K);
  return Valid(*gas.fluid, density, temperature_K, s.pressure_Pa) ? &s : nullptr;
}

}  // namespace

double TankPressure(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3) {
  // The cache's state when it is this one (a witness at the end of a step whose last stage the
  // right-hand side just evaluated there): the same p, to the bit.
  const double density = mass_kg / volume_m3;
  const TankStateCache& last = gas.last;
  if (last.density_kg_per_m3 == density && last.temperature_K == temperature_K) return last.state.pressure_Pa;
  if (gas.table != nullptr) return TankState(gas, density, temperature_K).pressure_Pa;
  return PressureFromDensityTemperature(*gas.fluid, density, temperature_K);
}

double TankTemperatureRate(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3,
                           double mass_rate_kg_per_s, double wall_heating_K_per_s) {
  const FluidState* s = ValidTankState(gas, mass_kg, temperature_K, volume_m3);
  if (s == nullptr || !(s->cv_J_per_kgK > 0.0)) return kNaN;
  // m c_v dT/dt = (h - u - rho (du/drho)_T) dm/dt + Q_wall  (models/equation_of_state.hpp)
  const double density = mass_kg / volume_m3;
  const double energy_per_mass_out = s->pressure_Pa / density - density * s->du_drho_at_constant_T_J_m3_per_kg2;
  return energy_per_mass_out * mass_rate_kg_per_s / (mass_kg * s->cv_J_per_kgK) + wall_heating_K_per_s;
}

TankEnergy TankEnergyTerms(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3) {
  const FluidState* s = ValidTankState(gas, mass_kg, temperature_K, volume_m3);
  if (s == nullptr) return {kNaN, kNaN, kNaN};
  return {mass_kg * s->cv_J_per_kgK, mass_kg * s->internal_energy_J_per_kg, s->enthalpy_J_per_kg};
}

double TankIsentropicExponent(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3) {
  const FluidState* s = ValidTankState(gas, mass_kg, temperature_K, volume_m3);
  if (s == nullptr) return kNaN;
  return (mass_kg / volume_m3) * s->speed_of_sound_m_per_s * s->speed_of_sound_m_per_s / s->pressure_Pa;
}

double TankTemperatureAfterHeat(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3,
                                double heat_J, double guess_K) {
  if (heat_J == 0.0) return temperature_K;
  const double density = mass_kg / volume_m3;
  const double energy_J_per_kg = TankState(gas, density, temperature_K).internal_energy_J_per_kg + heat_J / mass_kg;
  if (gas.table != nullptr) {
    // Newton on the table's u(T) at fixed rho (slope c_v), as the direct inversion does on the
    // equation's, so that the state keeps the heat it took; the direct inversion (and its
    // errors) where the table does not reach.
    double t = guess_K > 0.0 ? guess_K : temperature_K;
    for (int step = 0; step < kMaxNewtonSteps; ++step) {
      ReducedDerivatives reduced;
      if (!InterpolateReduced(*gas.table, *gas.fluid, density, t, reduced)) break;
      const FluidState s = StateFromReducedDerivatives(*gas.fluid, density, t, reduced);
      if (!(s.cv_J_per_kgK > 0.0)) break;
      const double dt = -(s.internal_energy_J_per_kg - energy_J_per_kg) / s.cv_J_per_kgK;
      t += dt;
      if (std::fabs(dt) <= kStepTolerance * t) {
        if (InterpolateReduced(*gas.table, *gas.fluid, density, t, reduced)) return t;
        break;
      }
    }
  }
  return TemperatureFromDensityEnergy(*gas.fluid, density, energy_J_per_kg, guess_K);
}

double TankMassAtPressure(const ReferenceGas& gas, double pressure_Pa, double temperature_K, double volume_m3) {
  return volume_m3 * DensityFromPressureTemperature(*gas.fluid, pressure_Pa, temperature_K, DensityRoot::kGas);
}

std::optional<std::string> TankStateProblem(const ReferenceGas& gas, double mass_kg, double temperature_K,
                                            double volume_m3) {
  const Fluid& fluid = *gas.fluid;
  const double density = mass_kg / volume_m3;
  if (auto violation = CheckDensityTemperature(fluid, density, temperature_K)) {
    return fmt::format("the tank gas ({} kg in {} m3) is outside the validity of the {}: {}", mass_kg, volume_m3,
                       fluid.equation, violation->message);
  }
  if (!(StateFromDensityTemperature(fluid, density, temperature_K).cv_J_per_kgK > 0.0)) {
    return fmt::format("the tank gas ({} kg in {} m3, {} K) has c_v <= 0 in the {}: not a fluid state", mass_kg,
                       volume_m3, temperature_K, fluid.equation);
  }
  return std::nullopt;
}

bool TankStateInDome(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3) {
  const std::optional<ValidityViolation> violation =
      CheckDensityTemperature(*gas.fluid, mass_kg / volume_m3, temperature_K);
  return violation && violation->kind == Validity::kTwoPhase;
}

namespace {

/// (rho, T) at (p, h) by 2-D Newton (the header's StateFromPressureEnthalpy), without the state's
/// final evaluation: the validity check takes p as given (the state's p equals it to ~1e-18).
struct DensityTemperature {
  double density_kg_per_m3;
  double temperature_K;
};
/// `state_at(rho, T)`: the state without entropy (the direct equation's, or a table's).
template <typename StateAtDensityTemperature>
std::optional<DensityTemperature> SolvePressureEnthalpy(const Fluid& fluid, double pressure_Pa, double enthalpy_J_per_kg,
                                                        double temperature_guess_K, double density_guess_kg_per_m3,
                                                        StateAtDensityTemperature&& state_at) {
  if (!(pressure_Pa > 0.0) || !(temperature_guess_K > 0.0) || !std::isfinite(enthalpy_J_per_kg)) return std::nullopt;
  double temperature = temperature_guess_K;
  double density = density_guess_kg_per_m3 > 0.0
                       ? density_guess_kg_per_m3
                       : pressure_Pa / (fluid.SpecificGasConstant_J_per_kgK() * temperature_guess_K);
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    // No one here reads s: the state without it is every other member to the bit, without the
    // ideal part's logarithms.
    const FluidState s = state_at(density, temperature);
    // F = (p(rho, T) - p, h(rho, T) - h); J from the state's derivatives, h = u + p/rho:
    //   dh/dT|rho = c_v + (dp/dT)_rho / rho,  dh/drho|T = (du/drho)_T + (dp/drho)_T / rho - p/rho^2.
    const double f1 = s.pressure_Pa - pressure_Pa;
    const double f2 = s.enthalpy_J_per_kg - enthalpy_J_per_kg;
    const double p_rho = s.dp_drho_at_constant_T_m2_per_s2;
    const double p_t = s.dp_dT_at_constant_rho_Pa_per_K;
    const double h_t = s.cv_J_per_kgK + p_t / density;
    const double h_rho = s.du_drho_at_constant_T_J_m3_per_kg2 + p_rho / density - s.pressure_Pa / (density * density);
    const double det = p_rho * h_t - p_t * h_rho;
    if (!std::isfinite(det) || det == 0.0) return std::nullopt;
    double d_density = -(f1 * h_t - f2 * p_t) / det;
    double d_temperature = -(p_rho * f2 - h_rho * f1) / det;
    if (!std::isfinite(d_density) || !std::isfinite(d_temperature)) return std::nullopt;
    // Keep rho and T positive: halve a step that would not.
    for (int halving = 0; halving < 60 && !(density + d_density > 0.0 && temperature + d_temperature > 0.0); ++halving) {
      d_density *= 0.5;
      d_temperature *= 0.5;
    }
    density += d_density;
    temperature += d_temperature;
    if (std::fabs(d_density) <= kStepTolerance * density && std::fabs(d_temperature) <= kStepTolerance * temperature) {
      if (!Valid(fluid, density, temperature, pressure_Pa)) return std::nullopt;
      return DensityTemperature{density, temperature};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<FluidState> StateFromPressureEnthalpy(const Fluid& fluid, double pressure_Pa, double enthalpy_J_per_kg,
                                                    double temperature_guess_K, double density_guess_kg_per_m3) {
  const auto solved =
      SolvePressureEnthalpy(fluid, pressure_Pa, enthalpy_J_per_kg, temperature_guess_K, density_guess_kg_per_m3,
                            [&](double rho, double t) { return StateWithoutEntropy(fluid, rho, t); });
  if (!solved) return std::nullopt;
  return StateFromDensityTemperature(fluid, solved->density_kg_per_m3, solved->temperature_K);
}

double TemperatureFromPressureEnthalpy(const Fluid& fluid, double pressure_Pa, double enthalpy_J_per_kg,
                                       double temperature_guess_K) {
  if (auto state = StateFromPressureEnthalpy(fluid, pressure_Pa, enthalpy_J_per_kg, temperature_guess_K)) {
    return state->temperature_K;
  }
  throw NoSolutionError(std::string(fluid.equation),
                        fmt::format("{} at {:.6g} Pa ({:.6g} bar) and h = {:.9g} J/kg: no valid single-phase state "
                                    "(outside the range, in the two-phase dome, or no convergence from {:.6g} K)",
                                    fluid.name, pressure_Pa, pressure_Pa * 1e-5, enthalpy_J_per_kg,
                                    temperature_guess_K));
}

double IsenthalpicOutletTemperature(const ReferenceGas& gas, double mass_kg, double temperature_K, double volume_m3,
                                    double outlet_pressure_Pa, OutletGuess* guess) {
  const Fluid& fluid = *gas.fluid;
  const double density = mass_kg / volume_m3;
  if (!(density > 0.0) || !(temperature_K > 0.0)) return kNaN;
  const FluidState tank = TankState(gas, density, temperature_K);
  if (!Valid(fluid, density, temperature_K, tank.pressure_Pa)) return kNaN;
  // Guess: the last outlet state, else one Joule-Thomson step from the tank, T + mu_JT (p_out - p).
  double temperature_guess = guess != nullptr ? guess->temperature_K : 0.0;
  double density_guess = guess != nullptr ? guess->density_kg_per_m3 : 0.0;
  if (!(temperature_guess > 0.0)) {
    temperature_guess = temperature_K + tank.joule_thomson_K_per_Pa * (outlet_pressure_Pa - tank.pressure_Pa);
    if (!(temperature_guess > fluid.minimum_temperature_K)) temperature_guess = temperature_K;
    density_guess = 0.0;
  }
  if (gas.table != nullptr && outlet_pressure_Pa == gas.table->outlet_pressure_Pa) {  // the tabulated outlet
    double t = 0.0, rho = 0.0;
    if (InterpolateOutlet(*gas.table, tank.enthalpy_J_per_kg, t, rho)) {
      if (guess != nullptr) *guess = {t, rho};
      return t;
    }
  }
  const auto outlet = SolvePressureEnthalpy(fluid, outlet_pressure_Pa, tank.enthalpy_J_per_kg, temperature_guess,
                                            density_guess, [&](double rho, double t) { return StateAt(gas, rho, t); });
  if (!outlet) return kNaN;
  if (guess != nullptr) *guess = {outlet->temperature_K, outlet->density_kg_per_m3};
  return outlet->temperature_K;
}

std::optional<std::string> OutletStateProblem(const ReferenceGas& gas, double mass_kg, double temperature_K,
                                              double volume_m3, double outlet_pressure_Pa) {
  if (auto problem = TankStateProblem(gas, mass_kg, temperature_K, volume_m3)) return problem;
  if (std::isfinite(IsenthalpicOutletTemperature(gas, mass_kg, temperature_K, volume_m3, outlet_pressure_Pa))) {
    return std::nullopt;
  }
  const Fluid& fluid = *gas.fluid;
  const FluidState tank = StateFromDensityTemperature(fluid, mass_kg / volume_m3, temperature_K);
  return fmt::format("the {} throttled at constant enthalpy from the tank ({:.6g} K, {:.6g} bar, h = {:.9g} J/kg) to "
                     "{:.6g} bar has no valid single-phase state there (below the {}, in the two-phase dome, or "
                     "outside the range of the {})",
                     fluid.name, temperature_K, tank.pressure_Pa * 1e-5, tank.enthalpy_J_per_kg,
                     outlet_pressure_Pa * 1e-5, fluid.minimum_temperature_name, fluid.equation);
}

}  // namespace coldgas
