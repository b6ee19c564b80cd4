#pragma once
/// The chapter-4 sizing: the report's 56 equations (53 plus three optimisations) in its 58
/// unknowns (Table 4.1), solved in the order of Table 4.2 for whichever free variables the
/// scenario gives, then checked against the five design criteria. Every property is that of the
/// last instant of the last jet of the mission (end of life), carried back to the start of life.

#include <string>
#include <vector>

#include "models/cost.hpp"
#include "models/criteria.hpp"
#include "models/parameters.hpp"
#include "models/wall_conduction.hpp"

namespace coldgas {

/// One station of the flow path (Table 5.3 columns): static and stagnation state.
struct Station {
  double mach = 0.0;
  double velocity_m_per_s = 0.0;
  double sound_speed_m_per_s = 0.0;
  double diameter_m = 0.0;
  double pressure_Pa = 0.0;
  double temperature_K = 0.0;
  double density_kg_per_m3 = 0.0;
  double stagnation_pressure_Pa = 0.0;
  double stagnation_temperature_K = 0.0;
  double stagnation_density_kg_per_m3 = 0.0;
};

/// One design criterion with its value, limit, verdict and relative margin (> 0 passes). What it
/// is (its limit key, unit and sense) is its row of the criteria table (models/criteria.hpp).
struct Criterion {
  CriterionId id = CriterionId::kMaxInitialPressure;
  std::string name;   // SpecOf(id).name: max_initial_pressure, min_firing_time, ...
  double value = 0.0;
  double limit = 0.0;          // the bound that binds (the nearer one for the throat range)
  bool pass = false;
  double margin = 0.0;         // (limit - value)/limit for a maximum, (value - limit)/limit for a minimum
  double lower_limit = 0.0;    // for a range criterion (throat_diameter); 0 otherwise
  double upper_limit = 0.0;
};

struct SizingResult {
  int solve_case = 0;                 // Table 4.2 case number
  std::vector<std::string> given;     // the scenario keys given of the four nozzle variables

  // Nozzle (eq. 4.1-4.8, 4.16)
  double thrust_N = 0.0;                   // F_e, per nozzle
  double stagnation_pressure_Pa = 0.0;     // p_0b
  double throat_diameter_m = 0.0;          // D_g
  double exit_diameter_m = 0.0;            // D_s
  double throat_area_m2 = 0.0;             // A_g
  double exit_area_m2 = 0.0;               // A_s
  double inlet_area_m2 = 0.0;              // A_e = pi D_T^2/4
  double exit_mach = 0.0;                  // M_s
  double inlet_mach = 0.0;                 // M_e, nozzle inlet
  double pipe_inlet_mach = 0.0;            // M_sr, tank outlet
  double divergent_length_m = 0.0;         // L
  double thrust_coefficient_factor = 0.0;  // lambda, eq. D.13
  double nozzle_inertia_kgm2 = 0.0;        // I_b, eq. 3.19
  double total_inertia_kgm2 = 0.0;         // I_t = I_s + N_b I_b, eq. 3.14
  double nozzle_mass_kg = 0.0;             // m_b = I_b / R_a^2: one nozzle, eq. 3.18's point mass at the arm
  double thrusters_mass_kg = 0.0;          // thrusters.axes N_b m_b: every set's nozzles
  bool exit_mach_optimised = false;

  // Flow path at end of life: R tank, SR tank outlet, E nozzle inlet, G throat, S exit
  Station tank, tank_outlet, nozzle_inlet, throat, exit;
  double feed_line_stagnation_ratio = 0.0; // p_f / p_0b, eq. 4.9 with 4.10, 4.11

  // Mission (eq. 4.17-4.56)
  double mass_flow_kg_per_s = 0.0;         // mdot per nozzle, eq. 4.45
  double firing_time_s = 0.0;              // t_1
  double coast_time_s = 0.0;               // t_d
  double correction_time_s = 0.0;          // t_f
  double residual_fraction = 0.0;          // x_m
  double gas_per_correction_kg = 0.0;      // m_s, eq. 4.50 (N_b mdot t_e: the valve's effective time for t_1)
  double initial_gas_mass_kg = 0.0;        // m_i, eq. 4.51 (with the leak's budget, models/leak.hpp)
  double residual_gas_mass_kg = 0.0;       // m_f, eq. 4.52
  double initial_pressure_Pa = 0.0;        // p_i, eq. 4.18
  double final_pressure_Pa = 0.0;          // p_f, eq. 4.11: the regulator's minimum inlet pressure
  double final_temperature_K = 0.0;        // T_f, eq. 4.19
  double tank_volume_m3 = 0.0;             // V, eq. 4.53
  double tank_diameter_m = 0.0;            // D_r, eq. 4.54
  double tank_wall_thickness_m = 0.0;      // e_p, eq. 4.55
  double tank_mass_kg = 0.0;               // m_r, shell only (a COPV: liner and overwrap)
  bool copv = false;                       // tank.construction = "copv" (models/tank.hpp SizeCopvShell)
  double tank_liner_thickness_m = 0.0;     // COPV: t_L
  double tank_overwrap_thickness_m = 0.0;  // COPV: t_c
  double tank_liner_mass_kg = 0.0;         // COPV: m_L
  double tank_overwrap_mass_kg = 0.0;      // COPV: m_c
  double tank_burst_pressure_Pa = 0.0;     // COPV: p_b = burst_factor p_i
  double total_mass_kg = 0.0;              // m_T = m_i + m_r, eq. 4.56
  double total_cost = 0.0;                 // C_T, eq. 4.49
  bool residual_fraction_optimised = false;
  bool residual_fraction_from_initial_pressure = false;  // x_m solved from the given p_i (eq. 4.18)
  bool firing_time_optimised = false;     // t_1 = eq. 4.46's (design.firing_time_s = "optimal")
  bool firing_time_least_cost = false;    // t_1 of least C_T within its limits ("least_cost")

  // The valve and the leak (issue 22; models/valve.hpp, models/leak.hpp)
  double effective_firing_time_s = 0.0;    // t_e of a jet commanded for t_1 (t_1 with instantaneous valves)
  double minimum_impulse_bit_Ns = 0.0;     // one nozzle's impulse over a command of thrusters.min_on_time_s
  double leak_mass_flow_kg_per_s = 0.0;    // mdot_0: tank.leak_rate_scc_per_s at p_i (the perfect gas's standard density)
  double leaked_gas_kg = 0.0;              // the budget: the gas the leak takes from t = 0 to the last jet of N_c

  std::vector<Criterion> criteria;         // the five criteria of chapter 4, then those in force of
                                           // max_correction_time (mission.max_correction_time_s given)
                                           // and max_operating_pressure (satellite.max_temperature_K given)
  bool passes_all() const;
};

/// The Table 4.2 case number for a set of given nozzle variables, or 0 when the combination is
/// not one of the ten (fewer than two, or all four, given).
int SolveCase(const DesignVariables& design);

/// Sizes the design the scenario describes. Throws NoSolutionError (no solution for the given
/// variables: which equation, and why) or NumericalError.
SizingResult SizeDesign(const SystemParams& scenario);

/// What the cost model (eq. 4.17, 4.46, 4.49) needs of a scenario and its design: F_e, p_f and
/// mdot are read from `design` (mdot may still be 0 where only eq. 4.17 is wanted).
CostInputs DesignCostInputs(const SystemParams& scenario, const SizingResult& design);

/// Evaluates the design criteria in force on a sized design: the five of chapter 4 (a COPV:
/// min_burst_factor in place of D_r/e_p), and those whose key the scenario gives
/// (models/criteria.hpp).
std::vector<Criterion> EvaluateCriteria(const SizingResult& design, const SystemParams& scenario);

/// The criterion `id` of a sized design, or null when it is not in force.
const Criterion* FindCriterion(const SizingResult& design, CriterionId id);

/// A timeline's load (models/budget.hpp): the gas the budget uses over the mission, and the cost
/// of the slews' time out of service (eq. 4.49's N_c C_m t_f / T_m, summed over the entries).
struct GasLoad {
  double gas_used_kg = 0.0;
  double time_cost = 0.0;
  double leaked_gas_kg = 0.0;  // the leak's budget (models/budget.hpp TimelineLeakGas): m_i carries it too
};
/// Sizes the load, the tank and C_T of a sized design for `load` instead of N_c m_s (eq. 4.51-4.56
/// with m_i = (1 + margin) (gas_used + leaked) / (1 - x_m), at the design's x_m and p_i; C_T by
/// TotalCostForLoad, a COPV's by eq. 3.23 with its masses). The criteria are left to the caller.
void SizeForLoad(const SystemParams& scenario, const GasLoad& load, SizingResult& design);

/// The total cost of a COPV design (eq. 3.23 with the COPV's masses): C_g1 m_i + C_r1 + C_r2 m_L +
/// C_o m_c + N_c C_m / T_m (t_1 + b/t_1) (t_1 + 2b/t_1 with the 1985 program's time term),
/// C_o = costs.overwrap_per_kg (default C_r2).
double CopvTotalCost(const SystemParams& scenario, const SizingResult& design, double timing_constant_s2);

/// The sized tank's wall as layers from the gas outward (the conducting wall of the mission and of
/// the blowdown of the sized tank): a COPV's liner and overwrap (tank.construction = "copv", the
/// thicknesses of models/tank.hpp SizeCopvShell; the overwrap's density the rule of mixtures
/// V_f rho_f + (1 - V_f) rho_m), or the metal sphere's shell of thickness e_p as one layer of
/// `shell` (its material: the caller's).
std::vector<WallLayer> SizedTankWallLayers(const TankParams& tank, const SizingResult& design, const WallLayer& shell);

}  // namespace coldgas
