// The field tables of the replay's records: the one place their names and units are listed.
#include "sim/records.hpp"

#include <algorithm>
#include <limits>
#include <numbers>
#include <vector>

namespace coldgas::sim {

namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kPhaseCodes = "0 rest, 1 first jet, 2 coast, 3 second jet";

using C = CorrectionRecord;
constexpr RecordField<C> kCorrectionFields[] = {
    {"index", "1", ColumnType::kInt64, [](const C& r) { return double(r.index); }},
    {"start_time_s", "s", ColumnType::kReal, [](const C& r) { return r.start_time_s; }},
    {"start_pressure_Pa", "Pa", ColumnType::kReal, [](const C& r) { return r.start.pressure_Pa; }},
    {"start_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.start.temperature_K; }},
    {"start_gas_mass_kg", "kg", ColumnType::kReal, [](const C& r) { return r.start.gas_mass_kg; }},
    {"end_pressure_Pa", "Pa", ColumnType::kReal, [](const C& r) { return r.end.pressure_Pa; }},
    {"end_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.end.temperature_K; }},
    {"end_gas_mass_kg", "kg", ColumnType::kReal, [](const C& r) { return r.end.gas_mass_kg; }},
    {"firing_time_s", "s", ColumnType::kReal, [](const C& r) { return r.firing_time_s; }},
    {"coast_time_s", "s", ColumnType::kReal, [](const C& r) { return r.coast_time_s; }},
    {"achieved_angle_deg", "deg", ColumnType::kReal, [](const C& r) { return r.achieved_angle_rad * kDegreesPerRadian; }},
    {"regulated", "1", ColumnType::kInt8, [](const C& r) { return r.regulated ? 1.0 : 0.0; }, nullptr,
     "1 while the regulator held p_0b through both jets"},
    {"end_rate_deg_per_s", "deg/s", ColumnType::kReal, [](const C& r) { return r.end_rate_rad_per_s * kDegreesPerRadian; }},
    {"gas_used_kg", "kg", ColumnType::kReal, [](const C& r) { return r.gas_used_kg; }},
    {"cross_axis_error_deg", "deg", ColumnType::kReal, [](const C& r) { return r.cross_axis_error_rad * kDegreesPerRadian; },
     nullptr, "the swing of the correction's rotation q_start^-1 q_end: how far the correction axis tipped (0 in single_axis)"},
    {"end_body_rate_deg_per_s", "deg/s", ColumnType::kReal,
     [](const C& r) { return r.end_body_rate_rad_per_s * kDegreesPerRadian; }, nullptr,
     "|omega| when the correction ends"},
    {"delta_v_m_per_s", "m/s", ColumnType::kReal, [](const C& r) { return r.delta_v_m_per_s; }, nullptr,
     "|net impulse| / satellite.mass_kg; NaN without satellite.mass_kg"},
    {"supported", "1", ColumnType::kInt8, [](const C& r) { return r.supported ? 1.0 : 0.0; }, nullptr,
     "open loop: 1 while the regulator held p_0b through both jets"},
    {"start_wall_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.start.wall_temperature_K; }, nullptr,
     "the tank wall at the start (tank.heat_transfer = \"wall\"; NaN without a wall)"},
    {"end_wall_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.end.wall_temperature_K; }, nullptr,
     "the tank wall at the end of the second jet (NaN without a wall)"},
    // Written only with a leak (CorrectionFields(true)): keep it last.
    {"leaked_gas_kg", "kg", ColumnType::kReal, [](const C& r) { return r.leaked_gas_kg; }, nullptr,
     "the gas the leak took since the previous correction's end (tank.leak_rate_scc_per_s > 0 only)"},
};

// The conducting wall's surfaces (tank.wall_model = "conduction"; CorrectionFields(.., true)): after
// every other column, the leak's included.
constexpr RecordField<C> kConductingWallCorrectionFields[] = {
    {"start_wall_inner_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.start.wall_inner_temperature_K; },
     nullptr, "the conducting wall's inner surface T_0 at the start (tank.wall_model = \"conduction\" only)"},
    {"end_wall_inner_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.end.wall_inner_temperature_K; },
     nullptr, "the conducting wall's inner surface T_0 at the end of the second jet"},
    {"start_wall_outer_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.start.wall_outer_temperature_K; },
     nullptr, "the conducting wall's outer surface T_N at the start"},
    {"end_wall_outer_temperature_K", "K", ColumnType::kReal, [](const C& r) { return r.end.wall_outer_temperature_K; },
     nullptr, "the conducting wall's outer surface T_N at the end of the second jet"},
};

using F = ClosedFormRecord;
constexpr RecordField<F> kClosedFormFields[] = {
    {"index", "1", ColumnType::kInt64, [](const F& r) { return double(r.index); }},
    {"start_pressure_Pa", "Pa", ColumnType::kReal, [](const F& r) { return r.defined ? r.tank.start_pressure_Pa : kNaN; }},
    {"start_gas_mass_kg", "kg", ColumnType::kReal, [](const F& r) { return r.defined ? r.tank.start_gas_mass_kg : kNaN; }},
    {"end_pressure_Pa", "Pa", ColumnType::kReal, [](const F& r) { return r.defined ? r.tank.end_pressure_Pa : kNaN; }},
    {"end_temperature_K", "K", ColumnType::kReal, [](const F& r) { return r.defined ? r.tank.end_temperature_K : kNaN; }},
    {"end_gas_mass_kg", "kg", ColumnType::kReal, [](const F& r) { return r.defined ? r.tank.end_gas_mass_kg : kNaN; }},
};

using S = Sample;
constexpr RecordField<S> kSampleFields[] = {
    {"time_s", "s", ColumnType::kReal, [](const S& r) { return r.time_s; }},
    {"tank_pressure_Pa", "Pa", ColumnType::kReal, [](const S& r) { return r.tank.pressure_Pa; }},
    {"tank_temperature_K", "K", ColumnType::kReal, [](const S& r) { return r.tank.temperature_K; }},
    {"tank_gas_mass_kg", "kg", ColumnType::kReal, [](const S& r) { return r.tank.gas_mass_kg; }},
    {"attitude_angle_deg", "deg", ColumnType::kReal, [](const S& r) { return r.attitude_angle_rad * kDegreesPerRadian; }},
    {"attitude_rate_deg_per_s", "deg/s", ColumnType::kReal,
     [](const S& r) { return r.attitude_rate_rad_per_s * kDegreesPerRadian; }},
    {"thrust_N", "N", ColumnType::kReal, [](const S& r) { return r.thrust_N; }},
    {"phase", "1", ColumnType::kInt8, [](const S& r) { return double(static_cast<int>(r.phase)); }, kPhaseCodes},
    {"correction", "1", ColumnType::kInt32, [](const S& r) { return double(r.correction); }},
    {"wall_temperature_K", "K", ColumnType::kReal, [](const S& r) { return r.tank.wall_temperature_K; }, nullptr,
     "the tank wall (tank.heat_transfer = \"wall\"; NaN without a wall)"},
};

constexpr RecordField<S> kConductingWallSampleFields[] = {
    {"wall_inner_temperature_K", "K", ColumnType::kReal, [](const S& r) { return r.tank.wall_inner_temperature_K; },
     nullptr, "the conducting wall's inner surface T_0 (tank.wall_model = \"conduction\" only)"},
    {"wall_outer_temperature_K", "K", ColumnType::kReal, [](const S& r) { return r.tank.wall_outer_temperature_K; },
     nullptr, "the conducting wall's outer surface T_N (tank.wall_model = \"conduction\" only)"},
};

/// A table followed by another, as one list (built once).
template <typename Record, std::size_t M>
std::vector<RecordField<Record>> Joined(std::span<const RecordField<Record>> first, const RecordField<Record> (&more)[M]) {
  std::vector<RecordField<Record>> all(first.begin(), first.end());
  all.insert(all.end(), std::begin(more), std::end(more));
  return all;
}

constexpr RecordVectorField<S> kSampleVectorFields[] = {
    {"quaternion", "1", 4, [](const S& r, double* out) { std::copy(r.quaternion.begin(), r.quaternion.end(), out); },
     "q = (w, x, y, z), scalar first, body to inertial (three_axis)"},
    {"body_rate_rad_per_s", "rad/s", 3,
     [](const S& r, double* out) { std::copy(r.body_rate_rad_per_s.begin(), r.body_rate_rad_per_s.end(), out); },
     "omega in the body frame (three_axis)"},
    {"net_force_N", "N", 3, [](const S& r, double* out) { std::copy(r.net_force_N.begin(), r.net_force_N.end(), out); },
     "the net force of the nozzles firing, body frame (three_axis; 0 for the couples and between jets)"},
};

using E = EventRecord;
#define COLDGAS_EVENT_STATE(side)                                                                                      \
  {#side "_pressure_Pa", "Pa", ColumnType::kReal, [](const E& r) { return r.side.tank.pressure_Pa; }},                \
      {#side "_temperature_K", "K", ColumnType::kReal, [](const E& r) { return r.side.tank.temperature_K; }},         \
      {#side "_gas_mass_kg", "kg", ColumnType::kReal, [](const E& r) { return r.side.tank.gas_mass_kg; }},            \
      {#side "_angle_deg", "deg", ColumnType::kReal, [](const E& r) { return r.side.angle_rad * kDegreesPerRadian; }}, \
      {#side "_rate_deg_per_s", "deg/s", ColumnType::kReal,                                                            \
       [](const E& r) { return r.side.rate_rad_per_s * kDegreesPerRadian; }},                                          \
      {#side "_thrust_N", "N", ColumnType::kReal, [](const E& r) { return r.side.thrust_N; }},                         \
      {#side "_mass_flow_kg_per_s", "kg/s", ColumnType::kReal, [](const E& r) { return r.side.mass_flow_kg_per_s; }}
constexpr RecordField<E> kEventFields[] = {
    {"kind", "1", ColumnType::kInt8, [](const E& r) { return double(static_cast<int>(r.kind)); },
     "0 regulator_dropout, 1 tank_exhausted"},
    {"correction", "1", ColumnType::kInt64, [](const E& r) { return double(r.correction); }},
    {"phase", "1", ColumnType::kInt8, [](const E& r) { return double(static_cast<int>(r.phase)); }, kPhaseCodes},
    {"time_s", "s", ColumnType::kReal, [](const E& r) { return r.time_s; }},
    {"local_time_s", "s", ColumnType::kReal, [](const E& r) { return r.local_time_s; }},
    COLDGAS_EVENT_STATE(before),
    COLDGAS_EVENT_STATE(after),
};
#undef COLDGAS_EVENT_STATE

using H = HoldDayRow;
constexpr RecordField<H> kHoldDayFields[] = {
    {"entry", "1", ColumnType::kInt32, [](const H& r) { return double(r.entry); }, nullptr,
     "the hold's [[maneuver]] index in the file, from 0"},
    {"start_time_s", "s", ColumnType::kReal, [](const H& r) { return r.start_s; }, nullptr, "the day's start, mission time"},
    {"duration_s", "s", ColumnType::kReal, [](const H& r) { return r.duration_s; }, nullptr,
     "86400 s, or less where the window ends or a slew or detumble pauses it"},
    {"pulses", "1", ColumnType::kInt64, [](const H& r) { return double(r.pulses); }, nullptr, "pulses in the day, all axes"},
    {"gas_kg", "kg", ColumnType::kReal, [](const H& r) { return r.gas_kg; }, nullptr, "the day's gas (the jets')"},
    {"max_abs_angle_x_deg", "deg", ColumnType::kReal, [](const H& r) { return r.max_abs_angle_rad[0] * kDegreesPerRadian; }},
    {"max_abs_angle_y_deg", "deg", ColumnType::kReal, [](const H& r) { return r.max_abs_angle_rad[1] * kDegreesPerRadian; }},
    {"max_abs_angle_z_deg", "deg", ColumnType::kReal, [](const H& r) { return r.max_abs_angle_rad[2] * kDegreesPerRadian; }},
    {"duty", "1", ColumnType::kReal, [](const H& r) { return r.duty; }, nullptr,
     "jet on-time over the day's duration, the axes summed"},
    {"closed_form_gas_kg", "kg", ColumnType::kReal, [](const H& r) { return r.closed_form_gas_kg; }, nullptr,
     "the hold's budget over the row's day (models/budget.hpp HoldGas, the design the replay flies)"},
    // Written only with a leak (HoldDayFields(true)): keep it last.
    {"leaked_gas_kg", "kg", ColumnType::kReal, [](const H& r) { return r.leaked_gas_kg; }, nullptr,
     "the gas the leak took over the row's day, the piece's first day also since the previous row's end "
     "(tank.leak_rate_scc_per_s > 0 only)"},
};

constexpr RecordField<C> kTimelineSlewFields[] = {
    {"entry", "1", ColumnType::kInt32, [](const C& r) { return double(r.entry); }, nullptr,
     "the slew's [[maneuver]] index in the file, from 0"},
    {"closed_form_gas_kg", "kg", ColumnType::kReal, [](const C& r) { return r.closed_form_gas_kg; }, nullptr,
     "the entry's gas per slew, m_s = N_b mdot t_1 (eq. 4.50)"},
};

using T = HoldTraceRow;
constexpr RecordField<T> kHoldTraceFields[] = {
    {"entry", "1", ColumnType::kInt32, [](const T& r) { return double(r.entry); }, nullptr,
     "the hold's [[maneuver]] index in the file, from 0"},
    {"time_s", "s", ColumnType::kReal, [](const T& r) { return r.time_s; }, nullptr, "mission time"},
    {"event", "1", ColumnType::kInt8, [](const T& r) { return double(static_cast<int>(r.event)); },
     "0 piece_start, 1 pulse_commanded, 2 valve_shut, 3 piece_end"},
    {"command_x", "1", ColumnType::kInt8, [](const T& r) { return double(r.command[0]); }, nullptr,
     "the pulse's torque sign about x at a command (-1, 0, +1)"},
    {"command_y", "1", ColumnType::kInt8, [](const T& r) { return double(r.command[1]); }},
    {"command_z", "1", ColumnType::kInt8, [](const T& r) { return double(r.command[2]); }},
    {"angle_x_deg", "deg", ColumnType::kReal, [](const T& r) { return r.angle_rad[0] * kDegreesPerRadian; }, nullptr,
     "the pointing error theta about x (one axis: about the correction axis)"},
    {"angle_y_deg", "deg", ColumnType::kReal, [](const T& r) { return r.angle_rad[1] * kDegreesPerRadian; }},
    {"angle_z_deg", "deg", ColumnType::kReal, [](const T& r) { return r.angle_rad[2] * kDegreesPerRadian; }},
    {"rate_x_deg_per_s", "deg/s", ColumnType::kReal, [](const T& r) { return r.rate_rad_per_s[0] * kDegreesPerRadian; },
     nullptr, "the body rate omega about x"},
    {"rate_y_deg_per_s", "deg/s", ColumnType::kReal, [](const T& r) { return r.rate_rad_per_s[1] * kDegreesPerRadian; }},
    {"rate_z_deg_per_s", "deg/s", ColumnType::kReal, [](const T& r) { return r.rate_rad_per_s[2] * kDegreesPerRadian; }},
    {"deadband_deg", "deg", ColumnType::kReal, [](const T& r) { return r.deadband_rad * kDegreesPerRadian; }, nullptr,
     "the entry's deadband_deg (the switching lines theta = +-theta_d)"},
    {"rate_limit_deg_per_s", "deg/s", ColumnType::kReal,
     [](const T& r) { return r.rate_limit_rad_per_s * kDegreesPerRadian; }, nullptr,
     "the entry's rate_limit_deg_per_s (the lines omega = +-omega_l)"},
};

using A = ActivityOutcome;
constexpr RecordField<A> kDetumbleFields[] = {
    {"entry", "1", ColumnType::kInt32, [](const A& r) { return double(r.entry); }, nullptr,
     "the detumble's [[maneuver]] index in the file, from 0"},
    {"start_time_s", "s", ColumnType::kReal, [](const A& r) { return r.start_s; }, nullptr, "mission time"},
    {"time_to_threshold_s", "s", ColumnType::kReal, [](const A& r) { return r.time_to_threshold_s; }, nullptr,
     "from the start until every axis is below rate_threshold_deg_per_s"},
    {"gas_kg", "kg", ColumnType::kReal, [](const A& r) { return r.gas_kg; }},
    {"pulses", "1", ColumnType::kInt64, [](const A& r) { return double(r.pulses); }},
    {"initial_rate_x_deg_per_s", "deg/s", ColumnType::kReal,
     [](const A& r) { return r.initial_rate_rad_per_s[0] * kDegreesPerRadian; }},
    {"initial_rate_y_deg_per_s", "deg/s", ColumnType::kReal,
     [](const A& r) { return r.initial_rate_rad_per_s[1] * kDegreesPerRadian; }},
    {"initial_rate_z_deg_per_s", "deg/s", ColumnType::kReal,
     [](const A& r) { return r.initial_rate_rad_per_s[2] * kDegreesPerRadian; }},
    {"final_rate_x_deg_per_s", "deg/s", ColumnType::kReal,
     [](const A& r) { return r.final_rate_rad_per_s[0] * kDegreesPerRadian; }},
    {"final_rate_y_deg_per_s", "deg/s", ColumnType::kReal,
     [](const A& r) { return r.final_rate_rad_per_s[1] * kDegreesPerRadian; }},
    {"final_rate_z_deg_per_s", "deg/s", ColumnType::kReal,
     [](const A& r) { return r.final_rate_rad_per_s[2] * kDegreesPerRadian; }},
    {"final_momentum_Nms", "N m s", ColumnType::kReal, [](const A& r) { return r.final_momentum_Nms; }, nullptr,
     "|H| = |I omega| at the end"},
    {"completed", "1", ColumnType::kInt8, [](const A& r) { return r.completed ? 1.0 : 0.0; }, nullptr,
     "1: the threshold reached; 0: the tank could not finish it"},
    {"closed_form_gas_kg", "kg", ColumnType::kReal, [](const A& r) { return r.closed_form_gas_kg; }, nullptr,
     "sum_i (|H_i| - I_ii omega_th)^+ / (R_a c), the budget line (models/budget.hpp DetumbleGas)"},
    // Written only with a leak (DetumbleFields(true)): keep it last.
    {"leaked_gas_kg", "kg", ColumnType::kReal, [](const A& r) { return r.leaked_gas_kg; }, nullptr,
     "the gas the leak took since the previous row's end: the gap before it and the detumble "
     "(tank.leak_rate_scc_per_s > 0 only)"},
};

}  // namespace

ClosedFormRecord ClosedFormRow(int index, double initial_mass_kg, double mass_per_correction_kg,
                               double initial_pressure_Pa, double initial_temperature_K, double k) {
  ClosedFormRecord row;
  row.index = index;
  row.defined = initial_mass_kg - index * mass_per_correction_kg > 0.0;
  if (row.defined) {
    row.tank = TankAfterCorrections(index, initial_mass_kg, mass_per_correction_kg, initial_pressure_Pa,
                                    initial_temperature_K, k);
  }
  return row;
}

std::span<const RecordField<CorrectionRecord>> CorrectionFields(bool leak, bool conducting_wall) {
  const std::span<const RecordField<CorrectionRecord>> all = kCorrectionFields;
  if (!conducting_wall) return leak ? all : all.first(all.size() - 1);
  static const std::vector<RecordField<C>> with_leak = Joined<C>(all, kConductingWallCorrectionFields);
  static const std::vector<RecordField<C>> without_leak =
      Joined<C>(all.first(all.size() - 1), kConductingWallCorrectionFields);
  return leak ? with_leak : without_leak;
}
std::span<const RecordField<ClosedFormRecord>> ClosedFormFields() { return kClosedFormFields; }
std::span<const RecordField<Sample>> SampleFields(bool conducting_wall) {
  if (!conducting_wall) return kSampleFields;
  static const std::vector<RecordField<S>> conducting = Joined<S>(kSampleFields, kConductingWallSampleFields);
  return conducting;
}
std::span<const RecordField<EventRecord>> EventFields() { return kEventFields; }
std::span<const RecordVectorField<Sample>> SampleVectorFields() { return kSampleVectorFields; }
std::span<const RecordField<HoldDayRow>> HoldDayFields(bool leak) {
  const std::span<const RecordField<HoldDayRow>> all = kHoldDayFields;
  return leak ? all : all.first(all.size() - 1);
}
std::span<const RecordField<ActivityOutcome>> DetumbleFields(bool leak) {
  const std::span<const RecordField<ActivityOutcome>> all = kDetumbleFields;
  return leak ? all : all.first(all.size() - 1);
}
std::span<const RecordField<CorrectionRecord>> TimelineSlewFields() { return kTimelineSlewFields; }
std::span<const RecordField<HoldTraceRow>> HoldTraceFields() { return kHoldTraceFields; }

}  // namespace coldgas::sim
