// coldgas select's JSON object and its table (io/select_report.hpp) of a selection
// (app/select_run.hpp).
#include "io/select_report.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "models/diagnostics.hpp"

namespace coldgas {

namespace {

constexpr double kSelectBar = 1e5;  // Pa; the report's daN/cm^2

/// The names of the criteria a design fails, in the criteria's order.
std::vector<std::string> SelectFailingCriteria(const SizingResult& design) {
  std::vector<std::string> names;
  for (const Criterion& c : design.criteria) if (!c.pass) names.push_back(c.name);
  return names;
}

}  // namespace

nlohmann::json SelectJson(const SelectOutcome& outcome) {
  nlohmann::json out{{"designs", nlohmann::json::array()},
                     {"cheapest_passing", nullptr},
                     {"objective", ObjectiveName(outcome.objective)},
                     {"best_passing", nullptr}};
  for (const SelectRow& row : outcome.rows) {
    nlohmann::json item{{"scenario", row.path}, {"title", row.scenario.title}, {"solved", row.design.has_value()}};
    if (row.design) {
      const SizingResult& d = *row.design;
      item.update({{"thrust_N", d.thrust_N}, {"throat_diameter_m", d.throat_diameter_m},
                   {"stagnation_pressure_Pa", d.stagnation_pressure_Pa}, {"initial_pressure_Pa", d.initial_pressure_Pa},
                   {"tank_diameter_m", d.tank_diameter_m},
                   {"diameter_to_thickness", d.tank_diameter_m / d.tank_wall_thickness_m},
                   {"firing_time_s", d.firing_time_s}, {"total_cost", d.total_cost},
                   {"total_mass_kg", d.total_mass_kg}, {"tank_mass_kg", d.tank_mass_kg},
                   {"passes_all", d.passes_all()}, {"failed_criteria", SelectFailingCriteria(d)},
                   {"rank", row.rank > 0 ? nlohmann::json(row.rank) : nlohmann::json(nullptr)}});
      nlohmann::json drivers = nlohmann::json::object();
      for (const Criterion& c : d.criteria) {
        if (!c.pass) drivers[c.name] = CriterionDriver(row.scenario, d, c);
      }
      item["failed_criteria_drivers"] = drivers;
    } else {
      item["error"] = row.error;
    }
    out["designs"].push_back(item);
  }
  if (outcome.cheapest) out["cheapest_passing"] = outcome.rows[*outcome.cheapest].path;
  if (outcome.best) out["best_passing"] = outcome.rows[*outcome.best].path;
  return out;
}

std::string SelectReport(const SelectOutcome& outcome) {
  const std::string objective = ObjectiveName(outcome.objective);
  // Table 5.1 of the report, with the masses; values computed rather than given in parentheses,
  // as it prints them.
  std::string text = fmt::format("{:<28} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7} {:>6} {:>8} {:>7} {:>7} {:>4}  {}\n",
                                 "design", "F_e", "D_g", "p_0b", "p_i", "D_r", "D_r/e_p", "t_1", "C_T", "m_r", "m_T",
                                 "rank", "fails");
  text += fmt::format("{:<28} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7} {:>6} {:>8} {:>7} {:>7}\n", "", "[N]", "[mm]",
                      "[bar]", "[bar]", "[mm]", "[-]", "[s]", "", "[kg]", "[kg]");
  const auto maybe_given = [](double value, bool given, int decimals) {
    const std::string shown = fmt::format("{:.{}f}", value, decimals);
    return given ? shown : "(" + shown + ")";
  };
  for (std::size_t i = 0; i < outcome.rows.size(); ++i) {
    const SelectRow& row = outcome.rows[i];
    const std::string name = std::filesystem::path(row.path).stem().string();
    if (!row.design) {
      text += fmt::format("{:<28} no solution: {}\n", name, row.error);
      continue;
    }
    const SizingResult& d = *row.design;
    const auto has = [&](const char* key) { return std::find(d.given.begin(), d.given.end(), key) != d.given.end(); };
    std::string fails;
    for (const std::string& n : SelectFailingCriteria(d)) fails += (fails.empty() ? "" : ", ") + n;
    text += fmt::format("{:<28} {:>8} {:>8} {:>8} {:>8.2f} {:>7.1f} {:>7.2f} {:>6.3f} {:>8.2f} {:>7.3f} {:>7.3f} {:>4}  {}{}\n",
                        name, maybe_given(d.thrust_N, has("thrust_N"), 3),
                        maybe_given(d.throat_diameter_m * 1e3, has("throat_diameter_m"), 2),
                        maybe_given(d.stagnation_pressure_Pa / kSelectBar, has("stagnation_pressure_Pa"), 2),
                        d.initial_pressure_Pa / kSelectBar, d.tank_diameter_m * 1e3,
                        d.tank_diameter_m / d.tank_wall_thickness_m, d.firing_time_s, d.total_cost, d.tank_mass_kg,
                        d.total_mass_kg, row.rank > 0 ? std::to_string(row.rank) : "-", fails.empty() ? "-" : fails,
                        outcome.best == i ? fmt::format("   <== best passing ({})", objective) : "");
  }
  text += "(F_e, D_g, p_0b in parentheses: computed by the sizing; without: given by the scenario. "
          "m_r: the tank shell, m_T: gas and tank.\n rank: the designs that pass every criterion in force, by " +
          objective + " (--objective); '-': fails one)\n";
  if (outcome.best) {
    const SelectRow& best = outcome.rows[*outcome.best];
    text += fmt::format("\nbest design passing every criterion in force by {}: {} (C_T = {:.2f}, m_T = {:.3f} kg)\n  {}\n",
                        objective, best.path, best.design->total_cost, best.design->total_mass_kg, best.scenario.title);
  } else {
    text += "\nno design passes every criterion in force\n";
  }
  for (const SelectRow& row : outcome.rows) {
    if (!row.design || row.design->passes_all()) continue;
    text += fmt::format("why {} fails:\n", std::filesystem::path(row.path).stem().string());
    for (const Criterion& c : row.design->criteria) {
      if (!c.pass) text += fmt::format("  {}: {}\n", c.name, CriterionDriver(row.scenario, *row.design, c));
    }
  }
  return text;
}

}  // namespace coldgas
