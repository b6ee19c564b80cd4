// simulation.rest_attitude = "free" (issue 10): the attitude propagates through the rest under the
// disturbance and the next correction starts from there. Against the exact solution of the single
// axis (a linear system: the free replay is the reset replay plus the start rate carried through),
// and three axes against one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace mission_free_rest_test {

struct Replayed {
  Scenario scenario;
  SizingResult design;
  std::vector<CorrectionRecord> rows;
  MissionResult result;
};

Replayed Replay(const std::vector<std::string>& overrides) {
  Replayed r;
  std::vector<std::string> all = {"simulation.corrections=6", "simulation.disturbance_torque_Nm=2e-7"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  r.scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml", all);
  r.design = SizeDesign(r.scenario);
  MemoryRecorder rows;
  r.result = ReplayMission(r.scenario, r.scenario.simulation, r.design, rows);
  r.rows = rows.rows;
  return r;
}

// psi and omega are polynomials in t in every phase (constant torques), so the free replay is the
// reset one plus the start rate omega_0 carried through the correction: the angle grows by
// omega_0 t_f and the end rate by omega_0, with omega_0 = the previous end rate + (tau_d / I_s)
// (interval - t_f) after the rest. Both replays integrate polynomials exactly (to rounding), so
// 1e-12 of delta psi and of the peak rate bound the rounding of the sums.
TEST(MissionFreeRest, SingleAxisCarriesTheRestsRateIntoTheNextCorrection) {
  const Replayed reset = Replay({});
  const Replayed free = Replay({"simulation.rest_attitude=free"});
  ASSERT_EQ(free.rows.size(), 6U);
  const double t_f = free.design.correction_time_s;
  const double interval_s = free.result.correction_interval_s;
  const double alpha = 2e-7 / free.scenario.satellite.inertia_kgm2;
  const double angle_scale = free.scenario.mission.correction_angle_rad;
  const double rate_scale = angle_scale / (free.design.firing_time_s + free.design.coast_time_s);
  double start_rate = 0.0;
  for (std::size_t i = 0; i < free.rows.size(); ++i) {
    if (i > 0) start_rate = free.rows[i - 1].end_rate_rad_per_s + alpha * (interval_s - t_f);
    EXPECT_NEAR(free.rows[i].achieved_angle_rad, reset.rows[i].achieved_angle_rad + start_rate * t_f, 1e-12 * angle_scale)
        << i + 1;
    EXPECT_NEAR(free.rows[i].end_rate_rad_per_s, reset.rows[i].end_rate_rad_per_s + start_rate, 1e-12 * rate_scale) << i + 1;
    EXPECT_EQ(free.rows[i].end.gas_mass_kg, reset.rows[i].end.gas_mass_kg) << i + 1;  // the tank does not see it
  }
  EXPECT_GT(start_rate * t_f, 1e-3 * angle_scale);  // a visible effect, not rounding
}

// The same in three axes (default tensor, disturbance about z): omega stays on z, phi's kinematics
// is exactly omega, and the rest is cut into pieces of at most 0.5 rad of turn, each a polynomial:
// the three-axis free replay is the single-axis one to 1e-12 relative.
TEST(MissionFreeRest, ThreeAxisFreeRestReproducesTheSingleAxisOne) {
  const Replayed single = Replay({"simulation.rest_attitude=free"});
  const Replayed three = Replay({"simulation.rest_attitude=free", "simulation.attitude=three_axis"});
  ASSERT_EQ(single.rows.size(), three.rows.size());
  // The end rate is what is left of two jets' opposite rate changes: its rounding is relative to
  // the peak rate, not to itself.
  const double rate_scale =
      single.scenario.mission.correction_angle_rad / (single.design.firing_time_s + single.design.coast_time_s);
  for (std::size_t i = 0; i < single.rows.size(); ++i) {
    EXPECT_NEAR(three.rows[i].achieved_angle_rad, single.rows[i].achieved_angle_rad,
                1e-12 * std::abs(single.rows[i].achieved_angle_rad)) << i + 1;
    EXPECT_NEAR(three.rows[i].end_rate_rad_per_s, single.rows[i].end_rate_rad_per_s, 1e-12 * rate_scale) << i + 1;
    EXPECT_LT(three.rows[i].cross_axis_error_rad, 1e-15) << i + 1;
  }
}

// Without a disturbance a free rest changes nothing: each correction ends at rest (its rate is
// rounding, ~1e-18 rad/s) and the next starts there.
TEST(MissionFreeRest, WithoutDisturbanceFreeIsReset) {
  const Replayed reset = Replay({"simulation.disturbance_torque_Nm=0", "simulation.attitude=three_axis"});
  const Replayed free = Replay({"simulation.disturbance_torque_Nm=0", "simulation.attitude=three_axis",
                                "simulation.rest_attitude=free"});
  for (std::size_t i = 0; i < reset.rows.size(); ++i) {
    // A rest of 6.3e4 s at the rounding rate left by the previous correction moves the next one's
    // angle by at most ~1e-13 rad: 1e-10 of delta psi bounds it.
    EXPECT_NEAR(free.rows[i].achieved_angle_rad, reset.rows[i].achieved_angle_rad, 1e-10 * reset.scenario.mission.correction_angle_rad)
        << i + 1;
  }
}

}  // namespace
}  // namespace coldgas::sim
