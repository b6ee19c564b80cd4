#pragma once
/// One attitude correction (report sec. 2.1, eq. 2.1-2.13): from rest, a jet of constant
/// angular acceleration for t_1, a coast t_d, the opposite jet for t_1, back at rest. With
/// alpha = N_b F_e R_a / (2 I) and b = 2 I dpsi / (N_b F_e R_a) = dpsi / alpha:
///   dpsi = alpha t_1 (t_1 + t_d)     (eq. 2.11)
///   t_f  = 2 t_1 + t_d = t_1 + b/t_1 (eq. 2.12, 2.13; 4.47, 4.48)

namespace coldgas {

struct CorrectionTiming {
  double firing_time_s;      // t_1
  double coast_time_s;       // t_d
  double correction_time_s;  // t_f
};

/// b = 2 I dpsi / (N_b F_e R_a), the constant of eq. 2.13 [s^2].
double TimingConstant(double inertia_kgm2, double angle_rad, int nozzles, double thrust_N, double arm_m);

/// Given t_1: t_f = t_1 + b/t_1 (eq. 2.13 = 4.47 for N_b = 4), t_d = t_f - 2 t_1 (4.48).
/// Throws NoSolutionError("eq. 4.48") when t_1 is longer than sqrt(b) (the jets alone overshoot).
CorrectionTiming TimingFromFiringTime(double firing_time_s, double timing_constant_s2);

/// Given t_d: t_f = sqrt(t_d^2 + 4 b) (eq. 4.47a, general in N_b), t_1 = (t_f - t_d)/2 (4.48a).
CorrectionTiming TimingFromCoastTime(double coast_time_s, double timing_constant_s2);

/// Angle reached by the three-phase bang-coast-bang profile: alpha t_1 (t_1 + t_d) (eq. 2.11).
double CorrectionAngle(double angular_acceleration, double firing_time_s, double coast_time_s);

}  // namespace coldgas
