#pragma once
/// What each of the report's assumptions costs (`coldgas assess`, issue 9 sec. 5). The sizing is
/// the report's closed form; the mission is replayed with each departure from the report alone,
/// then with them all together, and for each physics:
///   - the corrections the design supports (the replay continued until depleted: corrections
///     from the first on, each regulated through both jets);
///   - the gas left and the tank pressure at the end of the last jet of correction N_c;
///   - the initial load m_i' (in a tank of volume V' = V m_i'/m_i, i.e. at the same density, the
///     report's p_i volume rule V = m_i R T_i / p_i, eq. 4.53) for which the replay supports
///     exactly N_c corrections: the root in s = m_i'/m_i of p(end of correction N_c)/p_f - 1
///     (Brent, models/roots.hpp), the end-of-life condition eq. 4.18 puts on the sizing.
/// The departures: gas.model = "reference", feed_line.regulator = "isenthalpic",
/// simulation.mass_flow = "stagnation". The isenthalpic regulator acts only with a real gas (a
/// perfect gas's h = c_p T: throttling is isothermal) and only where the nozzle's T_0 is read
/// (the stagnation mass flow), so alone it is the report; the row "reference gas, stagnation flow"
/// is everything but the regulator, so its difference to "all together" is the regulator's cost.
/// The wall heat exchange (tank.heat_transfer = "wall", sim/mission.hpp) with the scenario's wall
/// keys (tank.wall_specific_heat_J_per_kgK, tank.wall_to_structure_W_per_K,
/// tank.inner_coefficient_scale): the perfect gas's film with nitrogen's transport alone, the
/// reference gas's in "all together"; the rests then re-warm by the wall (simulation.rewarming unused).
/// The nominal design is replayed ([as_built] is not applied).

#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas::studies {

/// One physics of the table: its name, the keys it sets (as --set would write them) and how.
struct Departure {
  const char* name;
  const char* keys;
  void (*apply)(Scenario&);
};

/// The rows, in order: the report, each departure alone, "reference gas, stagnation flow", all together.
const std::vector<Departure>& AssessedDepartures();

/// The wall heat exchange's row (issue 9 sec. 3) is in AssessedDepartures(), after the isenthalpic
/// regulator, and "all together" sets it too.
inline constexpr bool kWallHeatDeparture = true;

struct AssessRow {
  std::string physics;
  std::string keys;
  int corrections_supported = 0;
  bool supported_at_cap = false;            // still regulated at the replay's cap (100 N_c): at least that many
  double gas_left_kg = 0.0;                 // at the end of the last jet of correction N_c
  double tank_pressure_Pa = 0.0;            // there
  double required_initial_gas_mass_kg = 0.0;  // m_i' for exactly N_c corrections
  double required_over_sized = 0.0;         // m_i'/m_i
  int replays = 0;                          // replays the row took
};

struct Assessment {
  int corrections_designed = 0;        // N_c
  double sized_initial_gas_mass_kg = 0.0;
  double sized_initial_pressure_Pa = 0.0;
  double final_pressure_Pa = 0.0;      // p_f
  std::vector<AssessRow> rows;
};

/// The table for `scenario` sized as `design`. Throws ScenarioError when the gas has no reference
/// equation (gas.name not nitrogen, helium or argon), NumericalError / NoSolutionError from the replays.
Assessment Assess(const Scenario& scenario, const SizingResult& design);

/// One row alone (the tests).
AssessRow AssessOne(const Scenario& scenario, const SizingResult& design, const Departure& departure);

}  // namespace coldgas::studies
