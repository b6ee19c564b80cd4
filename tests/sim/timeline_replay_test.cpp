// The timeline's replay ([[maneuver]], issue 21; sim/mission.cpp FlyTimeline): one slew entry of
// N_c slews of the mission's angle at the default interval is the report's mission, every
// /corrections/ column of every row bit for bit (the default scenario and the ten report cases,
// and the default with each of today's replay switches); several slew entries of different
// angles, axes and firing times each reach their angle, and spend their budget's gas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "models/budget.hpp"
#include "models/leak.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace timeline_replay_test {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The scenario's text with mission.corrections and mission.correction_angle_deg taken out and
/// one [[maneuver]] slew of that count and angle (the file's own text of both numbers) appended.
std::string AsOneSlewTimeline(const std::string& text) {
  const std::regex corrections(R"(\ncorrections\s*=\s*([0-9]+)[^\n]*)");
  const std::regex angle(R"(\ncorrection_angle_deg\s*=\s*([0-9.eE+-]+)[^\n]*)");
  std::smatch count_match, angle_match;
  EXPECT_TRUE(std::regex_search(text, count_match, corrections));
  EXPECT_TRUE(std::regex_search(text, angle_match, angle));
  std::string out = std::regex_replace(text, corrections, "");
  out = std::regex_replace(out, angle, "");
  return out + fmt::format("\n[[maneuver]]\nkind = \"slew\"\nangle_deg = {}\ncount = {}\n", angle_match[1].str(),
                           count_match[1].str());
}

struct Flown {
  Scenario scenario;
  SizingResult design;
  MemoryRecorder recorder;
  MissionResult result;
};

Flown FlyReport(const std::string& path, const std::vector<std::string>& overrides) {
  Flown f;
  f.scenario = LoadScenario(path, overrides);
  f.design = SizeDesign(f.scenario);
  f.result = ReplayMission(f.scenario, f.scenario.simulation, f.design, f.recorder);
  return f;
}

/// A timeline flown as `coldgas simulate` flies it: sized for its budget (SizeTimeline).
Flown FlyTimelineText(const std::string& text, const std::vector<std::string>& overrides) {
  Flown f;
  f.scenario = ParseScenario(text, "timeline.toml", overrides);
  const TimelineSizing sized = SizeTimeline(f.scenario, f.scenario.simulation.inertia_tensor_kgm2);
  f.design = sized.design;
  ReplayOptions options;
  options.timeline_budget = &sized.budget;
  f.result = ReplayMission(f.scenario, f.scenario.simulation, f.design, f.recorder, options);
  return f;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

/// Every /corrections/ column of every row (CorrectionFields, the values the files store), every
/// event's, and the samples' (output = "full"), to the bit.
void ExpectSameReplay(const Flown& report, const Flown& timeline, const std::string& what) {
  ASSERT_EQ(report.recorder.rows.size(), timeline.recorder.rows.size()) << what;
  for (std::size_t i = 0; i < report.recorder.rows.size(); ++i) {
    for (const auto& field : CorrectionFields()) {
      const double a = field.value(report.recorder.rows[i]), b = field.value(timeline.recorder.rows[i]);
      ASSERT_TRUE(SameBits(a, b) || (std::isnan(a) && std::isnan(b)))
          << what << ": row " << i + 1 << " column " << field.name << ": " << a << " vs " << b;
    }
  }
  ASSERT_EQ(report.recorder.events.size(), timeline.recorder.events.size()) << what;
  for (std::size_t i = 0; i < report.recorder.events.size(); ++i) {
    for (const auto& field : EventFields()) {
      ASSERT_TRUE(SameBits(field.value(report.recorder.events[i]), field.value(timeline.recorder.events[i])))
          << what << ": event " << i << " column " << field.name;
    }
  }
  ASSERT_EQ(report.recorder.samples.size(), timeline.recorder.samples.size()) << what;
  for (std::size_t i = 0; i < report.recorder.samples.size(); ++i) {
    for (const auto& field : SampleFields()) {
      const double a = field.value(report.recorder.samples[i]), b = field.value(timeline.recorder.samples[i]);
      ASSERT_TRUE(SameBits(a, b) || (std::isnan(a) && std::isnan(b))) << what << ": sample " << i << " " << field.name;
    }
  }
  EXPECT_EQ(report.result.corrections_supported, timeline.result.corrections_supported) << what;
  EXPECT_TRUE(SameBits(report.result.end_of_life.gas_mass_kg, timeline.result.end_of_life.gas_mass_kg)) << what;
  EXPECT_TRUE(SameBits(report.design.initial_gas_mass_kg, timeline.design.initial_gas_mass_kg)) << what;
  EXPECT_EQ(report.result.counters.steps, timeline.result.counters.steps) << what;
}

void ExpectOneSlewIsTheReport(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string what = fmt::format("{} {}", path, fmt::join(overrides, " "));
  const Flown report = FlyReport(path, overrides);
  const Flown timeline = FlyTimelineText(AsOneSlewTimeline(ReadText(path)), overrides);
  ASSERT_EQ(timeline.scenario.timeline.size(), 1u);
  ExpectSameReplay(report, timeline, what);
  // The ledger's line: N_c slews, two jets each, their gas the rows'.
  ASSERT_EQ(timeline.result.timeline.size(), 1u);
  const EntryLedger& line = timeline.result.timeline[0];
  EXPECT_EQ(line.count, report.scenario.mission.corrections);
  EXPECT_EQ(line.pulses, 2L * report.scenario.mission.corrections);
  double gas_kg = 0.0;
  for (const CorrectionRecord& row : report.recorder.rows) gas_kg += row.gas_used_kg;
  EXPECT_EQ(line.replay_gas_kg, gas_kg);
  // Its closed form: N_c m_s (eq. 4.50) of the report's sizing.
  EXPECT_EQ(line.closed_form_gas_kg, report.scenario.mission.corrections * report.design.gas_per_correction_kg);
}

const std::string kDefault = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml";

TEST(TimelineReplay, OneSlewIsTheReportsMissionBitForBitDefault) { ExpectOneSlewIsTheReport(kDefault, {}); }

TEST(TimelineReplay, OneSlewIsTheReportsMissionBitForBitTheTenReportCases) {
  for (int n = 1; n <= 10; ++n) {
    ExpectOneSlewIsTheReport(fmt::format("{}/scenarios/inpe3638/case{:02d}.toml", COLDGAS_SOURCE_DIR, n), {});
  }
}

// Today's replay switches, each on the default shortened to 20 corrections over 20 days: the
// timeline's ledger calls the same profiles and rests (closed loop, three axes about a tilted
// axis, free rests under a disturbance, the wall, relaxation, the reference gas, the full output's
// samples, CVODE).
TEST(TimelineReplay, OneSlewIsTheReportsMissionBitForBitWithEachSwitch) {
  std::string text = ReadText(kDefault);
  text = std::regex_replace(text, std::regex(R"(\ncorrections\s*=\s*[0-9]+)"), "\ncorrections = 20");
  text = std::regex_replace(text, std::regex(R"(\nduration_days\s*=\s*[0-9.]+)"), "\nduration_days = 20.0");
  const std::string path = ::testing::TempDir() + "/timeline_twenty_corrections.toml";
  std::ofstream(path) << text;
  const std::vector<std::vector<std::string>> switches = {
      {},
      {"simulation.control=\"closed_loop\""},
      {"simulation.attitude=\"three_axis\"", "mission.correction_axis=[0.3, -0.2, 0.9]", "simulation.output=\"full\""},
      {"simulation.attitude=\"three_axis\"", "simulation.rest_attitude=\"free\"", "simulation.disturbance_torque_Nm=1e-8",
       "simulation.control=\"closed_loop\""},
      {"tank.heat_transfer=\"wall\"", "simulation.output=\"full\""},
      {"simulation.rewarming=\"relaxation\"", "simulation.mass_flow=\"stagnation\""},
      {"gas.model=\"reference\"", "feed_line.regulator=\"isenthalpic\""},
      {"simulation.integrator=\"cvode-bdf\"", "simulation.output=\"full\""},
  };
  for (const auto& overrides : switches) ExpectOneSlewIsTheReport(path, overrides);
}

/// A three-axis timeline of three slew entries of different angles, axes and firing times, over a
/// mission of 3 days.
std::string ThreeSlewEntries(const std::string& control) {
  std::string text = AsOneSlewTimeline(ReadText(kDefault));
  text = text.substr(0, text.find("\n[[maneuver]]"));
  text = std::regex_replace(text, std::regex(R"(\nduration_days\s*=\s*[0-9.]+)"), "\nduration_days = 3.0");
  text = std::regex_replace(text, std::regex(R"(\[simulation\])"),
                            "[simulation]\nattitude = \"three_axis\"\ncontrol = \"" + control + "\"");
  return text + R"(
[[maneuver]]
kind = "slew"
angle_deg = 10.0
axis = [0.0, 0.0, 1.0]
count = 5
interval_s = 40000.0

[[maneuver]]
kind = "slew"
angle_deg = 3.0
axis = [1.0, 0.0, 0.0]
count = 7
start_day = 0.3
interval_s = 30000.0
firing_time_s = "optimal"

[[maneuver]]
kind = "slew"
angle_deg = 20.0
axis = [1.0, 1.0, 0.0]
count = 3
start_day = 0.6
interval_s = 50000.0
firing_time_s = 1.5
)";
}

// Each slew reaches its own angle about its own axis (open loop: alpha t_1 (t_1 + t_d) = delta psi
// exactly while the regulator holds p_0b, eq. 2.11; the isotropic default inertia keeps the turn
// about its axis, so the cross-axis error is the integrator's), in time order, its row's t_1 and
// t_d its entry's (the budget's); each entry's replay gas against its closed form N m_s (eq. 4.50).
TEST(TimelineReplay, SeveralSlewEntriesEachReachTheirAngleAndSpendTheirBudget) {
  for (const std::string control : {"open_loop", "closed_loop"}) {
    const Flown f = FlyTimelineText(ThreeSlewEntries(control), {});
    SCOPED_TRACE(control);
    const TimelineSizing sized = SizeTimeline(f.scenario, std::nullopt);
    ASSERT_EQ(f.recorder.rows.size(), 15u) << control;
    // The events in time order: starts increasing, each at its entry's start + k interval.
    std::vector<double> expected_starts;
    std::vector<int> entry_of;
    for (std::size_t e = 0; e < f.scenario.timeline.size(); ++e) {
      const Maneuver& m = f.scenario.timeline[e];
      for (int k = 0; k < m.count; ++k) expected_starts.push_back(m.start_s + k * *m.interval_s);
    }
    std::sort(expected_starts.begin(), expected_starts.end());
    for (std::size_t i = 0; i < f.recorder.rows.size(); ++i) {
      const CorrectionRecord& row = f.recorder.rows[i];
      EXPECT_EQ(row.index, static_cast<int>(i) + 1);
      EXPECT_EQ(row.start_time_s, expected_starts[i]) << control << " row " << i;
      // Which entry: the one whose schedule has this start.
      int entry = -1;
      for (std::size_t e = 0; e < f.scenario.timeline.size(); ++e) {
        const Maneuver& m = f.scenario.timeline[e];
        for (int k = 0; k < m.count; ++k) {
          if (m.start_s + k * *m.interval_s == row.start_time_s) entry = static_cast<int>(e);
        }
      }
      ASSERT_GE(entry, 0);
      const Maneuver& m = f.scenario.timeline[static_cast<std::size_t>(entry)];
      const BudgetLine& line = sized.budget[static_cast<std::size_t>(entry)];
      EXPECT_EQ(row.firing_time_s, line.firing_time_s) << control << " row " << i;
      if (control == "open_loop") {
        EXPECT_EQ(row.coast_time_s, line.coast_time_s) << control << " row " << i;
      }
      // Open loop: to 1e-9 deg as the report's corrections (tests/sim/mission_test.cpp); closed
      // loop: stopped on the angle (to 1e-9 of it, the row's `supported`).
      EXPECT_NEAR(row.achieved_angle_rad * kDegreesPerRadian, m.angle_rad * kDegreesPerRadian, 1e-9)
          << control << " row " << i << " entry " << entry;
      EXPECT_LT(row.cross_axis_error_rad * kDegreesPerRadian, 1e-9) << control << " row " << i;
      EXPECT_TRUE(row.supported) << control << " row " << i;
    }
    ASSERT_EQ(f.result.timeline.size(), 3u);
    for (std::size_t e = 0; e < 3; ++e) {
      const EntryLedger& line = f.result.timeline[e];
      EXPECT_EQ(line.kind, ManeuverKind::kSlew);
      EXPECT_EQ(line.count, f.scenario.timeline[e].count);
      EXPECT_EQ(line.pulses, 2L * f.scenario.timeline[e].count);
      EXPECT_EQ(line.closed_form_gas_kg, sized.budget[e].gas_kg);
      // The closed form is eq. 4.50's N_b mdot t_1 at the design's mdot; simulation.mass_flow =
      // "design" (the default) flows exactly that, so the replay's gas is it to the rounding of
      // each row's start - end tank mass (~1e-16 m_i over m_s ~ 1e-3 m_i: 1e-13 a row). (With
      // "stagnation" the replay's choked flow at T_0 is not the sizing's mdot, ~20 % apart for
      // this design: the ledger shows it, as simulate's end-of-life comparison does for the
      // report's mission; that is the flow law's difference, not the timeline's.)
      EXPECT_NEAR(line.replay_gas_kg / line.closed_form_gas_kg - 1.0, 0.0, 1e-12) << control << " entry " << e;
      EXPECT_LT(line.worst_pointing_error_rad * kDegreesPerRadian, 1e-9) << control << " entry " << e;
    }
  }
}

// The three slew entries with valve ramps of 3 ms (opening) and 5 ms (closing) (issue 22): each
// jet commanded for the entry's t_1 flows t_e = t_1 - t_o/2 + t_c/2 open (written out here from the
// issue's closed form), so the budget's m_s is N_b mdot t_e (to rounding: 1e-15), and the replay
// spends it (simulation.mass_flow = "design": the flow mdot a(t) on the ramps is linear in t, which
// the ramps' one-step Dormand-Prince integrates exactly; the same 1e-12 as without ramps, the rows'
// start - end mass rounding). Open loop: the two equal pulses D = t_1 + t_d apart turn the body by
// alpha t_e D (models/valve.hpp; the isotropic default inertia keeps the turn about its axis), so
// each slew reaches delta psi t_e / t_1, to the 1e-9 deg of the report's corrections; closed loop
// stops on delta psi to 1e-9 deg (the braking predicts its closing ramp, tests/sim/valve_leak_test.cpp).
// Without the ramps in the budget (m_s = N_b mdot t_1) the gas check fails by (t_c - t_o) / (2 t_1),
// 1e-3 to 2.5e-3 here.
TEST(TimelineReplay, SlewsWithValveRampsSpendTheirEffectiveTimeAndOpenLoopTurnsByIt) {
  const std::vector<std::string> ramps = {"thrusters.valve_opening_time_s=0.003", "thrusters.valve_closing_time_s=0.005"};
  for (const std::string control : {"open_loop", "closed_loop"}) {
    // Given firing times that leave each slew a coast longer than the 5 ms closing ramp (the
    // design's optimum of 10 deg coasts 0.4 ms; open loop refuses a ramp that outlasts t_d).
    std::string text = ThreeSlewEntries(control);
    text = std::regex_replace(text, std::regex("interval_s = 40000.0"), "interval_s = 40000.0\nfiring_time_s = 1.0");
    text = std::regex_replace(text, std::regex("firing_time_s = \"optimal\""), "firing_time_s = 0.5");
    const Flown f = FlyTimelineText(text, ramps);
    SCOPED_TRACE(control);
    const TimelineSizing sized = SizeTimeline(f.scenario, std::nullopt);
    ASSERT_EQ(f.recorder.rows.size(), 15u);
    for (std::size_t e = 0; e < 3; ++e) {
      const BudgetLine& budget = sized.budget[e];
      const double t_e = budget.firing_time_s - 0.5 * 0.003 + 0.5 * 0.005;
      const double m_s = f.scenario.thrusters.count * f.design.mass_flow_kg_per_s * t_e;
      EXPECT_NEAR(budget.gas_per_slew_kg, m_s, 1e-15 * m_s) << "entry " << e;
      const EntryLedger& line = f.result.timeline[e];
      EXPECT_EQ(line.closed_form_gas_kg, budget.gas_kg);
      EXPECT_NEAR(line.replay_gas_kg / line.closed_form_gas_kg - 1.0, 0.0, 1e-12) << "entry " << e;
    }
    for (const CorrectionRecord& row : f.recorder.rows) {
      const Maneuver& m = f.scenario.timeline[static_cast<std::size_t>(row.entry)];
      const double t_1 = row.firing_time_s, t_e = t_1 - 0.5 * 0.003 + 0.5 * 0.005;
      const double expected_rad = control == "open_loop" ? m.angle_rad * t_e / t_1 : m.angle_rad;
      EXPECT_NEAR(row.achieved_angle_rad * kDegreesPerRadian, expected_rad * kDegreesPerRadian, 1e-9)
          << "row " << row.index << " entry " << row.entry;
      EXPECT_TRUE(row.supported) << "row " << row.index;
    }
  }
}

// A sized timeline supports itself: scenarios/examples/timeline_slews.toml without its margin,
// sized for its budget, replays every slew regulated and ends with at least the residual m_f =
// x_m m_i (eq. 4.52: the budget's sum is m_i (1 - x_m), and "design" mass flow spends it to
// rounding, so the gas left is m_f to ~1e-12 of m_i); with 5 % less load the regulator drops out
// before the last slews and they are not supported (the slews are the kind that runs out).
TEST(TimelineReplay, ASizedTimelineSupportsItsSlewsAndFivePercentLessDoesNot) {
  const std::string path = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/examples/timeline_slews.toml";
  const Flown f = FlyTimelineText(ReadText(path), {"mission.gas_margin_fraction=0"});
  const int slews = f.scenario.mission.corrections;
  ASSERT_EQ(static_cast<int>(f.recorder.rows.size()), slews);
  EXPECT_EQ(f.result.corrections_supported, slews);
  EXPECT_GE(f.result.end_of_life.gas_mass_kg, f.design.residual_gas_mass_kg * (1.0 - 1e-9));
  EXPECT_NEAR(f.result.end_of_life.gas_mass_kg / f.design.initial_gas_mass_kg,
              f.design.residual_gas_mass_kg / f.design.initial_gas_mass_kg, 1e-9);

  SizingResult less = f.design;
  less.initial_gas_mass_kg *= 0.95;
  MemoryRecorder recorder;
  const TimelineSizing sized = SizeTimeline(f.scenario, f.scenario.simulation.inertia_tensor_kgm2);
  ReplayOptions options;
  options.timeline_budget = &sized.budget;
  const MissionResult short_load = ReplayMission(f.scenario, f.scenario.simulation, less, recorder, options);
  EXPECT_LT(short_load.corrections_supported, slews);
  EXPECT_TRUE(short_load.regulator_dropout_time_s.has_value());
  EXPECT_FALSE(recorder.rows.back().supported);
  EXPECT_EQ(short_load.timeline.size(), 2u);
}

}  // namespace
}  // namespace coldgas::sim

namespace coldgas::sim {
namespace timeline_replay_test {

/// tests/data/timeline_one_axis.toml's hardware with `entries` for its [[maneuver]] array (and no
/// [[dispersion]]).
std::string OneAxisHardwareWith(const std::string& entries) {
  const std::string text = ReadText(std::string(COLDGAS_SOURCE_DIR) + "/tests/data/timeline_one_axis.toml");
  return text.substr(0, text.find("\n[[maneuver]]") + 1) + entries;
}

// The leak on a timeline (tank.leak_rate_scc_per_s, issue 22): lost at every instant of every
// slew, hold and gap. A hold without disturbance after four 10 deg slews never fires (the slews'
// residual rate drifts the error by far less than the deadband in 4 days), so after the last
// slew's second jet the tank only leaks, at T_i between the steps ("equilibrium" re-warms): the
// perfect gas's exponential m(t) = m_1 exp(-(t - t_1) mdot_0 / m_0) exactly (p_0 = m_0 R T_i / V,
// models/leak.hpp), its one-day pieces composed to rounding: 1e-12 relative (~10 ulps over ~10
// pieces). The rows' leaked_gas_kg (each since the previous row's end) and the exponential's
// tail after the last row sum to the leak by the mission's end (1e-12 of the load). Cases: a hold over the whole window (closed-form
// coasts in one axis; the Taylor series coasts in three axes), a hold over days 1-3 only (rests
// before and after it), no hold (the rest after the last slew to the mission's end, which
// without a leak is not flown).
TEST(TimelineReplay, ALeakOnlyTimelineEndsWithTheExponential) {
  const std::string slews = "[[maneuver]]\nkind = \"slew\"\nangle_deg = 10.0\ncount = 4\nstart_day = 0.1\ninterval_s = 3600.0\n";
  const std::string hold = "[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 0.5\nrate_limit_deg_per_s = 0.05\npulse_s = 0.02\n";
  const std::string part = hold + "start_day = 1.0\nend_day = 3.0\n";
  struct Case {
    std::string name, entries;
    std::vector<std::string> overrides;
    double tail_start_day;  // from here to the mission's end the leak is in no row (-1: the last slew's end)
  };
  const double rate_scc_per_s = 0.05;
  const std::string leak = fmt::format("tank.leak_rate_scc_per_s={}", rate_scc_per_s);
  const Case cases[] = {
      {"whole-window hold, one axis", slews + hold, {leak}, 4.0},
      {"whole-window hold, three axes", slews + hold, {leak, "simulation.attitude=three_axis"}, 4.0},
      {"hold over days 1-3", slews + part, {leak}, 3.0},
      {"no hold", slews, {leak}, -1.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Flown f = FlyTimelineText(OneAxisHardwareWith(c.entries), c.overrides);
    ASSERT_EQ(f.result.termination, Termination::kScheduleCompleted) << f.result.termination_message;
    ASSERT_EQ(f.recorder.rows.size(), 4u);
    long pulses = 0;
    double rows_leaked_kg = 0.0;
    for (const ActivityOutcome& a : f.recorder.activities) {
      pulses += a.pulses;
      for (const HoldDayRow& day : a.days) rows_leaked_kg += day.leaked_gas_kg;
    }
    EXPECT_EQ(pulses, 0);
    for (const CorrectionRecord& row : f.recorder.rows) rows_leaked_kg += row.leaked_gas_kg;
    const double m0_kg = f.result.initial.gas_mass_kg, end_kg = f.result.end_state.gas_mass_kg;
    const double mdot0 = LeakMassFlow(rate_scc_per_s, PerfectGasStandardDensity(f.scenario.gas.gas_constant_J_per_kgK));
    const double lambda = mdot0 / m0_kg;
    const CorrectionRecord& last = f.recorder.rows.back();
    const double t1_s = last.start_time_s + last.firing_time_s * 2.0 + last.coast_time_s;  // t_f: the second jet's end
    const double mission_s = f.scenario.mission.duration_s;
    const double expected_kg = last.end.gas_mass_kg * std::exp(-(mission_s - t1_s) * lambda);
    EXPECT_NEAR(end_kg / expected_kg, 1.0, 1e-12) << end_kg << " vs " << expected_kg;
    EXPECT_GT(f.result.leaked_gas_kg, 0.1 * m0_kg);
    // The rows' leak: the total less the tail no row has (the exponential's from the tail's start).
    const double tail_s = c.tail_start_day < 0.0 ? t1_s : c.tail_start_day * 86400.0;
    const double tail_kg = last.end.gas_mass_kg * std::exp(-(tail_s - t1_s) * lambda) * -std::expm1(-(mission_s - tail_s) * lambda);
    EXPECT_NEAR(rows_leaked_kg + tail_kg, f.result.leaked_gas_kg, 1e-12 * m0_kg);
    ASSERT_TRUE(f.result.timeline_end.has_value());
    // The closed form (the budget's, models/budget.hpp GasLeftWithLeak) is below the replay: each
    // slew's m_s spent at its end, the hold's line (its two-sided cycle's bound here, which the
    // replay at rest never spends) at its window's end. Without the hold it is the replay's but for
    // the leak while the slews fly (the closed form leaks at T_i until each slew's end; the jets'
    // cold tank leaks less): within the leak at p_0 over their t_f, mdot_0 sum t_f (measured 3e-5
    // of the end, against this bound's ~2e-3).
    EXPECT_GE(end_kg, f.result.timeline_end->closed_form_gas_mass_kg);
    double slews_s = 0.0;
    for (const CorrectionRecord& row : f.recorder.rows) slews_s += 2.0 * row.firing_time_s + row.coast_time_s;
    if (c.name == "no hold") {
      EXPECT_NEAR(f.result.timeline_end->closed_form_gas_mass_kg, end_kg, mdot0 * slews_s);
    }
    std::printf("%s: m0 %.9g end %.9g leaked %.9g rows %.9g tail %.3g cf %.9g\n", c.name.c_str(), m0_kg,
                end_kg, f.result.leaked_gas_kg, rows_leaked_kg, tail_kg, f.result.timeline_end->closed_form_gas_mass_kg);
  }
}

// A detumble's gas in the leak's budget (models/budget.hpp TimelineLeakGas, issue 22): spent by its
// end, start + DetumbleDuration, as a slew's m_s by its end and a hold's line by its window's end.
// A detumble at t = 0 of 20 deg/s about the axis to 0.05 deg/s (T_d = I delta_omega / ((N_b/2) F_e
// R_a) ~ 60 s, g = 15 g), then four slews, a leak of 0.05 scc/s over half a day, no margin; with
// valve ramps of 0.3 ms / 0.5 ms too (this hardware's coast t_d is ~1 ms: the closing ramp must
// end before the second jet opens). The
// flown detumble ends at the budget's time within 1e-6 of it (the regulated thrust is the
// design's F_e: only the witness's root and, with ramps, the closed form's jets). Between the
// activities the replay's tank is at T_i ("equilibrium" re-warming), so the budget's bound
// (timeline_end's closed form, models/budget.hpp GasLeftWithLeak) differs from the replay only over
// the jets, where the replay spends its gas along them and its cold tank leaks less (p ~ m^k
// while a jet expands it): the replay leaks about lambda T_d (m_0 - (k/2) g) over the detumble,
// the budget lambda T_d m_0. So the replay is at or above the bound, within lambda T_d g + mdot_0
// sum t_f of it (the detumble's over-count and the slews'), and its leak at most the budget's L
// (design.leaked_gas_kg). Spent at its start (until issue 22's detumble ramps), the budget leaked
// lambda T_d (m_0 - g) over it, below the replay's: the replay ~0.3 lambda T_d g below the bound
// and above L (the build before: 5.1e-7 kg below it, its leak 3.9804e-4 kg above L = 3.9754e-4 kg;
// now 1.39e-6 kg above it, against lambda T_d g = 2.1e-6 kg, the leak 3.982e-4 kg of L = 3.996e-4 kg).
TEST(TimelineReplay, ADetumbleSpendsItsGasByItsEndInTheLeaksBudget) {
  const std::string entries =
      "[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [0.0, 0.0, 20.0]\nrate_threshold_deg_per_s = 0.05\n"
      "[[maneuver]]\nkind = \"slew\"\nangle_deg = 10.0\ncount = 4\nstart_day = 0.1\ninterval_s = 3600.0\n";
  const std::vector<std::string> leak = {"tank.leak_rate_scc_per_s=0.05", "mission.duration_days=0.5",
                                         "mission.gas_margin_fraction=0"};
  std::vector<std::string> ramps = leak;
  ramps.insert(ramps.end(), {"thrusters.valve_opening_time_s=0.0003", "thrusters.valve_closing_time_s=0.0005"});
  for (const std::vector<std::string>& overrides : {leak, ramps}) {
    SCOPED_TRACE(overrides.size() == leak.size() ? "instantaneous valves" : "valve ramps");
    const Flown f = FlyTimelineText(OneAxisHardwareWith(entries), overrides);
    ASSERT_EQ(f.result.termination, Termination::kScheduleCompleted) << f.result.termination_message;
    ASSERT_EQ(f.recorder.activities.size(), 1u);
    const ActivityOutcome& detumble = f.recorder.activities[0];
    ASSERT_TRUE(detumble.completed);
    const BudgetInputs in = TimelineBudgetInputs(f.scenario, f.design, f.scenario.simulation.inertia_tensor_kgm2);
    const double budget_s = DetumbleDuration(in, f.scenario.timeline[0]);
    EXPECT_NEAR(detumble.time_to_threshold_s / budget_s, 1.0, 1e-6) << detumble.time_to_threshold_s << " s vs " << budget_s;
    const double m0_kg = f.result.initial.gas_mass_kg, end_kg = f.result.end_state.gas_mass_kg;
    const double mdot0 = LeakMassFlow(0.05, PerfectGasStandardDensity(f.scenario.gas.gas_constant_J_per_kgK));
    const double lambda = mdot0 / m0_kg;
    double slews_s = 0.0;
    for (const CorrectionRecord& row : f.recorder.rows) slews_s += 2.0 * row.firing_time_s + row.coast_time_s;
    ASSERT_TRUE(f.result.timeline_end.has_value());
    const double bound_kg = f.result.timeline_end->closed_form_gas_mass_kg;
    EXPECT_GE(end_kg, bound_kg);
    EXPECT_LE(end_kg - bound_kg, lambda * budget_s * detumble.gas_kg + mdot0 * slews_s);
    EXPECT_LE(f.result.leaked_gas_kg, f.design.leaked_gas_kg);
    std::printf("detumble in the leak's budget: T_d %.9f s (budget %.9f s), g %.6g kg, end %.12g kg, bound %.12g kg "
                "(end - bound %.3g kg, lambda T_d g %.3g kg), leaked %.9g kg of L %.9g kg\n",
                detumble.time_to_threshold_s, budget_s, detumble.gas_kg, end_kg, bound_kg, end_kg - bound_kg,
                lambda * budget_s * detumble.gas_kg, f.result.leaked_gas_kg, f.design.leaked_gas_kg);
  }
}

// A timeline sized with a leak is supported, and flown with twice the leak it is not (issue 22;
// models/budget.hpp TimelineLeakGas). timeline_slews.toml (three years, 1406 slews, whose closed
// form is the replay's to 1e-9) with 0.005 scc/s and no margin: the budget's leak L = 0.28 kg of
// the 2.08 kg load (14 %). The budget spends each slew's m_s at its end (the replay spends it
// during the slew, and its cold tank leaks less), so the replay leaks no more than L and ends at
// or above x_m m_i: every slew supported (measured: the leak and the end within 1e-7 of the
// budget's, the slews being the budget's instants). Twice the leak takes ~0.2 kg more, 30 times the
// residual: the last ~160 slews are not regulated through.
TEST(TimelineReplay, ATimelineSizedWithALeakIsSupportedAndTwiceTheLeakIsNot) {
  const std::string path = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/examples/timeline_slews.toml";
  const Flown f = FlyTimelineText(ReadText(path), {"mission.gas_margin_fraction=0", "tank.leak_rate_scc_per_s=0.005"});
  const int slews = static_cast<int>(f.recorder.rows.size());
  ASSERT_EQ(slews, 312 + 1094);
  EXPECT_GT(f.design.leaked_gas_kg, 0.1 * f.design.initial_gas_mass_kg);
  EXPECT_EQ(f.result.corrections_supported, slews) << f.result.termination_message;
  EXPECT_GE(f.result.end_state.gas_mass_kg, f.design.residual_gas_mass_kg);
  EXPECT_LE(f.result.leaked_gas_kg, f.design.leaked_gas_kg);  // the budget bounds the leak
  // The tank where the timeline ended above the budget's bound (timeline_end's closed form).
  ASSERT_TRUE(f.result.timeline_end.has_value());
  EXPECT_GE(f.result.end_state.gas_mass_kg, f.result.timeline_end->closed_form_gas_mass_kg);
  std::printf("sized with the leak: m_i %.6g leak budget %.6g leaked %.6g end %.6g residual %.6g\n",
              f.design.initial_gas_mass_kg, f.design.leaked_gas_kg, f.result.leaked_gas_kg, f.result.end_state.gas_mass_kg,
              f.design.residual_gas_mass_kg);

  Scenario twice = f.scenario;
  twice.tank.leak_rate_scc_per_s *= 2.0;
  const TimelineSizing sized = SizeTimeline(f.scenario, f.scenario.simulation.inertia_tensor_kgm2);
  ReplayOptions options;
  options.timeline_budget = &sized.budget;
  MemoryRecorder recorder;
  const MissionResult flown = ReplayMission(twice, twice.simulation, f.design, recorder, options);
  EXPECT_LT(flown.corrections_supported, slews - 100);
  EXPECT_FALSE(recorder.rows.back().supported);
  std::printf("twice the leak: %d of %d supported, leaked %.6g\n", flown.corrections_supported, slews, flown.leaked_gas_kg);
}

}  // namespace
}  // namespace coldgas::sim
