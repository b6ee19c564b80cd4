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
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace {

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
