#pragma once
/// The simulator: integrates one phase of the plant (sim/plant.hpp) from a context, through the
/// integrator (sim/ode_integrator.hpp), to its scheduled end or the control's event, and
/// dispatches the witnesses' events to their owners' handlers on the way:
///   the feed's        the mode's feed after the event (recorded: regulator_dropout, tank_exhausted);
///                     within kSimultaneousEventTime_s of the phase end, simultaneous with the
///                     valve closing: the jet finishes as it was
///   the control's     the phase ends (closed loop: the turn has stopped)
///   the activity's    the phase ends (a detumble's axis at its floor, a hold's axis in its region)
///   the wall's        the other side of Ra = 1e9 (held after kMaxConvectionSwitchesPerPhase)
/// With output = "full" it samples every step and the phase's eighths from the dense output (the
/// steps are never changed for the samples: the output level does not change what is computed).
/// No phase runs without a bound on its work (kMaxRootsPerPhase). Profiles (sim/profiles/) and
/// rests (sim/rests.hpp) call it phase by phase.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/reference_gas.hpp"
#include "sim/context.hpp"
#include "sim/ode_integrator.hpp"
#include "sim/one_step.hpp"
#include "sim/plant.hpp"
#include "sim/recorder.hpp"
#include "sim/records.hpp"

namespace coldgas::sim {

/// With output = "full", a phase is sampled at least at its eighths, from the integrator's dense
/// output between the steps it takes anyway (a one-step method crosses a jet in one step, and its
/// series would otherwise be two points).
inline constexpr int kFullOutputSamplesPerPhase = 8;
/// A root this many ulps of the phase end short of it is at the phase end (the solvers refuse to
/// start on an interval shorter than 2 ulps of t).
inline constexpr double kPhaseEndUlps = 4.0;
/// The work one phase may take across its re-entries after roots (the integrator's own step cap,
/// IntegratorOptions::max_steps, counts one call only and restarts at every root): a phase that
/// returns more roots than this ends the replay with a NumericalError naming the witness and the
/// state, so a phase takes at most (this + 1) x max_steps steps. A witness that chatters (root
/// after root without the phase getting on: Zeno behaviour) can therefore never hang a replay.
/// A phase has at most a few legitimate roots (the feed's events are one-way, the control's ends
/// the phase, convection_turbulent is held after kMaxConvectionSwitchesPerPhase).
inline constexpr int kMaxRootsPerPhase = 64;
/// convection_turbulent chatters where each side's h drives Ra straight back across 1e9 (the gas
/// slides along Ra = 1e9, a Filippov sliding mode: e.g. tank.inner_coefficient_scale = 1000, where
/// the exchange pins the gas to its wall and Ra sits at 1e9 through a jet). Past this many
/// switches in one phase the side it is on is held, unwatched, for the rest of the phase (its
/// correlation extended past 1e9, as every held side is: h then differs by at most the jump's
/// 24 % from the other side's over the remaining fraction of one phase, well inside the
/// correlation's own ~20 %). Letting the jump into the steps instead (evaluate_convection_as_is)
/// fails there: the error test fails at the discontinuity the solution slides on. Measured on the
/// shipped scenarios and the wall's tests: at most 2 switches a phase.
inline constexpr int kMaxConvectionSwitchesPerPhase = 16;
/// A wall phase is stiff when its fastest exchange time constant (WallBlock::FastestTimeConstant_s)
/// is below this fraction of the phase: the explicit method's stability (Dormand-Prince's
/// interval reaches ~3.3 / |lambda|) would then hold it to 30 or more steps where the solution
/// needs a few, and an "arkode-erk" replay integrates that phase with CVODE BDF
/// (OdeIntegrator::UseStiffMethod). It happens where the exchange is forced far past the
/// correlation (tank.inner_coefficient_scale, tank.wall_to_structure_W_per_K near their bounds:
/// time constants of microseconds) or past the end of life, a tank blown down to grams; never on
/// the shipped scenarios (MissionResult::wall.stiff_phases = 0, tested), whose slowest time
/// constants are ~1e3 s against phases of ~0.5 s.
inline constexpr double kStiffTimeConstantFraction = 1e-2;
/// A regulator dropout or exhaustion found closer than this to the scheduled end of its jet is
/// taken as simultaneous with the valve closing: the jet ends as it was, the next jet's feed is
/// decided from the state. It keeps the designed end of life (p = p_f exactly at the last
/// instant of the last jet, eq. 4.18) from flipping on the integrator's last digit; the gas such
/// a remnant would move is below 1e-12 of a correction.
inline constexpr double kSimultaneousEventTime_s = 1e-6;

/// What the simulator counts over a replay (into MissionResult).
struct SimulatorLedger {
  int events = 0;
  std::optional<double> regulator_dropout_time_s;  // global time of the first dropout
  std::optional<double> tank_exhausted_time_s;     // global time the tank first ran out
  // Where that was the gas at its equation's lowest temperature (lowest_temperature, sim/blocks/feed.hpp):
  // what happened, in words (the termination's message says it).
  std::optional<std::string> lowest_temperature_exhaustion;
  long convection_switches = 0;
  long convection_freezes = 0;
  long stiff_phases = 0;
  long rest_pieces = 0;
};

/// How the simulator runs, fixed for a replay.
struct SimulatorOptions {
  IntegratorOptions integrator;
  bool full_output = false;             // output = "full": samples
  bool closed_loop = false;             // simulation.control = "closed_loop": the second jet is open-ended
  double open_ended_max_step_s = 0.0;   // closed loop: the second jet's steps, at most t_1 + t_d
  double design_mass_flow_kg_per_s = 0.0;
  bool hold_convection_side = true;     // not ReplayOptions::evaluate_convection_as_is
  bool watch_only_what_can_cross = true;  // not ReplayOptions::watch_every_witness
  bool closed_form_ramps = true;          // not ReplayOptions::dormand_prince_ramps
  bool closed_form_leak_coasts = true;    // not ReplayOptions::integrate_leak_coasts
};

template <TankEquationOfState Gas>
class Simulator {
 public:
  Simulator(Plant<Gas>& plant, const SimulatorOptions& options, MissionRecorder& recorder)
      : plant_(plant),
        options_(options),
        recorder_(recorder),
        integrator_(plant, plant.layout.states(), plant.WitnessDeclarations(), options.integrator) {}

  Plant<Gas>& plant() { return plant_; }
  const Plant<Gas>& plant() const { return plant_; }
  const SimulatorOptions& options() const { return options_; }
  SimulatorLedger& ledger() { return ledger_; }
  OdeIntegrator& integrator() { return integrator_; }
  IntegratorCounters counters() const {
    IntegratorCounters sum = integrator_.counters();
    const IntegratorCounters& ramps = one_step_.counters();  // the valve's ramps (sim/one_step.hpp)
    sum.steps += ramps.steps;
    sum.rhs_evaluations += ramps.rhs_evaluations;
    sum.root_evaluations += ramps.root_evaluations + closed_form_ramp_witnesses_;
    return sum;
  }

  // What the last phase left.
  double phase_end_s() const { return phase_end_s_; }      // where it ended (closed loop: at its event)
  bool control_event() const { return control_event_; }    // it was ended by the control's event
  void ClearControlEvent() { control_event_ = false; }
  double dropout_local_s() const { return dropout_local_s_; }  // the last dropout found inside a jet
  void ForgetDropout() { dropout_local_s_ = -std::numeric_limits<double>::infinity(); }

  /// Restarts the integrator at the context's state (its time t).
  void Reinit(ReplayContext& context, double t) {
    plant_.Bind(context);
    integrator_.Reinit(t, context.x);
  }

  /// One phase from t_begin to its scheduled end t_end, with its events. Returns false when the
  /// feed was not regulated throughout (a jet only).
  bool RunPhase(ReplayContext& context, Phase phase, double t_begin, double t_end) {
    plant_.Bind(context);
    plant_.ClearInvalidState();
    try {
      return IntegratePhase(context, phase, t_begin, t_end);
    } catch (const NumericalError& error) {
      if (plant_.refused_in_dome()) throw InTheDome(context, phase);
      // The integrator's message has the local time and the state; add where in the mission, and
      // the state the equation of state refused, if that is why.
      const std::string refused =
          plant_.invalid_state().empty() ? "" : "; refused by the equation of state: " + plant_.invalid_state();
      throw NumericalError(fmt::format("correction {} (starting at t = {} s), phase {} [{} s, {} s]: {}{}",
                                       context.correction, context.correction_start_s, PhaseName(phase), t_begin,
                                       t_end, error.what(), refused));
    }
  }

  /// The phase could not go on because its tank gas reached the two-phase dome of the reference
  /// equation (every step past the last accepted state refused: Plant::refused_in_dome). That is
  /// the model's limit, not a numerical failure nor the tank's end: expanded further, the gas would
  /// condense, and the tank, a single-phase gas here, would hold a saturated mixture whose vapour
  /// still flows, at the vapour pressure (above p_f where the dome is met regulated). So no
  /// exhaustion is recorded (no verdict on the design past it), and the replay stops with the state
  /// (the last accepted, on the dome's vapour side) and the limit: a NoSolutionError (exit 3).
  NoSolutionError InTheDome(const ReplayContext& context, Phase phase) const {
    std::string equation = "the equation of state";
    if constexpr (std::is_same_v<Gas, ReferenceGas>) equation = plant_.tank.gas.fluid->equation;
    const std::span<const double> x = integrator_.state();
    const double local_s = integrator_.time();
    const double mass_kg = x[static_cast<std::size_t>(plant_.tank.mass)];
    const double temperature_K = x[static_cast<std::size_t>(plant_.tank.temperature)];
    return NoSolutionError(
        equation,
        fmt::format("correction {}, phase {} at t = {:.9g} s (local {:.9g} s): the tank gas reached its saturated "
                    "vapour line, the two-phase dome, at p = {:.6g} Pa, T = {:.6g} K ({:.6g} kg, {:.6g} kg/m3, "
                    "{:.3g} % of the load); expanded further it would condense. The replay's tank holds a "
                    "single-phase gas and cannot follow it (the vapour would flow on at the vapour pressure: not "
                    "the tank's end); a tank re-warmed between corrections (simulation.rewarming, "
                    "tank.heat_transfer = \"wall\") or loaded warmer stays clear of it",
                    context.correction, PhaseName(phase), context.correction_start_s + local_s, local_s,
                    plant_.Pressure(x.data()), temperature_K, mass_kg, mass_kg / plant_.tank.volume_m3,
                    100.0 * mass_kg / plant_.tank.initial_gas_mass_kg));
  }

  /// The feed a jet starting from x would have (exhausted at the mass floor, or with the gas at
  /// its lowest temperature).
  Feed FeedAt(const double* x) const {
    const bool empty = x[plant_.tank.mass] <= plant_.tank.exhausted_mass_kg ||
                       plant_.feed.AtLowestTemperature(x[plant_.tank.temperature]);
    return plant_.feed.At(plant_.Pressure(x), empty);
  }
  /// Whether a second jet fed as `feed` can brake the turn: thrust (a feed not exhausted) with a
  /// torque against the correction axis.
  bool CanBrake(Feed feed) const { return feed != Feed::kExhausted && plant_.attitude->SecondJetBrakes(); }

  /// A sample at local time t of the state x in the context's mode (output = "full"): into the
  /// held list (closed loop's trial coasts) or the recorder. Inside a closed-form wall rest the
  /// tank's temperatures are the closed form's at t.
  void RecordSample(const ReplayContext& context, double local_time_s, const std::vector<double>& state) {
    const Mode& mode = context.mode;
    const std::vector<double>& x = !wall_rest_.empty() ? WallRestState(local_time_s, state)
                                   : leak_coast_     ? LeakCoastState(local_time_s, state)
                                                     : state;
    const EventState observed = plant_.Observe(context, x.data(), mode.feed, mode.phase, local_time_s);
    Sample sample;
    sample.time_s = context.correction_start_s + local_time_s;
    sample.tank = observed.tank;
    sample.attitude_angle_rad = observed.angle_rad;
    sample.attitude_rate_rad_per_s = observed.rate_rad_per_s;
    sample.thrust_N = observed.thrust_N;
    sample.phase = mode.phase;
    sample.correction = context.correction;
    plant_.attitude->FillSample(context, x.data(), mode.phase, observed.thrust_N, sample);
    if (held_samples_ != nullptr) {
      held_samples_->push_back(sample);
    } else {
      recorder_.OnSample(sample);
    }
  }
  /// Closed loop's trial coasts: their samples into `held` (nullptr: to the recorder again).
  void HoldSamples(std::vector<Sample>* held) { held_samples_ = held; }
  void EmitSample(const Sample& sample) { recorder_.OnSample(sample); }

  void RecordEvent(const ReplayContext& context, EventKind kind, Phase phase, double t, const double* x, Feed before,
                   Feed after) {
    EventRecord event;
    event.kind = kind;
    event.correction = context.correction;
    event.phase = phase;
    event.local_time_s = t;
    event.time_s = context.correction_start_s + t;
    event.before = plant_.Observe(context, x, before, phase, t);
    event.after = plant_.Observe(context, x, after, phase, t);
    recorder_.OnEvent(event);
    ++ledger_.events;
    if (kind == EventKind::kRegulatorDropout && !ledger_.regulator_dropout_time_s) {
      ledger_.regulator_dropout_time_s = event.time_s;
    }
    if (after == Feed::kExhausted && !ledger_.tank_exhausted_time_s) {
      ledger_.tank_exhausted_time_s = event.time_s;
      if (plant_.feed.AtLowestTemperature(event.before.tank.temperature_K)) NoteLowestTemperature(event);
    }
  }

  /// A closed-form wall rest's pieces, for its samples (sim/rests.hpp); cleared at its end.
  std::vector<WallRelaxationPiece>& wall_rest() { return wall_rest_; }
  /// Whether the wall makes a phase of `span_s` from x stiff (kStiffTimeConstantFraction: the
  /// conducting wall's cells, C_i / (G_(i-1) + G_i) ~ dx^2 / (2 alpha), make its rests stiff, and
  /// its jets with cells of a few milliseconds or less); never with the tank held.
  bool StiffWall(const ReplayContext& context, const double* x, double span_s) const {
    if (!plant_.wall || context.hold_tank) return false;
    return plant_.wall->FastestTimeConstant_s(plant_.tank, context, x) < kStiffTimeConstantFraction * span_s;
  }
  void SetWallRestCapacity(double gas_heat_capacity_J_per_K) { wall_rest_gas_capacity_J_per_K_ = gas_heat_capacity_J_per_K; }
  /// The conducting wall's closed-form rest: each piece's starting nodes (nodes() a piece).
  std::vector<double>& wall_rest_nodes() { return wall_rest_nodes_; }

 private:
  void NoteLowestTemperature(const EventRecord& event);
  bool IntegratePhase(ReplayContext& context, Phase phase, double t_begin, double t_end);
  bool StepAcrossRamp(ReplayContext& context, double t_begin, double t_end, bool open_ended);
  bool ClosedFormRamp(ReplayContext& context, double t_begin, double t_end);
  StepOutcome Integrate(const ReplayContext& context, double phase_begin, double t_end);
  void HandleFeedEvent(ReplayContext& context, int feed_witness, double t);
  double MostGasTaken(const double* x, double duration_s) const;
  bool RegulatorMayDropOut(const double* x, double duration_s) const;
  bool MassFloorMayCross(const double* x, double duration_s) const;
  [[noreturn]] void ThrowChattering(int witness, int roots, double t, const std::vector<double>& x) const;
  const std::vector<double>& WallRestState(double local_time_s, const std::vector<double>& x);
  const std::vector<double>& LeakCoastState(double local_time_s, const std::vector<double>& x);

  Plant<Gas>& plant_;
  SimulatorOptions options_;
  MissionRecorder& recorder_;
  OdeIntegrator integrator_;
  OneStep one_step_;  // the valve's ramps
  SimulatorLedger ledger_;
  std::vector<double> ramp_end_;        // scratch: a closed-form ramp's end (ClosedFormRamp)
  std::vector<double> ramp_witnesses_;  // scratch: its witnesses at both ends
  std::int64_t closed_form_ramp_witnesses_ = 0;  // their evaluations (counters().root_evaluations)
  std::vector<double> sample_;     // scratch for samples
  int next_sample_ = 1;            // the next eighth of the phase to sample (output = "full")
  double phase_end_s_ = 0.0;
  bool control_event_ = false;
  double dropout_local_s_ = 0.0;
  std::vector<Sample>* held_samples_ = nullptr;
  std::vector<WallRelaxationPiece> wall_rest_;  // empty outside a closed-form wall rest
  double wall_rest_gas_capacity_J_per_K_ = 0.0;
  std::vector<double> wall_rest_sample_;        // scratch: the state at a sample inside the rest
  std::vector<double> wall_rest_nodes_;         // the conducting wall's pieces' nodes (wall_rest_'s)
  bool leak_coast_ = false;                     // inside a coast whose tank is the closed form's
  double leak_coast_begin_s_ = 0.0;             // its start (local time)
  std::vector<double> leak_coast_sample_;       // scratch: the state at a sample inside it
};

template <TankEquationOfState Gas>
bool Simulator<Gas>::IntegratePhase(ReplayContext& context, Phase phase, double t_begin, double t_end) {
  std::vector<double>& x = context.x;
  const bool jet = phase == Phase::kFirstJet || phase == Phase::kSecondJet;
  Mode mode{phase, Feed::kRegulated};
  if (jet) {
    // The feed of a jet is decided from the state at its start. A feed worse than the last jet's
    // (the regulator dropped out, or the tank ran out, since, or within kSimultaneousEventTime_s
    // of that jet's end) is an event at this start.
    mode.feed = FeedAt(x.data());
    if (mode.feed > context.jet_feed) {
      RecordEvent(context, context.jet_feed == Feed::kRegulated ? EventKind::kRegulatorDropout : EventKind::kTankExhausted,
                  phase, t_begin, x.data(), context.jet_feed, mode.feed);
    }
  }
  bool regulated = mode.feed == Feed::kRegulated;
  plant_.SetMode(mode);
  const bool ramp = context.valve.ramp != ValveState::Ramp::kOpen;  // a valve's ramp (sim/jets.hpp)
  if (jet && regulated && options_.watch_only_what_can_cross && !RegulatorMayDropOut(x.data(), t_end - t_begin)) {
    plant_.UnwatchRegulatorDropout();
    // A ramp's one step (sim/one_step.hpp) then watches nothing in open loop: its mass floor, far
    // below a regulated tank, is not evaluated either where the ramp cannot reach it (its two
    // witness calls were ~140 of a ramp's ~1.9 k instructions; the integrated phases keep
    // watching it, as before).
    if (ramp && !MassFloorMayCross(x.data(), t_end - t_begin)) plant_.UnwatchMassFloor();
  }
  // The wall's jets and coasts (tank.heat_transfer = "wall"): the side of Ra = 1e9 held; the
  // conducting wall's integrated rests too (with the jump inside its steps CVODE BDF took ~1630
  // steps a rest of the default, ~390 with the side held; the inner surface, a cell's
  // milliseconds from the wall behind it, then slides along Ra = 1e9 for a while and the side is
  // held after kMaxConvectionSwitchesPerPhase).
  const bool wall_phase = plant_.wall && (phase != Phase::kRest || plant_.wall->conducting());
  if (wall_phase && options_.hold_convection_side) plant_.HoldConvectionSide(x.data());
  // A coast's leak in closed form where it is one (Plant::LeakCoastInClosedForm): the tank held
  // while the attitude is integrated, its steps and witnesses those of the coast without a leak
  // (the tank's first law with its divisions was every coast right-hand side's), then the closed
  // form over the coast as flown (to its end or the attitude's event). Samples (output = "full")
  // take the closed form at their time.
  leak_coast_ = phase == Phase::kCoast && plant_.leak && options_.closed_form_leak_coasts && plant_.LeakCoastHasClosedForm();
  if (leak_coast_) {
    context.hold_tank = true;
    leak_coast_begin_s_ = t_begin;
  }
  if (options_.full_output) RecordSample(context, t_begin, x);
  next_sample_ = 1;
  double t = t_begin;
  int roots = 0, convection_switches = 0;
  // Closed loop: the second jet ends by the control, its scheduled end is only a cap. Its steps
  // are held to the planned correction, t_1 + t_d, so that one step over the cap cannot cross
  // the turn's stop twice. (The coast's trials end where the closed loop puts them; a closing
  // ramp, sim/jets.hpp, has its end.)
  const bool open_ended =
      options_.closed_loop && phase == Phase::kSecondJet && context.valve.ramp != ValveState::Ramp::kClosing;
  const double max_step = open_ended ? options_.open_ended_max_step_s : 0.0;
  // A valve's ramp: its closed form, or one Dormand-Prince step across it, where that holds.
  const bool stepped = ramp && StepAcrossRamp(context, t_begin, t_end, open_ended);
  if (stepped) t = t_end;
  while (!stepped) {
    // Closed loop: a second jet that cannot brake the turn (the tank exhausted, at its start or by
    // an event, or an explicit layout whose second jet gives no torque against the axis) ends
    // where it is: the turn is not stopped and the correction not supported, a verdict as open
    // loop's, instead of a jet without thrust integrated to its cap.
    if (open_ended && !CanBrake(context.mode.feed)) break;
    // First step (one-step methods only; CVODE picks its own): the rest of the phase, which the
    // solution is smooth enough to cross in one step. A relaxing rest starts with one time
    // constant: its solution changes on that scale.
    const double rest_of_phase =
        phase == Phase::kRest ? std::min(t_end - t, plant_.rewarming_time_constant_s) : t_end - t;
    plant_.attitude->Rebase(context, x.data());
    integrator_.WatchWitnesses(plant_.WatchesAny());
    // The wall's jets and coasts start with the first step the same phase took a correction ago:
    // the heat h (T_w - T), h ~ |T_w - T|^(1/4) laminar, is not smooth where T_w - T starts near 0
    // (after a rest), and the whole phase as a first step is refused several times over (measured
    // on the default mission with the reference gas: 69 right-hand sides a correction with the
    // whole phase, 53 with this).
    const bool phase_start = t == t_begin;
    double first = rest_of_phase;
    if (context.activity.first_step_s > 0.0) first = std::min(first, context.activity.first_step_s);  // a hold's coast
    // (Kept for the jet itself: a ramp integrated here neither reads nor writes it.)
    const double previous_first_s = context.wall_first_step_s[static_cast<std::size_t>(phase)];
    if (wall_phase && phase_start && !ramp && previous_first_s > 0.0) first = std::min(first, previous_first_s);
    const bool stiff = StiffWall(context, x.data(), t_end - t);
    integrator_.UseStiffMethod(stiff);
    if (stiff) ++ledger_.stiff_phases;
    integrator_.Reinit(t, x, open_ended ? std::min(first, max_step) : first, max_step);
    integrator_.SetStopTime(t_end);
    const StepOutcome outcome = Integrate(context, t_begin, t_end);
    if (wall_phase && phase_start && !stiff && !ramp) {
      context.wall_first_step_s[static_cast<std::size_t>(phase)] = integrator_.FirstAcceptedStep();
    }
    const auto state = integrator_.state();
    std::copy(state.begin(), state.end(), x.begin());
    t = outcome.t;
    if (outcome.kind == StepOutcome::Kind::kStopTime) break;
    const int witness = outcome.root;
    if (++roots > kMaxRootsPerPhase) ThrowChattering(witness, roots, t, x);
    const WitnessSlot& slot = plant_.witnesses[static_cast<std::size_t>(witness)];
    if (slot.owner == WitnessOwner::kWall) {  // h from the other side of Ra = 1e9; nothing else changes
      if (++convection_switches > kMaxConvectionSwitchesPerPhase) {
        plant_.FreezeConvectionSide();  // chattering: the side it is on, for the rest of the phase
        ++ledger_.convection_freezes;
      } else {
        plant_.SwitchConvectionSide();
        ++ledger_.convection_switches;
      }
      if (t_end - t <= kPhaseEndUlps * std::numeric_limits<double>::epsilon() * std::abs(t_end)) break;
      continue;
    }
    if (slot.owner == WitnessOwner::kControl || slot.owner == WitnessOwner::kActivity) {
      // closed loop: the turn has stopped; a detumble: an axis is braked to its floor; a hold's
      // coast: an axis entered its firing region
      control_event_ = true;
      break;
    }
    if (t_end - t <= kSimultaneousEventTime_s) {
      // Simultaneous with the valve closing: finish the jet as it was (see kSimultaneousEventTime_s).
      // A root at the phase end itself, or a few ulps short of it, leaves nothing to integrate
      // (the state would not change in a double; the solvers refuse so short an interval).
      if (t_end - t <= kPhaseEndUlps * std::numeric_limits<double>::epsilon() * std::abs(t_end)) break;
      plant_.UnwatchFeed();
      continue;
    }
    HandleFeedEvent(context, slot.local, t);
    if (context.mode.feed != Feed::kRegulated) regulated = false;
  }
  if (wall_phase) plant_.ReleaseConvectionSide();
  if (leak_coast_) {
    context.hold_tank = false;
    leak_coast_ = false;
    plant_.LeakCoastInClosedForm(t - t_begin, x.data());
  }
  if (jet) context.jet_feed = context.mode.feed;
  phase_end_s_ = t;
  return regulated;
}

/// A valve's ramp in closed form where it is one (ClosedFormRamp), else in one Dormand-Prince step
/// (sim/one_step.hpp), with the integrator's method
/// ARKODE ERK and the phase not stiff; false (nothing changed but the attitude's re-basing, which
/// the integrated phase repeats to the same state) where the step does not hold. With output =
/// "full", the phase's eighths from the step's Hermite interpolant, then its end.
template <TankEquationOfState Gas>
bool Simulator<Gas>::StepAcrossRamp(ReplayContext& context, double t_begin, double t_end, bool open_ended) {
  if (options_.integrator.method != IntegratorMethod::kArkodeErk) return false;
  if (open_ended && !CanBrake(context.mode.feed)) return false;
  std::vector<double>& x = context.x;
  if (StiffWall(context, x.data(), t_end - t_begin)) return false;
  plant_.attitude->Rebase(context, x.data());
  if (options_.closed_form_ramps && ClosedFormRamp(context, t_begin, t_end)) return true;
  const int witnesses = plant_.WatchesAny() ? static_cast<int>(plant_.witnesses.size()) : 0;
  if (!one_step_.Try(plant_, plant_.layout.states(), options_.integrator.relative_tolerance, witnesses, t_begin, t_end, x)) {
    return false;
  }
  if (options_.full_output) {
    const double spacing = (t_end - t_begin) / kFullOutputSamplesPerPhase;
    for (int i = 1; i < kFullOutputSamplesPerPhase; ++i) {
      one_step_.Interpolate(t_begin + i * spacing, sample_);
      RecordSample(context, t_begin + i * spacing, sample_);
    }
    RecordSample(context, t_end, x);
  }
  return true;
}

/// A valve's ramp in closed form (Plant::RampInClosedForm) where it is one and no watched witness
/// is zero at either end or changes sign between them (as the one step's, sim/one_step.hpp: a
/// witness crossing inside goes to the integrator, which finds its root). With output = "full",
/// the phase's eighths from the closed form itself, then its end. False: x unchanged.
template <TankEquationOfState Gas>
bool Simulator<Gas>::ClosedFormRamp(ReplayContext& context, double t_begin, double t_end) {
  std::vector<double>& x = context.x;
  ramp_end_ = x;
  if (!plant_.RampInClosedForm(t_begin, t_end, ramp_end_.data())) return false;
  if (plant_.WatchesAny()) {
    const std::size_t m = plant_.witnesses.size();
    ramp_witnesses_.resize(2 * m);
    closed_form_ramp_witnesses_ += 2;
    if (plant_.Witnesses(t_begin, x.data(), ramp_witnesses_.data()) != 0 ||
        plant_.Witnesses(t_end, ramp_end_.data(), ramp_witnesses_.data() + m) != 0) {
      return false;
    }
    for (std::size_t i = 0; i < m; ++i) {
      const double g0 = ramp_witnesses_[i], g1 = ramp_witnesses_[m + i];
      if (!(g0 > 0.0 && g1 > 0.0) && !(g0 < 0.0 && g1 < 0.0)) return false;
    }
  }
  if (options_.full_output) {
    const double spacing = (t_end - t_begin) / kFullOutputSamplesPerPhase;
    for (int i = 1; i < kFullOutputSamplesPerPhase; ++i) {
      sample_ = x;
      plant_.RampInClosedForm(t_begin, t_begin + i * spacing, sample_.data());
      RecordSample(context, t_begin + i * spacing, sample_);
    }
  }
  std::copy(ramp_end_.begin(), ramp_end_.end(), x.begin());
  if (options_.full_output) RecordSample(context, t_end, x);
  return true;
}

/// Integrates to t_end or the first event. With output = "full", step by step (the same steps):
/// the phase's eighths that fall inside each step from the dense output, then the step's end.
template <TankEquationOfState Gas>
StepOutcome Simulator<Gas>::Integrate(const ReplayContext& context, double phase_begin, double t_end) {
  if (!options_.full_output) return integrator_.IntegrateTo(t_end);
  sample_.resize(context.x.size());
  const double spacing = (t_end - phase_begin) / kFullOutputSamplesPerPhase;
  for (;;) {
    const double step_begin = integrator_.time();
    const StepOutcome outcome = integrator_.Step(t_end);
    for (; next_sample_ < kFullOutputSamplesPerPhase; ++next_sample_) {
      const double t = phase_begin + next_sample_ * spacing;
      if (t >= outcome.t) break;
      if (t <= step_begin) continue;
      integrator_.Interpolate(t, sample_);
      RecordSample(context, t, sample_);
    }
    const auto state = integrator_.state();
    std::copy(state.begin(), state.end(), sample_.begin());
    RecordSample(context, outcome.t, sample_);
    if (outcome.kind != StepOutcome::Kind::kStep) return outcome;
  }
}

/// The feed's handler: only the mode changes; the state is continuous through every event.
template <TankEquationOfState Gas>
void Simulator<Gas>::HandleFeedEvent(ReplayContext& context, int feed_witness, double t) {
  const FeedBlock::Event& declared = FeedBlock::kEvents[static_cast<std::size_t>(feed_witness)];
  Mode mode = context.mode;
  Feed feed = declared.feed_after;
  if (feed == Feed::kUnregulated && FeedAt(context.x.data()) == Feed::kExhausted) feed = Feed::kExhausted;
  RecordEvent(context, declared.kind, mode.phase, t, context.x.data(), mode.feed, feed);
  if (declared.kind == EventKind::kRegulatorDropout) dropout_local_s_ = t;
  mode.feed = feed;
  plant_.SetMode(mode);
}

/// The tank exhausted with its gas at the lowest temperature of its equation (the event's state at
/// or below T_floor: the lowest_temperature witness's root, or a jet starting there), said for
/// the termination's message.
template <TankEquationOfState Gas>
void Simulator<Gas>::NoteLowestTemperature(const EventRecord& event) {
  if constexpr (std::is_same_v<Gas, ReferenceGas>) {
    const Fluid& fluid = *plant_.tank.gas.fluid;
    const TankState& tank = event.before.tank;
    ledger_.lowest_temperature_exhaustion = fmt::format(
        "the tank exhausted in correction {}, {} at t = {:.9g} s (local {:.9f} s): its gas expanded to {:.6f} K, "
        "the lowest temperature of the {} (its {}, {} K, + {:g} %), with {:.6g} Pa and {:.6g} kg left",
        event.correction, PhaseName(event.phase), event.time_s, event.local_time_s, tank.temperature_K, fluid.equation,
        fluid.minimum_temperature_name, fluid.minimum_temperature_K, 100.0 * kLowestTemperatureMargin,
        tank.pressure_Pa, tank.gas_mass_kg);
  }
}

/// Whether a regulated jet of at most duration_s from x can take the tank down to p_f. Without
/// heat the pressure falls as d ln p = Gamma d ln m, Gamma = (d ln p / d ln rho)_s = rho c^2 / p
/// (k for the perfect gas; 1.87 for the default's nitrogen at 160.5 bar and 273 K); the wall's heat
/// makes it fall less unless the wall is far colder than the gas. The gas a jet can take is at
/// most the design flow's for the duration, taken twice (the stagnation mass flow at a
/// Joule-Thomson-cooled T_0 is ~6 % above it). Watched while p/p_f - 1 < 8 Gamma dm/m: a margin
/// of 8 on that fall, 16 with the flow's. Otherwise the dropout witness cannot cross zero in the
/// jet, and not evaluating it (for the reference gas a Helmholtz evaluation at each of the root
/// finder's trial states) changes no root and no step (ReplayOptions::watch_every_witness: the
/// same replay to the bit). The state's evaluation here is the jet's first right-hand side's.
template <TankEquationOfState Gas>
bool Simulator<Gas>::RegulatorMayDropOut(const double* x, double duration_s) const {
  const TankBlock<Gas>& tank = plant_.tank;
  const double mass_kg = x[tank.mass], temperature_K = x[tank.temperature];
  const double exponent = TankIsentropicExponent(tank.gas, mass_kg, temperature_K, tank.volume_m3);
  const double used_kg = MostGasTaken(x, duration_s);
  const double margin = plant_.Pressure(x) / plant_.feed.feed.final_pressure_Pa - 1.0;
  return !(mass_kg > 0.0) || !std::isfinite(exponent) || !(margin >= 8.0 * exponent * used_kg / mass_kg);
}

/// The most gas a jet of duration_s from x can take: the design flow's, twice (above), and with
/// the leak (sim/blocks/leak.hpp) the leak's at twice the pressure at x.
template <TankEquationOfState Gas>
double Simulator<Gas>::MostGasTaken(const double* x, double duration_s) const {
  const double jets_kg = 2.0 * plant_.nozzle.nozzles_per_jet * options_.design_mass_flow_kg_per_s * duration_s;
  return plant_.leak ? jets_kg + 2.0 * plant_.LeakFlow(x) * duration_s : jets_kg;
}

/// Whether a jet of at most duration_s from x can take the tank down to its mass floor: watched
/// while m - m_floor < 8 times the most gas it can take (16 times the design flow's).
template <TankEquationOfState Gas>
bool Simulator<Gas>::MassFloorMayCross(const double* x, double duration_s) const {
  const TankBlock<Gas>& tank = plant_.tank;
  return !(x[tank.mass] - tank.exhausted_mass_kg >= 8.0 * MostGasTaken(x, duration_s));
}

/// The phase's bound on work (kMaxRootsPerPhase) passed: a NumericalError with the witness, the
/// time and the state (RunPhase adds the correction and the phase).
template <TankEquationOfState Gas>
void Simulator<Gas>::ThrowChattering(int witness, int roots, double t, const std::vector<double>& x) const {
  std::string state;
  const std::vector<StateVariable>& names = plant_.layout.states();
  for (std::size_t i = 0; i < x.size(); ++i) state += fmt::format("{}{} = {}", i == 0 ? "" : ", ", names[i].name, x[i]);
  throw NumericalError(fmt::format(
      "too much work in one phase: {} roots by t = {} s (at most {} a phase): the witness '{}' returns root after "
      "root without the phase getting on (chattering), state {}",
      roots, t, kMaxRootsPerPhase, plant_.witnesses.at(static_cast<std::size_t>(witness)).declaration.name, state));
}

/// The state x (the tank held at the coast's start) with the tank of the closed-form leaking coast
/// at local time t.
template <TankEquationOfState Gas>
const std::vector<double>& Simulator<Gas>::LeakCoastState(double local_time_s, const std::vector<double>& x) {
  leak_coast_sample_ = x;
  plant_.LeakCoastInClosedForm(local_time_s - leak_coast_begin_s_, leak_coast_sample_.data());
  return leak_coast_sample_;
}

/// The state x with the tank's gas and wall temperatures of the closed-form rest at local time t.
template <TankEquationOfState Gas>
const std::vector<double>& Simulator<Gas>::WallRestState(double local_time_s, const std::vector<double>& x) {
  const WallBlock<Gas>& wall = *plant_.wall;
  if (wall.reduced || wall.conducting()) {  // the piece's modes or chain from its start (models/wall_conduction.hpp)
    auto piece = std::upper_bound(wall_rest_.begin(), wall_rest_.end(), local_time_s,
                                  [](double t, const WallRelaxationPiece& p) { return t < p.start_s; });
    if (piece != wall_rest_.begin()) --piece;
    const std::size_t states = static_cast<std::size_t>(wall.nodes());  // the kept modes, or the nodes
    const auto first = wall_rest_nodes_.begin() + static_cast<std::ptrdiff_t>(states) * (piece - wall_rest_.begin());
    wall_rest_sample_ = x;
    const std::span<double> sample(wall_rest_sample_.data() + wall.temperature, states);
    std::copy(first, first + static_cast<std::ptrdiff_t>(states), sample.begin());
    const double since_piece_s = std::max(0.0, local_time_s - piece->start_s);
    const WallRelaxation at =
        wall.reduced ? RelaxGasAndReducedWall(*wall.reduced, wall_rest_gas_capacity_J_per_K_, piece->conductance_W_per_K,
                                              wall.wall_to_structure_W_per_K, wall.structure_temperature_K,
                                              piece->gas_K, sample, since_piece_s)
                     : RelaxGasAndConductingWall(*wall.conduction, wall_rest_gas_capacity_J_per_K_,
                                                 piece->conductance_W_per_K, wall.wall_to_structure_W_per_K,
                                                 wall.structure_temperature_K, piece->gas_K, sample, since_piece_s);
    wall_rest_sample_[static_cast<std::size_t>(plant_.tank.temperature)] = at.gas_temperature_K;
    return wall_rest_sample_;
  }
  const WallRelaxation at = RelaxationAt(wall_rest_, wall_rest_gas_capacity_J_per_K_, wall.heat_capacity_J_per_K,
                                         wall.wall_to_structure_W_per_K, wall.structure_temperature_K, local_time_s);
  wall_rest_sample_ = x;
  wall_rest_sample_[static_cast<std::size_t>(plant_.tank.temperature)] = at.gas_temperature_K;
  wall_rest_sample_[static_cast<std::size_t>(wall.temperature)] = at.wall_temperature_K;
  return wall_rest_sample_;
}

}  // namespace coldgas::sim
