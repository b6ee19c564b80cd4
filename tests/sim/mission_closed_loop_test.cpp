// simulation.control = "closed_loop" (issue 10): the second jet starts when the angle to go equals
// the braking angle omega^2 / (2 alpha) at the thrust of that instant, and ends when the rate about
// the axis crosses zero. Against open loop (t_1, t_d, t_1) on the default mission replayed past
// the regulator's dropout (simulation.continue_until_depleted = true, 1200 corrections scheduled,
// N_c = 1000: the regulator drops out in correction 1001).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas::sim {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

class Rows final : public MissionRecorder {
 public:
  void OnCorrection(const CorrectionRecord& row) override { rows.push_back(row); }
  std::vector<CorrectionRecord> rows;
};

std::vector<CorrectionRecord> Replay(const std::vector<std::string>& overrides) {
  std::vector<std::string> all = {"simulation.continue_until_depleted=true", "simulation.corrections=1200"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml", all);
  const SizingResult design = SizeDesign(scenario);
  Rows rows;
  ReplayMission(scenario, scenario.simulation, design, rows);
  return rows.rows;
}

double ErrorDeg(const CorrectionRecord& row) { return row.achieved_angle_rad * kDegreesPerRadian - 1.0; }  // delta psi = 1 deg

void CheckClosedAgainstOpen(const std::vector<std::string>& attitude) {
  std::vector<std::string> open_overrides = attitude, closed_overrides = attitude;
  closed_overrides.push_back("simulation.control=closed_loop");
  const std::vector<CorrectionRecord> open = Replay(open_overrides);
  const std::vector<CorrectionRecord> closed = Replay(closed_overrides);
  ASSERT_EQ(open.size(), 1200U);
  ASSERT_EQ(closed.size(), 1200U);
  double regulated_worst = 0.0, dropout_worst = 0.0, open_worst = 0.0, stopped_worst = 0.0;
  for (std::size_t i = 0; i < closed.size(); ++i) {
    const bool regulated = i < 1000;  // the designed N_c: p = p_f as the last jet of 1000 ends
    ASSERT_EQ(open[i].regulated, regulated) << i + 1;
    ASSERT_EQ(closed[i].regulated, regulated) << i + 1;
    if (regulated) {
      // While the regulator holds p_0b, alpha is constant through the second jet: the braking
      // event lands the turn on delta psi, to the event's location (~1e-12 relative in time).
      // 1e-9 deg is the bound.
      regulated_worst = std::max(regulated_worst, std::abs(ErrorDeg(closed[i])));
      EXPECT_TRUE(closed[i].supported) << i + 1;
      continue;
    }
    // After the dropout the thrust decays within the jet: every turn is still stopped (the rate
    // about the axis crosses zero: |omega| below 1e-12 deg/s, the event's location) ...
    stopped_worst = std::max(stopped_worst, std::abs(closed[i].end_rate_rad_per_s * kDegreesPerRadian));
    // ... and lands closer than open loop, which falls short by up to the whole angle ...
    EXPECT_LT(std::abs(ErrorDeg(closed[i])), std::abs(ErrorDeg(open[i]))) << i + 1;
    // ... but overshoots: the braking starts at the thrust of that instant, which then decays.
    EXPECT_GT(ErrorDeg(closed[i]), 0.0) << i + 1;
    EXPECT_FALSE(closed[i].supported) << i + 1;  // not within 1e-9 deg of its angle
    dropout_worst = std::max(dropout_worst, std::abs(ErrorDeg(closed[i])));
    open_worst = std::max(open_worst, std::abs(ErrorDeg(open[i])));
  }
  EXPECT_LT(regulated_worst, 1e-9);
  EXPECT_LT(stopped_worst, 1e-12);
  // The measured overshoot right after the dropout (correction 1001): 5.67e-3 deg, against the open
  // loop's 8.69e-3 deg (open loop overshoots there, the weaker second jet; then falls short, down
  // to 5.4e-5 deg of the 1 deg by correction 1200). Bounds at the measured figures + 1 %: a
  // regression check of this control law, not a physical bound.
  EXPECT_LT(dropout_worst, 5.73e-3);
  EXPECT_GT(open_worst, 0.99);
  std::printf("closed loop: regulated worst %.3e deg; after dropout worst %.4e deg (overshoot), open loop worst %.4f deg; "
              "correction 1001: closed %+.4e deg, open %+.4e deg; 1200: closed %+.3e deg, open %+.6f deg\n",
              regulated_worst, dropout_worst, open_worst, ErrorDeg(closed[1000]), ErrorDeg(open[1000]),
              ErrorDeg(closed[1199]), ErrorDeg(open[1199]));
}

TEST(MissionClosedLoop, SingleAxisAgainstOpenLoopPastTheDropout) { CheckClosedAgainstOpen({}); }

TEST(MissionClosedLoop, ThreeAxisAgainstOpenLoopPastTheDropout) {
  CheckClosedAgainstOpen({"simulation.attitude=three_axis"});
}

}  // namespace
}  // namespace coldgas::sim
