#pragma once
/// The ledger: what the replay reports, row by row, as it goes. The replay pushes rows into a
/// MissionRecorder and keeps nothing itself, so memory does not grow with the number of
/// corrections; a sink that writes a file (tools/result_file.*) appends them in chunks.
/// Times are global (from the start of life) in time_s and local (from the start of the
/// correction, where they are exact) in local_time_s. SI units, angles in degrees.

#include "sim/state.hpp"

namespace coldgas::sim {

/// One correction: the tank at its start (after the previous re-warming) and at the end of its
/// second jet (point 4 of fig. 2.5, where eq. 2.37-2.39 give it), and what it achieved.
struct CorrectionRecord {
  int index = 0;                    // n, from 1
  double start_time_s = 0.0;        // (n-1) x correction interval
  double start_pressure_Pa = 0.0;
  double start_temperature_K = 0.0;
  double start_gas_mass_kg = 0.0;
  double end_pressure_Pa = 0.0;
  double end_temperature_K = 0.0;
  double end_gas_mass_kg = 0.0;
  double firing_time_s = 0.0;       // t_1 of each jet, as scheduled
  double coast_time_s = 0.0;        // t_d, as scheduled
  double achieved_angle_deg = 0.0;  // psi at the end of the second jet
  bool regulated = true;            // the regulator held p_0b through both jets
  // Additions to results-format.md:
  double end_rate_deg_per_s = 0.0;  // omega left at the end of the second jet (0 for a perfect correction)
  double gas_used_kg = 0.0;         // start minus end gas mass
};

/// One integrator step (output = "full"), and the start of every phase.
struct Sample {
  double time_s = 0.0;                    // global
  double tank_pressure_Pa = 0.0;
  double tank_temperature_K = 0.0;
  double tank_gas_mass_kg = 0.0;
  double attitude_angle_deg = 0.0;
  double attitude_rate_deg_per_s = 0.0;
  double thrust_N = 0.0;                  // per nozzle, 0 when no jet flows
  Phase phase = Phase::kRest;
  int correction = 0;                     // n: the correction the sample belongs to, its rest
                                          // included (the rest's last sample and the next
                                          // correction's first share a time; the angle resets between)
};

enum class EventKind : int {
  kRegulatorDropout = 0,  // the tank pressure fell to p_f: the regulator can no longer hold p_0b
  kTankExhausted = 1,     // the gas is gone (mass floor) or can no longer make thrust
};

inline const char* EventName(EventKind kind) {
  return kind == EventKind::kRegulatorDropout ? "regulator_dropout" : "tank_exhausted";
}

/// The tank and attitude at an event, as the outside world reads them.
struct EventState {
  double pressure_Pa = 0.0;
  double temperature_K = 0.0;
  double gas_mass_kg = 0.0;
  double angle_deg = 0.0;
  double rate_deg_per_s = 0.0;
  double thrust_N = 0.0;       // per nozzle, in the mode before / after
  double mass_flow_kg_per_s = 0.0;  // per nozzle, in the mode before / after
};

struct EventRecord {
  EventKind kind = EventKind::kRegulatorDropout;
  int correction = 0;        // n
  Phase phase = Phase::kRest;
  double time_s = 0.0;       // global
  double local_time_s = 0.0; // from the start of correction n: exact
  EventState before;
  EventState after;
};

/// The sink the replay streams into. Every method may throw (a full disk); the replay lets it through.
class MissionRecorder {
 public:
  virtual ~MissionRecorder() = default;
  virtual void OnCorrection(const CorrectionRecord& row) = 0;
  virtual void OnEvent(const EventRecord& /*event*/) {}
  /// Called only when the scenario asks for output = "full".
  virtual void OnSample(const Sample& /*sample*/) {}
};

/// Discards everything (benchmarks, and callers that only want the MissionResult).
class NullRecorder final : public MissionRecorder {
 public:
  void OnCorrection(const CorrectionRecord&) override {}
};

}  // namespace coldgas::sim
