// The three-axis hold's coast as Taylor series (models/rigid_coast.hpp) against the equations it
// solves: an exact rotation (isotropic body, no torque), a classical Runge-Kutta integration of
// Euler's equations and the quaternion kinematics at steps ~1000 times shorter than the series'
// (steps of 0.02-0.05 s: its error ~ T h^4 |e^(5)|, below 1e-14 rad), and the
// switching line the coast ends on.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Dense>

#include "models/hold_coast.hpp"
#include "models/rigid_body.hpp"
#include "models/rigid_coast.hpp"

namespace coldgas {
namespace rigid_coast_test {

constexpr double kDeg = std::numbers::pi / 180.0;

// The issue's benchmark body (bench/timeline_three_years.toml) and hold disturbance.
RigidCoast IssueCoast() {
  Eigen::Matrix3d inertia;
  inertia << 6.0, 0.3, -0.2, 0.3, 7.0, 0.4, -0.2, 0.4, 5.0;
  return MakeRigidCoast(MakeRigidBody(inertia), Eigen::Vector3d(1e-5, 1e-5, 1e-5), Eigen::Vector3d(2e-5, 2e-5, 2e-5), 5700.0);
}

const DeadbandLaw kLaw{0.5 * kDeg, 0.2 * kDeg};
const RigidCoastTolerance kTolerance{1e-10 * kLaw.deadband_rad, 1e-10 * kLaw.rate_limit_rad_per_s};

RigidPhase Start(const Eigen::Vector3d& theta_rad, const Eigen::Vector3d& omega_rad_per_s) {
  RigidPhase start;
  const Eigen::Vector3d v = 0.5 * theta_rad;
  start.error = Quaternion(std::sqrt(1.0 - v.squaredNorm()), v[0], v[1], v[2]);
  start.rate_rad_per_s = omega_rad_per_s;
  return start;
}

/// Classical RK4 of I domega/dt = tau(t) - omega x I omega, de/dt = 1/2 e (x) (0, omega).
RigidPhase RungeKutta(const RigidCoast& coast, const RigidPhase& start, double t0_s, double t_s, int steps) {
  using State = Eigen::Matrix<double, 7, 1>;
  const auto rates = [&](double t, const State& y) {
    const Eigen::Vector3d omega = y.head<3>();
    const Quaternion e = y.tail<4>();
    const Eigen::Vector3d torque =
        coast.bias_Nm + coast.amplitude_Nm * std::sin(2.0 * std::numbers::pi * t / coast.period_s);
    State dy;
    dy.head<3>() = coast.inverse_inertia_per_kgm2 * (torque - omega.cross(coast.inertia_kgm2 * omega));
    dy.tail<4>() = 0.5 * QuaternionProduct(e, Quaternion(0.0, omega[0], omega[1], omega[2]));
    return dy;
  };
  State y;
  y << start.rate_rad_per_s, start.error;
  const double h = (t_s - t0_s) / steps;
  for (int n = 0; n < steps; ++n) {
    const double t = t0_s + n * h;
    const State k1 = rates(t, y), k2 = rates(t + h / 2, y + h / 2 * k1), k3 = rates(t + h / 2, y + h / 2 * k2);
    const State k4 = rates(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return {y.tail<4>(), y.head<3>()};
}

Eigen::Vector3d Theta(const RigidPhase& p) { return 2.0 * p.error.tail<3>(); }

// Isotropic, no torque: omega constant, e(t) = e_0 (x) exp(omega t / 2) exactly (the series'
// floors of gamma and F keep its step finite there).
TEST(RigidCoast, IsotropicTorqueFreeBodyTurnsUniformly) {
  const RigidCoast coast = MakeRigidCoast(MakeRigidBody(5.0 * Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero(),
                                          Eigen::Vector3d::Zero(), 0.0);
  const RigidPhase start = Start({0.004, -0.002, 0.006}, {1e-3, -2e-3, 5e-4});
  const double t_s = 200.0;
  ASSERT_GT(RigidCoastStep(coast, start, kTolerance), 1.0);
  const RigidPhase end = RigidCoastState(coast, start, 1e6, 1e6 + t_s, kTolerance);
  const Quaternion exact = QuaternionProduct(start.error, QuaternionOfRotationVector(start.rate_rad_per_s * t_s));
  // The sum of the steps' bounds (at most t / step of them), and rounding.
  const double steps = std::ceil(t_s / RigidCoastStep(coast, start, kTolerance));
  EXPECT_LT((end.rate_rad_per_s - start.rate_rad_per_s).norm(), 1e-18);
  EXPECT_LT((Theta(end) - 2.0 * exact.tail<3>()).cwiseAbs().maxCoeff(), steps * kTolerance.angle_rad + 1e-15);
}

// The full tensor under the issue's disturbance, a year into the mission, from rates of the
// issue's hold (a 20 ms pulse turns 8e-4 rad/s) and five times them: one step of the series
// (RigidCoastStep's length) against RK4 within the step's stated remainder bound, and a chain of
// steps over 10 minutes within the sum of the steps' bounds (each step's error carried on by the
// near-identity flow of the next).
TEST(RigidCoast, SeriesSolvesEulersEquationsWithinItsBound) {
  const RigidCoast coast = IssueCoast();
  const double t0_s = 3.0e7 + 123.0;
  for (const double scale : {1.0, 5.0}) {
    const RigidPhase start = Start({0.005, -0.003, 0.008}, scale * Eigen::Vector3d(1e-3, -8e-4, 5e-4));
    const double h = RigidCoastStep(coast, start, kTolerance);
    ASSERT_GT(h, 5.0) << "scale " << scale;
    const RigidPhase series = RigidCoastState(coast, start, t0_s, t0_s + h, kTolerance);
    const RigidPhase reference = RungeKutta(coast, start, t0_s, t0_s + h, 2000);
    std::printf("series step %.4g s against RK4: theta %.3g rad, omega %.3g rad/s against the bounds %.3g, %.3g\n", h, (Theta(series) - Theta(reference)).cwiseAbs().maxCoeff(), (series.rate_rad_per_s - reference.rate_rad_per_s).cwiseAbs().maxCoeff(), kTolerance.angle_rad, kTolerance.rate_rad_per_s);
    EXPECT_LT((Theta(series) - Theta(reference)).cwiseAbs().maxCoeff(), kTolerance.angle_rad) << "scale " << scale;
    EXPECT_LT((series.rate_rad_per_s - reference.rate_rad_per_s).cwiseAbs().maxCoeff(), kTolerance.rate_rad_per_s)
        << "scale " << scale;
    // The gyroscopic term matters at this tolerance: it moves omega over the step by far more.
    RigidCoast no_gyro = coast;
    no_gyro.inertia_kgm2 = Eigen::Matrix3d::Identity();  // omega x omega = 0 in the series' momentum
    const RigidPhase wrong = RigidCoastState(no_gyro, start, t0_s, t0_s + h, kTolerance);
    EXPECT_GT((wrong.rate_rad_per_s - reference.rate_rad_per_s).norm(), 1e3 * kTolerance.rate_rad_per_s);

    const double long_s = 600.0;
    const RigidPhase chain = RigidCoastState(coast, start, t0_s, t0_s + long_s, kTolerance);
    const RigidPhase long_reference = RungeKutta(coast, start, t0_s, t0_s + long_s, 12000);
    const double steps = std::ceil(long_s / (0.5 * h));  // the rates grow over the chain: its steps at least h/2
    EXPECT_LT((Theta(chain) - Theta(long_reference)).cwiseAbs().maxCoeff(), steps * kTolerance.angle_rad)
        << "scale " << scale;
    EXPECT_LT((chain.rate_rad_per_s - long_reference.rate_rad_per_s).cwiseAbs().maxCoeff(),
              steps * kTolerance.rate_rad_per_s)
        << "scale " << scale;
  }
}

// The coast ends where an axis first enters its firing region (FiringRegionWitness >= 0): on the
// line there to the root's last bits, every axis outside its region a millisecond before, the
// entered axis inside a millisecond after with the command's sign.
TEST(RigidCoast, EndsOnTheFirstSwitchingLine) {
  const RigidCoast coast = IssueCoast();
  const double t0_s = 2.0e6;
  const RigidPhase start = Start({0.008, -0.002, 0.001}, {-6e-4, 3e-4, 2e-4});
  const RigidCoastToPulse out = RigidCoastUntilPulse(coast, kLaw, start, t0_s, t0_s + 1e4, kTolerance);
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (out.command[static_cast<std::size_t>(i)] != 0) axis = i;
  }
  ASSERT_GE(axis, 0);
  ASSERT_GT(out.end_s, t0_s + 1.0);
  const auto witness = [&](const RigidPhase& p, int i) {
    return FiringRegionWitness(kLaw, {Theta(p)[i], p.rate_rad_per_s[i]});
  };
  EXPECT_NEAR(witness(out.end, axis), 0.0, 1e-12);
  const RigidPhase before = RigidCoastState(coast, start, t0_s, out.end_s - 1e-3, kTolerance);
  for (int i = 0; i < 3; ++i) EXPECT_LT(witness(before, i), 0.0) << "axis " << i;
  const RigidPhase after = RigidCoastState(coast, start, t0_s, out.end_s + 1e-3, kTolerance);
  EXPECT_GT(witness(after, axis), 0.0);
  EXPECT_EQ(FiringRegionCommand(kLaw, {Theta(after)[axis], after.rate_rad_per_s[axis]}, 0.0),
            out.command[static_cast<std::size_t>(axis)]);
}

}  // namespace
}  // namespace coldgas
