#pragma once
/// The satellite as a rigid body in three axes (issue 10): Euler's equations with the full inertia
/// tensor and the quaternion kinematics, plus the swing-twist decomposition that says how far a
/// rotation turned about the correction axis (twist) and how far it tipped that axis (swing).
///
/// Conventions: the quaternion q = (w, x, y, z) is scalar first and rotates body vectors into the
/// inertial frame (v_I = R(q) v_B); the body rate omega and every torque are in the body frame.
///   I domega/dt = tau - omega x (I omega)          (Euler's equations, body frame)
///   dq/dt       = 1/2 q (x) (0, omega)              (kinematics, (x) the Hamilton product)
///                 - |omega|/4 (|q|^2 - 1) q         (zero on |q| = 1: holds the integrated norm)
/// The single-axis model (models/attitude.hpp) is the special case omega = omega_a a with a a
/// principal axis; three_axis reproduces it (tests/sim/mission_three_axis_test.cpp).

#include <Eigen/Dense>

namespace coldgas {

/// Scalar-first quaternion (w, x, y, z).
using Quaternion = Eigen::Vector4d;

/// The body's mass distribution, with its inverse computed once.
struct RigidBody {
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Identity();              // I, body frame, about the CM
  Eigen::Matrix3d inverse_inertia_per_kgm2 = Eigen::Matrix3d::Identity();  // I^-1
};

/// The body of inertia tensor I (symmetric positive definite; the loader checks it).
RigidBody MakeRigidBody(const Eigen::Matrix3d& inertia_kgm2);

/// Whether a 3x3 matrix is an inertia tensor: symmetric (to 1e-12 of its largest entry) and
/// positive definite (Cholesky succeeds with every pivot above 1e-12 of the largest entry).
bool IsInertiaTensor(const Eigen::Matrix3d& inertia_kgm2);

struct RigidBodyRates {
  Quaternion quaternion_per_s = Quaternion::Zero();                       // dq/dt
  Eigen::Vector3d body_rate_rad_per_s2 = Eigen::Vector3d::Zero();         // domega/dt
};

/// Euler's equations alone: domega/dt = I^-1 (tau - omega x I omega).
Eigen::Vector3d BodyAngularAcceleration(const RigidBody& body, const Eigen::Vector3d& omega_rad_per_s,
                                        const Eigen::Vector3d& torque_Nm);

/// Euler's equations and the kinematics at (q, omega) under the body torque tau.
RigidBodyRates RigidBodyDerivatives(const RigidBody& body, const Quaternion& q, const Eigen::Vector3d& omega_rad_per_s,
                                    const Eigen::Vector3d& torque_Nm);

/// The kinematics in the rotation vector phi of the body relative to a reference attitude q_0
/// (q = q_0 (x) exp(phi/2)), the form the replay integrates (sim/mission.cpp says why):
///   dphi/dt = omega + 1/2 phi x omega + (1/|phi|^2)(1 - (|phi|/2) cot(|phi|/2)) phi x (phi x omega)
/// (the inverse right Jacobian of SO(3); the last coefficient -> 1/12 as phi -> 0). For a turn
/// about a fixed axis (phi parallel to omega) both cross products vanish: dphi/dt = omega exactly.
/// Valid for |phi| < 2 pi; the replay re-bases q_0 at every phase start.
Eigen::Vector3d RotationVectorRate(const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& omega_rad_per_s);
/// exp(phi/2): the unit quaternion of the rotation vector phi.
Quaternion QuaternionOfRotationVector(const Eigen::Vector3d& phi_rad);

/// The Hamilton product a (x) b of scalar-first quaternions.
Quaternion QuaternionProduct(const Quaternion& a, const Quaternion& b);
/// The conjugate (the inverse of a unit quaternion).
Quaternion QuaternionConjugate(const Quaternion& q);
/// R(q): body to inertial, for a unit q.
Eigen::Matrix3d RotationMatrix(const Quaternion& q);

/// The angular momentum in the inertial frame, R(q) I omega: constant without torque.
Eigen::Vector3d InertialAngularMomentum(const RigidBody& body, const Quaternion& q, const Eigen::Vector3d& omega_rad_per_s);
/// The kinetic energy 1/2 omega . I omega: constant without torque.
double RotationalKineticEnergy(const RigidBody& body, const Eigen::Vector3d& omega_rad_per_s);

/// A rotation split as q = swing (x) twist: twist about the unit axis a (in the frame q acts on),
/// then a swing about an axis perpendicular to a.
struct SwingTwist {
  double twist_rad = 0.0;  // signed, in (-pi, pi]: the turn about a
  double swing_rad = 0.0;  // in [0, pi]: how far a itself is tipped
};
SwingTwist DecomposeSwingTwist(const Quaternion& q, const Eigen::Vector3d& unit_axis);

/// The rotation from q_start to q_end in the start's body frame, q_start^-1 (x) q_end.
Quaternion RelativeRotation(const Quaternion& q_start, const Quaternion& q_end);

}  // namespace coldgas
