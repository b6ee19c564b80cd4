// One correction: the bang-coast-bang profile integrated by hand (two parabolic arcs and a line)
// must reach the angle the timing equations promise.

#include <cmath>

#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/maneuver.hpp"

namespace coldgas {
namespace maneuver_test {

const double kAngle = M_PI / 180.0;  // 1 degree

TEST(Maneuver, FiringTimeGivesTheAngleAndTheTimeline) {
  const double b = TimingConstant(9.7, kAngle, 4, 0.8, 0.5);
  EXPECT_NEAR(b, 2.0 * 9.7 * kAngle / (4 * 0.8 * 0.5), 1e-15);
  const CorrectionTiming t = TimingFromFiringTime(0.448, b);
  // Report case 8 prints t_d = 0.024 s, t_f = 0.920 s for t_1 = 0.448 s
  EXPECT_NEAR(t.coast_time_s, 0.024, 0.0006);
  EXPECT_NEAR(t.correction_time_s, 0.920, 0.0006);
  const double alpha = 4 * 0.8 * 0.5 / (2.0 * 9.7);
  // jet: alpha t1^2/2; coast: alpha t1 td; jet: alpha t1^2/2 (by hand)
  const double by_hand = alpha * t.firing_time_s * t.firing_time_s + alpha * t.firing_time_s * t.coast_time_s;
  EXPECT_NEAR(CorrectionAngle(alpha, t.firing_time_s, t.coast_time_s), kAngle, 1e-15);
  EXPECT_NEAR(by_hand, kAngle, 1e-15);
}

TEST(Maneuver, CoastTimeFormIsTheInverse) {
  const double b = TimingConstant(9.7, kAngle, 4, 0.8, 0.5);
  const CorrectionTiming forward = TimingFromFiringTime(0.3, b);
  const CorrectionTiming back = TimingFromCoastTime(forward.coast_time_s, b);  // eq. 4.47a/4.48a
  EXPECT_NEAR(back.firing_time_s, 0.3, 1e-14);
  EXPECT_NEAR(back.correction_time_s, forward.correction_time_s, 1e-14);
  // zero coast: t_1 = sqrt(b)
  EXPECT_NEAR(TimingFromCoastTime(0.0, b).firing_time_s, std::sqrt(b), 1e-15);
}

TEST(Maneuver, AFiringTimeThatOvershootsIsRefused) {
  const double b = TimingConstant(9.7, kAngle, 4, 0.8, 0.5);
  try {
    TimingFromFiringTime(1.1 * std::sqrt(b), b);
    FAIL();
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 4.48");
  }
}

}  // namespace
}  // namespace coldgas
