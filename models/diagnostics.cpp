// The design's physics notes and the failing criteria's drivers (models/diagnostics.hpp).

#include "models/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"
#include "models/tank.hpp"

namespace coldgas {

namespace {

constexpr double kBar = 1e5;  // Pa; the report's daN/cm^2

/// The reference equation of state of the scenario's gas (nitrogen, helium, argon, by any of the
/// names the loader accepts: "N2", "Nitrogen", ...), or null.
const Fluid* ReferenceFluid(const std::string& gas_name) {
  const std::optional<Gas> gas = GasFromName(gas_name);
  return gas ? &FluidOf(*gas) : nullptr;
}

std::string Percent(double fraction) { return fmt::format("{:.2f} %", fraction * 100.0); }

}  // namespace

std::vector<std::string> DesignWarnings(const SystemParams& scenario, const SizingResult& r) {
  std::vector<std::string> warnings;
  const Fluid* fluid = ReferenceFluid(scenario.gas.name);
  const double t_i = scenario.satellite.temperature_K;
  // The gas states of the sizing against the fluid's reference equation: the loaded tank (p_i,
  // T_i) and the tank at end of life (p_f, T_f).
  if (fluid != nullptr) {
    const struct { const char* what; double p; double t; } states[] = {
        {"the loaded tank (p_i, T_i)", r.initial_pressure_Pa, t_i},
        {"the tank at end of life (p_f, T_f)", r.final_pressure_Pa, r.final_temperature_K},
    };
    for (const auto& state : states) {
      if (const auto violation = CheckPressureTemperature(*fluid, state.p, state.t)) {
        warnings.push_back(fmt::format("{} is not a gas state the model can hold: {}", state.what, violation->message));
      }
    }
  }
  if (fluid != nullptr && r.exit.temperature_K < fluid->minimum_temperature_K) {
    warnings.push_back(fmt::format(
        "nozzle exit static temperature {:.1f} K is below the lowest temperature of {}'s reference equation "
        "({:.2f} K, its {}): the ideal-gas expansion to M_s = {:.2f} is not physical (exit pressure {:.3g} "
        "Pa); the angular-acceleration optimum is flat, a shorter nozzle loses little thrust",
        r.exit.temperature_K, fluid->name, fluid->minimum_temperature_K, fluid->minimum_temperature_name, r.exit_mach,
        r.exit.pressure_Pa));
  }
  // The ideal gas of the sizing against the real one, at the loaded tank's state.
  if (fluid != nullptr && !CheckPressureTemperature(*fluid, r.initial_pressure_Pa, t_i)) {
    const double density = DensityFromPressureTemperature(*fluid, r.initial_pressure_Pa, t_i);
    const double z = StateFromDensityTemperature(*fluid, density, t_i).compressibility;
    if (std::abs(z - 1.0) > 0.01) {
      warnings.push_back(fmt::format(
          "the tank gas is treated as ideal at {:.0f} bar and {:.1f} K; real {} there has a compressibility "
          "Z = {:.4f} ({}): the volume V holds {:.1f} % {} gas than the sizing assumes",
          r.initial_pressure_Pa / kBar, t_i, fluid->name, z, fluid->equation, std::abs(1.0 / z - 1.0) * 100.0,
          z < 1.0 ? "more" : "less"));
    }
  } else if (fluid == nullptr && r.initial_pressure_Pa > 100.0 * kBar) {
    warnings.push_back(fmt::format(
        "the tank gas is treated as ideal at {:.0f} bar; coldgas has no reference equation for '{}' (nitrogen, "
        "helium and argon it has) to say how far the real gas departs from it there",
        r.initial_pressure_Pa / kBar, scenario.gas.name));
  }
  const double thickness_ratio = r.tank_wall_thickness_m / r.tank_diameter_m;
  if (thickness_ratio > 0.05) {
    warnings.push_back(fmt::format(
        "the tank wall is thick: e_p/D_r = {:.3f} > 0.05, where the thin-shell formulas of the sizing (eq. 3.29, "
        "3.31, 4.55) no longer hold", thickness_ratio));
  }
  if (r.coast_time_s < 0.1 * r.firing_time_s) {
    warnings.push_back(fmt::format(
        "the coast t_d = {:.3f} s is short beside the firing time t_1 = {:.3f} s that justifies the "
        "instantaneous-valve assumption", r.coast_time_s, r.firing_time_s));
  }
  return warnings;
}

std::string CriterionDriver(const SystemParams& s, const SizingResult& r, const Criterion& c) {
  if (c.pass) return "";
  const auto given = [&](const char* key) { return std::find(r.given.begin(), r.given.end(), key) != r.given.end(); };
  const std::string x_m = fmt::format("x_m = {} {}", Percent(r.residual_fraction),
                                      r.residual_fraction_optimised ? "(the cost optimum of eq. 4.17)"
                                      : r.residual_fraction_from_initial_pressure
                                          ? "(from the given p_i, design.initial_pressure_Pa)"
                                          : "(given, design.residual_fraction)");
  // How p_i can be raised: through x_m (eq. 4.18) and p_0b, or, when the fill pressure is given
  // (design.initial_pressure_Pa), only by giving a higher one (x_m would replace it, and p_0b then
  // moves x_m and m_i, not p_i).
  const bool fill_given = r.residual_fraction_from_initial_pressure;
  const std::string raise_p_i =
      fill_given ? fmt::format("the fill pressure is given (design.initial_pressure_Pa = {:.2f} bar): give a higher "
                               "one, up to limits.max_initial_pressure_Pa = {:.4g} bar",
                               r.initial_pressure_Pa / kBar, s.limits.max_initial_pressure_Pa / kBar)
                 : std::string("a smaller x_m, design.residual_fraction, or a higher p_0b, "
                               "design.stagnation_pressure_Pa");
  if (c.id == CriterionId::kMaxInitialPressure) {
    if (fill_given) {
      return fmt::format("the fill pressure is given (design.initial_pressure_Pa = {:.2f} bar), above the limit: "
                         "give at most {:.4g} (x_m then follows from eq. 4.18)",
                         r.initial_pressure_Pa / kBar, c.limit);
    }
    const std::optional<double> needed = ResidualFractionForInitialPressure(
        r.final_pressure_Pa, c.limit, s.mission.corrections, s.gas.heat_capacity_ratio);
    return fmt::format(
        "p_i is about p_f / x_m (eq. 4.18, with the last jet's expansion): p_f = {:.3f} bar is what the regulator "
        "needs at end of life (p_0b = {:.3f} bar and the feed line's loss, eq. 4.9-4.11), {}; p_i <= {:.4g} bar "
        "needs {} or a lower p_0b (design.stagnation_pressure_Pa)",
        r.final_pressure_Pa / kBar, r.stagnation_pressure_Pa / kBar, x_m, c.limit / kBar,
        needed ? fmt::format("x_m >= {} (design.residual_fraction)", Percent(*needed))
               : std::string("a p_f below the limit: no x_m reaches it"));
  }
  if (c.id == CriterionId::kMinFiringTime) {
    const std::string source = r.firing_time_optimised ? "the cost optimum of eq. 4.46 (the gas a correction uses "
                                                         "against its time, weighed by mission.cost C_m)"
                               : r.firing_time_least_cost ? "the least C_T over t_1 (design.firing_time_s = \"least_cost\")"
                               : given("firing_time_s")   ? "given (design.firing_time_s)"
                                                          : "set by the given coast (design.coast_time_s)";
    return fmt::format(
        "t_1 = {:.4f} s is {}; t_1 >= {:.4g} s (so the valves can be taken as instantaneous) comes with a lower "
        "thrust (design.thrust_N: a weaker jet fires longer for the same angle), a higher C_m (mission.cost), or "
        "design.firing_time_s = {:.4g} given (the correction then costs more gas)",
        r.firing_time_s, source, c.limit, c.limit);
  }
  if (c.id == CriterionId::kMaxTankDiameter) {
    const double max_volume = std::numbers::pi * std::pow(c.limit, 3) / 6.0;
    const double needed = r.initial_gas_mass_kg * s.gas.gas_constant_J_per_kgK * s.satellite.temperature_K / max_volume;
    if (fill_given) {
      return fmt::format(
          "D_r = (6 V / pi)^(1/3) with V = m_i R T_i / p_i (eq. 4.53-4.54): m_i = {:.4f} kg for {} corrections, at "
          "the given p_i = {:.2f} bar (design.initial_pressure_Pa); a sphere of {:.4g} mm holds that gas at "
          "p_i >= {:.2f} bar{}, or less gas does (fewer or smaller corrections, a longer arm "
          "satellite.thruster_arm_m)",
          r.initial_gas_mass_kg, s.mission.corrections, r.initial_pressure_Pa / kBar, c.limit * 1e3, needed / kBar,
          needed <= s.limits.max_initial_pressure_Pa
              ? fmt::format(" (give design.initial_pressure_Pa = {:.6g} or more)", needed)
              : fmt::format(", above limits.max_initial_pressure_Pa = {:.4g} bar: only less gas fits",
                            s.limits.max_initial_pressure_Pa / kBar));
    }
    return fmt::format(
        "D_r = (6 V / pi)^(1/3) with V = m_i R T_i / p_i (eq. 4.53-4.54): m_i = {:.4f} kg for {} corrections, at "
        "p_i = {:.2f} bar; a sphere of {:.4g} mm holds that gas at p_i >= {:.2f} bar (a smaller x_m, "
        "design.residual_fraction, or a higher p_0b, design.stagnation_pressure_Pa), or less gas does (fewer or "
        "smaller corrections, a longer arm satellite.thruster_arm_m)",
        r.initial_gas_mass_kg, s.mission.corrections, r.initial_pressure_Pa / kBar, c.limit * 1e3, needed / kBar);
  }
  if (c.id == CriterionId::kMaxDiameterToThickness) {
    const double minimum_p_i = MinimumPressureForDiameterToThickness(s.tank, c.limit);
    // Where the limit comes from: the scenario's limits.max_diameter_to_thickness, or its default.
    const bool limit_given = s.limits.max_diameter_to_thickness.has_value();
    if (minimum_p_i > s.limits.max_initial_pressure_Pa) {
      return fmt::format(
          "a thin sphere has D_r/e_p = 4 sigma_e / (s p_i) (eq. 4.55) whatever its size, so the limit {:.4g} ({}) "
          "is in effect a minimum storage pressure p_i >= 4 sigma_e / (s {:.4g}) = {:.2f} bar, above the maximum "
          "limits.max_initial_pressure_Pa = {:.4g} bar: with this tank material no design meets both. {}, or "
          "choose a material of lower sigma_e / E (tank.yield_strength_Pa, tank.youngs_modulus_Pa)",
          c.limit,
          limit_given ? "given, limits.max_diameter_to_thickness"
                      : "by default 0.2 E / sigma_ad, the report's thin-shell stability rule for its steel sphere",
          c.limit, minimum_p_i / kBar, s.limits.max_initial_pressure_Pa / kBar,
          limit_given ? "Check limits.max_diameter_to_thickness against the tank's own stability analysis"
                      : "Set limits.max_diameter_to_thickness from the tank's own stability analysis");
    }
    return fmt::format(
        "a thin sphere has D_r/e_p = 4 sigma_e / (s p_i) (eq. 4.55) whatever its size, so the limit {:.4g} ({}) is "
        "in effect a minimum storage pressure: p_i >= 4 sigma_e / (s {:.4g}) = {:.2f} bar, and this design stores "
        "its gas at {:.2f} bar; raise p_i ({}) or choose a tank material of lower sigma_e / E "
        "(tank.yield_strength_Pa, tank.youngs_modulus_Pa)",
        c.limit,
        limit_given ? "given, limits.max_diameter_to_thickness"
                    : "by default 0.2 E / sigma_ad, the thin shell's stability limit",
        c.limit, minimum_p_i / kBar, r.initial_pressure_Pa / kBar, raise_p_i);
  }
  if (c.id == CriterionId::kMaxOperatingPressure) {
    // The ideal fill whose load reaches exactly the limit at the hottest temperature: the real
    // gas's density there, times R T_i (eq. 4.53's V = m_i R T_i / p_i).
    const Fluid& fluid = FluidOf(*GasFromName(s.gas.name));
    const double hottest = *s.satellite.max_temperature_K;
    const double density = DensityFromPressureTemperature(fluid, c.limit, hottest);
    const double fill_Pa = density * s.gas.gas_constant_J_per_kgK * s.satellite.temperature_K;
    return fmt::format(
        "the load m_i = {:.4f} kg in V = {:.4f} L, filled at p_i = {:.2f} bar as an ideal gas at T_i = {:.2f} K, is "
        "{:.2f} bar of real {} ({}) at satellite.max_temperature_K = {:.2f} K, above limits.max_initial_pressure_Pa "
        "= {:.4g} bar; the fill must drop to p_i <= {:.2f} bar ({:.2f} bar, {:.1f} % lower: {})",
        r.initial_gas_mass_kg, r.tank_volume_m3 * 1e3, r.initial_pressure_Pa / kBar, s.satellite.temperature_K,
        c.value / kBar, fluid.name, fluid.equation, hottest, c.limit / kBar, fill_Pa / kBar,
        (r.initial_pressure_Pa - fill_Pa) / kBar, 100.0 * (r.initial_pressure_Pa - fill_Pa) / r.initial_pressure_Pa,
        fill_given ? fmt::format("give design.initial_pressure_Pa = {:.6g} or less", fill_Pa)
                   : std::string("a larger x_m, design.residual_fraction, or a lower p_0b, "
                                 "design.stagnation_pressure_Pa; or give design.initial_pressure_Pa"));
  }
  if (c.id == CriterionId::kMinBurstFactor) {
    return fmt::format(
        "the overwrap is sized by netting analysis at p_b = tank.burst_factor p_i = {:.4g} p_i; ANSI/AIAA S-081 "
        "asks a COPV for a design burst factor of at least {:.4g} (limits.min_burst_factor): raise tank.burst_factor",
        r.tank_burst_pressure_Pa / r.initial_pressure_Pa, c.limit);
  }
  if (c.id == CriterionId::kMaxCorrectionTime) {
    return fmt::format(
        "t_f = 2 t_1 + t_d = {:.4f} s (eq. 2.12: t_1 = {:.4f} s, t_d = {:.4f} s); a stronger jet (design.thrust_N) "
        "turns faster, and a higher C_m (mission.cost) weighs the correction time more in the cost optimum "
        "(eq. 4.46); or give design.firing_time_s",
        r.correction_time_s, r.firing_time_s, r.coast_time_s);
  }
  if (c.id == CriterionId::kThroatDiameter) {
    if (given("throat_diameter_m")) {
      return fmt::format("D_g = {:.4f} mm is given (design.throat_diameter_m)", r.throat_diameter_m * 1e3);
    }
    const bool small = r.throat_diameter_m < c.lower_limit;
    const double target = small ? c.lower_limit : c.upper_limit;
    return fmt::format(
        "D_g = {:.4f} mm follows from the thrust at the nozzle's pressure (eq. 4.2: A_g = F_e / (lambda C_F p_0b)), "
        "so D_g grows as sqrt(F_e / p_0b): {:.4g} mm needs F_e / p_0b {:.3g} times this design's ({} thrust, "
        "design.thrust_N, or a {} p_0b, design.stagnation_pressure_Pa)",
        r.throat_diameter_m * 1e3, target * 1e3, std::pow(target / r.throat_diameter_m, 2),
        small ? "a higher" : "a lower", small ? "lower" : "higher");
  }
  return "";
}

}  // namespace coldgas
