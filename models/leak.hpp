#pragma once
/// The system's leak (issue 22, tank.leak_rate_scc_per_s): valve seats and fittings let the stored
/// gas out at every instant of the mission. A leak is specified, as valve and fitting
/// specifications state it, in standard cubic centimetres per second of the stored gas at the
/// tank's initial state: the mass flow
///   mdot_0 = Q_scc 1e-6 m^3/cm^3 rho_std,   rho_std = rho(101325 Pa, 273.15 K)
/// of the equation of state in use (the sizing's perfect gas: p/(R T); nitrogen's reference
/// equation gives 1.2504 kg/m^3, the perfect gas 1.2500). The leak is choked, so proportional to
/// the tank pressure thereafter:
///   mdot_leak = mdot_0 p / p_0,   p_0 the tank's pressure at t = 0.
/// 1e-3 scc/s of nitrogen is 1.25e-9 kg/s: 0.079 kg over two years at p_0, 3.9 % of the default
/// design's 2.02 kg load.
///
/// A rest at constant temperature T (the report's re-warmed tank): dm/dt = -(mdot_0/p_0) p(m, T).
/// For the perfect gas p = m R T / V, so the mass decays exponentially, exactly:
///   m(t) = m exp(-t mdot_0 R T / (p_0 V))     (= m exp(-t mdot_0/m_0) at p_0 = m_0 R T / V).
/// For another equation of state p/m moves with m (nitrogen's Z = p/(rho R T) by ~1e-4 over a
/// rest); IsothermalLeakOver then takes Simpson's rule on ln m, d ln m/dt = -k z(m), z = p/m,
/// k = mdot_0/p_0, over pieces of at most kLeakPieceDecay of decay:
///   ln(m'/m) = -(h/6) (f(m) + 4 f(m_mid) + f(m_end)),   f = k z,
/// its inner states by exponential midpoint rules (error (h f)^3 (d ln z/d ln m)/24 in ln m each):
/// m_mid = m exp(-(h/2) f(m exp(-h f(m)/4))), m_end = m exp(-h f(m_mid)). Exact where z is
/// constant; its error is ~ (d ln z/d ln m)^2 (h f)^3 / 200 of a piece's leak: measured 3.3e-13 at
/// pieces of 1e-3 (nitrogen at 273 K and 160 bar, d ln z/d ln m ~ 0.3), so pieces of at most 1e-4,
/// below 1e-15; one piece over a rest of the default mission (4e-5 of decay, ~2e-17). (The
/// midpoint rule of before erred (d ln z/d ln m) (h f)^2 / 24 of the leak, 2e-11 there.) The leak
/// then is -m expm1(ln(m'/m)) (IsothermalLeak).
///
/// The sizing's budget, closed form over the mission (LoadWithLeak): the report's tank re-warms to
/// T_i between corrections (fig. 2.5), so there p = m R T_i / V and the leak is lambda m with
/// lambda = mdot_0 / m_i (p_0 = p_i = m_i R T_i / V, eq. 4.53). Correction n starts with M_n at T_i;
/// counted so that the replay leaks no more than the budget:
///   - over the correction's t_f the gas leaks as at its start pressure (the jets lower it): the
///     factor c = exp(-lambda t_f); then the jets take m_s (eq. 4.50);
///   - over the rest the gas leaks for the whole interval D = T_m / N_c (the replay's rest is
///     D - t_f, shorter): q = exp(-lambda D).
/// So M_{n+1} = q (c M_n - m_s), M_1 = m_i, and with a = q c (a linear recursion):
///   M_n = a^(n-1) m_i - q m_s (1 - a^(n-1)) / (1 - a),
///   m_f = c M_N - m_s                          (after the last jet of correction N_c).
/// The sizing keeps the report's end of life (x_m, p_f and T_f of eq. 4.17-4.19) and loads the m_i
/// that leaves m_f = x_m m_i: the root of m_f(m_i)/m_i - x_m (lambda depends on m_i), bracketed by
/// the leak-free load N_c m_s / (1 - x_m) (eq. 4.51) below and that load plus mdot_0 N_c (D + t_f)
/// / (1 - x_m) above (the leak never exceeds mdot_0, as p <= p_i). The tank is sized for it at the
/// report's p_i (eq. 4.18, 4.53). With the leak the last correction then starts with more gas
/// than eq. 4.18 assumes for its p_i (m_s / m_i is smaller), so the last jet ends at or above p_f
/// (the ratio m_f / M_N is larger than eq. 4.18's N_c x_m / (N_c x_m + 1 - x_m)). The leaked gas
/// over the mission is m_i - N_c m_s - m_f. (The derivation is also in docs/scenario-format.md,
/// tank.leak_rate_scc_per_s.)

#include <algorithm>
#include <cmath>

#include "models/equation_of_state.hpp"

namespace coldgas {

inline constexpr double kStandardTemperature_K = 273.15;  // the "standard" of scc: 0 degC
inline constexpr double kStandardPressure_Pa = 101325.0;  // and 1 atm
inline constexpr double kCubicMetresPerCubicCentimetre = 1e-6;
/// The largest decay h k z of one piece of IsothermalLeakOver's Simpson rule.
inline constexpr double kLeakPieceDecay = 1e-4;

/// mdot_0 [kg/s] of a leak of Q_scc standard cm^3/s, the gas's standard density given.
inline double LeakMassFlow(double leak_rate_scc_per_s, double standard_density_kg_per_m3) {
  return leak_rate_scc_per_s * kCubicMetresPerCubicCentimetre * standard_density_kg_per_m3;
}

/// The perfect gas's standard density p_std / (R T_std).
inline double PerfectGasStandardDensity(double gas_constant_J_per_kgK) {
  return kStandardPressure_Pa / (gas_constant_J_per_kgK * kStandardTemperature_K);
}

/// A rest's leak at constant temperature: the gas left and the gas leaked, each to its own
/// digits. The leaked gas is -m expm1(-u), not m - m exp(-u): at the default rest's decay u ~ 4e-5
/// the difference of the two masses keeps only the last ~12 of m's 16 digits (a rounding of m,
/// 1e-16 of it, is ~3e-12 of m u).
struct IsothermalLeak {
  double left_kg = 0.0;    // m exp(-u)
  double leaked_kg = 0.0;  // m (1 - exp(-u)) = -m expm1(-u)
};

/// The leak over a rest of `duration_s` at constant temperature T in V, leaking
/// (mdot_0 / p_0) p(m, T): the perfect gas's exponential, exactly.
inline IsothermalLeak IsothermalLeakOver(const IdealGas& gas, double volume_m3, double temperature_K, double mass_kg,
                                         double leak_per_Pa, double duration_s) {
  const double rate_per_s = leak_per_Pa * gas.gas_constant_J_per_kgK * temperature_K / volume_m3;
  const double decay = rate_per_s * duration_s;
  return {mass_kg * std::exp(-decay), -mass_kg * std::expm1(-decay)};
}

/// The same for any equation of state: Simpson's rule on ln m over pieces of at most
/// kLeakPieceDecay of decay (see above), each piece's leak -m expm1(-decay).
template <TankEquationOfState Gas>
IsothermalLeak IsothermalLeakOver(const Gas& gas, double volume_m3, double temperature_K, double mass_kg,
                                  double leak_per_Pa, double duration_s) {
  const auto rate_per_s = [&](double m) { return leak_per_Pa * TankPressure(gas, m, temperature_K, volume_m3) / m; };
  const double first_rate = rate_per_s(mass_kg);
  const int pieces = std::max(1, static_cast<int>(std::ceil(first_rate * duration_s / kLeakPieceDecay)));
  const double h = duration_s / pieces;
  IsothermalLeak out{mass_kg, 0.0};
  double& m = out.left_kg;
  for (int i = 0; i < pieces; ++i) {
    const double start_rate = i == 0 ? first_rate : rate_per_s(m);
    const double middle = m * std::exp(-0.5 * h * rate_per_s(m * std::exp(-0.25 * h * start_rate)));
    const double middle_rate = rate_per_s(middle);
    const double end_rate = rate_per_s(m * std::exp(-h * middle_rate));
    const double decay = h * (start_rate + 4.0 * middle_rate + end_rate) / 6.0;
    out.leaked_kg -= m * std::expm1(-decay);
    m *= std::exp(-decay);
  }
  return out;
}

/// The sizing's load with the leak, and the gas the leak takes over the mission (from t = 0 to
/// the last jet of correction N_c).
struct LeakBudget {
  double initial_gas_mass_kg = 0.0;  // m_i
  double leaked_gas_kg = 0.0;        // m_i - N_c m_s - m_f
};

/// m_f / m_i of the closed form above for the load m_i (lambda = mdot_0 / m_i).
double LeakyResidualFraction(double initial_gas_mass_kg, double gas_per_correction_kg, int corrections,
                             double interval_s, double correction_time_s, double leak_kg_per_s);

/// The load that leaves m_f = x_m m_i after N_c corrections with the leak (the root above); with
/// no leak eq. 4.51's N_c m_s / (1 - x_m), bit for bit.
LeakBudget LoadWithLeak(double gas_per_correction_kg, double residual_fraction, int corrections, double interval_s,
                        double correction_time_s, double leak_kg_per_s);

}  // namespace coldgas
