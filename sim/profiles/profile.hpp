#pragma once
/// A profile schedules the phases of one activity on the simulator: the report's correction (jet,
/// coast, opposite jet) open loop (open_loop.hpp) or closed loop (closed_loop.hpp), an attitude
/// hold in a deadband (hold.hpp), a detumble (detumble.hpp). Each is one file of sim/profiles/
/// behind the one interface below, which answers three questions (and is told where it starts,
/// Begin):
///   NextPhase(context)           the next phase to fly: its kind (a jet through the valve, a jet
///                                until a stop witness, a coast, a rest), its mode's phase code
///                                and its span; or done;
///   OnPhaseEnd(context, ended)   what the phase's crossed witnesses do to the schedule: the feed's
///                                (regulated or not), the control's or the activity's (the phase
///                                stopped there), and where it ended;
///   End(context)                 the outcome.
/// One driver, FlyProfile below, runs any profile: Begin, then NextPhase -> the phase on the
/// simulator (FlyPlannedPhase: Simulator::RunPhase, a jet of sim/jets.hpp, a rest of
/// sim/rests.hpp) -> OnPhaseEnd, until done, then End. What a phase watches is the plant's for its
/// mode (sim/plant.hpp), with what the profile set into the context before it (context.activity:
/// a detumble's floors, a hold's regions). The mission's ledger (sim/mission.cpp) builds the
/// profiles from the scenario, flies one per event (Profile::Fly: the driver) and writes the rows;
/// a rest (sim/rests.hpp) fills the gaps between them. The hold's rests are its own (the attitude
/// held, its coast being in closed form): it overrides Profile::Fly to give them to the driver
/// (HoldProfile::Fly).

#include <concepts>

#include "models/equation_of_state.hpp"
#include "sim/context.hpp"
#include "sim/jets.hpp"
#include "sim/profiles/activity.hpp"
#include "sim/rests.hpp"
#include "sim/simulator.hpp"

namespace coldgas::sim {

/// How the closed loop's braking start was found (sim/profiles/closed_loop.hpp StartCoast, EndTrial):
/// a correction not supported says why from it (sim/mission.cpp WhyNotSupported).
enum class BrakingStart {
  kFound,             // where braking stops the turn on delta psi (open loop: always)
  kPastAtOnce,        // braking at the first jet's end already stops the turn at or past delta psi
  kNotStoppedAtOnce,  // braking at the first jet's end does not stop the turn by the second jet's cap
  kCoastCap,          // the coast reached its cap with braking still stopping short of delta psi
  kSearchSpent,       // the search's kBrakingSearchIterations spent
};

/// What one correction did, for its row.
struct CorrectionOutcome {
  bool regulated = true;   // the regulator held p_0b through both jets
  bool stopped = true;     // closed loop: the turn stopped by the control (open loop: true)
  double end_s = 0.0;      // the local time the correction ended: its rest starts there
  double coast_time_s = 0.0;  // the coast flown
  BrakingStart braking = BrakingStart::kFound;  // closed loop
  /// Closed loop: the angle at which braking at the first jet's end stops the turn, less delta psi
  /// (the prediction's; at the second jet's cap where it does not stop it).
  double at_once_past_rad = 0.0;
};

/// The next phase a profile asks for (NextPhase), in the simulator's local time (from
/// context.correction_start_s, which the profile may re-base before it).
struct PlannedPhase {
  enum class Kind {
    kDone,             // the activity is over: End
    kJet,              // a jet commanded open over [begin_s, end_s] (sim/jets.hpp FlyJet: its valve's ramps)
    kJetUntilStopped,  // a jet commanded open at begin_s, told to close by a stop witness (the control's
                       // turn_stopped, an activity's floors) or at the cap end_s (FlyJetUntilStopped)
    kCoast,            // a coast over [begin_s, end_s], integrated (Simulator::RunPhase), ended early by a
                       // stop witness (an activity's)
    kWallCoast,        // a coast with the tank and its wall in closed form (Rests::ClosedFormWallCoast)
    kRest,             // a rest over [begin_s, end_s] (Rests::Fly)
  };
  Kind kind = Kind::kDone;
  Phase phase = Phase::kCoast;  // the mode's phase code (a jet's: kFirstJet or kSecondJet)
  double begin_s = 0.0;
  double end_s = 0.0;
};

/// How a planned phase ended (OnPhaseEnd).
struct PhaseEnded {
  bool regulated = true;  // the feed's witnesses: the regulator held p_0b through it (a jet; else true)
  double end_s = 0.0;     // where it ended: a jet's valve shut (its closing ramp's end), a stop witness's root
  bool stopped = false;   // a stop witness ended it (kJetUntilStopped: told to close; kCoast: the simulator's
                          // control_event)
};

/// The one profile interface, the three questions (and Begin), statically dispatched: a profile
/// is a class with these four members (the concept PhaseProfile below), deriving
/// ProfileOf<itself, Gas, Outcome>, whose Fly runs it through the driver:
///   - Begin(context, start_s, end_s): the activity starts at mission time start_s and ends never
///     after end_s (the next event's start, or the mission's end): the profile resets its
///     schedule;
///   - NextPhase(context) -> PlannedPhase, OnPhaseEnd(context, PhaseEnded), End(context) -> Outcome;
///   - a correction (CorrectionProfile, Outcome = CorrectionOutcome): at Begin the ledger has set
///     context.correction_start_s = start_s (local time 0 there), the attitude at the correction's
///     start and the wall's film; the profile flies its schedule in local time (the closed loop's
///     caps are fractions of its interval) and End returns its end in local time;
///   - an activity of a timeline (ActivityProfile, Outcome = ActivityOutcome, activity.hpp): a
///     hold's piece of its window, a detumble until its threshold; the calling contract is in
///     hold.hpp and detumble.hpp (mission time throughout, the outcome's end_s too).
/// The ledger holds a profile as a Profile<Gas, Outcome> and calls Fly: one virtual call per
/// activity; the questions per phase are calls on the concrete class (a virtual call for each cost
/// the default replay ~190 instructions a correction, 1.9 % of its ~9.9 k, callgrind).
template <class P, class Outcome>
concept PhaseProfile = requires(P& profile, ReplayContext& context, const PhaseEnded& ended, double t) {
  profile.Begin(context, t, t);
  { profile.NextPhase(context) } -> std::same_as<PlannedPhase>;
  profile.OnPhaseEnd(context, ended);
  { profile.End(context) } -> std::same_as<Outcome>;
};

/// What the ledger holds: a profile flown on `context` from mission time start_s (never past
/// end_s) on the simulator and the rests (sim/rests.hpp) of the caller.
template <TankEquationOfState Gas, class Outcome>
class Profile {
 public:
  virtual ~Profile() = default;
  virtual Outcome Fly(Simulator<Gas>& simulator, Rests<Gas>& rests, ReplayContext& context, double start_s,
                      double end_s) = 0;
};

template <TankEquationOfState Gas>
using CorrectionProfile = Profile<Gas, CorrectionOutcome>;
template <TankEquationOfState Gas>
using ActivityProfile = Profile<Gas, ActivityOutcome>;

/// One planned phase on the simulator (and its rests), from the context.
template <TankEquationOfState Gas>
PhaseEnded FlyPlannedPhase(Simulator<Gas>& simulator, Rests<Gas>& rests, ReplayContext& context,
                           const PlannedPhase& planned) {
  switch (planned.kind) {
    case PlannedPhase::Kind::kJet: {
      const JetOutcome jet = FlyJet(simulator, context, planned.phase, planned.begin_s, planned.end_s);
      return {jet.regulated, jet.end_s, false};
    }
    case PlannedPhase::Kind::kJetUntilStopped: {
      simulator.ClearControlEvent();
      const JetOutcome jet = FlyJetUntilStopped(simulator, context, planned.phase, planned.begin_s, planned.end_s);
      return {jet.regulated, jet.end_s, jet.stopped};
    }
    case PlannedPhase::Kind::kCoast: {
      simulator.ClearControlEvent();
      const bool regulated = simulator.RunPhase(context, planned.phase, planned.begin_s, planned.end_s);
      return {regulated, simulator.phase_end_s(), simulator.control_event()};
    }
    case PlannedPhase::Kind::kWallCoast:
      rests.ClosedFormWallCoast(context, planned.begin_s, planned.end_s);
      return {true, planned.end_s, false};
    case PlannedPhase::Kind::kRest:
      rests.Fly(context, planned.begin_s, planned.end_s);
      return {true, planned.end_s, false};
    case PlannedPhase::Kind::kDone:
      break;
  }
  return {true, planned.begin_s, false};
}

/// The driver: flies any profile on `context` from mission time start_s (never past end_s) and
/// returns its outcome.
template <TankEquationOfState Gas, class P>
auto FlyProfile(P& profile, Simulator<Gas>& simulator, Rests<Gas>& rests, ReplayContext& context, double start_s,
                double end_s) {
  profile.Begin(context, start_s, end_s);
  for (PlannedPhase planned = profile.NextPhase(context); planned.kind != PlannedPhase::Kind::kDone;
       planned = profile.NextPhase(context)) {
    profile.OnPhaseEnd(context, FlyPlannedPhase(simulator, rests, context, planned));
  }
  return profile.End(context);
}

/// The base of a profile class `Derived` (CRTP): its Fly is the driver's over Derived's questions.
template <class Derived, TankEquationOfState Gas, class Outcome>
class ProfileOf : public Profile<Gas, Outcome> {
 public:
  Outcome Fly(Simulator<Gas>& simulator, Rests<Gas>& rests, ReplayContext& context, double start_s,
              double end_s) final {
    static_assert(PhaseProfile<Derived, Outcome>, "a profile answers Begin, NextPhase, OnPhaseEnd and End");
    return FlyProfile(static_cast<Derived&>(*this), simulator, rests, context, start_s, end_s);
  }
};

}  // namespace coldgas::sim
