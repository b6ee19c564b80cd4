#pragma once
/// The correction in closed loop (simulation.control = "closed_loop"): the first jet for t_1, the
/// coast until braking from that instant ends the turn on delta psi, then the second jet until the
/// rate about the axis is zero (the plant's turn_stopped witness). The coast and the second jet
/// may run at most to their caps (kCoastCap, kSecondJetCap of the interval): the turn was then not
/// stopped.
///
/// "Braking from that instant" is computed, not assumed: a shadow of the replay (its own plant and
/// simulator, nothing recorded) flies the second jet ahead from a copy of the context, with the
/// same phase code, feed events, caps and tolerances as the jet that then follows from the same
/// state, so the prediction is the outcome to the last bit. While the thrust holds and without a
/// disturbance it is omega^2 / (2 alpha); it anticipates the thrust's decay after the regulator's
/// dropout. With valve ramps (sim/jets.hpp) the jets are commanded: the first for t_1, the coast
/// from its closing ramp's end, the second told to close where its closing ramp stops the turn
/// (the plant's turn_stopped with the ramp, sim/plant.hpp), and the shadow flies the same jet.

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "sim/profiles/profile.hpp"
#include "sim/recorders.hpp"

namespace coldgas::sim {

/// The coast and the second jet end by the control; these fractions of the correction interval
/// cap them (a turn the second jet has not stopped by its cap is not supported).
inline constexpr double kCoastCap = 0.5;
inline constexpr double kSecondJetCap = 0.9;
/// At most this many braking replays locate the braking start (StartCoast, NextTrial, EndTrial; 2 to 4 are measured).
inline constexpr int kBrakingSearchIterations = 60;

template <TankEquationOfState Gas>
class ClosedLoopCorrection final : public ProfileOf<ClosedLoopCorrection<Gas>, Gas, CorrectionOutcome> {
 public:
  /// `shadow_plant`: a plant equal to the simulator's, for the shadow (its own scratch).
  ClosedLoopCorrection(Simulator<Gas>& simulator, std::unique_ptr<Plant<Gas>> shadow_plant,
                       const ReplayContext& initial, double firing_time_s, double target_angle_rad, double interval_s)
      : simulator_(simulator),
        shadow_plant_(std::move(shadow_plant)),
        shadow_(*shadow_plant_, ShadowOptions(simulator.options()), shadow_recorder_),
        firing_s_(firing_time_s),
        target_rad_(target_angle_rad),
        interval_s_(interval_s) {
    shadow_context_ = initial;
    shadow_.Reinit(shadow_context_, 0.0);
  }

  ~ClosedLoopCorrection() override {
    if (searching_) simulator_.HoldSamples(nullptr);  // a replay ended by an error inside the search
  }

  /// From local time 0; its caps are the interval's (the window is not read).
  void Begin(ReplayContext& /*context*/, double /*start_s*/, double /*end_s*/) {
    step_ = Step::kFirstJet;
    outcome_ = CorrectionOutcome{};
  }

  /// The first jet for t_1; the coast's trials (StartCoast); the braking jet.
  PlannedPhase NextPhase(ReplayContext& context) {
    using Kind = PlannedPhase::Kind;
    switch (step_) {
      case Step::kFirstJet:
        return {Kind::kJet, Phase::kFirstJet, 0.0, firing_s_};
      case Step::kCoast:
        return {Kind::kCoast, Phase::kCoast, search_.t_short, NextTrial(context)};
      case Step::kSecondJet:
        simulator_.ForgetDropout();
        return {Kind::kJetUntilStopped, Phase::kSecondJet, braking_start_s_, kSecondJetCap * interval_s_};
      case Step::kDone:
        break;
    }
    return {};
  }

  void OnPhaseEnd(ReplayContext& context, const PhaseEnded& ended) {
    switch (step_) {
      case Step::kFirstJet:
        outcome_.regulated = ended.regulated;
        StartCoast(context, ended.end_s, kCoastCap * interval_s_);
        return;
      case Step::kCoast:
        EndTrial(context);
        return;
      case Step::kSecondJet: {
        outcome_.stopped = ended.stopped;
        outcome_.end_s = ended.end_s;
        // A dropout within kSimultaneousEventTime_s of the turn's stop is simultaneous with the valve
        // closing, as in open loop (the designed end of life: p = p_f as the last jet ends).
        const bool at_the_end =
            outcome_.stopped && outcome_.end_s - simulator_.dropout_local_s() <= kSimultaneousEventTime_s;
        outcome_.regulated = (ended.regulated || at_the_end) && outcome_.regulated;
        step_ = Step::kDone;
        return;
      }
      case Step::kDone:
        return;
    }
  }

  CorrectionOutcome End(ReplayContext& /*context*/) { return outcome_; }

  /// The shadow's work (part of the replay's).
  IntegratorCounters counters() const { return shadow_.counters(); }

 private:
  static SimulatorOptions ShadowOptions(SimulatorOptions options) {
    options.full_output = false;  // the shadow records nothing
    return options;
  }

  /// Where the turn ends if the second jet starts at (t, x) of the coast: that jet flown ahead by
  /// the shadow from a copy of the context.
  struct BrakingPrediction {
    double end_angle_rad = 0.0;  // the angle about the axis from the correction's start (at the cap if not stopped)
    bool stopped = false;        // the rate about the axis crossed zero before the cap
  };
  BrakingPrediction PredictBraking(const ReplayContext& context, double t, const std::vector<double>& x) {
    shadow_context_ = context;
    shadow_context_.x = x;
    shadow_.ClearControlEvent();
    const JetOutcome braking = FlyBrakingJet(shadow_, shadow_context_, t, kSecondJetCap * interval_s_);
    const double end_angle_rad = shadow_plant_->attitude->Motion(shadow_context_, shadow_context_.x.data()).twist_rad;
    return {end_angle_rad, braking.stopped};
  }

  /// The coast until the braking starts, where the angle at which the turn stops if the second jet
  /// starts now (PredictBraking) reaches delta psi: the braking start. The witness, that angle
  /// minus delta psi, costs a replay of the braking, so it is located here rather than by the
  /// integrator's root finder (~30 evaluations a correction): a Newton step on the rate about the
  /// axis (the witness grows at that rate; the braking angle changes only through the disturbance),
  /// then regula falsi (Illinois), each trial a coast (a planned phase) integrated forward from the
  /// last point short of the start. One trial lands it where the witness is linear (one axis, no
  /// disturbance), 2-4 otherwise; it ends within a few ulps of delta psi. Braking at once when
  /// that already ends at or past delta psi, or cannot stop the turn (the best left; the
  /// correction is not supported). StartCoast at the first jet's end, then NextTrial and EndTrial
  /// per trial, until Brake.
  void StartCoast(ReplayContext& context, double t_begin, double t_cap) {
    std::vector<double> y_short = std::move(search_.y_short);  // its storage kept
    search_ = Search{};
    search_.y_short = std::move(y_short);
    search_.tolerance_rad = 4.0 * std::numeric_limits<double>::epsilon() * target_rad_;
    search_.t_cap = t_cap;
    const BrakingPrediction at_once = PredictBraking(context, t_begin, context.x);
    search_.short_rad = at_once.end_angle_rad - target_rad_;  // < 0: braking now stops short
    outcome_.at_once_past_rad = search_.short_rad;
    if (!at_once.stopped || search_.short_rad >= -search_.tolerance_rad) {
      if (!at_once.stopped) outcome_.braking = BrakingStart::kNotStoppedAtOnce;
      else if (search_.short_rad > search_.tolerance_rad) outcome_.braking = BrakingStart::kPastAtOnce;
      Brake(t_begin);
      return;
    }
    search_.t_short = t_begin;
    search_.t_past = t_cap;
    search_.y_short = context.x;
    kept_.clear();
    // output = "full": the samples of the trials kept (short of the start, and the last), in order.
    if (simulator_.options().full_output) simulator_.HoldSamples(&trial_samples_);
    searching_ = true;
    step_ = Step::kCoast;
  }

  /// The next trial's end; the context at the last point short of the start.
  double NextTrial(ReplayContext& context) {
    Search& s = search_;
    // The trial starts where the last one short of the start ended (re-based there: a rejected
    // trial re-based the phase attitude at that point too).
    const AttitudeBlock& attitude = *simulator_.plant().attitude;
    attitude.Rebase(context, s.y_short.data());
    double t_trial;
    if (!s.bracketed) {
      const double rate_rad_per_s = attitude.Motion(context, s.y_short.data()).axis_rate_rad_per_s;
      t_trial = rate_rad_per_s > 0.0 ? std::min(s.t_cap, s.t_short - s.short_rad / rate_rad_per_s) : s.t_cap;
    } else {
      t_trial = s.t_short + (s.t_past - s.t_short) * s.short_rad / (s.short_rad - s.past_rad);
    }
    if (!(t_trial > s.t_short)) t_trial = std::nextafter(s.t_short, s.t_cap);
    context.x = s.y_short;
    trial_samples_.clear();
    s.t_trial = t_trial;
    return t_trial;
  }

  /// The trial coast flown to t_trial: the braking from there predicted; the start found, or the
  /// bracket moved.
  void EndTrial(ReplayContext& context) {
    Search& s = search_;
    const double t_trial = s.t_trial;
    const BrakingPrediction trial = PredictBraking(context, t_trial, context.x);
    const double trial_rad = trial.stopped ? trial.end_angle_rad - target_rad_ : std::numeric_limits<double>::infinity();
    if (std::abs(trial_rad) <= s.tolerance_rad || (t_trial >= s.t_cap && trial_rad < 0.0)) {
      if (std::abs(trial_rad) > s.tolerance_rad) outcome_.braking = BrakingStart::kCoastCap;
      kept_.insert(kept_.end(), trial_samples_.begin(), trial_samples_.end());
      Flush();
      Brake(t_trial);
      return;
    }
    if (trial_rad < 0.0) {
      s.t_short = t_trial, s.short_rad = trial_rad, s.y_short = context.x;
      kept_.insert(kept_.end(), trial_samples_.begin(), trial_samples_.end());
      if (s.kept_side == -1) s.past_rad *= 0.5;
      s.kept_side = -1;
    } else {
      s.t_past = t_trial, s.past_rad = std::isfinite(trial_rad) ? trial_rad : -s.short_rad, s.bracketed = true;
      if (s.kept_side == 1) s.short_rad *= 0.5;
      s.kept_side = 1;
    }
    const bool resolved =
        s.bracketed && s.t_past - s.t_short <= kPhaseEndUlps * std::numeric_limits<double>::epsilon() * s.t_past;
    if (resolved || ++s.iteration >= kBrakingSearchIterations) {
      if (!resolved) outcome_.braking = BrakingStart::kSearchSpent;
      // The start resolved to a few ulps of time (or the iterations spent): brake from the last point short of it.
      context.x = s.y_short;
      Flush();
      Brake(s.t_short);
    }
  }

  /// The samples kept, to the recorder, in order (output = "full").
  void Flush() {
    simulator_.HoldSamples(nullptr);
    searching_ = false;
    for (const Sample& sample : kept_) simulator_.EmitSample(sample);
  }

  /// The braking starts at braking_start_s: the second jet next.
  void Brake(double braking_start_s) {
    braking_start_s_ = braking_start_s;
    outcome_.coast_time_s = braking_start_s - firing_s_;
    step_ = Step::kSecondJet;
  }

  /// The braking start's search (StartCoast): the last point short of it and its bracket.
  struct Search {
    double tolerance_rad = 0.0;
    double t_cap = 0.0;
    double t_short = 0.0, short_rad = 0.0;
    double t_past = 0.0, past_rad = 0.0;
    double t_trial = 0.0;
    bool bracketed = false;
    int kept_side = 0;  // Illinois: the side kept twice in a row has its value halved
    int iteration = 0;
    std::vector<double> y_short;
  };
  enum class Step { kFirstJet, kCoast, kSecondJet, kDone };

  Simulator<Gas>& simulator_;
  std::unique_ptr<Plant<Gas>> shadow_plant_;
  NullRecorder shadow_recorder_;
  Simulator<Gas> shadow_;
  ReplayContext shadow_context_;
  double firing_s_;
  double target_rad_;
  double interval_s_;
  Step step_ = Step::kFirstJet;
  CorrectionOutcome outcome_;
  Search search_;
  double braking_start_s_ = 0.0;
  std::vector<Sample> kept_, trial_samples_;  // output = "full": the search's samples
  bool searching_ = false;                    // the trials' samples held (HoldSamples)
};

}  // namespace coldgas::sim
