// The sizing as JSON (docs/results-format.md) and as a readable report modelled on the report's
// printout (given data, global values, timings, station table).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "models/errors.hpp"
#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"
#include "models/tank.hpp"
#include "scenario/choices.hpp"
#include "scenario/input_hints.hpp"
#include "io/sizing_fields.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {

namespace {

constexpr double kBar = 1e5;  // Pa; the report's daN/cm^2

std::string EquationsName(EquationSet equations) {
  return std::string(ChoiceWord(equations));
}

/// One quantity of a flow station (models/sizing.hpp Station), once for every writer: its name
/// in the size JSON (SI, the unit in the name) and its row of the text report's station table
/// (symbol, unit shown, the value in that unit, format).
struct StationQuantity {
  const char* name;
  double Station::*member;
  const char* symbol;
  const char* text_unit;  // "" for a pure number
  double (*in_text_unit)(double si);
  const char* text_format;
};

double Same(double si) { return si; }

constexpr StationQuantity kStationQuantities[] = {
    {"mach", &Station::mach, "M", "", Same, "{:12.4f}"},
    {"velocity_m_per_s", &Station::velocity_m_per_s, "v", "m/s", Same, "{:12.1f}"},
    {"sound_speed_m_per_s", &Station::sound_speed_m_per_s, "c", "m/s", Same, "{:12.1f}"},
    {"diameter_m", &Station::diameter_m, "D", "mm", [](double m) { return m * 1e3; }, "{:12.2f}"},
    {"pressure_Pa", &Station::pressure_Pa, "p", "bar", [](double Pa) { return Pa / kBar; }, "{:12.4f}"},
    {"temperature_K", &Station::temperature_K, "T", "K", Same, "{:12.2f}"},
    {"density_kg_per_m3", &Station::density_kg_per_m3, "rho", "kg/m3", Same, "{:12.4f}"},
    {"stagnation_pressure_Pa", &Station::stagnation_pressure_Pa, "p_0", "bar", [](double Pa) { return Pa / kBar; },
     "{:12.4f}"},
    {"stagnation_temperature_K", &Station::stagnation_temperature_K, "T_0", "K", Same, "{:12.1f}"},
    {"stagnation_density_kg_per_m3", &Station::stagnation_density_kg_per_m3, "rho_0", "kg/m3", Same, "{:12.4f}"},
};

/// The stations from tank to nozzle exit: the JSON name, the report's letter, the result member.
struct StationPlace {
  const char* name;
  const char* letter;
  Station SizingResult::*member;
};

constexpr StationPlace kStationPlaces[] = {
    {"tank", "R", &SizingResult::tank},
    {"tank_outlet", "SR", &SizingResult::tank_outlet},
    {"nozzle_inlet", "E", &SizingResult::nozzle_inlet},
    {"throat", "G", &SizingResult::throat},
    {"exit", "S", &SizingResult::exit},
};

nlohmann::json StationsJson(const SizingResult& r) {
  nlohmann::json stations = nlohmann::json::object();
  for (const StationPlace& place : kStationPlaces) {
    nlohmann::json station = nlohmann::json::object();
    for (const StationQuantity& q : kStationQuantities) station[q.name] = r.*place.member.*q.member;
    stations[place.name] = station;
  }
  return stations;
}

/// The reference fluid of a gas name, if coldgas has one (models/fluids/fluid.hpp).
/// The reference equation of state of the scenario's gas (nitrogen, helium, argon, by any of the
/// names the loader accepts: "N2", "Nitrogen", ...), or null.
const Fluid* ReferenceFluid(const std::string& gas_name) {
  const std::optional<Gas> gas = GasFromName(gas_name);
  return gas ? &FluidOf(*gas) : nullptr;
}

std::string Percent(double fraction) { return fmt::format("{:.2f} %", fraction * 100.0); }

}  // namespace

std::vector<std::string> SizingWarnings(const Scenario& scenario, const SizingResult& r) {
  std::vector<std::string> warnings = UnitSlipWarnings(scenario);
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

std::string CriterionDriver(const Scenario& s, const SizingResult& r, const Criterion& c) {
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


bool ValveGiven(const SystemParams& scenario) {
  const ThrusterParams& t = scenario.thrusters;
  return t.valve_opening_time_s != 0.0 || t.valve_closing_time_s != 0.0 || t.min_on_time_s != 0.0;
}

CriterionDisplay DisplayOf(const Criterion& c) {
  const CriterionSpec& spec = SpecOf(c.id);
  CriterionDisplay display;
  display.bound = spec.sense == CriterionSense::kMinimum ? ">=" : "<=";
  if (spec.unit == "Pa") {
    display.scale = 1.0 / kBar;
    display.unit = "bar";
  } else if (spec.unit == "m") {
    display.scale = 1e3;
    display.unit = "mm";
  } else if (spec.unit == "s") {
    display.unit = "s";
  }
  return display;
}

nlohmann::json SizingJson(const Scenario& scenario, const SizingResult& r) {
  nlohmann::json criteria = nlohmann::json::array();
  for (const Criterion& c : r.criteria) {
    nlohmann::json item{{"name", c.name}, {"value", c.value}, {"limit", c.limit}, {"pass", c.pass}, {"margin", c.margin}};
    item["driver"] = c.pass ? nlohmann::json(nullptr) : nlohmann::json(CriterionDriver(scenario, r, c));
    if (c.lower_limit != 0.0 || c.upper_limit != 0.0) {
      item["lower_limit"] = c.lower_limit;
      item["upper_limit"] = c.upper_limit;
    }
    criteria.push_back(item);
  }
  const ModelOptions& m = scenario.model;
  nlohmann::json json{
      {"scenario", scenario.path},
      {"title", scenario.title},
      {"given", r.given},
      {"equations", EquationsName(m.equations)},
      {"model", {{"fanno_log_coefficient_half", m.fanno_log_coefficient_half},
                 {"firing_time_without_one", m.firing_time_without_one},
                 {"time_cost_doubled", m.time_cost_doubled},
                 {"tank_mass_first_order", m.tank_mass_first_order},
                 {"fanno_stagnation_exponent_printed", m.fanno_stagnation_exponent_printed}}},
      {"design", {{"exit_mach_optimised", r.exit_mach_optimised}}},
      {"stations", StationsJson(r)},
      {"firing_time_optimised", r.firing_time_optimised},
      {"firing_time_least_cost", r.firing_time_least_cost},
      {"residual_fraction_optimised", r.residual_fraction_optimised},
      {"residual_fraction_from_initial_pressure", r.residual_fraction_from_initial_pressure},
      {"criteria", criteria},
      {"passes_all", r.passes_all()},
      {"tank_construction", ChoiceWord(r.copv ? TankConstruction::kCopv : TankConstruction::kMetal)},
      {"copv", r.copv ? nlohmann::json{{"liner_thickness_m", r.tank_liner_thickness_m},
                                       {"overwrap_thickness_m", r.tank_overwrap_thickness_m},
                                       {"liner_mass_kg", r.tank_liner_mass_kg},
                                       {"overwrap_mass_kg", r.tank_overwrap_mass_kg},
                                       {"burst_pressure_Pa", r.tank_burst_pressure_Pa}}
                      : nlohmann::json(nullptr)},
      {"warnings", SizingWarnings(scenario, r)},
  };
  // Every numeric field from the one list of them (io/sizing_fields.hpp).
  for (const SizingField& field : SizingFields()) {
    (field.in_design_block ? json["design"] : json)[field.name] = field.value(r);
  }
  json["solve_case"] = r.solve_case;  // an integer, as the JSON has always given it
  // The valve and the leak (issue 22), only where the scenario gives them: without them the JSON is
  // the report's, as it was.
  if (ValveGiven(scenario)) {
    json["effective_firing_time_s"] = r.effective_firing_time_s;
    json["minimum_impulse_bit_Ns"] = r.minimum_impulse_bit_Ns;
  }
  if (scenario.tank.leak_rate_scc_per_s > 0.0) {
    json["leak_mass_flow_kg_per_s"] = r.leak_mass_flow_kg_per_s;
    json["leaked_gas_kg"] = r.leaked_gas_kg;
  }
  // thrusters.axes = 3 only (the report's one set has none of these): the three sets' nozzles.
  if (scenario.thrusters.axes != 1) {
    json["thruster_axes"] = scenario.thrusters.axes;
    json["nozzle_mass_kg"] = r.nozzle_mass_kg;
    json["thrusters_mass_kg"] = r.thrusters_mass_kg;
  }
  return json;
}

std::string SizingReport(const Scenario& s, const SizingResult& r) {
  std::string out;
  const auto line = [&out](const std::string& text) { out += text + "\n"; };
  const double deg = 180.0 / std::numbers::pi;
  const auto given = [&](const char* key) {
    return std::find(r.given.begin(), r.given.end(), key) != r.given.end() ? " (given)" : "";
  };

  line(s.title);
  line(fmt::format("scenario {}  |  Table 4.2 case {}  |  equations {}", s.path, r.solve_case, EquationsName(s.model.equations)));
  line("");
  line("GIVEN DATA");
  line(fmt::format("  gas {}: k = {:.3f}, R = {:.2f} J/(kg K)   satellite: I_s = {:.2f} kg m2, R_a = {:.2f} m, T_i = {:.2f} K, p_a = {:.4g} Pa",
                   s.gas.name, s.gas.heat_capacity_ratio, s.gas.gas_constant_J_per_kgK, s.satellite.inertia_kgm2,
                   s.satellite.thruster_arm_m, s.satellite.temperature_K, s.satellite.ambient_pressure_Pa));
  line(fmt::format("  nozzles: N_b = {}, theta = {:.2f} deg   feed line: D_T = {:.3f} mm, L_T = {:.2f} m, f = {:.4f}",
                   s.thrusters.count, s.thrusters.half_angle_rad * deg, s.feed_line.diameter_m * 1e3,
                   s.feed_line.length_m, s.feed_line.friction_factor));
  line(fmt::format("  mission: N_c = {}, dpsi = {:.2f} deg, T_m = {:.1f} days, C_m = {:.4g}",
                   s.mission.corrections, s.mission.correction_angle_rad * deg, s.mission.duration_s / 86400.0, s.mission.cost));
  line("");
  line("NOZZLE");
  line(fmt::format("  F_e  = {:10.4f} N{}        p_0b = {:10.4f} bar{}", r.thrust_N, given("thrust_N"),
                   r.stagnation_pressure_Pa / kBar, given("stagnation_pressure_Pa")));
  line(fmt::format("  D_g  = {:10.4f} mm{}       D_s  = {:10.3f} mm{}", r.throat_diameter_m * 1e3, given("throat_diameter_m"),
                   r.exit_diameter_m * 1e3, given("exit_diameter_m")));
  line(fmt::format("  M_s  = {:10.4f}{}    L = {:.3f} mm    lambda = {:.5f}    I_b = {:.4g} kg m2",
                   r.exit_mach, r.exit_mach_optimised ? " (optimal, eq. 4.1)" : "", r.divergent_length_m * 1e3,
                   r.thrust_coefficient_factor, r.nozzle_inertia_kgm2));
  line(fmt::format("  mdot = {:10.4f} g/s per nozzle", r.mass_flow_kg_per_s * 1e3));
  line("");
  line("TIMING (one correction)");
  line(fmt::format("  t_1 = {:.4f} s{}   t_d = {:.4f} s   t_f = {:.4f} s", r.firing_time_s,
                   r.firing_time_optimised    ? (r.copv ? " (optimal: C_T's minimum, COPV)" : " (optimal, eq. 4.46)")
                   : r.firing_time_least_cost ? " (least C_T over t_1, \"least_cost\")"
                                              : "",
                   r.coast_time_s, r.correction_time_s));
  if (ValveGiven(s)) {
    line(fmt::format("  valve: opens in {:.4g} ms, closes in {:.4g} ms: a jet commanded for t_1 flows as t_e = {:.6f} s "
                     "open (models/valve.hpp)",
                     s.thrusters.valve_opening_time_s * 1e3, s.thrusters.valve_closing_time_s * 1e3,
                     r.effective_firing_time_s));
    line(fmt::format("  minimum impulse bit {:.6g} N s (one nozzle, a command of {:.4g} ms, thrusters.min_on_time_s)",
                     r.minimum_impulse_bit_Ns, s.thrusters.min_on_time_s * 1e3));
  }
  if (s.thrusters.axes != 1) {
    line(fmt::format("  thrusters: {} sets of N_b = {} (the couples about each body axis, thrusters.axes), {} nozzles of "
                     "m_b = {:.6g} kg (eq. 3.18's mass at R_a): {:.6g} kg",
                     s.thrusters.axes, s.thrusters.count, s.thrusters.axes * s.thrusters.count, r.nozzle_mass_kg,
                     r.thrusters_mass_kg));
  }
  if (r.firing_time_optimised && !r.copv && (s.model.firing_time_without_one || s.model.time_cost_doubled)) {
    // Eq. 4.46 is dC_T/dt_1 = 0 of the printed eq. 4.49; with the 1985 program's departures (digest
    // items 2 and 3) it is not the minimum of the C_T the program reports.
    line("  (eq. 4.46 as the 1985 program solved it, not the least C_T of its own eq. 4.49: design.firing_time_s =");
    line("   \"least_cost\" gives that; docs/scenario-format.md, design.firing_time_s)");
  }
  line("");
  line("TANK AND GAS");
  line(fmt::format("  x_m = {:.3f} %{}   m_i = {:.4f} kg   m_f = {:.4f} kg   m_s = {:.4f} g per correction",
                   r.residual_fraction * 100.0,
                   r.residual_fraction_optimised && r.copv        ? " (optimal: C_T's minimum, COPV)"
                   : r.residual_fraction_optimised                ? " (optimal, eq. 4.17)"
                   : r.residual_fraction_from_initial_pressure ? " (from the given p_i, eq. 4.18)"
                                                                  : "",
                   r.initial_gas_mass_kg, r.residual_gas_mass_kg, r.gas_per_correction_kg * 1e3));
  if (r.residual_fraction_optimised && r.copv) {
    line("  (a COPV's shell weighs about its p_b V whatever p_i: C_T's minimum in x_m lies at a high p_i, where the");
    line("   shell's thick-wall terms balance the gas; give design.initial_pressure_Pa, the tank's MEOP)");
  } else if (r.residual_fraction_optimised) {
    line("  (eq. 4.17's x_m is the report's optimum with m_s and t_1 held fixed; C_T also depends on x_m through");
    line("   T_f and t_1, so its full minimum lies a little elsewhere: docs/scenario-format.md, design.residual_fraction)");
  }
  if (s.mission.gas_margin_fraction > 0.0) {
    line(fmt::format("  gas margin {}: m_i and m_f include {:.4f} kg over the N_c m_s / (1 - x_m) of eq. 4.51, in the tank",
                     Percent(s.mission.gas_margin_fraction),
                     r.initial_gas_mass_kg * s.mission.gas_margin_fraction / (1.0 + s.mission.gas_margin_fraction)));
  }
  if (s.tank.leak_rate_scc_per_s > 0.0) {
    line(fmt::format("  leak {:.4g} scc/s = {:.4g} kg/s at p_i, proportional to p: it takes {:.4f} kg ({}) of m_i by the "
                     "last jet, which m_i carries (models/leak.hpp)",
                     s.tank.leak_rate_scc_per_s, r.leak_mass_flow_kg_per_s, r.leaked_gas_kg,
                     Percent(r.leaked_gas_kg / r.initial_gas_mass_kg)));
  }
  line(fmt::format("  p_i = {:.3f} bar   p_f = {:.4f} bar   T_f = {:.2f} K", r.initial_pressure_Pa / kBar,
                   r.final_pressure_Pa / kBar, r.final_temperature_K));
  line(fmt::format("  V = {:.3f} L   D_r = {:.2f} mm   e_p = {:.3f} mm   m_r = {:.3f} kg   m_T = {:.3f} kg",
                   r.tank_volume_m3 * 1e3, r.tank_diameter_m * 1e3, r.tank_wall_thickness_m * 1e3, r.tank_mass_kg,
                   r.total_mass_kg));
  if (r.copv) {
    const double composite_density = s.tank.fibre_volume_fraction * s.tank.fibre_density_kg_per_m3 +
                                     (1.0 - s.tank.fibre_volume_fraction) * s.tank.matrix_density_kg_per_m3;
    line(fmt::format("  COPV: liner t_L = {:.3f} mm ({:.3f} kg), overwrap t_c = {:.3f} mm ({:.3f} kg, {:.0f} kg/m3) sized "
                     "by netting at p_b = {:.2f} bar = {:.3g} p_i",
                     r.tank_liner_thickness_m * 1e3, r.tank_liner_mass_kg, r.tank_overwrap_thickness_m * 1e3,
                     r.tank_overwrap_mass_kg, composite_density, r.tank_burst_pressure_Pa / kBar,
                     r.tank_burst_pressure_Pa / r.initial_pressure_Pa));
  }
  line(fmt::format("  C_T = {:.2f}", r.total_cost));
  line("");
  line("STATIONS AT END OF LIFE (R tank, SR tank outlet, E nozzle inlet, G throat, S exit), one nozzle's own line");
  std::string heading = fmt::format("  {:<14}", "");
  for (const StationPlace& place : kStationPlaces) heading += fmt::format("{:>12}", place.letter);
  line(heading);
  for (const StationQuantity& q : kStationQuantities) {
    const std::string label = *q.text_unit != '\0' ? fmt::format("{} [{}]", q.symbol, q.text_unit) : q.symbol;
    std::string text = fmt::format("  {:<14}", label);
    for (const StationPlace& place : kStationPlaces) {
      text += fmt::format(fmt::runtime(q.text_format), q.in_text_unit(r.*place.member.*q.member));
    }
    line(text);
  }
  line("");
  line("DESIGN CRITERIA");
  for (const Criterion& c : r.criteria) {
    // Shown in the units the report states its limits in.
    const CriterionDisplay display = DisplayOf(c);
    const double scale = display.scale;
    const char* unit = display.unit;
    const std::string limit = c.upper_limit != 0.0
                                  ? fmt::format("[{:.4g}, {:.4g}] {}", c.lower_limit * scale, c.upper_limit * scale, unit)
                                  : fmt::format("{} {:.4g} {}", display.bound, c.limit * scale, unit);
    line(fmt::format("  {:<27} {:>10.4f} {:<4} limit {:<18} {}  margin {:+.1f} %", c.name, c.value * scale, unit, limit,
                     c.pass ? "pass" : "FAIL", c.margin * 100.0));
    if (!c.pass) line("    why: " + CriterionDriver(s, r, c));
  }
  // The five of chapter 4 and those whose key the scenario gives (models/criteria.hpp).
  line(r.passes_all() ? fmt::format("  all {} criteria pass", r.criteria.size())
                      : "  the design fails at least one criterion");
  for (const std::string& w : SizingWarnings(s, r)) line("  note: " + w);
  return out;
}

nlohmann::json BudgetJson(const TimelineSizing& sized) {
  const double load_kg = sized.design.initial_gas_mass_kg;
  nlohmann::json budget = nlohmann::json::array();
  for (const BudgetLine& line : sized.budget) {
    nlohmann::json item{{"kind", ManeuverKindName(line.kind)}, {"entry", line.entry},       {"count", line.count},
                        {"gas_kg", line.gas_kg},                {"share_of_load", line.gas_kg / load_kg}};
    if (line.kind == ManeuverKind::kSlew) {
      item.update({{"firing_time_s", line.firing_time_s}, {"coast_time_s", line.coast_time_s},
                   {"correction_time_s", line.correction_time_s}, {"gas_per_slew_kg", line.gas_per_slew_kg},
                   {"min_firing_time_pass", line.firing_time_passes}});
    }
    if (line.kind == ManeuverKind::kHold) {
      item.update({{"one_sided_gas_kg", line.one_sided_gas_kg}, {"two_sided_gas_kg", line.two_sided_gas_kg},
                   {"excess_gas_kg", line.excess_gas_kg}, {"pulses", line.pulses}});
    }
    budget.push_back(item);
  }
  return budget;
}

std::string BudgetReport(const Scenario& scenario, const TimelineSizing& sized) {
  const SizingResult& r = sized.design;
  const double load_kg = r.initial_gas_mass_kg;
  std::string text = "\nPROPELLANT BUDGET OF THE TIMELINE ([[maneuver]], closed forms; m_i = (1 + margin) sum / (1 - x_m))\n"
                     "  (N_c and dpsi above are the timeline's slews and its first slew's angle, TIMING and m_s the first\n"
                     "   slew's; eq. 4.51's N_c m_s is the sum below, the gas margin is over sum / (1 - x_m))\n";
  text += fmt::format("  {:>5}  {:<9} {:>8} {:>12} {:>8}   {}\n", "entry", "kind", "count", "gas [kg]", "share", "");
  for (const BudgetLine& line : sized.budget) {
    std::string detail;
    if (line.kind == ManeuverKind::kSlew) {
      detail = fmt::format("t_1 = {:.4f} s{}, t_f = {:.4f} s, m_s = {:.6g} kg", line.firing_time_s,
                           line.firing_time_passes ? "" : " (below limits.min_firing_time_s: FAILS)",
                           line.correction_time_s, line.gas_per_slew_kg);
    }
    if (line.kind == ManeuverKind::kHold) {
      detail = fmt::format("one-sided {:.6g} kg + two-sided excess {:.6g} kg, about {:.4g} pulses (the two-sided "
                           "cycle's bound: {:.6g} kg)",
                           line.one_sided_gas_kg, line.excess_gas_kg, line.pulses, line.two_sided_gas_kg);
    }
    text += fmt::format("  {:>5}  {:<9} {:>8} {:>12.6f} {:>7.2f}%   {}\n", line.entry, ManeuverKindName(line.kind),
                        line.count, line.gas_kg, 100.0 * line.gas_kg / load_kg, detail);
  }
  const double x = r.residual_fraction, margin = scenario.mission.gas_margin_fraction;
  if (sized.budget.size() > 1 && sized.leaked_gas_kg > 0.0) {  // the leak over the mission (models/budget.hpp TimelineLeakGas)
    text += fmt::format("  {:>5}  {:<9} {:>8} {:>12.6f} {:>7.2f}%   tank.leak_rate_scc_per_s over the mission (the budget's "
                        "bound: each line spent at its latest time)\n",
                        "", "leak", "", sized.leaked_gas_kg, 100.0 * sized.leaked_gas_kg / load_kg);
  }
  const double carried_kg = sized.budget.size() > 1 ? sized.budget_gas_kg + sized.leaked_gas_kg : sized.budget_gas_kg;
  const double residual_kg = x * carried_kg / (1.0 - x);
  const double margin_kg = margin * carried_kg / (1.0 - x);
  text += fmt::format("  {:>5}  {:<9} {:>8} {:>12.6f} {:>7.2f}%   x_m = {:.6g} of sum / (1 - x_m)\n", "", "residual", "",
                      residual_kg, 100.0 * residual_kg / load_kg, x);
  if (margin > 0.0) {
    text += fmt::format("  {:>5}  {:<9} {:>8} {:>12.6f} {:>7.2f}%   mission.gas_margin_fraction = {:g}\n", "", "margin",
                        "", margin_kg, 100.0 * margin_kg / load_kg, margin);
  }
  text += fmt::format("  {:>5}  {:<9} {:>8} {:>12.6f} {:>7.2f}%   the load m_i\n", "", "total", "", load_kg, 100.0);
  return text;
}

}  // namespace coldgas
