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
///
/// A timeline ([[maneuver]], issue 21): the design is the timeline's sizing (models/budget.hpp
/// SizeTimeline) and each row flies the whole timeline once, with the nominal budget's commands
/// (its slews' t_1, t_d), under that row's departure: the slews supported (of the timeline's N_c),
/// whether every hold and detumble finished (else the entry that failed first), the gas and the
/// pressure when the timeline ended (the mission's end, or where the tank could not finish an
/// activity) against the design's residual m_f, and each kind's replay gas. A timeline is not flown
/// until depleted (the timeline schedules the replay), and the load for exactly N_c (a root over
/// the load, a dozen replays of the whole timeline) is not computed. The valve ramps' row flies
/// the timeline with its ramps, slews, holds and detumbles (not applicable to any timeline until
/// issue 22's detumble ramps); a row whose departure the timeline cannot fly is in the table,
/// marked not applicable with the reason: the ramps where, in open loop, a slew's closing ramp
/// outlasts its coast t_d (the jets would overlap), or a Departure::not_for_timeline.

#include <string>
#include <vector>

#include "models/budget.hpp"
#include "models/sizing.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::studies {

/// One physics of the table: its name, the keys it sets (as --set would write them) and how.
struct Departure {
  const char* name;
  const char* keys;
  void (*apply)(Scenario&);
  const char* not_for_timeline = nullptr;  // why a timeline cannot fly the row (null: it can)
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
  // A timeline ([[maneuver]]) only:
  bool applies = true;                      // false: the row is not flown, `not_applicable` says why
  std::string not_applicable;
  bool timeline_completed = false;          // every slew supported, every hold and detumble finished
  int failed_entry = -1;                    // the entry that failed first (sim::MissionResult); -1: none
  double end_gas_kg = 0.0;                  // the tank when the timeline ended
  double end_pressure_Pa = 0.0;
  double slew_gas_kg = 0.0, hold_gas_kg = 0.0, detumble_gas_kg = 0.0;  // the replay's gas of each kind
};

struct Assessment {
  int corrections_designed = 0;        // N_c
  double sized_initial_gas_mass_kg = 0.0;
  double sized_initial_pressure_Pa = 0.0;
  double final_pressure_Pa = 0.0;      // p_f
  std::vector<AssessRow> rows;
  bool timeline = false;               // a [[maneuver]] timeline: the rows are its replays (above)
  double residual_gas_mass_kg = 0.0;   // m_f of the design
};

/// The table for `scenario` sized as `design`. Throws ScenarioError when the gas has no reference
/// equation (gas.name not nitrogen, helium or argon), NumericalError / NoSolutionError from the replays.
/// A timeline: `timeline_budget` is its nominal sizing's budget (models/budget.hpp), which each row flies.
Assessment Assess(const Scenario& scenario, const SizingResult& design,
                  const std::vector<BudgetLine>* timeline_budget = nullptr);

/// One row alone (the tests).
AssessRow AssessOne(const Scenario& scenario, const SizingResult& design, const Departure& departure,
                    const std::vector<BudgetLine>* timeline_budget = nullptr);

}  // namespace coldgas::studies
