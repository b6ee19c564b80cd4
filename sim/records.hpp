#pragma once
/// The records the replay produces, and one description of each that every writer reads.
///
/// Records hold SI (angles in radians). Each record type has a field table (CorrectionFields(),
/// SampleFields(), EventFields(), ClosedFormFields()): the name of the column in the files
/// (docs/results-format.md), its unit there, its storage type and how its value is read from the
/// record, converted to the file's unit (degrees) at that boundary. The HDF5, JSON, CSV and text
/// writers loop over these tables; none lists the fields again.
///
/// Times are global (from the start of life) in time_s and local (from the start of the
/// correction, where they are exact) in local_time_s.

#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include "models/tank.hpp"
#include "sim/profiles/activity.hpp"
#include "sim/state.hpp"

namespace coldgas::sim {

/// The tank at one instant: correction starts and ends, events, the end of life.
struct TankState {
  double pressure_Pa = 0.0;
  double temperature_K = 0.0;
  double gas_mass_kg = 0.0;
  double wall_temperature_K = std::numeric_limits<double>::quiet_NaN();  // tank.heat_transfer = "wall"; NaN without a wall
                                                                         // (the conducting wall: its mean, sum C_i T_i / sum C_i)
  double wall_inner_temperature_K = std::numeric_limits<double>::quiet_NaN();  // the conducting wall's T_0 (NaN otherwise)
  double wall_outer_temperature_K = std::numeric_limits<double>::quiet_NaN();  // the conducting wall's T_N (NaN otherwise)
};

/// One correction: the tank at its start (after the previous re-warming) and at the end of its
/// second jet (point 4 of fig. 2.5, where eq. 2.37-2.39 give it), and what it achieved.
struct CorrectionRecord {
  int index = 0;                     // n, from 1
  double start_time_s = 0.0;         // (n-1) x correction interval
  TankState start;
  TankState end;
  double firing_time_s = 0.0;        // t_1 of each jet, as scheduled
  double coast_time_s = 0.0;         // t_d, as scheduled
  double achieved_angle_rad = 0.0;   // psi at the end of the second jet
  bool regulated = true;             // the regulator held p_0b through both jets
  double end_rate_rad_per_s = 0.0;   // omega left at the end of the second jet (0 for a perfect correction)
  double gas_used_kg = 0.0;          // start minus end gas mass
  // Three axes (issue 10); single axis: 0, |omega|, as below, and supported = regulated.
  double cross_axis_error_rad = 0.0;     // the swing of the correction's rotation: how far the axis tipped
  double end_body_rate_rad_per_s = 0.0;  // |omega| when the second jet ends
  double delta_v_m_per_s = 0.0;          // |net impulse| / satellite.mass_kg; NaN without the mass
  bool supported = true;                 // open loop: = regulated
  double leaked_gas_kg = 0.0;            // the leak's gas since the previous correction's end (its rest and this correction)
  // A timeline's slew ([[maneuver]]; TimelineSlewFields): its entry and the entry's closed form.
  int entry = 0;                         // the [[maneuver]] index, from 0
  double closed_form_gas_kg = 0.0;       // m_s of the entry, eq. 4.50 (models/budget.hpp BudgetLine)
};

/// One integrator step (output = "full"), and the start of every phase.
struct Sample {
  double time_s = 0.0;                  // global
  TankState tank;
  double attitude_angle_rad = 0.0;
  double attitude_rate_rad_per_s = 0.0;
  double thrust_N = 0.0;                // per nozzle, 0 when no jet flows
  Phase phase = Phase::kRest;
  bool three_axis = false;              // quaternion and body rate hold the rigid body's state
  std::array<double, 4> quaternion{1.0, 0.0, 0.0, 0.0};   // scalar first, body to inertial
  std::array<double, 3> body_rate_rad_per_s{0.0, 0.0, 0.0};
  std::array<double, 3> net_force_N{0.0, 0.0, 0.0};       // body frame: 0 for the couples and between jets
  int correction = 0;                   // n: the correction the sample belongs to, its rest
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
  TankState tank;
  double angle_rad = 0.0;
  double rate_rad_per_s = 0.0;
  double thrust_N = 0.0;            // per nozzle, in the mode before / after
  double mass_flow_kg_per_s = 0.0;  // per nozzle, in the mode before / after
};

struct EventRecord {
  EventKind kind = EventKind::kRegulatorDropout;
  int correction = 0;         // n
  Phase phase = Phase::kRest;
  double time_s = 0.0;        // global
  double local_time_s = 0.0;  // from the start of correction n: exact
  EventState before;
  EventState after;
};

/// The closed forms eq. 2.35-2.39 at correction n (models/tank.hpp), beside the replay's row;
/// `defined` is false where m_i - n m_s <= 0 (no gas left in the closed form: NaN in the files).
struct ClosedFormRecord {
  int index = 0;
  bool defined = false;
  TankClosedForm tank;
};

/// The closed-form row of correction n.
ClosedFormRecord ClosedFormRow(int index, double initial_mass_kg, double mass_per_correction_kg,
                               double initial_pressure_Pa, double initial_temperature_K, double k);

/// How a column is stored.
enum class ColumnType : std::int8_t { kReal, kInt8, kInt32, kInt64 };

/// One column of a record: its name and unit in the files, its storage, its value in that unit.
template <typename Record>
struct RecordField {
  const char* name;                   // "achieved_angle_deg"
  const char* unit;                   // "deg"; "1" for counts, flags and codes
  ColumnType type;
  double (*value)(const Record&);     // in `unit`; integers are exact in a double
  const char* codes = nullptr;        // an enumeration's codes: "0 rest, 1 first jet, ..."
  const char* description = nullptr;  // a one-line meaning, where the name is not enough
};

/// A column of several components per row (an N x width dataset): the quaternion, the body rate.
template <typename Record>
struct RecordVectorField {
  const char* name;                            // "quaternion"
  const char* unit;                            // "1", "rad/s"
  int width;                                   // components per row
  void (*values)(const Record&, double* out);  // `width` values, in `unit`
  const char* description;
};

/// The columns of /corrections/; with `leak` (tank.leak_rate_scc_per_s > 0) also leaked_gas_kg
/// (the files of a replay without a leak are as they were before the leak existed); with
/// `conducting_wall` (tank.wall_model = "conduction") then the wall's inner and outer surfaces at
/// the start and end, the last.
std::span<const RecordField<CorrectionRecord>> CorrectionFields(bool leak = false, bool conducting_wall = false);
std::span<const RecordField<ClosedFormRecord>> ClosedFormFields();
/// The columns of /timeseries/; with `conducting_wall` also wall_inner_temperature_K and
/// wall_outer_temperature_K, the last.
std::span<const RecordField<Sample>> SampleFields(bool conducting_wall = false);
std::span<const RecordField<EventRecord>> EventFields();
/// The samples' vector columns, written only in three axes (Sample::three_axis).
std::span<const RecordVectorField<Sample>> SampleVectorFields();
/// A timeline's holds: the columns of /hold/, one row per day of a hold (sim/profiles/activity.hpp);
/// with `leak` also leaked_gas_kg, the last (as CorrectionFields).
std::span<const RecordField<HoldDayRow>> HoldDayFields(bool leak = false);
/// A timeline's detumbles: the columns of /detumble/, one row per detumble; with `leak` also
/// leaked_gas_kg, the last.
std::span<const RecordField<ActivityOutcome>> DetumbleFields(bool leak = false);
/// /corrections/'s columns of a timeline's slews (written only with a [[maneuver]] timeline).
std::span<const RecordField<CorrectionRecord>> TimelineSlewFields();
/// /hold_trace/: the traced day's hold events (simulation.hold_trace_day).
std::span<const RecordField<HoldTraceRow>> HoldTraceFields();

}  // namespace coldgas::sim
