// The replay in three axes (simulation.attitude = "three_axis", issue 10) against the single-axis
// replay it must reduce to: with the couples layout about a principal axis, the rigid body turns
// about that axis alone, and gas, pressure and angle must be the single-axis ones.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace mission_three_axis_test {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

std::string ScenarioPath(const std::string& name) { return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/" + name; }

struct Replayed {
  MemoryRecorder recorder;
  MissionResult result;
};

Replayed Replay(const std::string& name, const std::vector<std::string>& overrides) {
  const Scenario scenario = LoadScenario(ScenarioPath(name), overrides);
  const SizingResult design = SizeDesign(scenario);
  Replayed run;
  run.result = ReplayMission(scenario, scenario.simulation, design, run.recorder);
  return run;
}

double Relative(double value, double reference) {
  return reference == 0.0 ? std::abs(value) : std::abs(value - reference) / std::abs(reference);
}

const char* const kReportCases[] = {
    "inpe3638/case01.toml", "inpe3638/case02.toml", "inpe3638/case03.toml", "inpe3638/case04.toml",
    "inpe3638/case05.toml", "inpe3638/case06.toml", "inpe3638/case07.toml", "inpe3638/case08.toml",
    "inpe3638/case09.toml", "inpe3638/case10.toml"};

// The test: couples in three_axis reproduce single_axis on the ten report cases, gas,
// pressure and angle at every correction to 1e-12 relative. The default tensor is I_s on the
// diagonal and the couples torque about z, so omega stays on z and q = (cos psi/2, 0, 0, sin psi/2):
// the two replays integrate the same tank equations, and the attitude to the same tolerance
// (relative 1e-12). A tolerance of 1e-12 relative is then what "the same to the integrator's
// accuracy" means; the tank states differ only through the steps the integrator chooses.
TEST(MissionThreeAxis, CouplesReproduceSingleAxisOnTheTenReportCases) {
  for (const char* name : kReportCases) {
    const Replayed single = Replay(name, {});
    const Replayed three = Replay(name, {"simulation.attitude=three_axis"});
    ASSERT_EQ(single.recorder.rows.size(), three.recorder.rows.size()) << name;
    double worst_gas = 0.0, worst_pressure = 0.0, worst_angle = 0.0, worst_swing_deg = 0.0;
    for (std::size_t i = 0; i < single.recorder.rows.size(); ++i) {
      const CorrectionRecord& a = single.recorder.rows[i];
      const CorrectionRecord& b = three.recorder.rows[i];
      worst_gas = std::max({worst_gas, Relative(b.end.gas_mass_kg, a.end.gas_mass_kg), Relative(b.gas_used_kg, a.gas_used_kg)});
      worst_pressure = std::max({worst_pressure, Relative(b.end.pressure_Pa, a.end.pressure_Pa),
                                 Relative(b.start.pressure_Pa, a.start.pressure_Pa)});
      worst_angle = std::max(worst_angle, Relative(b.achieved_angle_rad, a.achieved_angle_rad));
      worst_swing_deg = std::max(worst_swing_deg, b.cross_axis_error_rad * kDegreesPerRadian);
      EXPECT_EQ(a.regulated, b.regulated) << name << " correction " << a.index;
      EXPECT_EQ(b.supported, b.regulated) << name << " correction " << a.index;
    }
    EXPECT_LT(worst_gas, 1e-12) << name;
    EXPECT_LT(worst_pressure, 1e-12) << name;
    EXPECT_LT(worst_angle, 1e-12) << name;
    // omega stays on z, phi_x = phi_y = 0 exactly: the swing is rounding in the swing-twist
    // product (w (-z/n) + z (w/n), a few ulps of 1), far below any physical cross-axis error.
    EXPECT_LT(worst_swing_deg, 1e-13) << name;
    EXPECT_EQ(single.result.corrections_supported, three.result.corrections_supported) << name;
    std::printf("%s: worst relative gas %.2g, pressure %.2g, angle %.2g, swing %.2g deg; steps %lld vs %lld\n", name, worst_gas,
                worst_pressure, worst_angle, worst_swing_deg, static_cast<long long>(single.result.counters.steps),
                static_cast<long long>(three.result.counters.steps));
  }
}

TEST(MissionThreeAxis, RecordsTheNewFieldsInBothModels) {
  const Replayed single = Replay("default.toml", {"simulation.corrections=3"});
  for (const CorrectionRecord& row : single.recorder.rows) {
    EXPECT_EQ(row.cross_axis_error_rad, 0.0);
    EXPECT_EQ(row.end_body_rate_rad_per_s, std::abs(row.end_rate_rad_per_s));
    EXPECT_TRUE(std::isnan(row.delta_v_m_per_s));  // no satellite.mass_kg
    EXPECT_TRUE(row.supported);
  }
  const Replayed three = Replay("default.toml", {"simulation.corrections=3", "simulation.attitude=three_axis",
                                            "satellite.mass_kg=150", "simulation.output=full"});
  for (const CorrectionRecord& row : three.recorder.rows) {
    EXPECT_EQ(row.delta_v_m_per_s, 0.0);  // couples: no net force
  }
  ASSERT_FALSE(three.recorder.samples.empty());
  for (const Sample& sample : three.recorder.samples) {
    ASSERT_TRUE(sample.three_axis);
    const double norm = std::hypot(std::hypot(sample.quaternion[0], sample.quaternion[1]),
                                   std::hypot(sample.quaternion[2], sample.quaternion[3]));
    EXPECT_NEAR(norm, 1.0, 1e-12);  // the rigid body's norm bound (tests/sim/rigid_body_test.cpp)
  }
  ASSERT_TRUE(three.result.max_delta_v_m_per_s.has_value());
  EXPECT_EQ(*three.result.max_delta_v_m_per_s, 0.0);
}

// thrusters.couple_axis (issue 26): a slew of 15 deg about z on a small satellite (I = 0.5 kg m^2 on
// the diagonal) whose tensor has a product of inertia I_xz = 0.05 kg m^2, so z is not principal.
// Couples along the correction axis tip it by 1.51 deg a slew (the number; to first order
// the swing is (I_xz / I) delta psi = 1.50 deg, since I^-1 z leans off z by I_xz / I: 1 % apart, the
// rest the gyroscopic term); couples along I a leave 0.26 deg, the gyroscopic term alone (omega x
// I omega, second order in the slew: 1.15e-3 deg for a 1 deg slew, (1/15)^2 of 0.26, checked to 10 %).
// The figures have three digits: 5e-3 deg.
TEST(MissionThreeAxis, CouplesAlongIaDoNotTipANonPrincipalSlewAxis) {
  const std::vector<std::string> slew = {"simulation.attitude=three_axis", "simulation.corrections=2",
                                         "satellite.inertia_kgm2=0.5", "mission.correction_angle_deg=15",
                                         "satellite.inertia_tensor_kgm2=[[0.5, 0, 0.05], [0, 0.5, 0], [0.05, 0, 0.5]]"};
  std::vector<std::string> along_a = slew, along_ia = slew;
  along_ia.push_back("thrusters.couple_axis=inertia");
  const double tip_a = Replay("default.toml", along_a).result.max_cross_axis_error_deg;
  const double tip_ia = Replay("default.toml", along_ia).result.max_cross_axis_error_deg;
  EXPECT_NEAR(tip_a, 1.51, 5e-3);
  EXPECT_NEAR(tip_ia, 0.26, 5e-3);
  EXPECT_NEAR(tip_a, 0.05 / 0.5 * 15.0, 0.02 * 1.5);  // the first-order lean, to 2 %
  // Second order: a slew of 1 deg tips (1/15)^2 as much along I a.
  std::vector<std::string> small = along_ia;
  small[3] = "mission.correction_angle_deg=1";
  EXPECT_NEAR(Replay("default.toml", small).result.max_cross_axis_error_deg, tip_ia / 225.0, 0.1 * tip_ia / 225.0);
  // About a principal axis (no product) both are the same replay, bit for bit.
  std::vector<std::string> principal = {"simulation.attitude=three_axis", "simulation.corrections=2"};
  std::vector<std::string> principal_ia = principal;
  principal_ia.push_back("thrusters.couple_axis=inertia");
  EXPECT_EQ(Replay("default.toml", principal).recorder.rows.back().end.pressure_Pa,
            Replay("default.toml", principal_ia).recorder.rows.back().end.pressure_Pa);
  EXPECT_EQ(Replay("default.toml", principal).result.final_angle_deg,
            Replay("default.toml", principal_ia).result.final_angle_deg);
}

// Explicit nozzles give their own torque: aiming couples along I a there is bad input, naming the key.
TEST(MissionThreeAxis, CoupleAxisInertiaNeedsTheCouplesLayout) {
  try {
    LoadScenario(ScenarioPath("examples/three_axis_tilted.toml"), {"thrusters.couple_axis=inertia"});
    FAIL() << "no ScenarioError";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("key 'thrusters.couple_axis' = \"inertia\""), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace coldgas::sim
