#pragma once
/// De Laval nozzle with a conical divergent (report sec. 2.4, ch. 3.1, app. A, B, D).
/// Isentropic flow from the stagnation state p_0b, T_0b at the inlet to the exit S; the thrust
/// is F_e = lambda mdot v_s + (p_s - p_a) A_s (eq. 2.62), in closed form eq. 3.13 = 4.2 with
///   e = (k+1)/(2(k-1)),  J_1 = (2/(k+1))^e,  J_2 = 1 + (k-1)/2 M_s^2   (eq. 3.12).
/// With p_0b held by the regulator the thrust does not depend on T_0 (app. A).

#include <cmath>

#include "models/parameters.hpp"

namespace coldgas {

double NozzleExponent(double k);            // e = (k+1)/(2(k-1)), eq. 3.12
double NozzleJ1(double k);                  // J_1 = (2/(k+1))^e, eq. 3.12
double DivergenceFactor(double half_angle_rad);  // lambda = (1 + cos theta)/2, eq. D.13

/// Exit-to-throat area ratio A_s/A_g = J_1 J_2^e / M_s (eq. 4.3).
double ExitAreaRatio(double exit_mach, double k);

/// Thrust of one nozzle, eq. 4.2 (3.13):
///   F_e = A_g J_1 J_2^(-1/2) / M_s (lambda k p_0b M_s^2 + p_0b - p_a J_2^(k/(k-1))).
double NozzleThrust(double throat_area_m2, double exit_mach, double stagnation_pressure_Pa,
                    double ambient_pressure_Pa, double lambda, double k);

/// p_0b that gives the thrust F_e, eq. 4.2a.
double StagnationPressureForThrust(double thrust_N, double throat_area_m2, double exit_mach,
                                   double ambient_pressure_Pa, double lambda, double k);

/// A_g that gives the thrust F_e at p_0b, eq. 4.2b.
double ThroatAreaForThrust(double thrust_N, double stagnation_pressure_Pa, double exit_mach,
                           double ambient_pressure_Pa, double lambda, double k);

/// Length of the conical divergent, eq. 4.8 (B.5): L = [D_s - (1.625 - 0.625 cos theta) D_g]/(2 tan theta).
double DivergentLength(double throat_diameter_m, double exit_diameter_m, double half_angle_rad);

/// The nozzle-mass constants of eq. 3.18: K_1 = rho_b e_b R_a^2 / tan theta and
/// K_2 = m_b0 R_a^2 - K_1 A_g (1.625 - 0.625 cos theta)^2.
struct NozzleInertiaConstants { double k1; double k2; };
NozzleInertiaConstants NozzleInertiaCoefficients(const ThrusterParams& thrusters, double arm_m,
                                                 double throat_area_m2);

/// Moment of inertia of one nozzle about the satellite axis, I_b = K_1 A_g J_1 J_2^e / M_s + K_2 (eq. 3.19).
double NozzleInertia(const ThrusterParams& thrusters, double arm_m, double throat_area_m2,
                     double exit_mach, double k);

/// Angular acceleration of the satellite with its nozzles, alpha = N_b F_e R_a / (2 I_t) with
/// I_t = I_s + N_b I_b (eq. 3.5, 3.14, 3.21).
double AngularAcceleration(const ThrusterParams& thrusters, const SatelliteParams& satellite,
                           double throat_area_m2, double exit_mach, double stagnation_pressure_Pa,
                           double k);

/// Left side of eq. 4.1 (3.23), dalpha/dM_s = 0 rearranged; its zero in M_s is the exit Mach
/// number of maximum angular acceleration:
///   (I_s + N_b K_2)[p_0b(lambda k M^2 + M^2 - k M^2 - 1) + p_a J_2^(k/(k-1)) (1 - M^2)]
///   + k N_b K_1 A_g p_0b M J_1 J_2^e (2 lambda - lambda M^2 - 1).
double OptimalExitMachResidual(const ThrusterParams& thrusters, const SatelliteParams& satellite,
                               double throat_area_m2, double exit_mach, double stagnation_pressure_Pa,
                               double k);

/// p_0b at which M_s is the optimum for the throat A_g, eq. 4.1a (typos corrected, digest sec. 8).
/// Only meaningful for p_a > 0: with p_a = 0 it returns 0.
double StagnationPressureForOptimalMach(const ThrusterParams& thrusters, const SatelliteParams& satellite,
                                        double throat_area_m2, double exit_mach, double k);

/// A sized nozzle away from its design point, as the replay needs it: thrust and mass flow at any
/// inlet stagnation state (p_0, T_0). Eq. 4.2 is affine in p_0, F = a p_0 - b, with
/// b = p_a A_g J_1 J_2^(k/(k-1)-1/2)/M_s (0 in vacuum); eq. 4.45 is linear in p_0 and goes as
/// 1/sqrt(T_0), mdot = C p_0/sqrt(T_0).
struct NozzleFlowLaw {
  double design_pressure_Pa = 0.0;         // p_0b
  double design_thrust_N = 0.0;            // F_e at p_0b (eq. 4.2)
  double design_mass_flow_kg_per_s = 0.0;  // mdot as sized (eq. 4.45 at the sizing's temperature)
  double thrust_per_pressure_m2 = 0.0;     // a
  double thrust_offset_N = 0.0;            // b
  double choked_flow_coefficient = 0.0;    // C
  bool choked_at_gas_temperature = false;  // mdot = C p_0/sqrt(T_0); else the sized mdot scaled by p_0/p_0b
};

/// The flow law of the nozzle (A_g, M_s, lambda) sized for F_e and mdot at p_0b; C from eq. 4.45
/// at T_ref, a and b from two evaluations of eq. 4.2.
NozzleFlowLaw MakeNozzleFlowLaw(double throat_area_m2, double exit_mach, double ambient_pressure_Pa, double lambda,
                                double k, double gas_constant_J_per_kgK, double reference_temperature_K,
                                double design_pressure_Pa, double design_thrust_N, double design_mass_flow_kg_per_s,
                                bool choked_at_gas_temperature);

/// The inlet stagnation pressure below which the nozzle makes no thrust, b/a (0 in vacuum).
inline double CutoffPressure(const NozzleFlowLaw& law) {
  return law.thrust_offset_N > 0.0 ? law.thrust_offset_N / law.thrust_per_pressure_m2 : 0.0;
}

/// Thrust and mass flow of one nozzle.
struct NozzleFlow {
  double thrust_N = 0.0;
  double mass_flow_kg_per_s = 0.0;
};

/// At its design point p_0b, held by the regulator: the design thrust (app. A: it does not depend
/// on T_0), and the sized mdot or eq. 4.45 at the gas temperature T_0.
inline NozzleFlow DesignPointFlow(const NozzleFlowLaw& law, double stagnation_temperature_K) {
  const double mass_flow = law.choked_at_gas_temperature
                               ? law.choked_flow_coefficient * law.design_pressure_Pa / std::sqrt(stagnation_temperature_K)
                               : law.design_mass_flow_kg_per_s;
  return {law.design_thrust_N, mass_flow};
}

/// Off its design point, at p_0: F = a p_0 - b (eq. 4.2); mdot from eq. 4.45 at T_0, or the sized
/// mdot scaled by p_0/p_0b (choked flow is linear in p_0 at the temperature the sizing assumed).
inline NozzleFlow OffDesignFlow(const NozzleFlowLaw& law, double stagnation_pressure_Pa, double stagnation_temperature_K) {
  const double thrust = law.thrust_per_pressure_m2 * stagnation_pressure_Pa - law.thrust_offset_N;
  const double mass_flow = law.choked_at_gas_temperature
                               ? law.choked_flow_coefficient * stagnation_pressure_Pa / std::sqrt(stagnation_temperature_K)
                               : law.design_mass_flow_kg_per_s * stagnation_pressure_Pa / law.design_pressure_Pa;
  return {thrust, mass_flow};
}

}  // namespace coldgas
