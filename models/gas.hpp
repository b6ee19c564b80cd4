#pragma once
/// Perfect-gas isentropic relations (report sec. 2.4, eq. 2.57-2.61; Shapiro 1953). k is the
/// heat-capacity ratio, M the Mach number. Ratios are static over stagnation.

namespace coldgas {

/// 1 + (k-1)/2 M^2, the J_2 of eq. 3.12 when M is the exit Mach number.
inline double StagnationTemperatureRatio(double mach, double k) { return 1.0 + 0.5 * (k - 1.0) * mach * mach; }

double TemperatureRatio(double mach, double k);  // T/T_0, eq. 2.59 (4.24, 4.27)
double PressureRatio(double mach, double k);     // p/p_0, eq. 2.57 (4.12, 4.14)
double DensityRatio(double mach, double k);      // rho/rho_0, eq. 2.58 (4.41, 4.43)
double SoundSpeed(double temperature_K, double k, double gas_constant_J_per_kgK);  // c = sqrt(k R T), 4.28

/// A/A* of isentropic flow at Mach M: (1/M) [2/(k+1) (1 + (k-1)/2 M^2)]^((k+1)/(2(k-1))), eq. 2.61.
double AreaRatio(double mach, double k);

/// The Mach number of area ratio A/A* >= 1 on the subsonic (M < 1) or supersonic branch.
/// Throws NoSolutionError("eq. <equation>") when the area ratio is below 1.
double MachFromAreaRatio(double area_ratio, double k, bool supersonic, const char* equation);

/// Choked mass flow through a throat A_g fed at stagnation p_0, T_0 (eq. 3.7 = 4.45).
double ChokedMassFlow(double throat_area_m2, double stagnation_pressure_Pa,
                      double stagnation_temperature_K, double k, double gas_constant_J_per_kgK);

}  // namespace coldgas
