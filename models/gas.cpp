#include "models/gas.hpp"

#include <cmath>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/roots.hpp"

namespace coldgas {

double TemperatureRatio(double mach, double k) { return 1.0 / StagnationTemperatureRatio(mach, k); }

double PressureRatio(double mach, double k) {
  return std::pow(StagnationTemperatureRatio(mach, k), k / (1.0 - k));
}

double DensityRatio(double mach, double k) {
  return std::pow(StagnationTemperatureRatio(mach, k), 1.0 / (1.0 - k));
}

double SoundSpeed(double temperature_K, double k, double gas_constant_J_per_kgK) {
  return std::sqrt(k * gas_constant_J_per_kgK * temperature_K);
}

double AreaRatio(double mach, double k) {
  const double e = (k + 1.0) / (2.0 * (k - 1.0));
  return std::pow(2.0 / (k + 1.0) * StagnationTemperatureRatio(mach, k), e) / mach;
}

double MachFromAreaRatio(double area_ratio, double k, bool supersonic, const char* equation) {
  if (!(area_ratio >= 1.0)) {
    throw NoSolutionError(equation, fmt::format("area ratio A/A* = {:.6g} is below 1: no isentropic flow reaches it", area_ratio));
  }
  if (area_ratio == 1.0) return 1.0;
  const auto residual = [&](double mach) { return std::log(AreaRatio(mach, k) / area_ratio); };
  if (!supersonic) return FindRoot(residual, 1e-12, 1.0, equation);
  // Supersonic branch: A/A* grows like M^((k+1)/(k-1))/..., so the root lies below this bound.
  double hi = 2.0;
  while (residual(hi) < 0.0) hi *= 2.0;
  return FindRoot(residual, 1.0, hi, equation);
}

double ChokedMassFlow(double throat_area_m2, double stagnation_pressure_Pa,
                      double stagnation_temperature_K, double k, double gas_constant_J_per_kgK) {
  // eq. 3.7: mdot = A_g p_0 / sqrt(T_0) sqrt(k/R (2/(k+1))^((k+1)/(k-1)))
  return throat_area_m2 * stagnation_pressure_Pa / std::sqrt(stagnation_temperature_K) *
         std::sqrt(k / gas_constant_J_per_kgK * std::pow(2.0 / (k + 1.0), (k + 1.0) / (k - 1.0)));
}

}  // namespace coldgas
