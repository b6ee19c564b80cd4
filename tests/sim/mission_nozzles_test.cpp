// thrusters.layout = "explicit" ([[thrusters.nozzle]], issue 10): the report's couples written out
// as nozzles reproduce the couples layout, and one nozzle tilted out of the plane gives the
// cross-axis error of the small-angle closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"
#include "tests/scenario/loader_support.hpp"

namespace coldgas::sim {
namespace mission_nozzles_test {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

using test_scenario::DefaultText;

/// Case 8 (scenarios/default.toml: N_b = 4, R_a = 0.5 m) with its couples written out as nozzles
/// at (+-R_a, 0, 0) firing along -+y, the first jet's nozzle at +R_a tilted by `tilt_rad` out of
/// the plane (towards +z).
std::string ExplicitCase8(double tilt_rad) {
  std::string text = DefaultText();
  text.insert(text.find("[thrusters]\n") + 12, "layout = \"explicit\"\n");
  text += fmt::format(R"(
[[thrusters.nozzle]]
position_m = [0.5, 0.0, 0.0]
direction = [0.0, {}, {}]
jet = "first"

[[thrusters.nozzle]]
position_m = [-0.5, 0.0, 0.0]
direction = [0.0, -1.0, 0.0]
jet = "first"

[[thrusters.nozzle]]
position_m = [0.5, 0.0, 0.0]
direction = [0.0, -1.0, 0.0]
jet = "second"

[[thrusters.nozzle]]
position_m = [-0.5, 0.0, 0.0]
direction = [0.0, 1.0, 0.0]
jet = "second"
)",
                      std::cos(tilt_rad), std::sin(tilt_rad));
  return text;
}

struct Replayed {
  Scenario scenario;
  SizingResult design;
  MemoryRecorder recorder;
  MissionResult result;
};

Replayed Replay(const std::string& text, const std::vector<std::string>& overrides) {
  Replayed r;
  r.scenario = ParseScenario(text, "case8_explicit.toml", overrides);
  r.design = SizeDesign(r.scenario);
  r.result = ReplayMission(r.scenario, r.scenario.simulation, r.design, r.recorder);
  return r;
}

const std::vector<std::string> kThreeAxis = {"simulation.attitude=three_axis", "simulation.corrections=20",
                                             "satellite.mass_kg=150"};

// The couples as four nozzles: the same torque (2 F R_a about z), no net force, so the same
// corrections as the couples layout: the angle to 1e-12 relative (the replay's tolerance; the
// explicit layout integrates three more states, the impulse, which are 0 here), and no delta-v.
TEST(MissionNozzles, CouplesWrittenOutAsNozzlesReproduceTheCouplesLayout) {
  const Replayed couples = Replay(DefaultText(), kThreeAxis);
  const Replayed nozzles = Replay(ExplicitCase8(0.0), kThreeAxis);
  ASSERT_EQ(couples.recorder.rows.size(), nozzles.recorder.rows.size());
  for (std::size_t i = 0; i < couples.recorder.rows.size(); ++i) {
    const CorrectionRecord& a = couples.recorder.rows[i];
    const CorrectionRecord& b = nozzles.recorder.rows[i];
    EXPECT_NEAR(b.achieved_angle_rad, a.achieved_angle_rad, 1e-12 * a.achieved_angle_rad) << a.index;
    EXPECT_NEAR(b.end.gas_mass_kg, a.end.gas_mass_kg, 1e-12 * a.end.gas_mass_kg) << a.index;
    EXPECT_EQ(b.cross_axis_error_rad, 0.0) << a.index;
    EXPECT_EQ(b.delta_v_m_per_s, 0.0) << a.index;
  }
}

// One nozzle of the first jet tilted by eps out of the plane: its thrust F (cos eps y + sin eps z)
// at r = R_a x adds the torque -F R_a sin eps about y during the first jet only. With the default
// tensor (I_s about every axis, so Euler's equations do not couple the axes), the rate about y
// grows to alpha_y t_1, alpha_y = F R_a sin(eps) / I_s, and the axis tips by
//   theta = alpha_y t_1^2 / 2 + alpha_y t_1 t_d + alpha_y t_1 t_1 = alpha_y t_1 (3 t_1 / 2 + t_d)
// by the end of the correction (first jet, coast, second jet). That is the small-angle closed
// form: it adds the rotations about y and z as if they commuted. Its error is second order in the
// angles: relative O(eps) from the tilt's own pull on the turn (the first jet's couple is
// F R_a (1 + cos eps)) and O(delta psi^2) from the finite twist (the swing of exp(phi) is
// |phi_perp| tan(psi/2)/(psi/2), 1 + psi^2/12 = 1 + 2.5e-5 for delta psi = 1 deg).
/// The relative error of the closed form for the first correction, at the tilt and the correction angle.
double ClosedFormError(double tilt_deg, double correction_angle_deg, bool print) {
  {
    const double tilt_rad = tilt_deg / kDegreesPerRadian;
    std::vector<std::string> overrides = kThreeAxis;
    overrides.push_back(fmt::format("mission.correction_angle_deg={}", correction_angle_deg));
    const Replayed r = Replay(ExplicitCase8(tilt_rad), overrides);
    const double thrust_N = r.design.thrust_N;
    const double t1 = r.design.firing_time_s;
    const double td = r.design.coast_time_s;
    const double alpha = thrust_N * r.scenario.satellite.thruster_arm_m * std::sin(tilt_rad) / r.scenario.satellite.inertia_kgm2;
    const double closed_deg = alpha * t1 * (1.5 * t1 + td) * kDegreesPerRadian;
    const double replay_deg = r.recorder.rows.front().cross_axis_error_rad * kDegreesPerRadian;
    const double relative = (replay_deg - closed_deg) / closed_deg;
    if (print) {
      std::printf("tilt %.2f deg, delta psi %.1f deg: cross-axis error %.9e deg, closed form %.9e deg, relative %.4e; "
                  "delta-v %.3e m/s\n",
                  tilt_deg, correction_angle_deg, replay_deg, closed_deg, relative, r.recorder.rows.front().delta_v_m_per_s);
    }
    return relative;
  }
}

TEST(MissionNozzles, TiltedNozzleCrossAxisErrorMatchesTheSmallAngleClosedForm) {
  // Case 8 (delta psi = 1 deg), a 1 deg tilt: the figure of the issue.
  const double case8 = ClosedFormError(1.0, 1.0, true);
  // The measured order: the error does not move with the tilt (O(eps) below 1e-7 relative: the
  // tilt changes the turn's couple only at second order, 1 - cos eps) ...
  const double small_tilt = ClosedFormError(0.01, 1.0, true);
  EXPECT_NEAR(small_tilt, case8, 1e-7);
  // ... and grows as delta psi^2 (x 4.00 for twice the angle, x 100 for ten times: second order;
  // the 1 % band allows the next term, O(delta psi^4) / O(delta psi^2) ~ delta psi^2 ~ 1e-2 at 10 deg).
  const double double_angle = ClosedFormError(1.0, 2.0, true);
  const double ten_times = ClosedFormError(1.0, 10.0, true);
  EXPECT_NEAR(double_angle / case8, 4.0, 0.04);
  EXPECT_NEAR(ten_times / case8, 100.0, 1.0);
  // The closed form neglects exactly that: at 1 deg it is 1.5e-5 relative (the replay's own
  // accuracy, 1e-12, is far below), negative: the axis tips less than the commuting sum says,
  // since the body's y axis turns with the twist while the tilt pushes.
  EXPECT_LT(case8, 0.0);
  EXPECT_LT(std::abs(case8), 2e-5);
}

// scenarios/examples/three_axis_tilted.toml does what its header says (20 of its corrections: each
// is the same to the tank's slow decay). Bounds: the measured figures +-1 % (a regression check of
// the example's description; the physics of each part is checked above and in the closed-loop test).
// Issue 20 item 3: an explicit layout whose second jet fires the same way as the first cannot
// brake. In closed loop that is the verdict "turn not stopped" at the second jet's start (it was
// a jet accelerating the turn, integrated to its cap of 0.9 of the interval at steps of t_1 + t_d:
// ARK_TOO_MUCH_WORK at correction 1); in open loop the correction ends far from its angle (the
// second jet doubles the rate instead of stopping it).
TEST(MissionNozzles, ASecondJetThatCannotBrakeIsAVerdict) {
  std::string text = ExplicitCase8(0.0);
  // The second jet's nozzles turned round: the same torque as the first jet's.
  const std::string second = "direction = [0.0, -1.0, 0.0]\njet = \"second\"";
  const std::string second_other = "direction = [0.0, 1.0, 0.0]\njet = \"second\"";
  const std::size_t a = text.find(second), b = text.find(second_other);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  text.replace(b, second_other.size(), "direction = [0.0, -1.0, 0.0]\njet = \"second\"");
  text.replace(a, second.size(), "direction = [0.0, 1.0, 0.0]\njet = \"second\"");
  std::vector<std::string> closed = kThreeAxis;
  closed.push_back("simulation.control=closed_loop");
  closed.push_back("simulation.corrections=3");
  const Replayed r = Replay(text, closed);
  ASSERT_EQ(r.recorder.rows.size(), 3U);
  EXPECT_EQ(r.result.corrections_supported, 0);
  for (const CorrectionRecord& row : r.recorder.rows) EXPECT_FALSE(row.supported) << row.index;
  const Replayed open = Replay(text, kThreeAxis);
  EXPECT_GT(open.recorder.rows.front().achieved_angle_rad * kDegreesPerRadian, 1.5);  // 1 deg asked (measured 1.95)
}

TEST(MissionNozzles, TheThreeAxisExampleDoesWhatItsHeaderSays) {
  const std::string path = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/examples/three_axis_tilted.toml";
  const Scenario scenario = LoadScenario(path, {"simulation.corrections=20"});
  const SizingResult design = SizeDesign(scenario);
  MemoryRecorder rows;
  const MissionResult result = ReplayMission(scenario, scenario.simulation, design, rows);
  EXPECT_EQ(result.corrections_supported, 20);
  EXPECT_LT(result.max_correction_error_deg, 1e-9);  // closed loop: on its angle
  EXPECT_NEAR(result.max_cross_axis_error_deg, 0.02195, 0.01 * 0.02195);
  ASSERT_TRUE(result.max_delta_v_m_per_s.has_value());
  EXPECT_NEAR(*result.max_delta_v_m_per_s, 4.170e-5, 0.01 * 4.170e-5);
}

}  // namespace
}  // namespace coldgas::sim
