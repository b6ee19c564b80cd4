#pragma once
/// The time-domain replay of a sized design over its mission (report sec. 2.1-2.2 as a hybrid
/// system, without the closed forms' shortcuts).
///
/// Each correction n starts at rest (psi = 0, omega = 0, as the report assumes): jet +alpha for
/// t_1, coast t_d, jet -alpha for t_1, then rest until the next one, one correction interval
/// later. Each correction runs in its own local time (t = 0 at its start), so every scheduled
/// phase end is an exact integrator stop time even ten years into a mission; the global time
/// (n-1) x interval is only added when recording.
///   jet (N_b/2 nozzles flowing):  dm/dt = -(N_b/2) mdot,  dT/dt = (k-1) T (dm/dt)/m  (isentropic)
///                                 dpsi/dt = omega,  domega/dt = (+-(N_b/2) F R_a + tau_d)/I
///   coast:                        only the attitude moves (tau_d/I)
///   rest:                         "equilibrium": T back to T_i at the end of the rest (a reset);
///                                 "relaxation": dT/dt = (T_i - T)/tau, integrated
/// tank.heat_transfer = "wall" (issue 9 sec. 3): a lumped wall, one more state T_w, exchanges heat
/// with the gas in every phase (jets, coasts, rests) and with the structure held at T_i:
///   Q_wall = s_h h A_in (T_w - T)     h: natural convection inside, models/wall_heat.hpp (Geankoplis
///                                     Nu = C Ra^n, L = D_r of the sphere, the film at (p, (T_w + T)/2)),
///                                     A_in = pi D_r^2, s_h = tank.inner_coefficient_scale
///   m c_v dT/dt = (h - u - rho (du/drho)_T) dm/dt + Q_wall          (models/equation_of_state.hpp)
///   m_r c_w dT_w/dt = G (T_i - T_w) - Q_wall                       (G = tank.wall_to_structure_W_per_K)
/// m_r is the sized shell (SizingResult::tank_mass_kg), D_r = (6 V / pi)^(1/3). The rests are
/// integrated (the wall re-warms the gas), instead of simulation.rewarming's prescription. With
/// gas.model = "ideal" the film's transport properties are those of the gas named (gas.name:
/// nitrogen, helium or argon; models/real_gas.hpp) at the perfect gas's density p/(R T_film),
/// beta = 1/T_film, c_p = k R/(k-1).
/// State events, found by the integrator's root finding during a jet:
///   regulator dropout  p - p_f falling: the nozzles are then fed straight from the tank,
///                      p_0b = p_tank / (p_f/p_0b of the feed line);
///   tank exhausted     m - 1e-9 m_i falling, or the nozzle stagnation pressure falling to the
///                      pressure at which the thrust vanishes (0 when p_a = 0): the jet stops.
/// A jet's feed is decided from the state at its start; a feed worse than the last jet's (p fell
/// below p_f since, or within kSimultaneousEventTime_s (sim/simulator.hpp) of that jet's end) is an
/// event at the start.
/// A timeline ([[maneuver]], issue 21; sim/mission.cpp FlyTimeline): the slews of every entry in
/// time order, each this correction at its entry's t_1, t_d, angle and axis, the same rests between
/// them; a hold's or detumble's window by its profile (MakeActivityProfile; sim/profiles/profile.hpp).
/// One slew entry of N_c at the mission's angle and the default interval is the report's mission to the bit.
/// The physics is composed from the blocks of models/ (equation_of_state, tank, feed, nozzle,
/// attitude); the output level (output = "full") only adds samples from the dense output between
/// the same steps, so what is computed never depends on what is recorded.

#include <optional>
#include <string>
#include <vector>

#include "models/fluids/fluid.hpp"
#include "models/budget.hpp"
#include "models/parameters.hpp"
#include "sim/simulation_params.hpp"
#include "models/sizing.hpp"
#include "sim/ode_integrator.hpp"
#include "sim/records.hpp"
#include "sim/recorder.hpp"

namespace coldgas::sim {

/// Why a replay ended, as a solver's summary says why it stopped.
enum class Termination {
  kScheduleCompleted = 0,  // every scheduled correction was replayed
  kDesignFailed = 1,       // "until depleted": past the schedule, a correction was not regulated through both jets;
                           // a timeline: a hold or a detumble the tank could not finish (it ends there)
  kCorrectionCap = 2,      // "until depleted": still regulated at the cap of max(scheduled, 100 N_c) corrections
};

/// The energy ledger of tank.heat_transfer = "wall" (the tests' conservation check): over the
/// replay, the gas's m u + the wall's C_w T_w + the enthalpy carried out by the jets - the heat
/// taken from the structure is constant.
struct WallLedger {
  double wall_heat_capacity_J_per_K = 0.0;  // C_w = m_r c_w
  double heat_from_structure_J = 0.0;       // integral of G (T_i - T_w) dt
  double enthalpy_out_J = 0.0;              // integral of h (N_b/2) mdot dt over the jets
  double heat_to_gas_J = 0.0;               // integral of Q_wall dt (wall to gas)
  TankState final_state;                    // the tank (and wall) when the replay ends
  long rest_pieces = 0;                     // the closed-form rests' pieces, all rests (H held over each)
  long convection_switches = 0;             // jets and coasts: Ra crossed 1e9, h changed sides (a state event, not recorded)
  long stiff_phases = 0;                    // phases integrated by CVODE BDF as stiff (sim/mission.cpp kStiffTimeConstantFraction)
  long convection_freezes = 0;              // phases where that side chattered and was held for the rest of it (sim/mission.cpp)
};

/// One [[maneuver]] entry of a timeline as the replay flew it, beside its closed form
/// (models/budget.hpp): the simulate JSON's `budget`.
struct EntryLedger {
  ManeuverKind kind = ManeuverKind::kSlew;
  int entry = 0;                        // the index in the file's [[maneuver]] array, from 0
  int count = 0;                        // slews flown (1 for a hold or a detumble flown)
  double closed_form_gas_kg = 0.0;      // BudgetLine::gas_kg
  double replay_gas_kg = 0.0;           // the tank's mass lost to the jets over the entry's activities
  long pulses = 0;                      // valve openings: two per slew, a hold's and a detumble's pulses
  double worst_pointing_error_rad = 0.0;  // slew: max |achieved - delta psi|; hold, detumble: max |theta_i|
  double time_outside_deadband_s = 0.0;   // hold: time with some |theta_i| > theta_d (0 otherwise)
  double worst_pointing_error_acquired_rad = 0.0;  // hold: max |theta_i| after each piece's acquisition
};

struct MissionResult {
  Termination termination = Termination::kScheduleCompleted;
  std::string termination_message;  // one line: why, and after how many corrections
  int corrections_simulated = 0;
  int corrections_supported = 0;   // corrections from the first on, each regulated through both jets
  std::optional<double> regulator_dropout_time_s;  // global time of the first dropout
  std::optional<double> tank_exhausted_time_s;     // global time the tank first ran out
  TankState initial;               // the tank at t = 0, as filled (tank.fill) under the equation of state
  int end_of_life_correction = 0;  // N_c (or the last simulated correction, if fewer)
  TankState end_of_life;           // at the end of the last jet of that correction
  double max_correction_error_deg = 0.0;  // max |achieved - delta psi| over the corrections
  double max_supported_correction_error_deg = 0.0;  // the same over the supported corrections only
  double final_angle_deg = 0.0;           // achieved by the last correction
  double max_cross_axis_error_deg = 0.0;  // the largest swing of the correction axis (three axes; 0 in one)
  std::optional<double> max_delta_v_m_per_s;  // the largest delta-v of a correction (with satellite.mass_kg)
  double correction_interval_s = 0.0;
  int events = 0;
  double leaked_gas_kg = 0.0;      // the gas the leak took by the end of life (tank.leak_rate_scc_per_s; 0 without)
  IntegratorCounters counters;
  WallLedger wall;                 // tank.heat_transfer = "wall" only (zeros otherwise)
  std::vector<EntryLedger> timeline;  // one per [[maneuver]] entry, in file order (empty without a timeline)
  /// The first correction (slew) not supported, and why (sim/mission.cpp WhyNotSupported): its angle
  /// against delta psi, what the closed loop's braking start met, and the physical reason where
  /// it can be stated. None while every correction flown was supported.
  struct Unsupported {
    int correction = 0;               // n, from 1 (corrections_supported + 1)
    double achieved_angle_deg = 0.0;  // its psi at the end of its second jet
    double angle_error_deg = 0.0;     // achieved less delta psi (> 0: past it)
    std::string reason;               // one line
  };
  std::optional<Unsupported> first_unsupported;
  /// A timeline: the entry of what first failed, in time order: the first slew not supported, or
  /// the hold or detumble the tank could not finish (where the timeline ends); -1: none.
  int first_failed_entry = -1;
  TankState end_state;             // the tank when the replay ended (a timeline: at the mission's end, or where it stopped)
  /// A timeline's end (FlyTimeline): where the ledger stopped (the mission's end, or the activity
  /// the tank could not finish; the tank there is end_state), and the closed form's gas there: the
  /// gas loaded less the budget's closed forms of what was flown (each slew's m_s, each detumble's
  /// line, each hold's HoldGas over its window up to the end). The budget checked as eq. 2.39
  /// checks N_c m_s.
  struct TimelineEnd {
    double time_s = 0.0;
    double closed_form_gas_mass_kg = 0.0;  // m_0 - sum of the closed forms flown
  };
  std::optional<TimelineEnd> timeline_end;
};

/// Knobs that are not part of the scenario: for benchmarks and method comparisons.
struct ReplayOptions {
  std::optional<IntegratorMethod> method{};  // overrides the scenario's simulation.integrator
  std::optional<double> initial_temperature_K{};  // the gas temperature at t = 0 (default T_i; T_i stays the re-warming target)
  /// The tank's gas as this reference fluid's energy balance whatever gas.model says (tests: an
  /// ideal gas written as a Helmholtz fluid against the IdealGas replay).
  const Fluid* reference_fluid = nullptr;
  /// tank.heat_transfer = "wall": the rests and the open-loop coasts integrated by the ODE solver at
  /// the scenario's tolerance, instead of in closed form (tests: the closed form's reference).
  bool integrate_wall_rests = false;
  /// tank.wall_model = "conduction": every node of the wall a state of the replay (the method of
  /// lines), instead of the reduced wall of its slow modes (sim/blocks/wall.hpp; tests: the
  /// reduced wall's reference).
  bool wall_method_of_lines = false;
  /// tank.heat_transfer = "wall": h = max(floor, Geankoplis) evaluated as it is at every right-hand
  /// side, its jump at Ra = 1e9 inside the steps, instead of the side of it held and its crossing
  /// a state event (sim/mission.cpp, convection_turbulent; tests: the event's reference).
  bool evaluate_convection_as_is = false;
  /// The regulator-dropout witness watched in every regulated jet, also where the jet cannot take
  /// the tank down to p_f (sim/mission.cpp RegulatorMayDropOut; tests: the same replay to the bit).
  bool watch_every_witness = false;
  /// ARKODE ERK: every step taken by ARKODE itself, also the phases the integrator's one-step
  /// phase takes (sim/ode_integrator.hpp; tests: the same replay to the bit).
  bool every_step_by_arkode = false;
  /// Valve ramps: every ramp integrated (its one Dormand-Prince step, sim/one_step.hpp), also where
  /// its closed form holds (sim/plant.hpp RampInClosedForm; tests: the closed form's reference).
  bool dormand_prince_ramps = false;
  /// The leak (tank.leak_rate_scc_per_s): every coast's tank integrated with its leak, also where
  /// the coast is in closed form (the perfect gas without the wall, sim/plant.hpp
  /// LeakCoastInClosedForm; tests: the closed form's reference).
  bool integrate_leak_coasts = false;
  /// A timeline: the nominal design's budget (models/budget.hpp SizeTimeline), whose slew timings
  /// are the commands flown and whose gas is each entry's closed form. Null: the replay budgets
  /// the params it is given.
  const std::vector<BudgetLine>* timeline_budget = nullptr;
};

/// The mass below which the tank counts as empty, relative to m_i.
inline constexpr double kExhaustedMassFraction = 1e-9;

/// Replays the mission the scenario describes with the sized design, streaming every row into
/// `recorder`. Throws NumericalError (with the state) if the integrator fails, NoSolutionError
/// if the schedule is impossible (a correction interval shorter than the correction).
MissionResult ReplayMission(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design,
                            MissionRecorder& recorder, const ReplayOptions& options = {});

/// The correction interval the replay uses: simulation.correction_interval_s or T_m / N_c.
double CorrectionInterval(const SystemParams& params, const SimulationParams& simulation);
/// The number of corrections scheduled: simulation.corrections or N_c.
int ScheduledCorrections(const SystemParams& params, const SimulationParams& simulation);

}  // namespace coldgas::sim
