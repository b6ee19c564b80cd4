#pragma once
/// What an activity of a timeline ([[maneuver]], issue 21) other than a slew did over its window:
/// an attitude hold in a deadband (sim/profiles/hold.hpp) or a detumble (sim/profiles/detumble.hpp).
/// The timeline's ledger (sim/mission.cpp) flies each window on the mission's context and writes
/// these into the /hold/ and /detumble/ records and the simulate JSON's `budget`; a slew is the
/// report's correction (sim/profiles/profile.hpp) and keeps its /corrections/ row.

#include <array>
#include <vector>

#include "models/parameters.hpp"

namespace coldgas::sim {

/// One day of a hold (the /hold/ row): from its start_s (mission time) for one day or to the
/// window's end.
struct HoldDayRow {
  int entry = 0;                            // the [[maneuver]] index, from 0
  double start_s = 0.0;                     // mission time of the day's start
  double duration_s = 0.0;                  // 86400 s, or less at the window's end
  long pulses = 0;                          // pulses commanded in the day (all axes)
  double gas_kg = 0.0;                      // the day's gas (the tank's mass lost to the jets)
  std::array<double, 3> max_abs_angle_rad{};  // max |theta_i| per body axis over the day
  double duty = 0.0;                        // jet on-time over the day's duration (all axes summed)
  double closed_form_gas_kg = 0.0;          // the hold's budget over [start_s, start_s + duration_s]
                                            // (models/budget.hpp HoldGas; the ledger's)
  double leaked_gas_kg = 0.0;               // the leak over the day (tank.leak_rate_scc_per_s; the piece's first
                                            // day also since the previous row's end, the ledger's)
};

/// One event of the traced day's hold (simulation.hold_trace_day; the /hold_trace/ row): every
/// body axis's pointing error and rate at a piece's start and end and at each pulse's command and
/// valve shut. Between two rows the axes coast (or a pulse fires); tools/plot_timeline.py draws
/// them in the phase plane.
struct HoldTraceRow {
  enum class Event { kPieceStart = 0, kPulseCommanded = 1, kValveShut = 2, kPieceEnd = 3 };
  int entry = 0;
  double time_s = 0.0;  // mission time
  Event event = Event::kPieceStart;
  std::array<int, 3> command{};                 // each axis's pulse sign at a command (0: none)
  std::array<double, 3> angle_rad{};            // theta_i (one axis: x only)
  std::array<double, 3> rate_rad_per_s{};       // omega_i
  double deadband_rad = 0.0;                    // the entry's theta_d
  double rate_limit_rad_per_s = 0.0;            // and omega_l
};

/// What one non-slew activity did over one window (a hold's window is split by the slews that
/// pause it: one outcome per piece, summed per entry by the ledger).
struct ActivityOutcome {
  ManeuverKind kind = ManeuverKind::kHold;
  int entry = 0;
  double start_s = 0.0;  // mission time
  double end_s = 0.0;    // mission time: the window's end (a detumble: the threshold reached)
  double gas_kg = 0.0;   // the replay's gas over the window (jets only; the leak is the ledger's)
  long pulses = 0;
  std::array<double, 3> max_abs_angle_rad{};  // worst pointing error per body axis
  // hold: the worst after acquisition, per body axis: from the first segment end (coast or pulse)
  // with |theta_i| <= theta_d on (the piece's start counts if inside; the segment that enters is not)
  std::array<double, 3> max_abs_angle_acquired_rad{};
  double time_outside_deadband_s = 0.0;       // hold: time with some |theta_i| > theta_d
  std::vector<HoldDayRow> days;               // hold: one row per day of the window
  std::vector<HoldTraceRow> trace;            // hold: the events inside simulation.hold_trace_day
  double closed_form_gas_kg = 0.0;            // detumble: its budget line (models/budget.hpp DetumbleGas)
  // detumble
  double time_to_threshold_s = 0.0;
  std::array<double, 3> initial_rate_rad_per_s{};
  std::array<double, 3> final_rate_rad_per_s{};
  double final_momentum_Nms = 0.0;  // |H| = |I omega| at the end
  double leaked_gas_kg = 0.0;       // the leak over it (and since the previous row's end: the ledger's)
  bool completed = true;            // false: the tank could not finish it (then the mission ends)
  bool regulated = true;            // every jet regulated (p_0b held); false: the first jet that was not
                                    // (the tank at the design's residual, p = p_f) ended the activity
};

}  // namespace coldgas::sim
