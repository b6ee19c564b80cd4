// The keys of the attitude in three axes (issue 10) through the loader: arrays, their checks and
// messages (file:line, key, value, what was expected), their defaults, and --set of an array.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace coldgas {
namespace scenario_three_axis_test {

std::string DefaultPath() { return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml"; }

std::string DefaultText() {
  std::ifstream file(DefaultPath());
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// The default scenario with `line` put in right under the header of `section`; the 1-based line
/// number it lands on in `*at`.
std::string WithLine(const std::string& section, const std::string& line, int* at) {
  std::string text = DefaultText();
  const std::string header = "[" + section + "]\n";
  std::size_t where = text.find(header);
  if (where == std::string::npos) {
    text += "\n" + header;
    where = text.find(header);
  }
  where += header.size();
  *at = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(where), '\n'));
  text.insert(where, line + "\n");
  return text;
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(text, "x.toml", overrides);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "(accepted)";
}

/// The default in three axes with an explicit layout of four nozzles: the first jet's two at
/// `first_positions` firing along `first_directions`, the second jet's the report's couple.
std::string ExplicitLayout(const std::array<std::string, 2>& first_positions, const std::array<std::string, 2>& first_directions) {
  std::string text = DefaultText();
  text.insert(text.find("[thrusters]\n") + 12, "layout = \"explicit\"\n");
  text.insert(text.find("\n", text.find("[simulation]")) + 1, "attitude = \"three_axis\"\n");
  for (int i = 0; i < 2; ++i) {
    text += "\n[[thrusters.nozzle]]\nposition_m = " + first_positions[i] + "\ndirection = " + first_directions[i] +
            "\njet = \"first\"\n";
  }
  text += "\n[[thrusters.nozzle]]\nposition_m = [0.5, 0.0, 0.0]\ndirection = [0.0, -1.0, 0.0]\njet = \"second\"\n";
  text += "\n[[thrusters.nozzle]]\nposition_m = [-0.5, 0.0, 0.0]\ndirection = [0.0, 1.0, 0.0]\njet = \"second\"\n";
  return text;
}

// Issue 20 item 3: a first jet that gives no torque about the correction axis (z here) cannot
// turn the satellite: exit 2 naming the nozzles and their lines (it used to fail in the replay, at
// correction 1). At the centre of mass, radial (thrust along the arm), and a torque about another
// axis (y); the report's couple passes.
TEST(ScenarioThreeAxis, AFirstJetWithoutTorqueAboutTheAxisIsRefused) {
  const std::array<std::string, 2> couple_positions = {"[0.5, 0.0, 0.0]", "[-0.5, 0.0, 0.0]"};
  const std::array<std::string, 2> couple_directions = {"[0.0, 1.0, 0.0]", "[0.0, -1.0, 0.0]"};
  EXPECT_EQ(ErrorOf(ExplicitLayout(couple_positions, couple_directions)), "(accepted)");
  const std::vector<std::pair<std::array<std::string, 2>, std::array<std::string, 2>>> cannot = {
      {{"[0.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]"}, couple_directions},      // at the centre of mass
      {couple_positions, {"[1.0, 0.0, 0.0]", "[-1.0, 0.0, 0.0]"}},      // radial
      {couple_positions, {"[0.0, 0.0, 1.0]", "[0.0, 0.0, -1.0]"}},      // a torque about y
      {couple_positions, {"[0.0, -1.0, 0.0]", "[0.0, 1.0, 0.0]"}},      // about -z: the wrong way
  };
  for (const auto& [positions, directions] : cannot) {
    const std::string error = ErrorOf(ExplicitLayout(positions, directions));
    EXPECT_NE(error.find("x.toml:"), std::string::npos) << error;
    EXPECT_NE(error.find("key 'thrusters.nozzle'"), std::string::npos) << error;
    EXPECT_NE(error.find("the first jet (nozzles 1 at line"), std::string::npos) << error;
    EXPECT_NE(error.find("mission.correction_axis"), std::string::npos) << error;
  }
}

TEST(ScenarioThreeAxis, DefaultsAreTheSingleAxisModel) {
  const Scenario scenario = LoadScenario(DefaultPath());
  EXPECT_EQ(scenario.simulation.attitude, AttitudeModel::kSingleAxis);
  EXPECT_FALSE(scenario.simulation.inertia_tensor_kgm2.has_value());
  EXPECT_EQ(scenario.simulation.correction_axis, (std::array<double, 3>{0.0, 0.0, 1.0}));
  EXPECT_FALSE(scenario.simulation.disturbance_torque_body_Nm.has_value());
  EXPECT_FALSE(scenario.simulation.satellite_mass_kg.has_value());
}

TEST(ScenarioThreeAxis, ReadsTheArraysAndNormalisesTheAxis) {
  int line = 0;
  const Scenario base = ParseScenario(WithLine("satellite", "inertia_tensor_kgm2 = [[10.0, 0.5, 0], [0.5, 9, -0.2], [0, -0.2, 7]]\nmass_kg = 120", &line), "x.toml",
                                      {"mission.correction_axis=[3, 0, 4]", "simulation.attitude=three_axis",
                                       "simulation.disturbance_torque_Nm=[1e-5, 0, -2e-5]"});
  EXPECT_EQ(base.simulation.attitude, AttitudeModel::kThreeAxis);
  ASSERT_TRUE(base.simulation.inertia_tensor_kgm2.has_value());
  EXPECT_EQ((*base.simulation.inertia_tensor_kgm2)[1], 0.5);
  EXPECT_EQ((*base.simulation.inertia_tensor_kgm2)[7], -0.2);
  EXPECT_DOUBLE_EQ(base.simulation.correction_axis[0], 0.6);  // [3, 0, 4] / 5: exact to rounding
  EXPECT_DOUBLE_EQ(base.simulation.correction_axis[2], 0.8);
  ASSERT_TRUE(base.simulation.disturbance_torque_body_Nm.has_value());
  EXPECT_EQ((*base.simulation.disturbance_torque_body_Nm)[2], -2e-5);
  EXPECT_EQ(base.simulation.satellite_mass_kg, 120.0);
  // The text kept in the result files reads back as the same scenario (the --set arrays written in).
  const Scenario again = ParseScenario(base.text, "again.toml");
  EXPECT_EQ(again.simulation.correction_axis, base.simulation.correction_axis);
  EXPECT_EQ(again.simulation.disturbance_torque_body_Nm, base.simulation.disturbance_torque_body_Nm);
  // A number stays a number: about the correction axis.
  const Scenario number = LoadScenario(DefaultPath(), {"simulation.disturbance_torque_Nm=1e-4"});
  EXPECT_EQ(number.simulation.disturbance_torque_Nm, 1e-4);
  EXPECT_FALSE(number.simulation.disturbance_torque_body_Nm.has_value());
}

TEST(ScenarioThreeAxis, BadInertiaTensorsAreRefusedWithTheirLine) {
  int line = 0;
  const std::string asymmetric = WithLine("satellite", "inertia_tensor_kgm2 = [[10, 0.5, 0], [0, 9, 0], [0, 0, 7]]", &line);
  EXPECT_EQ(ErrorOf(asymmetric),
            "x.toml:" + std::to_string(line) + ": key 'satellite.inertia_tensor_kgm2' = [[10, 0.5, 0], [0, 9, 0], [0, 0, 7]]: "
            "expected a symmetric (to 1e-12 of its largest entry) positive definite inertia tensor");
  const std::string indefinite = WithLine("satellite", "inertia_tensor_kgm2 = [[1, 2, 0], [2, 1, 0], [0, 0, 3]]", &line);
  EXPECT_NE(ErrorOf(indefinite).find("x.toml:" + std::to_string(line) + ": key 'satellite.inertia_tensor_kgm2'"),
            std::string::npos) << ErrorOf(indefinite);
  const std::string flat = WithLine("satellite", "inertia_tensor_kgm2 = [10, 9, 7]", &line);
  EXPECT_EQ(ErrorOf(flat), "x.toml:" + std::to_string(line) +
                               ": key 'satellite.inertia_tensor_kgm2' = [10, 9, 7]: expected a 3x3 array of finite "
                               "numbers [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]");
  const std::string text_entry = WithLine("satellite", "inertia_tensor_kgm2 = [[10, 0, 0], [0, \"9\", 0], [0, 0, 7]]", &line);
  EXPECT_NE(ErrorOf(text_entry).find("x.toml:" + std::to_string(line)), std::string::npos) << ErrorOf(text_entry);
  const std::string number = WithLine("satellite", "inertia_tensor_kgm2 = 9.7", &line);
  EXPECT_NE(ErrorOf(number).find("key 'satellite.inertia_tensor_kgm2' = 9.7: expected a 3x3 array"), std::string::npos)
      << ErrorOf(number);
}

TEST(ScenarioThreeAxis, BadAxesAndTorquesAreRefused) {
  int line = 0;
  const std::string zero = WithLine("mission", "correction_axis = [0, 0.0, 0]", &line);
  EXPECT_EQ(ErrorOf(zero), "x.toml:" + std::to_string(line) +
                               ": key 'mission.correction_axis' = [0, 0.0, 0]: expected a non-zero vector [x, y, z] (the "
                               "axis every correction turns about, normalised on loading)");
  const std::string two = WithLine("mission", "correction_axis = [0, 1]", &line);
  EXPECT_EQ(ErrorOf(two), "x.toml:" + std::to_string(line) +
                              ": key 'mission.correction_axis' = [0, 1]: expected an array of 3 finite numbers [x, y, z]");
  EXPECT_EQ(ErrorOf(DefaultText(), {"simulation.disturbance_torque_Nm=[0, 0, 1e3]"}),
            "x.toml: --set simulation.disturbance_torque_Nm=[0, 0, 1e3]: key 'simulation.disturbance_torque_Nm' = "
            "[0, 0, 1000.0]: expected a number in [-100, 100], or an array of 3 such numbers [x, y, z]");
  EXPECT_EQ(ErrorOf(DefaultText(), {"mission.correction_axis=z"}),
            "x.toml: --set mission.correction_axis=z: key 'mission.correction_axis' = z: expected an array of 3 finite "
            "numbers [x, y, z]");
  EXPECT_EQ(ErrorOf(DefaultText(), {"simulation.attitude=3d"}),
            "x.toml: --set simulation.attitude=3d: key 'simulation.attitude' = \"3d\": expected one of \"single_axis\", "
            "\"three_axis\"");
}

/// The default scenario with thrusters.layout = "explicit" and these nozzle entries (three axes
/// by --set: kThree).
std::string WithNozzles(const std::vector<std::string>& entries) {
  std::string text = DefaultText();
  text.insert(text.find("[thrusters]\n") + 12, "layout = \"explicit\"\n");
  for (const std::string& entry : entries) text += "\n[[thrusters.nozzle]]\n" + entry + "\n";
  return text;
}

/// The 1-based line of the n-th (from 1) "[[thrusters.nozzle]]" header in `text`, plus `offset`.
int NozzleLine(const std::string& text, int n, int offset = 0) {
  std::size_t at = 0;
  for (int i = 0; i < n; ++i) at = text.find("[[thrusters.nozzle]]", i == 0 ? 0 : at + 1);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n')) + offset;
}

const std::vector<std::string> kThree = {"simulation.attitude=three_axis"};
const std::string kFirstA = "position_m = [0.5, 0, 0]\ndirection = [0, 1, 0]\njet = \"first\"";
const std::string kFirstB = "position_m = [-0.5, 0, 0]\ndirection = [0, -1, 0]\njet = \"first\"";
const std::string kSecondA = "position_m = [0.5, 0, 0]\ndirection = [0, -2, 0]\njet = \"second\"";
const std::string kSecondB = "position_m = [-0.5, 0, 0]\ndirection = [0, 1, 0]\njet = \"second\"";

TEST(ScenarioThreeAxis, ReadsTheNozzlesAndNormalisesTheirDirections) {
  const Scenario scenario = ParseScenario(WithNozzles({kFirstA, kFirstB, kSecondA, kSecondB}), "x.toml", kThree);
  EXPECT_EQ(scenario.simulation.layout, ThrusterLayout::kExplicit);
  ASSERT_EQ(scenario.simulation.nozzles.size(), 4U);
  EXPECT_EQ(scenario.simulation.nozzles[2].direction, (std::array<double, 3>{0.0, -1.0, 0.0}));
  EXPECT_FALSE(scenario.simulation.nozzles[2].first_jet);
  EXPECT_EQ(scenario.simulation.nozzles[1].position_m, (std::array<double, 3>{-0.5, 0.0, 0.0}));
}

TEST(ScenarioThreeAxis, BadNozzlesAreRefusedNamingTheKey) {
  // A nozzle count that differs from thrusters.count.
  std::string text = WithNozzles({kFirstA, kFirstB, kSecondA});
  EXPECT_EQ(ErrorOf(text, kThree), "x.toml:" + std::to_string(NozzleLine(text, 1)) +
                               ": key 'thrusters.nozzle': 3 [[thrusters.nozzle]] entries: expected exactly thrusters.count = 4");
  // A zero direction.
  text = WithNozzles({kFirstA, "position_m = [-0.5, 0, 0]\ndirection = [0, 0, 0]\njet = \"first\"", kSecondA, kSecondB});
  EXPECT_EQ(ErrorOf(text, kThree), "x.toml:" + std::to_string(NozzleLine(text, 2, 2)) +
                               ": key 'thrusters.nozzle.direction' = [0, 0, 0]: expected a non-zero vector [x, y, z] of "
                               "finite numbers (normalised on loading)");
  // First and second jets unbalanced.
  text = WithNozzles({kFirstA, kFirstB, "position_m = [0.5, 0, 0]\ndirection = [0, -1, 0]\njet = \"first\"", kSecondB});
  EXPECT_EQ(ErrorOf(text, kThree), "x.toml:" + std::to_string(NozzleLine(text, 1)) +
                               ": key 'thrusters.nozzle.jet': 3 nozzles in the first jet and 1 in the second: expected "
                               "N_b/2 = 2 in each");
  // A bad jet, a missing position, an unknown field.
  text = WithNozzles({kFirstA, kFirstB, kSecondA, "position_m = [-0.5, 0, 0]\ndirection = [0, 1, 0]\njet = \"third\""});
  EXPECT_NE(ErrorOf(text, kThree).find(": key 'thrusters.nozzle.jet' = \"third\": expected \"first\" or \"second\""),
            std::string::npos) << ErrorOf(text, kThree);
  text = WithNozzles({kFirstA, kFirstB, kSecondA, "direction = [0, 1, 0]\njet = \"second\""});
  EXPECT_NE(ErrorOf(text, kThree).find("without 'thrusters.nozzle.position_m'"), std::string::npos) << ErrorOf(text, kThree);
  text = WithNozzles({kFirstA, kFirstB, kSecondA, kSecondB + "\nthrust_N = 1"});
  EXPECT_NE(ErrorOf(text, kThree).find("unknown key 'thrusters.nozzle.thrust_N'"), std::string::npos) << ErrorOf(text, kThree);
  // "explicit" needs three axes; nozzles need "explicit".
  EXPECT_NE(ErrorOf(WithNozzles({kFirstA, kFirstB, kSecondA, kSecondB}), {"simulation.attitude=single_axis"})
                .find("key 'thrusters.layout' = \"explicit\": expected \"couples\" with simulation.attitude"),
            std::string::npos);
  EXPECT_NE(ErrorOf(WithNozzles({kFirstA, kFirstB, kSecondA, kSecondB}), {"simulation.attitude=three_axis", "thrusters.layout=couples"})
                .find("key 'thrusters.nozzle': [[thrusters.nozzle]] given, but 'thrusters.layout' is \"couples\""),
            std::string::npos);
}

// Issue 20 item 12: a nozzle's position is bounded, each coordinate in [-100, 100] m (the range of
// satellite.thruster_arm_m: no nozzle further from the centre of mass than the largest arm the
// sizing takes); [1e308, 0, 0] passed and ended the replay at t = 0 with a numerical failure.
TEST(ScenarioThreeAxis, NozzlePositionsAreBoundedByTheLargestArm) {
  for (const std::string position : {"[1e308, 0, 0]", "[0, -100.5, 0]", "[0, 0, 1e3]"}) {
    const std::string text =
        WithNozzles({kFirstA, kFirstB, kSecondA, "position_m = " + position + "\ndirection = [0, 1, 0]\njet = \"second\""});
    const std::string error = ErrorOf(text, kThree);
    EXPECT_NE(error.find("x.toml:" + std::to_string(NozzleLine(text, 4, 1)) + ": key 'thrusters.nozzle.position_m' = "),
              std::string::npos) << error;
    EXPECT_NE(error.find("each in [-100, 100] m"), std::string::npos) << error;
  }
  const Scenario at_bound = ParseScenario(
      WithNozzles({kFirstA, kFirstB, kSecondA, "position_m = [-100, 100, -100]\ndirection = [0, 1, 0]\njet = \"second\""}),
      "x.toml", kThree);
  EXPECT_EQ(at_bound.simulation.nozzles[3].position_m, (std::array<double, 3>{-100.0, 100.0, -100.0}));
}

}  // namespace
}  // namespace coldgas
