// The rigid body of models/rigid_body.hpp through the replay's integrator (sim/ode_integrator.*)
// at the replay's default tolerances (relative 1e-12, absolute 1e-12 of each state's scale):
// torque-free motion against its invariants, the Dzhanibekov flip against its closed-form period,
// and the swing-twist decomposition against rotations built from known angles.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/rigid_body.hpp"
#include "sim/ode_integrator.hpp"

namespace coldgas::sim {
namespace rigid_body_test {

/// Torque-free rigid body: q (4), omega (3). Witness: the body rate about `watched_axis`
/// (a unit vector of the body frame; zero: nothing is watched, the witness stays 1).
class TorqueFree final : public OdeSystem {
 public:
  TorqueFree(const RigidBody& body, Eigen::Vector3d watched_axis) : body_(body), watched_(watched_axis) {}
  int Derivatives(double, const double* y, double* ydot) override {
    const Quaternion q(y[0], y[1], y[2], y[3]);
    const Eigen::Vector3d omega(y[4], y[5], y[6]);
    const RigidBodyRates rates = RigidBodyDerivatives(body_, q, omega, Eigen::Vector3d::Zero());
    for (int i = 0; i < 4; ++i) ydot[i] = rates.quaternion_per_s[i];
    for (int i = 0; i < 3; ++i) ydot[4 + i] = rates.body_rate_rad_per_s2[i];
    return 0;
  }
  int Witnesses(double, const double* y, double* g) override {
    g[0] = watched_.isZero() ? 1.0 : watched_.dot(Eigen::Vector3d(y[4], y[5], y[6]));
    return 0;
  }

 private:
  RigidBody body_;
  Eigen::Vector3d watched_;
};

/// The replay's tolerances: 1e-12 relative, absolute 1e-12 x the state's scale (1 for the
/// quaternion, the initial |omega| for the rates, as the replay scales them by the peak rate).
std::vector<StateVariable> States(double rate_scale_rad_per_s) {
  std::vector<StateVariable> states;
  for (const char* name : {"q_w", "q_x", "q_y", "q_z"}) states.push_back({name, 1e-12});
  for (const char* name : {"omega_x", "omega_y", "omega_z"}) states.push_back({name, 1e-12 * rate_scale_rad_per_s});
  return states;
}

std::vector<double> Initial(const Quaternion& q, const Eigen::Vector3d& omega) {
  return {q[0], q[1], q[2], q[3], omega[0], omega[1], omega[2]};
}

/// A rotation by `angle` about the unit `axis`.
Quaternion AxisAngle(const Eigen::Vector3d& axis, double angle_rad) {
  Quaternion q;
  q[0] = std::cos(0.5 * angle_rad);
  q.tail<3>() = std::sin(0.5 * angle_rad) * axis.normalized();
  return q;
}

TEST(RigidBody, TorqueFreeMotionKeepsMomentumEnergyAndNorm) {
  // A full tensor with products of inertia (positive definite: principal moments ~6.9, 9.0, 12.1).
  Eigen::Matrix3d inertia;
  inertia << 12.0, 0.5, -0.3, 0.5, 9.0, 0.2, -0.3, 0.2, 7.0;
  ASSERT_TRUE(IsInertiaTensor(inertia));
  const RigidBody body = MakeRigidBody(inertia);
  const Eigen::Vector3d omega0(0.01, -0.02, 0.03);  // rad/s: ~60 turns in 1e4 s, well off any principal axis
  const Quaternion q0 = AxisAngle(Eigen::Vector3d(1, 2, 3), 0.7);
  TorqueFree system(body, Eigen::Vector3d::Zero());
  IntegratorOptions options;  // the replay's: ARKODE ERK, relative tolerance 1e-12
  options.max_steps = 10000000;
  OdeIntegrator integrator(system, States(omega0.norm()), {{"none", 0}}, options);
  integrator.Reinit(0.0, Initial(q0, omega0));
  const Eigen::Vector3d h0 = InertialAngularMomentum(body, q0, omega0);
  const double e0 = RotationalKineticEnergy(body, omega0);
  double worst_h = 0.0, worst_e = 0.0, worst_norm = 0.0;
  // Checked at 100 instants over 1e4 s.
  for (int i = 1; i <= 100; ++i) {
    const double t = 100.0 * i;
    integrator.SetStopTime(t);
    ASSERT_EQ(integrator.IntegrateTo(t).kind, StepOutcome::Kind::kStopTime);
    const auto y = integrator.state();
    const Quaternion q(y[0], y[1], y[2], y[3]);
    const Eigen::Vector3d omega(y[4], y[5], y[6]);
    worst_h = std::max(worst_h, (InertialAngularMomentum(body, q, omega) - h0).norm() / h0.norm());
    worst_e = std::max(worst_e, std::abs(RotationalKineticEnergy(body, omega) - e0) / e0);
    worst_norm = std::max(worst_norm, std::abs(q.norm() - 1.0));
  }
  // The bounds: the invariants to 1e-10 relative, |q| = 1 to 1e-12, over 1e4 s. The
  // integrator holds each step's local error to 1e-12 relative; these bound its accumulation.
  EXPECT_LT(worst_h, 1e-10);
  EXPECT_LT(worst_e, 1e-10);
  EXPECT_LT(worst_norm, 1e-12);
  RecordProperty("worst_momentum_error", std::to_string(worst_h));
  RecordProperty("worst_energy_error", std::to_string(worst_e));
  RecordProperty("worst_norm_error", std::to_string(worst_norm));
  std::printf("torque-free 1e4 s: |dH|/|H| %.3g, |dE|/E %.3g, ||q|-1| %.3g, %lld steps\n", worst_h, worst_e,
              worst_norm, static_cast<long long>(integrator.counters().steps));
}

/// The Dzhanibekov flip: a spin about the intermediate principal axis, perturbed slightly towards
/// the major axis, reverses periodically. With I_1 < I_2 < I_3 and M^2 > 2 E I_2 the body rates
/// are Jacobi elliptic functions (Landau & Lifshitz, Mechanics, sec. 37, eq. 37.10-37.11):
///   omega_2 ~ sn(tau, k),  tau = t sqrt((I_3 - I_2)(M^2 - 2 E I_1) / (I_1 I_2 I_3)),
///   k^2 = (I_2 - I_1)(2 E I_3 - M^2) / ((I_3 - I_2)(M^2 - 2 E I_1)),
/// so omega_2 repeats (one flip and back) with the period T = 4 K(k) sqrt(I_1 I_2 I_3 / ((I_3 - I_2)(M^2 - 2 E I_1))).
/// The principal frame is turned by a known rotation inside the body, so the full tensor (with
/// products of inertia) is exercised.
TEST(RigidBody, DzhanibekovFlipPeriodMatchesTheEllipticIntegral) {
  const double i1 = 2.0, i2 = 3.0, i3 = 4.0;  // kg m^2
  const Eigen::Matrix3d principal = Eigen::Vector3d(i1, i2, i3).asDiagonal();
  const Eigen::Matrix3d turn = RotationMatrix(AxisAngle(Eigen::Vector3d(0.3, -1.0, 0.5), 0.9));
  const Eigen::Matrix3d inertia = turn * principal * turn.transpose();
  ASSERT_TRUE(IsInertiaTensor(inertia));
  const RigidBody body = MakeRigidBody(inertia);
  const Eigen::Vector3d omega_principal(0.0, 1.0, 1e-3);  // rad/s: about axis 2, a 1e-3 perturbation along 3
  const Eigen::Vector3d omega0 = turn * omega_principal;
  const double energy2 = omega_principal.dot(principal * omega_principal);                 // 2E
  const double momentum2 = (principal * omega_principal).squaredNorm();                    // M^2
  ASSERT_GT(momentum2, energy2 * i2);
  const double k2 = (i2 - i1) * (energy2 * i3 - momentum2) / ((i3 - i2) * (momentum2 - energy2 * i1));
  const double period_s = 4.0 * std::comp_ellint_1(std::sqrt(k2)) * std::sqrt(i1 * i2 * i3 / ((i3 - i2) * (momentum2 - energy2 * i1)));

  TorqueFree system(body, turn.col(1));  // omega_2 = the rate about the intermediate axis
  IntegratorOptions options;
  options.max_steps = 10000000;
  OdeIntegrator integrator(system, States(omega0.norm()), {{"omega_2 rising", +1}}, options);
  integrator.Reinit(0.0, Initial(Quaternion(1, 0, 0, 0), omega0));
  const double t_end = 3.5 * period_s;
  integrator.SetStopTime(t_end);
  std::vector<double> rising;
  double lowest = 1.0;
  for (;;) {
    const StepOutcome outcome = integrator.Step(t_end);
    const auto y = integrator.state();
    lowest = std::min(lowest, turn.col(1).dot(Eigen::Vector3d(y[4], y[5], y[6])));
    if (outcome.kind == StepOutcome::Kind::kRoot) rising.push_back(outcome.t);
    if (outcome.kind == StepOutcome::Kind::kStopTime) break;
  }
  // It flips: omega_2 goes from +1 to (nearly) -1 rad/s (to 1e-3, the perturbation's size) ...
  EXPECT_LT(lowest, -0.999);
  // ... three times in 3.5 periods, and comes back with the closed-form period. The rising
  // crossings are located by the integrator's root finding to about 1e-12 of t; the solution
  // itself is held to ~1e-12 relative per step, its phase error grows over the ~25 s periods:
  // 1e-9 relative leaves that room and is still 1e6 times tighter than the perturbation's effect
  // on T (T depends on log(1e-3) through K(k)).
  ASSERT_EQ(rising.size(), 3U);
  const double measured_s = rising[2] - rising[1];
  EXPECT_NEAR(measured_s, period_s, 1e-9 * period_s) << "k^2 = " << k2;
  EXPECT_NEAR(rising[1] - rising[0], period_s, 1e-9 * period_s);
  std::printf("Dzhanibekov: T closed form %.15g s, measured %.15g s, relative %.3g\n", period_s, measured_s,
              std::abs(measured_s - period_s) / period_s);
}

/// The replay's form (sim/mission.cpp): phi (3) and omega (3), q = exp(phi/2).
class TorqueFreeRotationVector final : public OdeSystem {
 public:
  explicit TorqueFreeRotationVector(const RigidBody& body) : body_(body) {}
  int Derivatives(double, const double* y, double* ydot) override {
    const Eigen::Vector3d phi(y), omega(y + 3);
    const Eigen::Vector3d phi_rate = RotationVectorRate(phi, omega);
    const Eigen::Vector3d omega_rate = BodyAngularAcceleration(body_, omega, Eigen::Vector3d::Zero());
    for (int i = 0; i < 3; ++i) ydot[i] = phi_rate[i], ydot[3 + i] = omega_rate[i];
    return 0;
  }
  int Witnesses(double, const double*, double* g) override {
    g[0] = 1.0;
    return 0;
  }

 private:
  RigidBody body_;
};

// The rotation vector's kinematics (the inverse right Jacobian) against the quaternion's, on the
// same torque-free tumble with a full tensor, over 30 s (a turn of 2.6 rad, inside |phi| < 2 pi):
// the two attitudes agree to 1e-11 (both integrated at 1e-12 relative; the bound allows each its
// accumulated error over ~100 steps), and phi stays exactly on a fixed axis for a spin about it.
TEST(RigidBody, RotationVectorKinematicsAgreesWithTheQuaternion) {
  Eigen::Matrix3d inertia;
  inertia << 12.0, 0.5, -0.3, 0.5, 9.0, 0.2, -0.3, 0.2, 7.0;
  const RigidBody body = MakeRigidBody(inertia);
  const Eigen::Vector3d omega0(0.03, -0.06, 0.05);
  IntegratorOptions options;
  TorqueFree quaternion_system(body, Eigen::Vector3d::Zero());
  OdeIntegrator by_quaternion(quaternion_system, States(omega0.norm()), {{"none", 0}}, options);
  by_quaternion.Reinit(0.0, Initial(Quaternion(1, 0, 0, 0), omega0));
  TorqueFreeRotationVector vector_system(body);
  std::vector<StateVariable> states;
  for (const char* name : {"phi_x", "phi_y", "phi_z"}) states.push_back({name, 1e-12});
  for (const char* name : {"omega_x", "omega_y", "omega_z"}) states.push_back({name, 1e-12 * omega0.norm()});
  OdeIntegrator by_vector(vector_system, states, {{"none", 0}}, options);
  by_vector.Reinit(0.0, std::vector<double>{0, 0, 0, omega0[0], omega0[1], omega0[2]});
  double worst = 0.0, largest_turn = 0.0;
  for (int i = 1; i <= 30; ++i) {
    for (OdeIntegrator* integrator : {&by_quaternion, &by_vector}) {
      integrator->SetStopTime(i);
      ASSERT_EQ(integrator->IntegrateTo(i).kind, StepOutcome::Kind::kStopTime);
    }
    const auto a = by_quaternion.state();
    const auto b = by_vector.state();
    const Eigen::Vector3d phi(b[0], b[1], b[2]);
    const Quaternion q = QuaternionOfRotationVector(phi);
    const double sign = q.dot(Quaternion(a[0], a[1], a[2], a[3])) < 0 ? -1.0 : 1.0;
    worst = std::max(worst, (sign * q - Quaternion(a[0], a[1], a[2], a[3])).norm());
    largest_turn = std::max(largest_turn, phi.norm());
  }
  EXPECT_GT(largest_turn, 2.0);  // far from the small-angle series: the closed form is exercised
  EXPECT_LT(worst, 1e-11);
  std::printf("rotation vector vs quaternion over 30 s: %.3g (turn up to %.3g rad)\n", worst, largest_turn);
  // About a fixed axis both cross products vanish: dphi/dt = omega, exactly.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.0, 0.0, 0.3);
  EXPECT_EQ(RotationVectorRate(Eigen::Vector3d(0.0, 0.0, 1.7), axis), axis);
}

TEST(RigidBody, SwingTwistOfKnownRotations) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const Eigen::Vector3d across = axis.unitOrthogonal();
  for (const double twist : {-2.5, -0.3, 1e-6, 0.2, 3.0}) {
    for (const double swing : {0.0, 1e-7, 0.05, 1.2}) {
      // q = swing (x) twist, each built from its angle.
      const Quaternion q = QuaternionProduct(AxisAngle(across, swing), AxisAngle(axis, twist));
      for (const double sign : {1.0, -1.0}) {  // q and -q: the same rotation
        const SwingTwist split = DecomposeSwingTwist(sign * q, axis);
        // Rounding only: a few ulps of the angles (and of 1 for the smallest).
        EXPECT_NEAR(split.twist_rad, twist, 1e-14 * (1.0 + std::abs(twist))) << twist << " " << swing;
        EXPECT_NEAR(split.swing_rad, swing, 1e-14 * (1.0 + swing)) << twist << " " << swing;
      }
    }
  }
  // The relative rotation q_start^-1 q_end of two turns about the same axis is the difference.
  const Quaternion start = AxisAngle(axis, 0.4);
  const Quaternion end = AxisAngle(axis, 1.1);
  EXPECT_NEAR(DecomposeSwingTwist(RelativeRotation(start, end), axis).twist_rad, 0.7, 1e-15);
}

TEST(RigidBody, InertiaTensorChecks) {
  Eigen::Matrix3d good;
  good << 10, 1, 0, 1, 8, 0, 0, 0, 6;
  EXPECT_TRUE(IsInertiaTensor(good));
  Eigen::Matrix3d asymmetric = good;
  asymmetric(0, 1) = 1.1;
  EXPECT_FALSE(IsInertiaTensor(asymmetric));
  Eigen::Matrix3d indefinite;
  indefinite << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // eigenvalues 3, -1, 1
  EXPECT_FALSE(IsInertiaTensor(indefinite));
  EXPECT_FALSE(IsInertiaTensor(Eigen::Matrix3d::Zero()));
}

}  // namespace
}  // namespace coldgas::sim
