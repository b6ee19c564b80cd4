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
#include "tools/io/sizing_report.hpp"
#include "tools/io/sizing_fields.hpp"

namespace coldgas {

namespace {

constexpr double kBar = 1e5;                       // Pa; the report's daN/cm^2
constexpr double kNitrogenTriplePoint_K = 63.15;   // digest sec. 9

std::string EquationsName(EquationSet equations) {
  return equations == EquationSet::kReportProgram ? "report-program" : "report-text";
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

/// What a careful user should be told about the physics behind the numbers (digest sec. 9).
std::vector<std::string> ValidityWarnings(const Scenario& scenario, const SizingResult& r) {
  std::vector<std::string> warnings;
  if (scenario.gas.name == "nitrogen" && r.exit.temperature_K < kNitrogenTriplePoint_K) {
    warnings.push_back(fmt::format(
        "nozzle exit static temperature {:.1f} K is below the triple point of nitrogen ({:.2f} K): the ideal-gas "
        "expansion to M_s = {:.2f} is not physical (exit pressure {:.3g} Pa); the angular-acceleration optimum is "
        "flat, a shorter nozzle loses little thrust",
        r.exit.temperature_K, kNitrogenTriplePoint_K, r.exit_mach, r.exit.pressure_Pa));
  }
  if (r.initial_pressure_Pa > 100.0 * kBar) {
    warnings.push_back(fmt::format(
        "the tank gas is treated as ideal at {:.0f} bar; real nitrogen near 273 K departs from it by a few percent "
        "there (compressibility about 0.98-1.04 at 150-250 bar)", r.initial_pressure_Pa / kBar));
  }
  if (r.coast_time_s < 0.1 * r.firing_time_s) {
    warnings.push_back(fmt::format(
        "the coast t_d = {:.3f} s is short beside the firing time t_1 = {:.3f} s that justifies the "
        "instantaneous-valve assumption", r.coast_time_s, r.firing_time_s));
  }
  return warnings;
}

}  // namespace

nlohmann::json SizingJson(const Scenario& scenario, const SizingResult& r) {
  nlohmann::json criteria = nlohmann::json::array();
  for (const Criterion& c : r.criteria) {
    nlohmann::json item{{"name", c.name}, {"value", c.value}, {"limit", c.limit}, {"pass", c.pass}, {"margin", c.margin}};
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
      {"residual_fraction_optimised", r.residual_fraction_optimised},
      {"criteria", criteria},
      {"passes_all", r.passes_all()},
      {"warnings", ValidityWarnings(scenario, r)},
  };
  // Every numeric field from the one list of them (tools/io/sizing_fields.hpp).
  for (const SizingField& field : SizingFields()) {
    (field.in_design_block ? json["design"] : json)[field.name] = field.value(r);
  }
  json["solve_case"] = r.solve_case;  // an integer, as the JSON has always given it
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
                   r.firing_time_optimised ? " (optimal, eq. 4.46)" : "", r.coast_time_s, r.correction_time_s));
  line("");
  line("TANK AND GAS");
  line(fmt::format("  x_m = {:.3f} %{}   m_i = {:.4f} kg   m_f = {:.4f} kg   m_s = {:.4f} g per correction",
                   r.residual_fraction * 100.0, r.residual_fraction_optimised ? " (optimal, eq. 4.17)" : "",
                   r.initial_gas_mass_kg, r.residual_gas_mass_kg, r.gas_per_correction_kg * 1e3));
  line(fmt::format("  p_i = {:.3f} bar   p_f = {:.4f} bar   T_f = {:.2f} K", r.initial_pressure_Pa / kBar,
                   r.final_pressure_Pa / kBar, r.final_temperature_K));
  line(fmt::format("  V = {:.3f} L   D_r = {:.2f} mm   e_p = {:.3f} mm   m_r = {:.3f} kg   m_T = {:.3f} kg",
                   r.tank_volume_m3 * 1e3, r.tank_diameter_m * 1e3, r.tank_wall_thickness_m * 1e3, r.tank_mass_kg,
                   r.total_mass_kg));
  line(fmt::format("  C_T = {:.2f}", r.total_cost));
  line("");
  line("STATIONS AT END OF LIFE (R tank, SR tank outlet, E nozzle inlet, G throat, S exit)");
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
    const bool pressure = c.name == "max_initial_pressure", time = c.name == "min_firing_time";
    const double scale = pressure ? 1.0 / kBar : (time || c.name == "max_diameter_to_thickness") ? 1.0 : 1e3;
    const char* unit = pressure ? "bar" : time ? "s" : c.name == "max_diameter_to_thickness" ? "" : "mm";
    const std::string limit = c.upper_limit != 0.0
                                  ? fmt::format("[{:.4g}, {:.4g}] {}", c.lower_limit * scale, c.upper_limit * scale, unit)
                                  : fmt::format("{}{:.4g} {}", c.name.starts_with("min") ? ">= " : "<= ", c.limit * scale, unit);
    line(fmt::format("  {:<27} {:>10.4f} {:<4} limit {:<18} {}  margin {:+.1f} %", c.name, c.value * scale, unit, limit,
                     c.pass ? "pass" : "FAIL", c.margin * 100.0));
  }
  line(r.passes_all() ? "  all five criteria pass" : "  the design fails at least one criterion");
  for (const std::string& w : ValidityWarnings(s, r)) line("  note: " + w);
  return out;
}

}  // namespace coldgas
