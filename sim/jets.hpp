#pragma once
/// A jet through its valve (sim/blocks/valve.hpp, models/valve.hpp): the phases one jet takes on
/// the simulator. Commanded open at t_on and closed at t_off (the correction's local time), with
/// opening time t_o and closing time t_c, the jet is
///   its opening ramp  [t_on, t_on + min(t_o, t_off - t_on)]   a = (t - t_on)/t_o
///   open              [t_on + t_o, t_off]                       a = 1 (when t_off - t_on > t_o)
///   its closing ramp  [t_off, t_off + a_c t_c]                  a = a_c - (t - t_off)/t_c
/// each a phase of the simulator with its exact stop time and a smooth right-hand side, all in the
/// jet's phase code (/timeseries/phase does not tell the ramps apart; the thrust column does).
/// The closing ramp runs past the commanded end: the report's t_1 is the command (open to close),
/// t_d the time from the first jet's close command to the second's open command, so the valves
/// are shut for t_d - t_c of it and a correction lasts t_f + t_c (docs/scenario-format.md,
/// thrusters.valve_closing_time_s). With t_o = t_c = 0 a jet is the one phase [t_on, t_off], the
/// report's, and nothing else is done. A ramp shorter than the phases' resolution (a few ulps of
/// t) is no phase: the valve is at its end already.
///
/// Closed loop's second jet (FlyBrakingJet) has no commanded end: it is commanded open at the
/// braking start, and told to close by the control's turn_stopped witness (sim/plant.hpp
/// BrakingWitness: when the closing ramp from there stops the turn), during the opening ramp (it
/// then closes from the fraction reached) or open; the closing ramp follows.

#include <algorithm>
#include <cmath>
#include <limits>

#include "models/valve.hpp"
#include "sim/context.hpp"
#include "sim/simulator.hpp"

namespace coldgas::sim {

/// What one jet did.
struct JetOutcome {
  bool regulated = true;  // the regulator held p_0b through the jet, its ramps included
  double end_s = 0.0;     // where the valve was shut: the closing ramp's end (t_off with t_c = 0)
  bool stopped = false;   // FlyBrakingJet: the control told it to close (the turn stops)
};

namespace jets_detail {

/// Whether [begin, end] is long enough to be a phase (the solvers refuse fewer than 2 ulps of t).
inline bool IsPhase(double begin_s, double end_s) {
  return end_s - begin_s > kPhaseEndUlps * std::numeric_limits<double>::epsilon() * std::abs(end_s);
}

/// One piece of a jet on the valve's `ramp` from `begin_s` (closing from `fraction`).
template <TankEquationOfState Gas>
void RunPiece(Simulator<Gas>& simulator, ReplayContext& context, Phase phase, ValveState valve, double begin_s,
              double end_s, JetOutcome& outcome) {
  if (!IsPhase(begin_s, end_s)) return;
  context.valve = valve;
  outcome.regulated = simulator.RunPhase(context, phase, begin_s, end_s) && outcome.regulated;
}

/// The closing ramp after the close command at `off_s` from the fraction `fraction`; the valve
/// is then left open (what coasts and rests never read).
template <TankEquationOfState Gas>
void Close(Simulator<Gas>& simulator, ReplayContext& context, Phase phase, double off_s, double fraction,
           JetOutcome& outcome) {
  const double closing_s = fraction * simulator.plant().valve.timing.closing_time_s;
  outcome.end_s = off_s;
  if (closing_s > 0.0 && IsPhase(off_s, off_s + closing_s)) {
    RunPiece(simulator, context, phase, {ValveState::Ramp::kClosing, off_s, fraction}, off_s, off_s + closing_s, outcome);
    outcome.end_s = off_s + closing_s;
  }
  context.valve = ValveState{};
}

}  // namespace jets_detail

/// A jet commanded open over [on_s, off_s].
template <TankEquationOfState Gas>
JetOutcome FlyJet(Simulator<Gas>& simulator, ReplayContext& context, Phase phase, double on_s, double off_s) {
  const ValveTiming& valve = simulator.plant().valve.timing;
  if (valve.instantaneous()) return {simulator.RunPhase(context, phase, on_s, off_s), off_s, false};
  JetOutcome outcome;
  const double command_s = off_s - on_s;
  const double open_s = command_s > valve.opening_time_s ? on_s + valve.opening_time_s : off_s;
  if (valve.opening_time_s > 0.0) {
    jets_detail::RunPiece(simulator, context, phase, {ValveState::Ramp::kOpening, on_s, 0.0}, on_s, open_s, outcome);
  }
  if (open_s < off_s) jets_detail::RunPiece(simulator, context, phase, ValveState{}, open_s, off_s, outcome);
  jets_detail::Close(simulator, context, phase, off_s, CommandedFraction(valve, command_s), outcome);
  return outcome;
}

/// A jet commanded open at on_s and told to close by a stop witness that ends its phase (closed
/// loop's turn_stopped, a detumble's momentum floors: the simulator's control_event()), or at
/// cap_s (then not stopped); its closing ramp follows, from the fraction reached. The witness
/// predicts the closing ramp (sim/plant.hpp BrakingWitness, FloorMomentum), so the jet stops where
/// what that ramp still does brings the turn to rest or the axis to its floor.
/// thrusters.min_on_time_s (t_min, the shortest command the valve driver accepts): a stop before
/// on_s + t_min is not accepted; the jet is held open (its ramp flown) to on_s + t_min unwatched
/// (ValveState::held), and closes there if the stop witness is at or past zero (stopped: the turn
/// braked past rest, the axis past its floor, by what the longer command did), else flies on,
/// watched. The caller clears the simulator's control event first. Instantaneous valves and
/// t_min = 0: the one phase [on_s, the stop or cap_s].
template <TankEquationOfState Gas>
JetOutcome FlyJetUntilStopped(Simulator<Gas>& simulator, ReplayContext& context, Phase phase, double on_s,
                              double cap_s) {
  const ValveBlock& valve = simulator.plant().valve;
  const double held_s = std::min(cap_s, on_s + valve.min_on_time_s);  // the driver's shortest command's end
  const bool held = held_s > on_s;
  if (valve.instantaneous() && !held) {
    const bool regulated = simulator.RunPhase(context, phase, on_s, cap_s);
    return {regulated, simulator.phase_end_s(), simulator.control_event()};
  }
  JetOutcome outcome;
  double off_s = cap_s, fraction = 1.0;
  const double open_s = std::min(cap_s, on_s + valve.timing.opening_time_s);
  const ValveState opening{ValveState::Ramp::kOpening, on_s, 0.0};
  bool closing = false;
  // Without an opening ramp the valve is open at once, and its closing ramp alone removes a t_c / 2
  // of the open jet's: where that is already past the stop, the valve closes at once (the shortest
  // jet there is; with t_o > 0 the witness starts above zero, a = 0).
  if (valve.timing.opening_time_s == 0.0 && valve.timing.closing_time_s > 0.0 && !held) {
    context.mode = Mode{phase, simulator.FeedAt(context.x.data())};
    if (simulator.plant().StopReached(context, on_s, context.x.data())) {
      outcome.stopped = true;
      jets_detail::Close(simulator, context, phase, on_s, 1.0, outcome);
      return outcome;
    }
  }
  // One stretch of the jet on the valve's `state` over [begin_s, end_s], split at held_s: false
  // once the jet is told to close (off_s, fraction set).
  const auto fly = [&](const ValveState& state, double begin_s, double end_s) {
    if (!jets_detail::IsPhase(begin_s, end_s)) return true;
    if (held && begin_s < held_s) {
      ValveState held_state = state;
      held_state.held = true;
      const double until_s = std::min(end_s, held_s);
      if (jets_detail::IsPhase(begin_s, until_s)) {
        jets_detail::RunPiece(simulator, context, phase, held_state, begin_s, until_s, outcome);
        if (simulator.phase_end_s() < until_s) {  // it cannot go on (a second jet that cannot brake)
          off_s = simulator.phase_end_s();
          fraction = valve.Fraction(state, off_s);
          return false;
        }
      }
      if (until_s == held_s && simulator.plant().StopReached(context, held_s, context.x.data())) {
        off_s = held_s;
        fraction = valve.Fraction(state, held_s);
        outcome.stopped = true;
        return false;
      }
      begin_s = until_s;
      if (!jets_detail::IsPhase(begin_s, end_s)) return true;
    }
    jets_detail::RunPiece(simulator, context, phase, state, begin_s, end_s, outcome);
    if (simulator.control_event() || simulator.phase_end_s() < end_s) {  // told to close (or cannot go on)
      off_s = simulator.phase_end_s();
      fraction = valve.Fraction(state, off_s);
      outcome.stopped = simulator.control_event();
      return false;
    }
    return true;
  };
  if (valve.timing.opening_time_s > 0.0) closing = !fly(opening, on_s, open_s);
  if (!closing) {
    const double from_s = valve.timing.opening_time_s > 0.0 ? open_s : on_s;
    if (fly(ValveState{}, from_s, cap_s)) outcome.stopped = false;
  }
  jets_detail::Close(simulator, context, phase, off_s, fraction, outcome);
  return outcome;
}

/// Closed loop's second jet: commanded open at on_s, told to close by the control's turn_stopped
/// (or at cap_s, the turn then not stopped; FlyJetUntilStopped).
template <TankEquationOfState Gas>
JetOutcome FlyBrakingJet(Simulator<Gas>& simulator, ReplayContext& context, double on_s, double cap_s) {
  return FlyJetUntilStopped(simulator, context, Phase::kSecondJet, on_s, cap_s);
}

}  // namespace coldgas::sim
