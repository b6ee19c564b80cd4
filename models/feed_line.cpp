#include "models/feed_line.hpp"

#include <cmath>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/roots.hpp"

namespace coldgas {

namespace {
double Sq(double x) { return x * x; }
// 2 + (k-1) M^2, the factor every Fanno ratio of app. C is built from.
double Fanno(double mach, double k) { return 2.0 + (k - 1.0) * mach * mach; }
}  // namespace

double FannoFrictionParameter(double inlet_mach, double outlet_mach, double k, double log_coefficient) {
  // eq. 4.7 (C.9), left side
  return 1.0 / Sq(inlet_mach) - 1.0 / Sq(outlet_mach) +
         log_coefficient * std::log(Sq(inlet_mach) * Fanno(outlet_mach, k) / (Sq(outlet_mach) * Fanno(inlet_mach, k)));
}

double FannoPressureRatio(double inlet_mach, double outlet_mach, double k) {
  // eq. C.12 (4.15): p_1/p_2 = (M_2/M_1) [(2+(k-1)M_2^2)/(2+(k-1)M_1^2)]^(1/2)
  return outlet_mach / inlet_mach * std::sqrt(Fanno(outlet_mach, k) / Fanno(inlet_mach, k));
}

double FannoTemperatureRatio(double inlet_mach, double outlet_mach, double k) {
  // eq. C.14 (4.25, with M_e for the printed M_s): T_1/T_2 = (2+(k-1)M_2^2)/(2+(k-1)M_1^2)
  return Fanno(outlet_mach, k) / Fanno(inlet_mach, k);
}

double FannoDensityRatio(double inlet_mach, double outlet_mach, double k) {
  // eq. C.16 (4.44): rho_1/rho_2 = (M_2/M_1) [(2+(k-1)M_1^2)/(2+(k-1)M_2^2)]^(1/2)
  return outlet_mach / inlet_mach * std::sqrt(Fanno(inlet_mach, k) / Fanno(outlet_mach, k));
}

double FannoVelocityRatio(double inlet_mach, double outlet_mach, double k) {
  // eq. C.18: v_1/v_2 = rho_2/rho_1 (continuity at constant area)
  return 1.0 / FannoDensityRatio(inlet_mach, outlet_mach, k);
}

double FannoStagnationPressureRatio(double inlet_mach, double outlet_mach, double k, bool printed_exponent) {
  // eq. 4.9 (C.20, C.21): p_01/p_02 = (M_2/M_1) [(2+(k-1)M_1^2)/(2+(k-1)M_2^2)]^n
  const double n = printed_exponent ? k / (k - 1.0) : (k + 1.0) / (2.0 * (k - 1.0));
  return outlet_mach / inlet_mach * std::pow(Fanno(inlet_mach, k) / Fanno(outlet_mach, k), n);
}

FeedLineFlow SolveFeedLine(const FeedLineParams& line, double outlet_mach, double k,
                           const ModelOptions& model) {
  if (!(outlet_mach > 0.0 && outlet_mach < 1.0)) {
    throw NoSolutionError("eq. 4.7", fmt::format("the nozzle-inlet Mach number {:.6g} is not subsonic", outlet_mach));
  }
  const double log_coefficient = model.fanno_log_coefficient_half ? 0.5 : 0.5 * (k + 1.0);
  const double friction = k * line.friction_factor * line.length_m / line.diameter_m;  // k f L_T / D_T
  if (friction == 0.0) {
    return {outlet_mach, outlet_mach, 1.0};
  }
  // The parameter falls from +inf (M_sr -> 0) to 0 (M_sr = M_e) on the subsonic branch.
  const auto residual = [&](double inlet_mach) {
    return FannoFrictionParameter(inlet_mach, outlet_mach, k, log_coefficient) / friction - 1.0;
  };
  const double inlet_mach = FindRoot(residual, 1e-9 * outlet_mach, outlet_mach, "eq. 4.7");
  return {inlet_mach, outlet_mach,
          FannoStagnationPressureRatio(inlet_mach, outlet_mach, k, model.fanno_stagnation_exponent_printed)};
}

}  // namespace coldgas
