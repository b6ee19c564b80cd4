#pragma once
/// The valve block (issue 22, models/valve.hpp): the jets' flow area as a fraction a(t) of the
/// open area, ramping linearly from shut to open over t_o after the open command and back over
/// t_c after the close command (from the area reached, if the command was shorter than t_o). No
/// integrated state: a(t) is a function of time within the ramp the context holds
/// (ReplayContext::valve), and the plant scales the jet's choked mass flow and thrust by it. Each
/// ramp is a phase of its own (sim/jets.hpp), so every phase's right-hand side is smooth in t: a
/// jet is its opening ramp, then open, then its closing ramp, which runs past the commanded end.
/// With t_o = t_c = 0 a jet is one phase, open throughout (the report), and nothing here is read.

#include "models/valve.hpp"

namespace coldgas::sim {

/// Where a jet's valve is: open (a = 1), or on one of its ramps since `start_s` (local time).
struct ValveState {
  enum class Ramp : signed char { kOpen, kOpening, kClosing };
  Ramp ramp = Ramp::kOpen;
  double start_s = 0.0;          // the ramp's start
  double start_fraction = 1.0;   // closing: the fraction it closes from, a_c
  /// thrusters.min_on_time_s still running on a jet told to close by a witness (sim/jets.hpp
  /// FlyJetUntilStopped): the driver does not accept the close command yet, so the stop witness
  /// (closed loop's turn_stopped, a detumble's momentum floors) is not watched.
  bool held = false;
};

struct ValveBlock {
  ValveTiming timing;
  double min_on_time_s = 0.0;  // thrusters.min_on_time_s: the shortest command the driver accepts

  bool instantaneous() const { return timing.instantaneous(); }

  /// a(t) on the ramp `state` is on (clamped to [0, 1]: a trial stage a few ulps past the ramp's end).
  /// Inlined always: a ramp's right-hand side calls it at every stage (out of line, GCC's choice
  /// as the callers grow, it was ~14 of a ramp right-hand side's ~115 instructions).
  [[gnu::always_inline]] double Fraction(const ValveState& state, double t) const {
    switch (state.ramp) {
      case ValveState::Ramp::kOpen: return 1.0;
      case ValveState::Ramp::kOpening: {
        const double a = (t - state.start_s) / timing.opening_time_s;
        return a < 0.0 ? 0.0 : a > 1.0 ? 1.0 : a;
      }
      case ValveState::Ramp::kClosing: {
        const double a = state.start_fraction - (t - state.start_s) / timing.closing_time_s;
        return a < 0.0 ? 0.0 : a > 1.0 ? 1.0 : a;
      }
    }
    return 1.0;
  }
};

}  // namespace coldgas::sim
