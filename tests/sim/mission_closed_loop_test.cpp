// simulation.control = "closed_loop" (issue 10): the second jet starts when braking from that
// instant ends the turn on delta psi (the braking replayed ahead from the state, so it anticipates
// the thrust's decay after the regulator's dropout), and ends when the rate about the axis crosses
// zero. Against open loop (t_1, t_d, t_1) on the default mission replayed past the regulator's
// dropout (simulation.continue_until_depleted = true, 1200 corrections scheduled, N_c = 1000: the
// regulator drops out in correction 1001; closed loop goes on while its corrections hold).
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

TEST(MissionClosedLoop, ThreeAxisAgainstOpenLoopPastTheDropout) {
  CheckClosedAgainstOpen({"simulation.attitude=three_axis"});
}

}  // namespace
}  // namespace coldgas::sim
