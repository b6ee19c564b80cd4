// The rigid body in three axes: see rigid_body.hpp.
#include "models/rigid_body.hpp"

#include <algorithm>
#include <cmath>

namespace coldgas {

bool IsInertiaTensor(const Eigen::Matrix3d& inertia_kgm2) {
  const double scale = inertia_kgm2.cwiseAbs().maxCoeff();
  if (!inertia_kgm2.allFinite() || !(scale > 0.0)) return false;
  if ((inertia_kgm2 - inertia_kgm2.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return false;
  const Eigen::LLT<Eigen::Matrix3d> cholesky(inertia_kgm2);
  if (cholesky.info() != Eigen::Success) return false;
  const Eigen::Vector3d pivots = cholesky.matrixL().toDenseMatrix().diagonal();
  return (pivots.array() * pivots.array()).minCoeff() > 1e-12 * scale;
}

RigidBody MakeRigidBody(const Eigen::Matrix3d& inertia_kgm2) {
  RigidBody body;
  body.inertia_kgm2 = inertia_kgm2;
  body.inverse_inertia_per_kgm2 = inertia_kgm2.inverse();
  return body;
}

Quaternion QuaternionProduct(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

Quaternion QuaternionConjugate(const Quaternion& q) { return {q[0], -q[1], -q[2], -q[3]}; }

Eigen::Matrix3d RotationMatrix(const Quaternion& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

Eigen::Vector3d BodyAngularAcceleration(const RigidBody& body, const Eigen::Vector3d& omega_rad_per_s,
                                        const Eigen::Vector3d& torque_Nm) {
  const Eigen::Vector3d momentum = body.inertia_kgm2 * omega_rad_per_s;
  return body.inverse_inertia_per_kgm2 * (torque_Nm - omega_rad_per_s.cross(momentum));
}

RigidBodyRates RigidBodyDerivatives(const RigidBody& body, const Quaternion& q, const Eigen::Vector3d& omega_rad_per_s,
                                    const Eigen::Vector3d& torque_Nm) {
  RigidBodyRates rates;
  rates.body_rate_rad_per_s2 = BodyAngularAcceleration(body, omega_rad_per_s, torque_Nm);
  const Quaternion pure{0.0, omega_rad_per_s[0], omega_rad_per_s[1], omega_rad_per_s[2]};
  // The unit-norm constraint, stabilised (Baumgarte): -|omega|/4 (|q|^2 - 1) q vanishes on
  // |q| = 1, so the exact solution is unchanged, and pulls an integrator's drift of the norm back
  // at the rate |omega| (within a radian of turn). Without it ARKODE ERK at 1e-12 lets |q| drift by
  // 4e-11 over 1e4 s of torque-free motion; with it 5e-13 (tests/sim/rigid_body_test.cpp). A
  // stronger pull (|omega| or 4 |omega| in place of |omega|/4) costs 1.8-4.3x the steps there.
  const double drift = q.squaredNorm() - 1.0;
  rates.quaternion_per_s = 0.5 * QuaternionProduct(q, pure) - 0.25 * omega_rad_per_s.norm() * drift * q;
  return rates;
}

Eigen::Vector3d RotationVectorRate(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& omega_rad_per_s) {
  const Eigen::Vector3d cross = phi_rad.cross(omega_rad_per_s);
  const double angle2 = phi_rad.squaredNorm();
  // (1 - (t/2) cot(t/2)) / t^2 = 1/12 + t^2/720 + t^4/30240 + ...: the series below 1e-2 rad,
  // where the closed form would lose digits to cancellation (its truncation there is < 1e-17).
  double coefficient = 1.0 / 12.0 + angle2 / 720.0 + angle2 * angle2 / 30240.0;
  if (angle2 > 1e-4) {
    const double angle = std::sqrt(angle2);
    coefficient = (1.0 - 0.5 * angle / std::tan(0.5 * angle)) / angle2;
  }
  return omega_rad_per_s + 0.5 * cross + coefficient * phi_rad.cross(cross);
}

Quaternion QuaternionOfRotationVector(const Eigen::Vector3d& phi_rad) {
  const double angle = phi_rad.norm();
  Quaternion q{std::cos(0.5 * angle), 0.0, 0.0, 0.0};
  // sin(t/2)/t, by its series where t is tiny (t = 0 included).
  const double factor = angle > 1e-4 ? std::sin(0.5 * angle) / angle : 0.5 - angle * angle / 48.0;
  q.tail<3>() = factor * phi_rad;
  return q;
}

Eigen::Vector3d InertialAngularMomentum(const RigidBody& body, const Quaternion& q, const Eigen::Vector3d& omega_rad_per_s) {
  return RotationMatrix(q) * (body.inertia_kgm2 * omega_rad_per_s);
}

double RotationalKineticEnergy(const RigidBody& body, const Eigen::Vector3d& omega_rad_per_s) {
  return 0.5 * omega_rad_per_s.dot(body.inertia_kgm2 * omega_rad_per_s);
}

SwingTwist DecomposeSwingTwist(const Quaternion& q, const Eigen::Vector3d& unit_axis) {
  // q and -q are the same rotation: take w >= 0 so that the twist lands in (-pi, pi].
  const Quaternion p = q[0] < 0.0 ? Quaternion(-q) : q;
  const Eigen::Vector3d vector = p.tail<3>();
  const double along = vector.dot(unit_axis);
  SwingTwist result;
  result.twist_rad = 2.0 * std::atan2(along, p[0]);
  // twist = (w, along a) / |.|, swing = q (x) twist^-1; its angle is 2 atan2(|v_s|, |w_s|).
  const double norm = std::hypot(p[0], along);
  if (!(norm > 0.0)) {
    result.twist_rad = 0.0;  // a half-turn about an axis perpendicular to a: no twist defined, take 0
    result.swing_rad = 2.0 * std::atan2(vector.norm(), std::abs(p[0]));
    return result;
  }
  Quaternion twist_inverse{p[0] / norm, 0.0, 0.0, 0.0};
  twist_inverse.tail<3>() = -(along / norm) * unit_axis;
  const Quaternion swing = QuaternionProduct(p, twist_inverse);
  result.swing_rad = 2.0 * std::atan2(swing.tail<3>().norm(), std::abs(swing[0]));
  return result;
}

Quaternion RelativeRotation(const Quaternion& q_start, const Quaternion& q_end) {
  return QuaternionProduct(QuaternionConjugate(q_start), q_end);
}

}  // namespace coldgas
