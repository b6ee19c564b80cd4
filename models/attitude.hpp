#pragma once
/// The satellite's attitude in the time domain: a rigid body turning about the maneuver axis
/// (report sec. 2.1), driven by the couple of the firing nozzles and a disturbance torque.
///   dpsi/dt = omega,  I domega/dt = torque                    (eq. 2.1-2.5)
/// A jet fires N_b/2 nozzles as couples at the arm R_a, +alpha then -alpha (eq. 2.1-2.5).

namespace coldgas {

/// Single axis: the angle psi and rate omega about the maneuver axis.
struct SingleAxis {
  double inertia_kgm2 = 0.0;  // I_s (the report's timing) or I_t = I_s + N_b I_b (eq. 3.14)
};

struct SingleAxisRates {
  double angle_rad_per_s = 0.0;  // dpsi/dt
  double rate_rad_per_s2 = 0.0;  // domega/dt
};

/// dpsi/dt = omega, domega/dt = torque / I.
inline SingleAxisRates AttitudeRates(const SingleAxis& axis, double rate_rad_per_s, double torque_Nm) {
  return {rate_rad_per_s, torque_Nm / axis.inertia_kgm2};
}

/// The couple of one jet plus the disturbance, sign (N_b/2) F R_a + tau_d (eq. 2.1-2.5); sign is
/// +1 for the first jet (+alpha), -1 for the second.
inline double JetTorque(double sign, double nozzles_per_jet, double thrust_N, double arm_m, double disturbance_torque_Nm) {
  return sign * nozzles_per_jet * thrust_N * arm_m + disturbance_torque_Nm;
}

}  // namespace coldgas
