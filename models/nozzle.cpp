#include "models/nozzle.hpp"

#include <cmath>

#include "models/gas.hpp"

namespace coldgas {

namespace {
// App. B: the cone of the divergent begins where the throat's rounding meets it, at the
// diameter (1.625 - 0.625 cos theta) D_g.
double ThroatArcFactor(double half_angle_rad) { return 1.625 - 0.625 * std::cos(half_angle_rad); }
}  // namespace

double NozzleExponent(double k) { return (k + 1.0) / (2.0 * (k - 1.0)); }
double NozzleJ1(double k) { return std::pow(2.0 / (k + 1.0), NozzleExponent(k)); }
double DivergenceFactor(double half_angle_rad) { return 0.5 * (1.0 + std::cos(half_angle_rad)); }

double ExitAreaRatio(double exit_mach, double k) {
  // eq. 4.3: A_s/A_g = J_1 J_2^e / M_s
  return NozzleJ1(k) * std::pow(StagnationTemperatureRatio(exit_mach, k), NozzleExponent(k)) / exit_mach;
}

double NozzleThrust(double throat_area_m2, double exit_mach, double stagnation_pressure_Pa,
                    double ambient_pressure_Pa, double lambda, double k) {
  const double m2 = exit_mach * exit_mach;
  const double j2 = StagnationTemperatureRatio(exit_mach, k);
  // eq. 4.2 (3.13)
  return throat_area_m2 * NozzleJ1(k) / (std::sqrt(j2) * exit_mach) *
         (lambda * k * stagnation_pressure_Pa * m2 + stagnation_pressure_Pa -
          ambient_pressure_Pa * std::pow(j2, k / (k - 1.0)));
}

double StagnationPressureForThrust(double thrust_N, double throat_area_m2, double exit_mach,
                                   double ambient_pressure_Pa, double lambda, double k) {
  const double j2 = StagnationTemperatureRatio(exit_mach, k);
  // eq. 4.2a: p_0b = J_2^(1/2)/(lambda k M_s^2 + 1) (F_e M_s/(A_g J_1) + p_a J_2^e)
  return std::sqrt(j2) / (lambda * k * exit_mach * exit_mach + 1.0) *
         (thrust_N * exit_mach / (throat_area_m2 * NozzleJ1(k)) +
          ambient_pressure_Pa * std::pow(j2, NozzleExponent(k)));
}

double ThroatAreaForThrust(double thrust_N, double stagnation_pressure_Pa, double exit_mach,
                           double ambient_pressure_Pa, double lambda, double k) {
  const double j2 = StagnationTemperatureRatio(exit_mach, k);
  // eq. 4.2b: A_g = F_e M_s / (J_1 [p_0b J_2^(-1/2) (lambda k M_s^2 + 1) - p_a J_2^e])
  return thrust_N * exit_mach /
         (NozzleJ1(k) * (stagnation_pressure_Pa / std::sqrt(j2) * (lambda * k * exit_mach * exit_mach + 1.0) -
                         ambient_pressure_Pa * std::pow(j2, NozzleExponent(k))));
}

double DivergentLength(double throat_diameter_m, double exit_diameter_m, double half_angle_rad) {
  // eq. 4.8 (B.5)
  return (exit_diameter_m - ThroatArcFactor(half_angle_rad) * throat_diameter_m) /
         (2.0 * std::tan(half_angle_rad));
}

NozzleInertiaConstants NozzleInertiaCoefficients(const ThrusterParams& thrusters, double arm_m,
                                                 double throat_area_m2) {
  // eq. 3.18 (with the wall thickness e_b of the divergent, digest sec. 8)
  const double k1 = thrusters.density_kg_per_m3 * thrusters.wall_thickness_m * arm_m * arm_m /
                    std::tan(thrusters.half_angle_rad);
  const double arc = ThroatArcFactor(thrusters.half_angle_rad);
  const double k2 = thrusters.base_mass_kg * arm_m * arm_m - k1 * throat_area_m2 * arc * arc;
  return {k1, k2};
}

double NozzleInertia(const ThrusterParams& thrusters, double arm_m, double throat_area_m2,
                     double exit_mach, double k) {
  const NozzleInertiaConstants c = NozzleInertiaCoefficients(thrusters, arm_m, throat_area_m2);
  // eq. 3.19: I_b = K_1 A_g J_1 J_2^e / M_s + K_2 = K_1 A_s + K_2
  return c.k1 * throat_area_m2 * ExitAreaRatio(exit_mach, k) + c.k2;
}

double AngularAcceleration(const ThrusterParams& thrusters, const SatelliteParams& satellite,
                           double throat_area_m2, double exit_mach, double stagnation_pressure_Pa,
                           double k) {
  const double thrust = NozzleThrust(throat_area_m2, exit_mach, stagnation_pressure_Pa,
                                     satellite.ambient_pressure_Pa,
                                     DivergenceFactor(thrusters.half_angle_rad), k);
  const double total_inertia =
      satellite.inertia_kgm2 +
      thrusters.count * NozzleInertia(thrusters, satellite.thruster_arm_m, throat_area_m2, exit_mach, k);
  // eq. 3.5 with 3.14
  return thrusters.count * thrust * satellite.thruster_arm_m / (2.0 * total_inertia);
}

double OptimalExitMachResidual(const ThrusterParams& thrusters, const SatelliteParams& satellite,
                               double throat_area_m2, double exit_mach, double stagnation_pressure_Pa,
                               double k) {
  const NozzleInertiaConstants c = NozzleInertiaCoefficients(thrusters, satellite.thruster_arm_m, throat_area_m2);
  const double lambda = DivergenceFactor(thrusters.half_angle_rad);
  const double nb = thrusters.count;
  const double m = exit_mach, m2 = m * m;
  const double j2 = StagnationTemperatureRatio(m, k);
  const double p0 = stagnation_pressure_Pa, pa = satellite.ambient_pressure_Pa;
  // eq. 4.1 (3.23)
  return (satellite.inertia_kgm2 + nb * c.k2) *
             (p0 * (lambda * k * m2 + m2 - k * m2 - 1.0) + pa * std::pow(j2, k / (k - 1.0)) * (1.0 - m2)) +
         k * nb * c.k1 * throat_area_m2 * p0 * m * NozzleJ1(k) * std::pow(j2, NozzleExponent(k)) *
             (2.0 * lambda - lambda * m2 - 1.0);
}

double StagnationPressureForOptimalMach(const ThrusterParams& thrusters, const SatelliteParams& satellite,
                                        double throat_area_m2, double exit_mach, double k) {
  const NozzleInertiaConstants c = NozzleInertiaCoefficients(thrusters, satellite.thruster_arm_m, throat_area_m2);
  const double lambda = DivergenceFactor(thrusters.half_angle_rad);
  const double nb = thrusters.count;
  const double m = exit_mach, m2 = m * m;
  const double j2 = StagnationTemperatureRatio(m, k);
  const double inertia = satellite.inertia_kgm2 + nb * c.k2;
  // eq. 4.1a, with "k M_s^2" and "K_1 A_g M_s J_1" as corrected in the digest (sec. 8)
  return satellite.ambient_pressure_Pa * std::pow(j2, k / (k - 1.0)) * (m2 - 1.0) * inertia /
         (inertia * (lambda * k * m2 + m2 - k * m2 - 1.0) +
          k * nb * c.k1 * throat_area_m2 * m * NozzleJ1(k) * std::pow(j2, NozzleExponent(k)) *
              (2.0 * lambda - lambda * m2 - 1.0));
}

NozzleFlowLaw MakeNozzleFlowLaw(double throat_area_m2, double exit_mach, double ambient_pressure_Pa, double lambda,
                                double k, double gas_constant_J_per_kgK, double reference_temperature_K,
                                double design_pressure_Pa, double design_thrust_N, double design_mass_flow_kg_per_s,
                                bool choked_at_gas_temperature) {
  NozzleFlowLaw law;
  law.design_pressure_Pa = design_pressure_Pa;
  law.design_thrust_N = design_thrust_N;
  law.design_mass_flow_kg_per_s = design_mass_flow_kg_per_s;
  law.choked_at_gas_temperature = choked_at_gas_temperature;
  // eq. 4.45 is linear in p_0 and goes as 1/sqrt(T_0): one evaluation gives C.
  law.choked_flow_coefficient =
      ChokedMassFlow(throat_area_m2, design_pressure_Pa, reference_temperature_K, k, gas_constant_J_per_kgK) *
      std::sqrt(reference_temperature_K) / design_pressure_Pa;
  // eq. 4.2 is affine in p_0: F = a p_0 - b; two evaluations give a and b.
  const auto thrust_at = [&](double stagnation_pressure_Pa) {
    return NozzleThrust(throat_area_m2, exit_mach, stagnation_pressure_Pa, ambient_pressure_Pa, lambda, k);
  };
  law.thrust_offset_N = -thrust_at(0.0);
  law.thrust_per_pressure_m2 = (thrust_at(design_pressure_Pa) + law.thrust_offset_N) / design_pressure_Pa;
  return law;
}

}  // namespace coldgas
