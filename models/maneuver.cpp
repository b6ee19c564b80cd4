#include "models/maneuver.hpp"

#include <cmath>

#include <fmt/format.h>

#include "models/errors.hpp"

namespace coldgas {

double TimingConstant(double inertia_kgm2, double angle_rad, int nozzles, double thrust_N, double arm_m) {
  return 2.0 * inertia_kgm2 * angle_rad / (nozzles * thrust_N * arm_m);  // eq. 2.13
}

CorrectionTiming TimingFromFiringTime(double firing_time_s, double timing_constant_s2) {
  const double correction_time = firing_time_s + timing_constant_s2 / firing_time_s;  // eq. 2.13 (4.47)
  const double coast_time = correction_time - 2.0 * firing_time_s;                     // eq. 4.48
  if (coast_time < 0.0) {
    throw NoSolutionError("eq. 4.48", fmt::format(
        "the firing time {:.6g} s is longer than the {:.6g} s that reaches the angle with no coast: t_d would be {:.6g} s",
        firing_time_s, std::sqrt(timing_constant_s2), coast_time));
  }
  return {firing_time_s, coast_time, correction_time};
}

CorrectionTiming TimingFromCoastTime(double coast_time_s, double timing_constant_s2) {
  const double correction_time = std::sqrt(coast_time_s * coast_time_s + 4.0 * timing_constant_s2);  // eq. 4.47a
  return {0.5 * (correction_time - coast_time_s), coast_time_s, correction_time};                    // eq. 4.48a
}

double CorrectionAngle(double angular_acceleration, double firing_time_s, double coast_time_s) {
  return angular_acceleration * firing_time_s * (firing_time_s + coast_time_s);  // eq. 2.11
}

}  // namespace coldgas
