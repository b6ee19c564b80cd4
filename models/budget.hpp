#pragma once
/// The propellant budget of a mission timeline ([[maneuver]], issue 21): the gas of each entry
/// from closed forms, and the sizing of the load from their sum (eq. 4.51's structure).
///
/// Every kind spends the angular momentum it must remove from (or give to) the satellite: a couple
/// of n nozzles of thrust F_e at the arm R_a gives the torque n F_e R_a for the gas rate n mdot, so
/// a momentum H costs H / (R_a c) of gas, c = F_e / mdot (one nozzle's), whatever n.
///   slew:     the report's correction, m_s = N_b mdot t_1 (eq. 4.50) per slew, t_1 by eq. 4.46-4.48
///             (with valve ramps N_b mdot t_e, t_e = PulseEffectiveTime(t_1), models/valve.hpp)
///   hold:     the one-sided limit cycle, the disturbance's momentum, sum over the body axes of
///             int |tau_d,i(t)| dt / (R_a c) (= |int tau_d,i dt| while tau_d,i keeps its sign), plus
///             the pulses the cycle spends beyond it where it is two-sided (HoldExcessGas; an axis
///             without disturbance: the two-sided limit cycle's upper bound, TwoSidedLimitCycleGas)
///   detumble: sum over the body axes of (|H_i| - I_ii omega_th)^+ / (R_a c), H = I omega_0
/// The hold and the detumble act on every body axis, with couples of the design about each, or with
/// thrusters.layout = "explicit" the nozzles the selection fires (models/thruster_selection.hpp):
/// about axis i with the sign s the set S(s e_i) of n_is nozzles, whose torque along s e_i per
/// newton A_is gives the effective arm R_is = A_is / n_is in place of R_a (AxisPulse). The hold's
/// one-sided term takes, per axis, the sign that opposes the disturbance (the larger gas of the
/// two where it reverses), its two-sided term the larger of the two signs' cycles, the detumble
/// the sign against H_i. These are exact where each set's torque is along its axis and a command
/// about several axes fires the union of their sets (a layout of pure couples about the body
/// axes, e.g. the 12-nozzle cube); elsewhere the sets' cross-axis torque is left out of the budget.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "models/parameters.hpp"
#include "models/sizing.hpp"
#include "models/valve.hpp"

namespace coldgas {

/// "slew", "hold", "detumble": the kind as the scenario and the outputs spell it.
std::string_view ManeuverKindName(ManeuverKind kind);

/// int_{t0}^{t1} |b + a sin(2 pi t / P)| dt, exactly: the antiderivative b t - (a P / 2 pi)
/// cos(2 pi t / P) between the sign changes. A whole period gives (P / 2 pi)(4 alpha |b| + 4 |a|
/// cos alpha), alpha = asin(|b| / |a|) (|a| > |b|), else |b| P. P = 0 or a = 0: |b| (t1 - t0).
double AbsoluteTorqueImpulse(double bias_Nm, double amplitude_Nm, double period_s, double start_s, double end_s);

/// The two-sided limit cycle of a deadband hold without disturbance (the phase plane (theta,
/// omega): the satellite coasts across the deadband 2 theta_d and a pulse at each edge reverses
/// its rate). A pulse of t_p from a couple of n nozzles changes the rate by
///   d_omega = n F_e R_a t_p / I
/// and the least rate it leaves is d_omega / 2 (from +d_omega/2 to -d_omega/2; a rate w in
/// (0, d_omega) alternates with d_omega - w, a longer period), so the period and gas per cycle are
///   P_lc = 2 (2 theta_d) / (d_omega / 2) = 8 theta_d / d_omega,   m_cycle = 2 n mdot t_p,
/// and over a window T: m = T m_cycle / P_lc = n mdot t_p T d_omega / (4 theta_d).
/// (The minimum-impulse limit cycle of thruster attitude control: Wertz (ed.) 1978, "Spacecraft
/// Attitude Determination and Control", ch. 18; Sidi 1997, "Spacecraft Dynamics and Control",
/// ch. 7.) The largest gas of the cycles the deadband allows: an upper bound of the floor. The
/// period leaves out the pulses' own 2 t_p (a relative 2 t_p d_omega / (8 theta_d), tests/models/
/// budget_test.cpp flies the law exactly).
struct LimitCycle {
  double rate_change_rad_per_s;  // d_omega of one pulse
  double period_s;               // P_lc
  double gas_per_cycle_kg;       // two pulses
};
LimitCycle TwoSidedLimitCycle(int nozzles_per_pulse, double thrust_N, double mass_flow_kg_per_s, double arm_m,
                              double inertia_kgm2, double pulse_s, double deadband_rad);
double TwoSidedLimitCycleGas(const LimitCycle& cycle, double window_s);

/// What the closed forms need of the body and the design.
struct BudgetInputs {
  std::array<double, 9> inertia_kgm2{};  // the body-frame tensor, row-major (I_s on the diagonal without one)
  double arm_m = 0.0;                   // R_a
  int nozzles = 4;                      // N_b; a hold pulse fires a couple of N_b / 2
  double thrust_N = 0.0;                // F_e
  double mass_flow_kg_per_s = 0.0;      // mdot, one nozzle's (eq. 4.45)
  // thrusters.layout = "explicit": each nozzle's r x d per newton (ThrusterParams); empty: the couples.
  std::vector<std::array<double, 3>> nozzle_torque_per_N;
  double leak_kg_per_s = 0.0;           // mdot_0 of tank.leak_rate_scc_per_s (models/leak.hpp); 0: none
  // The valve's ramps (thrusters.valve_*_time_s): a pulse commanded for t_p gives the impulse and
  // gas of t_e = PulseEffectiveTime(t_p) open (models/valve.hpp); instantaneous: t_e = t_p.
  ValveTiming valve;
};

/// A hold's pulse or a detumble's jet about body axis i (0-2) with the sign s (+1, -1): the nozzles
/// it fires n and its arm R such that the torque along s e_i is n F R and the gas rate n mdot:
/// the couples N_b/2 and R_a; "explicit" n_is and R_is = A_is / n_is (R = 0: no nozzle torques
/// that way). Its gas per momentum is 1 / (R c), c = F / mdot.
struct AxisPulse {
  int nozzles = 0;
  double arm_m = 0.0;
};
AxisPulse PulseAbout(const BudgetInputs& in, int axis, double sign);

/// Hold: sum over the axes of int |tau_i| dt over the window / (R_a c) (the one-sided limit cycle).
double HoldOneSidedGas(const BudgetInputs& in, const Maneuver& hold);
/// Hold: sum over the axes of the two-sided limit cycle's gas over the window (its upper bound,
/// the rates +-d_omega/2: the budget's floor before the excess below; still reported).
double HoldTwoSidedGas(const BudgetInputs& in, const Maneuver& hold);
/// Hold: its budget over the entry's window [hold.start_s, hold.end_s] (the line's gas_kg): the
/// one-sided term plus HoldExcessGas. Additive in the window: the /hold/ rows' closed form is this
/// over each row's day.
double HoldGas(const BudgetInputs& in, const Maneuver& hold);

/// Hold: the gas the limit cycle spends beyond the one-sided term, a closed form to check the
/// replay against (not a bound). Per body axis, tau(t) = b + a sin(2 pi t / P), I = I_ii, the
/// pulse's d_omega = n F_e R_a t_p / I, D = 2 theta_d, and the torque of the two-sided cycle's
/// upper bound tau_eq = I d_omega^2 / (2 D) (its gas rate is tau_eq / (R_a c)). The phase plane
/// (Wertz (ed.) 1978 ch. 18, Sidi 1997 ch. 7: coasts are parabolas, a pulse moves omega by
/// d_omega at an edge) gives, by the momentum balance, gas = (int |tau| dt + 2 I d_omega N_w) /
/// (R_a c): every pulse on the edge the torque does not push to ("wrong", N_w of them) costs its
/// own and one more on the other edge. N_w:
///  - no torque on the axis (b = a = 0): the two-sided cycle's upper bound (the initial rate, which
///    sets the cycle's rates w and d_omega - w, is not the budget's to know);
///  - wherever |tau(t)| < beta_t tau_eq, beta_t = (1 + 1/sqrt 2)^-2 = 0.343 (below it the cycle from
///    rest in the deadband's middle is not trapped one-sided: the first arrival sqrt(alpha D)
///    leaves d_omega - sqrt(alpha D), which the torque must turn inside D), the two-sided ratchet:
///    each two-sided cycle raises the arrival rate by the torque's alpha T_cycle, so its phase phi
///    = w / d_omega sweeps (0, 1) uniformly in time and the wrong pulses come at the rate
///    int_0^1 phi (1 - phi) d phi d_omega / D = d_omega / (6 D): 2 I d_omega N_w = (2/3) tau_eq per
///    unit time (exact as tau -> 0; at 0.02 < tau / tau_eq < 0.343 of a constant torque the map
///    locks onto periodic orbits that depend on the initial state: the replay 0.69-0.93 of it);
///    the time below in closed form over the sinusoid (the phases with sin in an interval);
///  - and at each reversal of the torque (|a| > |b|: its zeros in closed form) 1/2 pulse: the last
///    pulse before the reversal leaves at u, which the old torque's impulse A after it does not
///    return: the cost is 2 (u - A) / d_omega pulses, 1/2 on the phases' average in a deadband
///    wide against the reversal (lambda = D sqrt(alpha') / d_omega^(3/2) >= 0.5, alpha' the
///    acceleration's slope at the zero; tools/hold_reversal_table.py flies the phase plane of an
///    isolated reversal; below 0.5 its excess is the ratchet near the zero, the term above).
/// The accuracy against the replay (tests/sim/hold_budget_test.cpp): stated there.
/// With valve ramps (BudgetInputs::valve) every t_p of the two-sided and excess terms is the
/// pulse's effective time t_e = PulseEffectiveTime(t_p) (d_omega and the pulse's gas are F and
/// mdot times it, models/valve.hpp); the one-sided term does not change (it is the disturbance's
/// momentum over R_a c, and thrust and flow scale together).
double HoldExcessGas(const BudgetInputs& in, const Maneuver& hold);
/// HoldExcessGas's term of one body axis (0, 1, 2).
double HoldAxisExcessGas(const BudgetInputs& in, const Maneuver& hold, int axis);
/// Detumble: sum over the axes of (|H_i| - I_ii omega_th)^+ / (R_a c), H = I omega_0. With valve
/// ramps the same: each axis's couple removes n F R_a t_e of momentum for n mdot t_e of gas, t_e its
/// jets' effective time (models/valve.hpp), so the gas per momentum is 1 / (R_a c) whatever the
/// ramps; they change when the momentum is removed (DetumbleDuration), not its gas.
double DetumbleGas(const BudgetInputs& in, const Maneuver& detumble);
/// Detumble: how long its jets take from its start. Each body axis needs the effective time T_i =
/// (|H_i| - I_ii omega_th)^+ / (n_i F R_i) of its couple (or "explicit" set, PulseAbout); the couples
/// fire at once, all close at the first axis's floor and the others re-open (sim/profiles/
/// detumble.hpp), so with the T_i sorted the jets' effective times are T_(k) - T_(k-1), each lasting
/// its command and its closing ramp (models/valve.hpp PulseDuration): sum_k PulseDuration(T_(k) -
/// T_(k-1)); max_i T_i without ramps. Exact without cross-axis coupling (one axis, or a diagonal
/// tensor's axes with the body's rotation about one), at the design's thrust F = F_e.
double DetumbleDuration(const BudgetInputs& in, const Maneuver& detumble);

/// The leak over a timeline (tank.leak_rate_scc_per_s, models/leak.hpp), in closed form for the
/// report's isothermal-rest tank: between the activities the gas re-warms to T_i, so p = m R T_i / V
/// and the leak is lambda m, lambda = mdot_0 / m_i (p_0 = p_i). With the activities' gas g(t),
///   dm/dt = -lambda m - g(t):   m(T) = m_i exp(-lambda T) - int_0^T g(s) exp(-lambda (T - s)) ds.
/// The budget spends each entry's gas at the latest time it can be spent (TimedGas): a slew's m_s
/// at its end t_k + t_f (+ a_c t_c, its last closing ramp), a hold's line at its window's end, a
/// detumble's at its end, its start + DetumbleDuration (until issue 22's detumble ramps at its
/// start: gas spent before it goes leaks less, so its own seconds were under-counted, lambda t g
/// of the leak). Gas spent later leaks longer before it goes, so
///   m(T) >= m_i exp(-lambda T) - sum_k g_k exp(-lambda (T - t_k))          (GasLeftWithLeak)
/// (and a jet's cold tank, at a lower pressure than T_i's, leaks less). The load with the leak is
/// the m_i = (G + L) / (1 - x_m) (eq. 4.51 with G + L, G = sum g_k) that leaves x_m m_i at T by it:
/// the root L in (0, mdot_0 T] (at L = 0 the right side is below x_m m_i, at L = mdot_0 T above,
/// since m_i exp(-lambda T) >= m_i - mdot_0 T). With a margin, m_i (1 + margin) leaks more than L
/// (lambda = mdot_0 / m_i smaller: its pressure, and the leak with it, falls slower; at most
/// mdot_0 T), which the margin's own gas covers. 0 without a leak.
struct TimedGas {
  double time_s = 0.0;  // mission time it is spent by
  double gas_kg = 0.0;
};
double GasLeftWithLeak(double load_kg, double leak_kg_per_s, double end_s, const std::vector<TimedGas>& spent);
double TimelineLeakGas(const std::vector<TimedGas>& spent, double residual_fraction, double leak_kg_per_s,
                       double duration_s);

/// One line of the budget: one [[maneuver]] entry.
struct BudgetLine {
  ManeuverKind kind = ManeuverKind::kSlew;
  int entry = 0;          // the index in the file's [[maneuver]] array, from 0
  int count = 1;          // slews of the entry (1 for a hold or a detumble)
  double gas_kg = 0.0;    // the entry's gas, all its slews
  // slew: its timing (eq. 4.46-4.48) and its gas per slew (eq. 4.50)
  double firing_time_s = 0.0;
  double coast_time_s = 0.0;
  double correction_time_s = 0.0;
  double gas_per_slew_kg = 0.0;
  bool firing_time_passes = true;  // t_1 >= limits.min_firing_time_s
  // hold: its terms, and the pulses gas_kg takes (gas / one pulse's n mdot t_p; n = N_b/2, or
  // "explicit" the mean of the six sets' n_is)
  double one_sided_gas_kg = 0.0;
  double two_sided_gas_kg = 0.0;  // the two-sided cycle's upper bound (HoldTwoSidedGas; not in gas_kg)
  double excess_gas_kg = 0.0;     // HoldExcessGas: gas_kg = one_sided_gas_kg + excess_gas_kg
  double pulses = 0.0;            // gas_kg / (n mdot t_e), t_e the pulse's effective time (t_p without ramps)
};

/// A timeline's sizing: the design sized for the budget's load, and the budget.
struct TimelineSizing {
  SizingResult design;
  std::vector<BudgetLine> budget;
  double budget_gas_kg = 0.0;  // sum of the lines: m_i (1 - x_m) / (1 + margin) less leaked_gas_kg
  double leaked_gas_kg = 0.0;  // the leak over the mission (TimelineLeakGas; 0 without a leak)
};

/// What the closed forms take of a design `r` sized (or as built) for the scenario `s`: its tensor
/// (`inertia_tensor_kgm2`, else I_s on the diagonal), R_a, N_b, F_e and one nozzle's mdot.
BudgetInputs TimelineBudgetInputs(const SystemParams& s, const SizingResult& r,
                                  const std::optional<std::array<double, 9>>& inertia_tensor_kgm2);

/// Sizes the design of a scenario with a timeline (s.timeline not empty, with at least one slew):
///  - the nozzle, x_m, p_i, T_f and the design's t_1 are the report's equations for the first slew
///    entry's angle and firing time, with N_c the timeline's number of slews (eq. 4.17-4.19: the
///    end-of-life expansion is one slew's share of the slews' gas);
///  - each entry's gas by its closed form; the load m_i = (1 + margin) (sum + L) / (1 - x_m) (L the
///    leak over the mission, TimelineLeakGas; 0 without a leak), its tank
///    at p_i and C_T as eq. 4.49 with the load (eq. 4.51-4.56), the time out of service of every
///    slew (N_c C_m t_f / T_m per entry; holds and detumbles are the satellite in service);
///  - the criteria with min_firing_time and max_correction_time at the slew that binds.
/// One slew entry is the report's mission itself: SizeDesign's result, bit for bit.
/// `inertia_tensor_kgm2`: satellite.inertia_tensor_kgm2 where given (else I_s on the diagonal).
TimelineSizing SizeTimeline(const SystemParams& s, const std::optional<std::array<double, 9>>& inertia_tensor_kgm2);

}  // namespace coldgas
