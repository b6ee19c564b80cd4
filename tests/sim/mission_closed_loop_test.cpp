// simulation.control = "closed_loop" (issue 10): the second jet starts when braking from that
// instant ends the turn on delta psi (the braking replayed ahead from the state, so it anticipates
// the thrust's decay after the regulator's dropout), and ends when the rate about the axis crosses
// zero. Against open loop (t_1, t_d, t_1) on the default mission replayed past the regulator's
// dropout (simulation.continue_until_depleted = true, 1200 corrections scheduled, N_c = 1000: the
// regulator drops out in correction 1001; closed loop goes on while its corrections hold).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace mission_closed_loop_test {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

std::vector<CorrectionRecord> Replay(const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"simulation.continue_until_depleted=true", "simulation.corrections=1200"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml", all);
  const SizingResult design = SizeDesign(scenario);
  MemoryRecorder rows;
  ReplayMission(scenario, scenario.simulation, design, rows);
  return rows.rows;
}

double ErrorDeg(const CorrectionRecord& row) { return row.achieved_angle_rad * kDegreesPerRadian - 1.0; }  // delta psi = 1 deg

void CheckClosedAgainstOpen(const std::vector<std::string>& attitude) {
  std::vector<std::string> open_overrides = attitude, closed_overrides = attitude;
  closed_overrides.push_back("simulation.control=closed_loop");
  const std::vector<CorrectionRecord> open = Replay(open_overrides);
  const std::vector<CorrectionRecord> closed = Replay(closed_overrides);
  ASSERT_EQ(open.size(), 1200U);  // open loop: on to the schedule's end past its failure
  // Closed loop goes on while every turn is stopped on its angle: measured 1221 supported, the
  // 1222nd not (the tank down to 4.7 Pa: its first jet leaves a rate that the coast, capped at
  // half the interval, turns through 0.98864 deg only).
  ASSERT_GT(closed.size(), 1200U);
  ASSERT_LT(closed.size(), 1300U);
  double regulated_worst = 0.0, dropout_worst = 0.0, open_worst = 0.0, stopped_worst = 0.0;
  for (std::size_t i = 0; i + 1 < closed.size(); ++i) {
    const bool regulated = i < 1000;  // the designed N_c: p = p_f as the last jet of 1000 ends
    if (i < open.size()) {
      ASSERT_EQ(open[i].regulated, regulated) << i + 1;
    }
    ASSERT_EQ(closed[i].regulated, regulated) << i + 1;
    // Every correction but the last lands on delta psi: 1e-9 deg is the bound; measured
    // within 1e-15 deg (a few ulps of delta psi: the braking start is located to that, and the
    // braking that follows is the one predicted, from the same state).
    EXPECT_TRUE(closed[i].supported) << i + 1;
    const double error_deg = std::abs(ErrorDeg(closed[i]));
    // ... with the turn stopped (the rate about the axis crossed zero: below 1e-12 deg/s, the
    // event's location) ...
    stopped_worst = std::max(stopped_worst, std::abs(closed[i].end_rate_rad_per_s * kDegreesPerRadian));
    if (regulated) {
      regulated_worst = std::max(regulated_worst, error_deg);
      continue;
    }
    // ... also after the dropout, where the thrust decays within each jet and open loop misses.
    dropout_worst = std::max(dropout_worst, error_deg);
    if (i < open.size()) {
      EXPECT_GT(std::abs(ErrorDeg(open[i])), 1e-6) << i + 1;
      open_worst = std::max(open_worst, std::abs(ErrorDeg(open[i])));
    }
  }
  EXPECT_LT(regulated_worst, 1e-9);
  EXPECT_LT(dropout_worst, 1e-9);
  EXPECT_LT(stopped_worst, 1e-12);
  EXPECT_FALSE(closed.back().supported);
  // The recorded coast is the one flown: t_d while the regulator holds (to the braking start's
  // location), far longer as the thrust fades (measured 8.76 h, the cap, in the last).
  EXPECT_NEAR(closed[0].coast_time_s, open[0].coast_time_s, 1e-9 * open[0].coast_time_s);
  EXPECT_NEAR(closed.back().coast_time_s, 0.5 * 63072.0 - closed.back().firing_time_s, 1e-6);  // 1e-6 s: the stop time, to the ulps of 3e4 s
  // Open loop after the dropout: +8.69e-3 deg at correction 1001 (the weaker second jet
  // overshoots), then short, by 0.99995 deg at 1200 (measured).
  EXPECT_GT(open_worst, 0.99);
  std::printf("closed loop: regulated worst %.3e deg, after dropout worst %.3e deg, %zu corrections, the last %+.6f deg "
              "(supported %d); open loop after dropout worst %.5f deg; correction 1001: closed %+.3e deg, open %+.4e deg; "
              "1200: closed %+.3e deg, open %+.6f deg\n",
              regulated_worst, dropout_worst, closed.size(), ErrorDeg(closed.back()), int{closed.back().supported},
              open_worst, ErrorDeg(closed[1000]), ErrorDeg(open[1000]), ErrorDeg(closed[1199]), ErrorDeg(open[1199]));
}

TEST(MissionClosedLoop, SingleAxisAgainstOpenLoopPastTheDropout) { CheckClosedAgainstOpen({}); }

// Issue 20 item 3: past the depletion an empty tank is a verdict, not a numerical failure. With
// 1335 corrections scheduled (not "until depleted"), closed loop supports the 1221 it does above
// and replays the rest with a tank run down to the mass floor; its second jets, without thrust,
// cannot brake and end where they start (they used to be integrated to their cap, 0.9 of the
// interval, at steps of t_1 + t_d: ARK_TOO_MUCH_WORK at correction 1335). Every row is there, the
// last ones not supported.
TEST(MissionClosedLoop, AnEmptyTankIsAVerdictNotAFailure) {
  const Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml",
                                         {"simulation.control=closed_loop", "simulation.corrections=1335"});
  const SizingResult design = SizeDesign(scenario);
  MemoryRecorder rows;
  const MissionResult result = ReplayMission(scenario, scenario.simulation, design, rows);
  ASSERT_EQ(rows.rows.size(), 1335U);
  EXPECT_EQ(result.termination, Termination::kScheduleCompleted);
  EXPECT_EQ(result.corrections_supported, 1221);
  EXPECT_FALSE(rows.rows.back().supported);
  EXPECT_TRUE(result.tank_exhausted_time_s.has_value());
}

// A disturbance along the turn (simulation.disturbance_torque_Nm = 0.08 N m, 1/10 of the couples'
// C = (N_b/2) F_e R_a = 0.8 N m) that makes braking overshoot as soon as it may: the first jet turns
// the satellite by (C + tau_d) t_1^2 / (2 I) and leaves the rate (C + tau_d) t_1 / I, which braking
// at C - tau_d stops after (C + tau_d)^2 t_1^2 / (2 I (C - tau_d)) more: past delta psi = C t_1 (t_1 +
// t_d) / I (eq. 2.11) where tau_d / C > t_d / (2 t_1 + t_d) (0.0264 for the default design). Every
// correction then overshoots by that closed form and none is supported; the replay says so, the
// first (correction 1), by how much, and why: the disturbance against the couples' torque. The
// thrust is regulated (F_e) in both jets and the attitude a polynomial the explicit method
// integrates exactly; the turn's stop is located to a few ulps of time where the angle is
// stationary: 1e-12 relative is rounding. (Before: "corrections supported 0" and nothing else;
// MissionResult::first_unsupported did not exist.) At 0.02 N m (0.025 of C, below the bound) every
// correction is supported and nothing is said.
TEST(MissionClosedLoop, ABrakingThatOvershootsAtOnceSaysWhy) {
  const std::vector<std::string> overrides = {"simulation.control=closed_loop", "simulation.corrections=2",
                                              "simulation.disturbance_torque_Nm=0.08"};
  for (const char* attitude : {"simulation.attitude=single_axis", "simulation.attitude=three_axis"}) {
    SCOPED_TRACE(attitude);
    std::vector<std::string> all = overrides;
    all.push_back(attitude);
    const Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml", all);
    const SizingResult design = SizeDesign(scenario);
    MemoryRecorder rows;
    const MissionResult result = ReplayMission(scenario, scenario.simulation, design, rows);
    EXPECT_EQ(result.corrections_supported, 0);
    ASSERT_TRUE(result.first_unsupported.has_value());
    const MissionResult::Unsupported& first = *result.first_unsupported;
    EXPECT_EQ(first.correction, 1);
    const double couple_Nm = 0.5 * scenario.thrusters.count * design.thrust_N * scenario.satellite.thruster_arm_m;
    const double tau_Nm = 0.08, t1 = design.firing_time_s, inertia = scenario.satellite.inertia_kgm2;
    const double angle_rad = (couple_Nm + tau_Nm) * t1 * t1 / (2.0 * inertia) +
                             std::pow((couple_Nm + tau_Nm) * t1, 2) / (2.0 * inertia * (couple_Nm - tau_Nm));
    EXPECT_LT(std::abs(first.achieved_angle_deg / (angle_rad * kDegreesPerRadian) - 1.0), 1e-12);
    EXPECT_LT(std::abs(first.angle_error_deg - (angle_rad * kDegreesPerRadian - 1.0)), 1e-12);
    EXPECT_GT(first.angle_error_deg, 0.15);  // 0.159 deg past
    const std::string& why = first.reason;
    EXPECT_NE(why.find("correction 1 stopped its turn at"), std::string::npos) << why;
    EXPECT_NE(why.find("braking as soon as its first jet ended already stops the turn"), std::string::npos) << why;
    EXPECT_NE(why.find("the disturbance torque 0.08 N m about the slew's axis (along the turn) is 0.1 of the couples'"),
              std::string::npos) << why;
    EXPECT_NE(why.find(fmt::format("above t_d / (2 t_1 + t_d) = {:.4g}", design.coast_time_s / (2.0 * t1 + design.coast_time_s))),
              std::string::npos) << why;
  }
  const Scenario below = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml",
                                      {"simulation.control=closed_loop", "simulation.corrections=2",
                                       "simulation.disturbance_torque_Nm=0.02"});
  MemoryRecorder rows;
  const MissionResult result = ReplayMission(below, below.simulation, SizeDesign(below), rows);
  EXPECT_EQ(result.corrections_supported, 2);
  EXPECT_FALSE(result.first_unsupported.has_value());
}

TEST(MissionClosedLoop, ThreeAxisAgainstOpenLoopPastTheDropout) {
  CheckClosedAgainstOpen({"simulation.attitude=three_axis"});
}

}  // namespace
}  // namespace coldgas::sim
