// The [[maneuver]] timeline at the door (scenario/scenario.cpp ReadTimeline, issue 21): each
// field in SI, and one test per rejection rule, asserting the message names the entry's index and
// line and the field; the rules against the sized design (RequireTimelineFits); the document's
// field table against the loader's (ManeuverFields).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <vector>

#include <fmt/format.h>
#include <sstream>
#include <string>

#include "models/budget.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {
namespace timeline_input_test {

const std::string kSource = COLDGAS_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// `text` without the line that starts with `start` (its first one). (Plain string handling:
/// GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.)
std::string WithoutLine(std::string text, const std::string& start) {
  const std::size_t at = text.find("\n" + start);
  if (at == std::string::npos) return text;
  return text.erase(at + 1, text.find('\n', at + 1) - at);
}

std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

/// scenarios/default.toml without mission.corrections and mission.correction_angle_deg, then `tail`
/// (`simulation`: the [simulation] header replaced by this text, e.g. with a key after it).
std::string WithTimeline(const std::string& tail, bool keep_corrections = false, const std::string& simulation = "") {
  std::string text = ReadText(kSource + "/scenarios/default.toml");
  if (!simulation.empty()) text = Replaced(text, "\n[simulation]", "\n" + simulation);
  if (!keep_corrections) text = WithoutLine(text, "corrections = 1000");
  text = WithoutLine(text, "correction_angle_deg = 1.0");
  return text + "\n" + tail;
}

/// The line of the first `needle` in `text`, from 1.
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos ? -1 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "t.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kSlew = "[[maneuver]]\nkind = \"slew\"\nangle_deg = 2.0\ncount = 100\n";

TEST(TimelineInput, ReadsEveryFieldInSI) {
  const std::string text = WithTimeline(std::string(kSlew) +
                                        "axis = [0.0, 3.0, 4.0]\ninterval_s = 3600.0\nstart_day = 2.0\nfiring_time_s = 0.5\n"
                                        "[[maneuver]]\nkind = \"hold\"\nstart_day = 1.0\nend_day = 30.0\ndeadband_deg = 0.5\n"
                                        "rate_limit_deg_per_s = 0.05\npulse_s = 0.02\ndisturbance_torque_Nm = [1e-6, 0.0, -2e-6]\n"
                                        "cyclic_torque_Nm = [0.0, 3e-6, 0.0]\ncyclic_period_s = 5700.0\n"
                                        "[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [1.0, -2.0, 0.5]\n"
                                        "rate_threshold_deg_per_s = 0.1\n[[maneuver]]\nkind = \"slew\"\nangle_deg = 10.0\n"
                                        "count = 5\nfiring_time_s = \"optimal\"\n",
                                        false, "[simulation]\nattitude = \"three_axis\"");  // the slew about [0, 3, 4]
  const Scenario s = ParseScenario(text, "t.toml");
  ASSERT_EQ(s.timeline.size(), 4u);
  const double degree = std::numbers::pi / 180.0;  // the schema's factor (scenario/scenario_schema.cpp)
  const Maneuver& slew = s.timeline[0];
  EXPECT_EQ(slew.kind, ManeuverKind::kSlew);
  EXPECT_EQ(slew.line, LineOf(text, "[[maneuver]]"));
  EXPECT_EQ(slew.angle_rad, 2.0 * degree);
  EXPECT_EQ(slew.count, 100);
  EXPECT_EQ(slew.axis[0], 0.0);
  EXPECT_EQ(slew.axis[1], 0.6);
  EXPECT_EQ(slew.axis[2], 0.8);
  EXPECT_EQ(slew.interval_s, 3600.0);
  EXPECT_EQ(slew.start_s, 2.0 * 86400.0);
  EXPECT_EQ(slew.firing_time, SlewFiringTime::kGiven);
  EXPECT_EQ(slew.firing_time_s, 0.5);
  const Maneuver& hold = s.timeline[1];
  EXPECT_EQ(hold.start_s, 86400.0);
  EXPECT_EQ(hold.end_s, 30.0 * 86400.0);
  EXPECT_EQ(hold.deadband_rad, 0.5 * degree);
  EXPECT_EQ(hold.rate_limit_rad_per_s, 0.05 * degree);
  EXPECT_EQ(hold.pulse_s, 0.02);
  EXPECT_EQ(hold.disturbance_torque_Nm[2], -2e-6);
  EXPECT_EQ(hold.cyclic_torque_Nm[1], 3e-6);
  EXPECT_EQ(hold.cyclic_period_s, 5700.0);
  const Maneuver& detumble = s.timeline[2];
  EXPECT_EQ(detumble.initial_rate_rad_per_s[1], -2.0 * degree);
  EXPECT_EQ(detumble.rate_threshold_rad_per_s, 0.1 * degree);
  EXPECT_EQ(s.timeline[3].firing_time, SlewFiringTime::kOptimal);
  // The report's N_c and delta psi are the timeline's: its slews, its first slew's angle.
  EXPECT_EQ(s.mission.corrections, 105);
  EXPECT_EQ(s.mission.correction_angle_rad, 2.0 * degree);
  // Defaults: a hold to the mission's end, a slew about mission.correction_axis.
  const Scenario d = ParseScenario(WithTimeline(std::string(kSlew) +
                                                "[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\n"
                                                "rate_limit_deg_per_s = 0.1\npulse_s = 0.01\n"),
                                   "t.toml");
  EXPECT_EQ(d.timeline[1].end_s, d.mission.duration_s);
  EXPECT_EQ(d.timeline[0].axis, d.simulation.correction_axis);
  EXPECT_EQ(d.timeline[0].firing_time, SlewFiringTime::kDesign);
  EXPECT_FALSE(d.timeline[0].interval_s.has_value());
  // The replay flies every kind (sim/profiles/hold.hpp, detumble.hpp): nothing refused.
  EXPECT_FALSE(d.replay_not_yet.has_value());
  EXPECT_FALSE(ParseScenario(WithTimeline(kSlew), "t.toml").replay_not_yet.has_value());
}

TEST(TimelineInput, NoTimelineIsTheReportsMission) {
  const Scenario s = LoadScenario(kSource + "/scenarios/default.toml");
  EXPECT_TRUE(s.timeline.empty());
  EXPECT_FALSE(s.replay_not_yet.has_value());
}

TEST(TimelineInput, TheMissionsCorrectionsWithATimelineNameTheKeys) {
  const std::string text = WithTimeline(kSlew, true);
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find(fmt::format("t.toml:{}", LineOf(text, "\ncorrections = ") + 1)), std::string::npos) << error;
  EXPECT_NE(error.find("'mission.corrections'"), std::string::npos) << error;
  EXPECT_NE(error.find("[[maneuver]]"), std::string::npos) << error;
  const std::string both = ErrorOf(ReadText(kSource + "/scenarios/default.toml") + "\n" + kSlew);
  EXPECT_NE(both.find("'mission.corrections' and 'mission.correction_angle_deg'"), std::string::npos) << both;
}

/// The message of `tail` (after the one good slew) names entry 1, its line and the field.
void ExpectEntryError(const std::string& tail, const std::string& field, const std::string& also = "") {
  const std::string text = WithTimeline(std::string(kSlew) + tail);
  const std::string error = ErrorOf(text);
  ASSERT_FALSE(error.empty()) << tail;
  EXPECT_NE(error.find("[[maneuver]] entry 1"), std::string::npos) << error;
  EXPECT_NE(error.find("'maneuver." + field + "'"), std::string::npos) << error;
  // The line of the entry's field, or of its header where the field is not there.
  const std::size_t entry = text.rfind("[[maneuver]]");
  const std::size_t at = text.find("\n" + field + " ", entry);
  const std::size_t place = at == std::string::npos ? entry : at + 1;
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(place), '\n'));
  EXPECT_NE(error.find(fmt::format("t.toml:{}:", line)), std::string::npos) << error << " (line " << line << ")";
  if (!also.empty()) {
    EXPECT_NE(error.find(also), std::string::npos) << error;
  }
}

TEST(TimelineInput, AnUnknownKindIsRefused) {
  ExpectEntryError("[[maneuver]]\nkind = \"spin\"\n", "kind", "\"slew\", \"hold\" or \"detumble\"");
}
TEST(TimelineInput, AFieldOfAnotherKindIsRefused) {
  ExpectEntryError("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 2\ndeadband_deg = 1.0\n", "deadband_deg",
                   "a slew takes angle_deg, axis, count");
}
TEST(TimelineInput, AMissingRequiredFieldIsRefused) {
  ExpectEntryError("[[maneuver]]\nkind = \"slew\"\ncount = 2\n", "angle_deg", "missing");
}
TEST(TimelineInput, AValueOutOfItsRangeIsRefused) {
  ExpectEntryError("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 0\n", "count", "an integer in [1, 1e+06]");
  ExpectEntryError("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 2\naxis = [0.0, 0.0, 0.0]\n", "axis");
  ExpectEntryError("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 2\nfiring_time_s = \"fast\"\n",
                   "firing_time_s", "\"optimal\"");
}
TEST(TimelineInput, AWindowOutsideTheMissionIsRefused) {
  ExpectEntryError("[[maneuver]]\nkind = \"hold\"\nend_day = 800.0\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 0.1\n"
                   "pulse_s = 0.01\n",
                   "end_day", "mission.duration_days = 730");
  ExpectEntryError("[[maneuver]]\nkind = \"hold\"\nstart_day = 20.0\nend_day = 10.0\ndeadband_deg = 1.0\n"
                   "rate_limit_deg_per_s = 0.1\npulse_s = 0.01\n",
                   "end_day", "after start_day");
  ExpectEntryError("[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [1.0, 0.0, 0.0]\nstart_day = 730.0\n",
                   "start_day", "within the mission");
  ExpectEntryError("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 10\ninterval_s = 1e7\n", "interval_s",
                   "within the mission");
}
TEST(TimelineInput, ACyclicTorqueNeedsItsPeriod) {
  ExpectEntryError("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 0.1\npulse_s = 0.01\n"
                   "cyclic_torque_Nm = [1e-6, 0.0, 0.0]\n",
                   "cyclic_period_s", "missing");
}
TEST(TimelineInput, ATimelineNeedsASlewAndNoLeastCost) {
  std::string error = ErrorOf(WithTimeline("[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [1.0, 0.0, 0.0]\n"));
  EXPECT_NE(error.find("without a slew: not yet"), std::string::npos) << error;
  error = ErrorOf(Replaced(WithTimeline(kSlew), "firing_time_s = \"optimal\"", "firing_time_s = \"least_cost\""));
  EXPECT_NE(error.find("'design.firing_time_s' = \"least_cost\" with [[maneuver]]: not yet"), std::string::npos) << error;
}

// Valve ramps on a timeline (issue 22): its slews, holds and detumbles fly them and the budget
// carries them (models/budget.hpp BudgetInputs::valve), so a timeline of slews, a hold and a
// detumble accepts them (a detumble with ramps was refused until issue 22's detumble ramps); 0
// is the default and is accepted. A leak is budgeted (models/budget.hpp TimelineLeakGas) and
// accepted; a negative one exits 2 naming the key.
TEST(TimelineInput, ValveRampsWithATimelineAreFlownWithADetumbleTooALeakIsAccepted) {
  const std::string leaky =
      Replaced(WithTimeline(kSlew), "[tank]", "[tank]\nleak_rate_scc_per_s = 0.003\n#");
  EXPECT_EQ(ErrorOf(leaky), "");
  const std::string negative = Replaced(WithTimeline(kSlew), "[tank]", "[tank]\nleak_rate_scc_per_s = -0.003\n#");
  EXPECT_NE(ErrorOf(negative).find("leak_rate_scc_per_s"), std::string::npos) << ErrorOf(negative);
  const std::string hold = "[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 1.0\npulse_s = 0.01\n";
  const std::string detumble = "[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [1.0, 0.0, 0.0]\n";
  for (const char* key : {"valve_opening_time_s", "valve_closing_time_s"}) {
    // After the section's header, whose comment then starts the next line.
    const auto with = [&](const std::string& tail, const char* value) {
      return Replaced(WithTimeline(tail), "[thrusters]", std::string("[thrusters]\n") + key + " = " + value + "\n#");
    };
    EXPECT_EQ(ErrorOf(with(std::string(kSlew) + hold, "0.003")), "") << key;
    EXPECT_EQ(ErrorOf(with(std::string(kSlew) + detumble, "0.003")), "") << key;
    EXPECT_EQ(ErrorOf(with(std::string(kSlew) + hold + detumble, "0.003")), "") << key;
    EXPECT_EQ(ErrorOf(with(std::string(kSlew) + detumble, "0.0")), "") << key;
  }
}

/// RequireTimelineFits's message for the scenario `tail` (after the one good slew), sized.
std::string FitError(const std::string& tail) {
  const Scenario s = ParseScenario(WithTimeline(std::string(kSlew) + tail), "t.toml");
  try {
    RequireTimelineFits(s, SizeTimeline(s, s.simulation.inertia_tensor_kgm2));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// Against the sized default design: F_e = 0.8 N, R_a = 0.5 m, N_b = 4, I_s = 9.7 kg m^2, so one
// couple gives 0.8 N m and a pulse of t_p changes the rate by d_omega = 0.8 t_p / 9.7 rad/s.
TEST(TimelineInput, TheHoldMustFitThePulse) {
  EXPECT_EQ(FitError("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 1.0\npulse_s = 0.01\n"), "");
  // t_p = 0.5 s: d_omega = 0.0412 rad/s, 1.18 deg crossed in one pulse against 2 theta_d = 1 deg.
  std::string error = FitError("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 0.5\nrate_limit_deg_per_s = 10.0\npulse_s = 0.5\n");
  EXPECT_NE(error.find("[[maneuver]] entry 1 (hold): key 'maneuver.deadband_deg' = 0.5 deg"), std::string::npos) << error;
  // t_p = 0.1 s: d_omega / 2 = 0.236 deg/s above a 0.1 deg/s rate limit.
  error = FitError("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 5.0\nrate_limit_deg_per_s = 0.1\npulse_s = 0.1\n");
  EXPECT_NE(error.find("key 'maneuver.rate_limit_deg_per_s' = 0.1 deg/s"), std::string::npos) << error;
  // A disturbance of 1 N m about y: more than the couple's 0.8 N m.
  error = FitError("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 1.0\npulse_s = 0.01\n"
                   "disturbance_torque_Nm = [0.0, 1.0, 0.0]\n");
  EXPECT_NE(error.find("key 'maneuver.disturbance_torque_Nm': the disturbance about body axis y"), std::string::npos)
      << error;
  // Slews closer than one slew: 100 slews every 0.5 s, t_f is about 1 s.
  error = FitError("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 100\ninterval_s = 0.5\n");
  EXPECT_NE(error.find("[[maneuver]] entry 1 (slew): key 'maneuver.interval_s' = 0.5 s"), std::string::npos) << error;
  EXPECT_NE(error.find("would overlap"), std::string::npos) << error;
}

/// RequireTimelineFits's message for the scenario `tail` (after the one good slew) with `thrusters`
/// (keys of [thrusters], one a line), sized.
std::string FitErrorWith(const std::string& thrusters, const std::string& tail) {
  const std::string text = Replaced(WithTimeline(std::string(kSlew) + tail), "[thrusters]", "[thrusters]\n" + thrusters + "\n#");
  const Scenario s = ParseScenario(text, "t.toml");
  try {
    RequireTimelineFits(s, SizeTimeline(s, s.simulation.inertia_tensor_kgm2));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// thrusters.min_on_time_s against each command of a timeline (issue 22): each hold's pulse_s and
// each slew's t_1 at least the shortest command the valve driver accepts, else exit 2 naming the
// entry and the field; at the command itself it is accepted (the driver takes it).
TEST(TimelineInput, EveryCommandIsAtLeastTheMinimumOnTime) {
  const std::string hold = "[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 1.0\npulse_s = 0.01\n";
  EXPECT_EQ(FitErrorWith("min_on_time_s = 0.01", hold), "");
  std::string error = FitErrorWith("min_on_time_s = 0.02", hold);
  EXPECT_NE(error.find("[[maneuver]] entry 1 (hold): key 'maneuver.pulse_s': its command of 0.01 s is shorter than "
                       "thrusters.min_on_time_s = 0.02 s"),
            std::string::npos)
      << error;
  const std::string slew = "[[maneuver]]\nkind = \"slew\"\nangle_deg = 0.01\ncount = 3\nstart_day = 1.0\n"
                           "interval_s = 1000.0\nfiring_time_s = 0.03\n";
  EXPECT_EQ(FitErrorWith("min_on_time_s = 0.03", slew), "");
  error = FitErrorWith("min_on_time_s = 0.04", slew);
  EXPECT_NE(error.find("[[maneuver]] entry 1 (slew): key 'maneuver.firing_time_s': its command of 0.03 s is shorter "
                       "than thrusters.min_on_time_s = 0.04 s"),
            std::string::npos)
      << error;
}

// The closing ramp of each slew of a timeline (sim/jets.hpp: a_c t_c past each close command): its
// last one inside the slew's interval, and in open loop the first jet's inside the slew's coast
// t_d. A slew entry of 1 deg at t_1 = 0.45 s (t_d = b / t_1 - t_1, about 0.02 s, shorter than the
// first entry's), its interval t_f + 0.75 t_d: a closing ramp of 0.5 t_d fits; 0.9 t_d fits the
// coast but not the interval; half-way between its t_d and the first entry's (at a 10 s interval)
// fits that one's coast (so entry 0 passes) but not its own.
TEST(TimelineInput, EachSlewsClosingRampFitsItsCoastAndInterval) {
  const auto slew = [](double interval_s) {
    return fmt::format("[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 3\nstart_day = 1.0\n"
                       "interval_s = {}\nfiring_time_s = 0.45\n", interval_s);
  };
  const Scenario plain = ParseScenario(WithTimeline(std::string(kSlew) + slew(10.0)), "t.toml");
  const TimelineSizing sized = SizeTimeline(plain, std::nullopt);
  const double t_d = sized.budget[1].coast_time_s, t_f = sized.budget[1].correction_time_s;
  ASSERT_LT(t_d, sized.budget[0].coast_time_s);
  const std::string tail = slew(t_f + 0.75 * t_d);
  const auto closing = [](double s) { return fmt::format("valve_closing_time_s = {}", s); };
  EXPECT_EQ(FitErrorWith(closing(0.5 * t_d), tail), "");
  std::string error = FitErrorWith(closing(0.9 * t_d), tail);
  EXPECT_NE(error.find("[[maneuver]] entry 1 (slew): key 'maneuver.interval_s' = "), std::string::npos) << error;
  EXPECT_NE(error.find("expected at least one slew, t_f + a_c t_c = "), std::string::npos) << error;
  error = FitErrorWith(closing(0.5 * (t_d + sized.budget[0].coast_time_s)), slew(10.0));
  EXPECT_NE(error.find("[[maneuver]] entry 1 (slew): key 'maneuver.firing_time_s': key "
                       "'thrusters.valve_closing_time_s' = "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("expected the first jet shut before the second opens"), std::string::npos) << error;
}

/// The 12-nozzle cube as [[thrusters.nozzle]] entries (tests/models/thruster_selection_test.cpp):
/// about body axis i (j, k the next two) the couple +e_i at +-R e_j + -h e_k firing along +-e_k,
/// the couple -e_i reversed. The first jet: the +z couple and the two about x (their torques
/// cancel); the second the rest. `without_minus_x`: the -x couple's nozzles turned to +x ones.
std::string CubeNozzles(bool without_minus_x = false) {
  std::string out;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (const double sign : {1.0, -1.0}) {
      for (const double side : {1.0, -1.0}) {
        std::array<double, 3> r{}, d{};
        r[static_cast<std::size_t>(j)] = side * 0.5;
        r[static_cast<std::size_t>(k)] = side * 0.3;
        d[static_cast<std::size_t>(k)] = side * (without_minus_x && i == 0 ? 1.0 : sign);
        const bool first = (i == 2 && sign > 0.0) || i == 0;
        out += fmt::format("\n[[thrusters.nozzle]]\nposition_m = [{}, {}, {}]\ndirection = [{}, {}, {}]\njet = \"{}\"\n", r[0],
                           r[1], r[2], d[0], d[1], d[2], first ? "first" : "second");
      }
    }
  }
  return out;
}

/// The default in three axes with thrusters.count = 12, the explicit layout with `nozzles`, and `tail`.
std::string WithExplicitTimeline(const std::string& nozzles, const std::string& tail) {
  std::string text = WithTimeline(tail, false, "[simulation]\nattitude = \"three_axis\"");
  text = Replaced(text, "count = 4 ", "count = 12");
  text = Replaced(text, "[thrusters]\n", "[thrusters]\nlayout = \"explicit\"\n");
  return text + nozzles;
}

// thrusters.layout = "explicit" with a hold or a detumble: the thruster selection's nozzles read
// (r x d per nozzle, for the budget); a layout without a torque one way about an axis is exit 2
// naming the entry (index, kind, line), the key and its line, the values and what was expected.
TEST(TimelineInput, AnExplicitLayoutMustTorqueBothWaysAboutEachAxis) {
  const std::string hold = "[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 0.05\npulse_s = 0.01\n";
  const std::string cube = WithExplicitTimeline(CubeNozzles(), std::string(kSlew) + hold);
  ASSERT_EQ(ErrorOf(cube), "");
  const Scenario scenario = ParseScenario(cube, "t.toml");
  ASSERT_EQ(scenario.thrusters.nozzle_torque_per_N.size(), 12U);
  EXPECT_EQ(scenario.thrusters.nozzle_torque_per_N[0], (std::array<double, 3>{0.5, 0.0, 0.0}));  // +e_x couple's first
  const std::string detumble = "[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [1.0, 0.0, 0.0]\n"
                               "rate_threshold_deg_per_s = 0.05\n";
  for (const std::string& entry : {hold, detumble}) {
    const std::string text = WithExplicitTimeline(CubeNozzles(true), std::string(kSlew) + entry);
    const std::string kind = entry == hold ? "hold" : "detumble";
    const std::string error = ErrorOf(text);
    EXPECT_NE(error.find(fmt::format("t.toml:{}: [[maneuver]] entry 1 ({}) with key 'thrusters.nozzle' (line {}): the "
                                     "nozzles' torques r x d per newton have x components [0.5, 0.5, 0.5, 0.5, 0, 0, 0, 0,"
                                     " 0, 0, 0, 0] m: none negative, so the thruster selection fires nothing for a torque "
                                     "about -x: expected nozzles that torque both ways about each body axis x, y and z",
                                     LineOf(text, "[[maneuver]]\nkind = \"" + kind), kind, LineOf(text, "[[thrusters.nozzle]]"))),
              std::string::npos)
        << error;
  }
  // Slews alone need no torque about -x: accepted.
  EXPECT_EQ(ErrorOf(WithExplicitTimeline(CubeNozzles(true), kSlew)), "");
}

// After the sizing, the explicit layout's hold is checked with the thruster selection's sets (models/
// budget.hpp PulseAbout), not N_b/2 nozzles at R_a: on the 12-nozzle cube (N_b = 12) each set is
// one couple of 2 nozzles at R_a = 0.5 m, a torque of F_e N m against the couples' 3 F_e. A
// disturbance of 1.5 F_e about y is refused naming the selection's torque; a pulse whose rate change
// 3 F_e t_p / I would cross the deadband in one pulse, but F_e t_p / I does not, is accepted.
TEST(TimelineInput, AnExplicitHoldFitsTheSelectionsTorque) {
  const auto fit = [](const std::string& hold) {
    const Scenario s = ParseScenario(WithExplicitTimeline(CubeNozzles(), std::string(kSlew) + hold), "t.toml");
    const TimelineSizing sized = SizeTimeline(s, s.simulation.inertia_tensor_kgm2);
    try {
      RequireTimelineFits(s, sized);
    } catch (const ScenarioError& e) {
      return std::make_pair(std::string(e.what()), sized.design.thrust_N);
    }
    return std::make_pair(std::string(), sized.design.thrust_N);
  };
  const std::string hold = "[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 1.0\npulse_s = 0.01\n";
  const double thrust_N = fit(hold).second;
  EXPECT_EQ(fit(hold + fmt::format("disturbance_torque_Nm = [0.0, {}, 0.0]\n", 0.5 * thrust_N)).first, "");
  const std::string error = fit(hold + fmt::format("disturbance_torque_Nm = [0.0, {}, 0.0]\n", 1.5 * thrust_N)).first;
  EXPECT_NE(error.find(fmt::format("key 'maneuver.disturbance_torque_Nm': the disturbance about body axis y reaches "
                                   "{:.6g} N m, not less than the weaker thruster selection's torque about it, F_e A = "
                                   "{:.6g} N m",
                                   1.5 * thrust_N, thrust_N)),
            std::string::npos)
      << error;
  // The pulse: 2 theta_d I / (F_e t_p) between 1 and 3 times t_p (I = 9.7 kg m^2 on the diagonal).
  const double deadband_rad = 1.0 * std::numbers::pi / 180.0;
  const double pulse_s = std::sqrt(2.0 * deadband_rad * 9.7 / (2.0 * thrust_N));  // F_e t_p^2 / I = theta_d
  EXPECT_EQ(fit(fmt::format("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 100.0\n"
                            "pulse_s = {}\n", pulse_s)).first,
            "");
  EXPECT_NE(fit(fmt::format("[[maneuver]]\nkind = \"hold\"\ndeadband_deg = 1.0\nrate_limit_deg_per_s = 100.0\n"
                            "pulse_s = {}\n", 1.5 * pulse_s)).first.find("key 'maneuver.deadband_deg' = 1 deg"),
            std::string::npos);
}

/// The [[maneuver]] field table of docs/scenario-format.md, `| kind | `field` | type | unit |
/// default | range | meaning |`, against ManeuverFields: the same fields, types, units, defaults.
// One axis turns about the maneuver axis only: a slew about another is exit 2 naming the entry,
// its line and the field; three axes fly it; "explicit" nozzles not yet.
TEST(TimelineInput, InSingleAxisASlewsAxisIsTheManeuverAxis) {
  const std::string tail = std::string(kSlew) + "[[maneuver]]\nkind = \"slew\"\nangle_deg = 3.0\ncount = 2\naxis = [1.0, 0.0, 0.0]\n";
  const std::string text = WithTimeline(tail);
  const std::string error = ErrorOf(text);
  EXPECT_NE(error.find(fmt::format("t.toml:{}", LineOf(text, "axis = [1.0"))), std::string::npos) << error;
  EXPECT_NE(error.find("[[maneuver]] entry 1 (slew): key 'maneuver.axis' = [1.0, 0.0, 0.0]"), std::string::npos) << error;
  EXPECT_NE(error.find("simulation.attitude = \"three_axis\""), std::string::npos) << error;
  // The maneuver axis itself, given: accepted.
  EXPECT_EQ(ErrorOf(WithTimeline(std::string(kSlew) + "axis = [0.0, 0.0, 2.0]\n")), "");
  // Three axes: accepted.
  const std::string three = Replaced(text, "[simulation]", "[simulation]\nattitude = \"three_axis\"");
  EXPECT_EQ(ErrorOf(three), "");
}

// The replay's schedule is the timeline's: simulation.corrections, correction_interval_s and
// continue_until_depleted = true are refused with it, naming the key and its line.
TEST(TimelineInput, TheReportsScheduleKeysAreNotUsedWithATimeline) {
  for (const std::string key : {"corrections = 5", "correction_interval_s = 100.0", "continue_until_depleted = true"}) {
    std::string text = WithTimeline(kSlew);
    text = WithoutLine(text, "continue_until_depleted = false");
    text = Replaced(text, "[simulation]", "[simulation]\n" + key);
    const std::string error = ErrorOf(text);
    const std::string name = key.substr(0, key.find(' '));
    EXPECT_NE(error.find(fmt::format("t.toml:{}: key 'simulation.{}' with [[maneuver]]", LineOf(text, key), name)),
              std::string::npos)
        << error;
  }
}

TEST(TimelineInput, TheDocumentsFieldTableIsTheLoaders) {
  std::ifstream file(kSource + "/docs/scenario-format.md");
  std::set<std::string> documented;
  const auto trim = [](std::string text) {
    while (!text.empty() && text.back() == ' ') text.pop_back();
    while (!text.empty() && text.front() == ' ') text.erase(0, 1);
    return text;
  };
  for (std::string line; std::getline(file, line);) {
    std::vector<std::string> cells;  // | kind | `field` | type | unit | default | range | meaning |
    for (std::size_t start = 1, bar; (bar = line.find('|', start)) != std::string::npos; start = bar + 1) {
      cells.push_back(trim(line.substr(start, bar - start)));
    }
    if (!line.starts_with("| ") || cells.size() < 7) continue;
    const std::string& kind = cells[0];
    if (kind != "slew" && kind != "hold" && kind != "detumble") continue;
    if (cells[1].size() < 3 || cells[1].front() != '`' || cells[1].back() != '`') continue;
    const std::string field = cells[1].substr(1, cells[1].size() - 2);
    const std::string key = kind + "." + field;
    documented.insert(key);
    const ManeuverField* found = nullptr;
    for (const ManeuverField& f : ManeuverFields()) {
      if (f.kind == kind && f.field == field) found = &f;
    }
    ASSERT_NE(found, nullptr) << "docs/scenario-format.md documents " << key << ", which the loader does not know";
    const std::string type = found->type == KeyType::kVector3           ? "array 3"
                             : found->type == KeyType::kInteger         ? "integer"
                             : found->type == KeyType::kOptimalOrNumber ? "number or \"optimal\""
                                                                        : "number";
    EXPECT_EQ(cells[2], type) << key;
    EXPECT_EQ(cells[3], std::string(found->unit)) << key;
    const std::string default_text = found->presence == Presence::kRequired ? "required"
                                     : found->default_text.empty()          ? "not given"
                                                                            : std::string(found->default_text);
    EXPECT_EQ(cells[4], default_text) << key;
    const std::string range = found->bounds.Describe().empty() ? "not zero" : found->bounds.Describe();
    EXPECT_EQ(cells[5], range) << key;
  }
  for (const ManeuverField& f : ManeuverFields()) {
    EXPECT_TRUE(documented.contains(fmt::format("{}.{}", f.kind, f.field)))
        << "docs/scenario-format.md has no row for [[maneuver]] " << f.kind << "." << f.field;
  }
}

}  // namespace
}  // namespace coldgas
