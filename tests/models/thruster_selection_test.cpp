// The explicit layout's thruster selection (models/thruster_selection.hpp, issue 21) on the
// 12-nozzle cube, two couples each way about each body axis, and on layouts without its symmetry;
// and the budget's hold and detumble with explicit nozzles (models/budget.hpp PulseAbout).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "models/budget.hpp"
#include "models/thruster_selection.hpp"
#include "tests/models/round_budget.hpp"

namespace coldgas {
namespace thruster_selection_test {

using Vector = std::array<double, 3>;

double Dot(const Vector& a, const Vector& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Norm(const Vector& a) { return std::sqrt(Dot(a, a)); }
/// The angle between a and b, atan2(|a x b|, a . b) (acos loses it near 0).
double AngleRad(const Vector& a, const Vector& b) {
  const Vector c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  return std::atan2(Norm(c), Dot(a, b));
}
Vector Unit(int axis, double sign) {
  Vector e{};
  e[static_cast<std::size_t>(axis)] = sign;
  return e;
}

struct Mount {
  Vector position_m;
  Vector direction;
};

/// The 12-nozzle cube: about body axis i (j, k the next two, cyclic), the couple +e_i of the nozzles
/// at +L e_j + h e_k firing along +e_k and at -L e_j - h e_k along -e_k ((L e_j) x e_k = L e_i), the
/// couple -e_i with the directions reversed. h (along the thrust) moves no torque: each nozzle's r x
/// d is L along one axis, each couple's net force is zero.
std::vector<Mount> Cube(double arm_m, double h_m = 0.3) {
  std::vector<Mount> out;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (const double sign : {1.0, -1.0}) {
      for (const double side : {1.0, -1.0}) {
        Vector r{}, d{};
        r[static_cast<std::size_t>(j)] = side * arm_m;
        r[static_cast<std::size_t>(k)] = side * h_m;
        d[static_cast<std::size_t>(k)] = side * sign;
        out.push_back({r, d});
      }
    }
  }
  return out;
}

std::vector<Vector> Torques(const std::vector<Mount>& mounts) {
  std::vector<Vector> out;
  for (const Mount& m : mounts) out.push_back(NozzleTorquePerNewton(m.position_m, m.direction));
  return out;
}

/// Command directions spread over the sphere (a fixed seed: the same set every run).
std::vector<Vector> Commands(int count) {
  std::mt19937_64 random(21);
  std::normal_distribution<double> normal;
  std::vector<Vector> out;
  for (int n = 0; n < count; ++n) out.push_back({normal(random), normal(random), normal(random)});
  return out;
}

TEST(ThrusterSelection, NozzleTorqueIsPositionCrossDirection) {
  // e_y x e_z = e_x, scaled by the arm; a position along the thrust adds nothing.
  const Vector t = NozzleTorquePerNewton({0.2, 0.5, 0.3}, {0.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(t[0], 0.5);
  EXPECT_DOUBLE_EQ(t[1], -0.2);
  EXPECT_DOUBLE_EQ(t[2], 0.0);
}

// The rule's own property, on every command: a nozzle is selected exactly when its torque has a
// positive component along the command (beyond 1e-9 of |t||u|, the rounding the rule ignores), so
// the achieved torque's component along the command is positive: within 90 deg of it.
TEST(ThrusterSelection, SelectsExactlyTheNozzlesWithAPositiveComponent) {
  std::vector<Mount> tilted = Cube(0.5);
  tilted[3].direction = {0.17364817766693033, 0.0, 0.984807753012208};  // one nozzle (+e_z) tilted by 10 deg
  std::vector<std::vector<Vector>> layouts = {Torques(Cube(0.5)), Torques(tilted)};
  std::mt19937_64 random(7);  // and eight nozzles anywhere (no symmetry)
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  std::vector<Vector> scattered;
  for (int k = 0; k < 8; ++k) {
    scattered.push_back(NozzleTorquePerNewton({uniform(random), uniform(random), uniform(random)},
                                              {uniform(random), uniform(random), uniform(random)}));
  }
  layouts.push_back(scattered);
  for (const std::vector<Vector>& torques : layouts) {
    for (const Vector& u : Commands(2000)) {
      const NozzleSelection set = SelectNozzles(torques, u);
      std::vector<bool> selected(torques.size(), false);
      for (const int k : set.nozzles) selected[static_cast<std::size_t>(k)] = true;
      Vector sum{};
      for (std::size_t k = 0; k < torques.size(); ++k) {
        const double along = Dot(torques[k], u);
        EXPECT_EQ(selected[k], along > 1e-9 * Norm(torques[k]) * Norm(u)) << "nozzle " << k;
        if (!selected[k]) continue;
        for (std::size_t i = 0; i < 3; ++i) sum[i] += torques[k][i];
      }
      for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(set.torque_per_N[i], sum[i]);
      if (!set.nozzles.empty()) {
        EXPECT_GT(Dot(set.torque_per_N, u), 0.0);
      }
    }
  }
}

// The 12-nozzle cube: a command sum_i c_i e_i (c_i in {-1, 0, 1}, what the hold's per-axis law
// and the detumble command) fires the couples of its axes, 2 nozzles each: the achieved torque
// 2 L c exactly along the command (1e-12 rad: rounding), and the least gas for it: over all 4095
// sets of the 12 nozzles, none gives more torque along the command per nozzle among those whose
// torque is along it (1e-9 rad). Any other command direction: within arccos(1/sqrt 3) = 54.7 deg
// (T = 2 L sign(u) there, the bound at u near an axis with small other components).
TEST(ThrusterSelection, CubeFiresTheCommandedCouplesAlongTheCommand) {
  const double arm_m = 0.5;
  const std::vector<Vector> torques = Torques(Cube(arm_m));
  for (int a = -1; a <= 1; ++a) {
    for (int b = -1; b <= 1; ++b) {
      for (int c = -1; c <= 1; ++c) {
        const Vector u{static_cast<double>(a), static_cast<double>(b), static_cast<double>(c)};
        const int axes = std::abs(a) + std::abs(b) + std::abs(c);
        if (axes == 0) continue;
        const NozzleSelection set = SelectNozzles(torques, u);
        EXPECT_EQ(static_cast<int>(set.nozzles.size()), 2 * axes);
        EXPECT_LT(AngleRad(set.torque_per_N, u), 1e-12);
        EXPECT_NEAR(Norm(set.torque_per_N), 2.0 * arm_m * std::sqrt(static_cast<double>(axes)), 1e-15);
        const double efficiency = Dot(set.torque_per_N, u) / Norm(u) / static_cast<double>(set.nozzles.size());
        double best = 0.0;
        for (unsigned mask = 1; mask < (1U << 12); ++mask) {
          Vector t{};
          int n = 0;
          for (std::size_t k = 0; k < 12; ++k) {
            if (!(mask & (1U << k))) continue;
            ++n;
            for (std::size_t i = 0; i < 3; ++i) t[i] += torques[k][i];
          }
          if (Norm(t) == 0.0 || AngleRad(t, u) > 1e-9) continue;
          best = std::max(best, Dot(t, u) / Norm(u) / n);
        }
        EXPECT_NEAR(efficiency, best, 1e-15) << "command " << a << " " << b << " " << c;
      }
    }
  }
  const double bound_rad = std::acos(1.0 / std::sqrt(3.0));
  double worst_rad = 0.0;
  for (const Vector& u : Commands(20000)) {
    const NozzleSelection set = SelectNozzles(torques, u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(set.torque_per_N[i], 2.0 * arm_m * (u[i] > 0.0 ? 1.0 : -1.0));
    worst_rad = std::max(worst_rad, AngleRad(set.torque_per_N, u));
  }
  EXPECT_LE(worst_rad, bound_rad + 1e-12);
  EXPECT_GT(worst_rad, 0.9 * bound_rad);  // the bound is reached near the axes (20000 commands)
  for (int i = 0; i < 3; ++i) {
    for (const double sign : {1.0, -1.0}) {
      const AxisSelection about = SelectAboutAxis(torques, i, sign);
      EXPECT_EQ(about.nozzles, 2);
      EXPECT_DOUBLE_EQ(about.torque_along_axis_per_N, 2.0 * arm_m);
      EXPECT_LT(AngleRad(SelectNozzles(torques, Unit(i, sign)).torque_per_N, Unit(i, sign)), 1e-15);
    }
  }
}

// The budget with explicit nozzles: the cube at the arm R_a is the couples of N_b/2 = 2 nozzles
// at R_a about each axis, so every closed form equals the couples' (1e-12: the operations differ
// in order). With the +z couple at twice the arm (its nozzles 2 R_a from the axis), a momentum
// removed by +z torque costs half: the detumble's z term (H_z < 0) and the hold's against a -z
// disturbance halve, against a +z one they do not.
TEST(ThrusterSelection, BudgetTakesEachAxisSetsEffectiveArm) {
  const BudgetInputs couples = test_budget::RoundBudgetInputs();
  BudgetInputs cube = couples;
  cube.nozzle_torque_per_N = Torques(Cube(couples.arm_m));
  Maneuver hold;
  hold.kind = ManeuverKind::kHold;
  hold.start_s = 0.0;
  hold.end_s = 30.0 * 86400.0;
  hold.disturbance_torque_Nm = {1e-5, 0.0, -2e-5};
  hold.cyclic_torque_Nm = {0.0, 3e-5, 0.0};
  hold.cyclic_period_s = 5700.0;
  hold.deadband_rad = 0.01;
  hold.pulse_s = 0.1;
  Maneuver detumble;
  detumble.kind = ManeuverKind::kDetumble;
  detumble.initial_rate_rad_per_s = {0.1, -0.2, -0.1};
  detumble.rate_threshold_rad_per_s = 0.05;
  const auto near = [](double a, double b) { EXPECT_NEAR(a, b, 1e-12 * std::fabs(b)); };
  near(HoldOneSidedGas(cube, hold), HoldOneSidedGas(couples, hold));
  near(HoldTwoSidedGas(cube, hold), HoldTwoSidedGas(couples, hold));
  near(DetumbleGas(cube, detumble), DetumbleGas(couples, detumble));
  for (int i = 0; i < 3; ++i) {
    const AxisPulse pulse = PulseAbout(cube, i, -1.0);
    EXPECT_EQ(pulse.nozzles, 2);
    EXPECT_DOUBLE_EQ(pulse.arm_m, couples.arm_m);
  }

  // The +z couple at 2 R_a: nozzles 8 and 9 of Cube (axis 2, sign +1) moved out along x.
  std::vector<Mount> wide = Cube(couples.arm_m);
  for (const int k : {8, 9}) wide[static_cast<std::size_t>(k)].position_m[0] *= 2.0;
  BudgetInputs uneven = couples;
  uneven.nozzle_torque_per_N = Torques(wide);
  EXPECT_DOUBLE_EQ(PulseAbout(uneven, 2, 1.0).arm_m, 2.0 * couples.arm_m);
  EXPECT_DOUBLE_EQ(PulseAbout(uneven, 2, -1.0).arm_m, couples.arm_m);
  // The detumble: H = I omega_0 = [1, -4, -3] N m s less the floors [0.5, 1, 1.5]: x 0.5 and y 3 N m s
  // at R_a (2e-3 kg per N m s), z 1.5 N m s by +z torque at 2 R_a (1e-3 kg per N m s).
  near(DetumbleGas(uneven, detumble), (0.5 + 3.0) * 2e-3 + 1.5 * 1e-3);
  // The hold: -2e-5 N m about z is opposed by +z pulses at 2 R_a: half the couples' z term.
  Maneuver z_only = hold;
  z_only.disturbance_torque_Nm = {0.0, 0.0, -2e-5};
  z_only.cyclic_torque_Nm = {0.0, 0.0, 0.0};
  z_only.cyclic_period_s = 0.0;
  near(HoldOneSidedGas(uneven, z_only), 0.5 * HoldOneSidedGas(couples, z_only));
  z_only.disturbance_torque_Nm = {0.0, 0.0, 2e-5};  // opposed by -z pulses at R_a
  near(HoldOneSidedGas(uneven, z_only), HoldOneSidedGas(couples, z_only));
}

}  // namespace
}  // namespace coldgas
