#pragma once
/// Real-gas properties from the reference Helmholtz equations of state (models/fluids/fluid.hpp
/// names the fluids, their papers and the reference states of h and s). SI mass units: kg/m3, K,
/// Pa, J/kg, J/(kg K). The property formulas are those of the data files' `forms` block (Span 2000,
/// table 3.3), with tau = T_r/T, delta = rho/rho_r, A = 1 + delta alphar_d - delta tau alphar_dt and
/// B = 1 + 2 delta alphar_d + delta^2 alphar_dd:
///   p = rho R T (1 + delta alphar_d)     u = R T tau (alpha0_t + alphar_t)     h = u + p/rho
///   s = R [tau (alpha0_t + alphar_t) - alpha0 - alphar]     c_v = -R tau^2 (alpha0_tt + alphar_tt)
///   c_p = c_v + R A^2/B     w^2 = R T (B - A^2/(tau^2 (alpha0_tt + alphar_tt)))
///   mu_JT rho R = -(delta alphar_d + delta^2 alphar_dd + delta tau alphar_dt) / (A^2 - tau^2 alpha_tt B)
///
/// Validity: the equations hold from the triple point (helium: lambda point) to the published
/// maximum temperature and pressure, in the single-phase region (the limits are applied with a
/// relative slack of 1e-9, so that a state computed at a limit is not refused for its rounding).
/// StateFromDensityTemperature and PressureFromDensityTemperature evaluate the equation as given,
/// without checks (the caller asks CheckDensityTemperature). The inversions throw NoSolutionError,
/// naming the fluid and the state, when the state they find or are asked for is outside the
/// validity range or not a gas. The data have no melting lines: a compressed state beyond the
/// melting line is not recognised as such (except where the equation gives c_v <= 0 there).

#include <optional>
#include <string>

#include "models/fluids/fluid.hpp"

namespace coldgas {

struct FluidState {
  double density_kg_per_m3 = 0.0;
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  double compressibility = 0.0;           // Z = p/(rho R T)
  double internal_energy_J_per_kg = 0.0;
  double enthalpy_J_per_kg = 0.0;
  double entropy_J_per_kgK = 0.0;
  double cv_J_per_kgK = 0.0;
  double cp_J_per_kgK = 0.0;
  double speed_of_sound_m_per_s = 0.0;
  double joule_thomson_K_per_Pa = 0.0;    // (dT/dp)_h
  // The partial derivatives a rigid tank's first law needs (models/equation_of_state.hpp):
  double dp_drho_at_constant_T_m2_per_s2 = 0.0;     // (dp/drho)_T = R T B
  double dp_dT_at_constant_rho_Pa_per_K = 0.0;      // (dp/dT)_rho = rho R A
  double du_drho_at_constant_T_J_m3_per_kg2 = 0.0;  // (du/drho)_T = R T delta tau alphar_dt / rho
};

/// Every property at (rho, T), from one pass over the ideal and one over the residual terms.
FluidState StateFromDensityTemperature(const Fluid& fluid, double density_kg_per_m3, double temperature_K);
/// The same state without its entropy (NaN), which alone needs ln(delta), ln(tau) and the
/// ideal part's logarithms: every other member to the bit (the replay's tank state at each
/// right-hand side, models/reference_gas.cpp).
FluidState StateWithoutEntropy(const Fluid& fluid, double density_kg_per_m3, double temperature_K);

/// The reduced derivatives a state's properties are made of (the header's formulas): of the
/// residual part d = delta alphar_d, dd = delta^2 alphar_dd, dt = delta tau alphar_dt, and of the
/// whole alpha0 + alphar t = tau alpha_t, tt = tau^2 alpha_tt (the ideal part's delta
/// derivatives are ln(delta)'s).
struct ReducedDerivatives {
  double d = 0.0;
  double dd = 0.0;
  double dt = 0.0;
  double t = 0.0;
  double tt = 0.0;
};
/// They at (tau, delta), from one pass over the ideal and one over the residual terms.
ReducedDerivatives ReducedDerivativesAt(const Fluid& fluid, double tau, double delta);
/// The state at (rho, T) from them, every member but the entropy (NaN): StateWithoutEntropy is
/// this of ReducedDerivativesAt; a tabulated equation (models/reference_table.hpp) gives its own.
FluidState StateFromReducedDerivatives(const Fluid& fluid, double density_kg_per_m3, double temperature_K,
                                       const ReducedDerivatives& reduced);

/// p(rho, T) alone (the residual part only).
double PressureFromDensityTemperature(const Fluid& fluid, double density_kg_per_m3, double temperature_K);

/// Which root of p(rho, T) = p: the gas (below T_c: the vapour, rho <= rho''(T)) or, below T_c,
/// the liquid (rho >= rho'(T)). Above T_c both are the one supercritical root.
enum class DensityRoot { kGas, kLiquid };

/// rho from (p, T): Newton steps on p(rho) at fixed T inside a bracket, bisection when a step
/// would leave it; below T_c the bracket ends at the saturated vapour (gas) or starts at the
/// saturated liquid (liquid). Within 1e-3 T_c of the critical point (above or below it) the
/// bracket comes from the isotherm alone, without the phase equilibrium: the gas is the smallest
/// root, below the vapour spinodal (where (dp/drho)_T = 0) when the isotherm has a loop, the
/// liquid beyond the liquid spinodal (tests/models/critical_point_test.cpp). Stops when the Newton
/// step is below 1e-12 relative. Throws
/// NoSolutionError for a (p, T) outside the validity range, and for a gas at or above the
/// saturation pressure (or a liquid below it). density_guess_kg_per_m3 > 0 (a nearby state's)
/// starts the Newton steps there instead of at the ideal gas's (or the saturation's) density.
double DensityFromPressureTemperature(const Fluid& fluid, double pressure_Pa, double temperature_K,
                                      DensityRoot root = DensityRoot::kGas, double density_guess_kg_per_m3 = 0.0);

/// T from (rho, u) and from (rho, s): Newton on u(T) (slope c_v) and s(T) (slope c_v/T) at fixed
/// rho inside [T_min, T_max], until the step is below 1e-9 relative (the error after it is
/// ~1e-18). guess_K > 0 (e.g. the previous step's T) saves iterations. A T deep inside the dome,
/// or where the equation has c_v <= 0 (beyond the melting line), counts as too low: the root is
/// sought above it. Throws NoSolutionError when the root is outside [T_min, T_max], above the
/// pressure limit, inside the two-phase dome, or does not exist on the c_v > 0 branch.
double TemperatureFromDensityEnergy(const Fluid& fluid, double density_kg_per_m3,
                                    double internal_energy_J_per_kg, double guess_K = 0.0);
double TemperatureFromDensityEntropy(const Fluid& fluid, double density_kg_per_m3,
                                     double entropy_J_per_kgK, double guess_K = 0.0);

/// Phase equilibrium at T (T_min <= T < T_c): p(rho', T) = p(rho'', T) and g(rho', T) = g(rho'', T),
/// solved with Akasaka's Newton method (J. Therm. Sci. Technol. 3 (2008) 442) on the reduced
/// J = delta (1 + delta alphar_d) and K = delta alphar_d + alphar + ln delta, from the ancillary
/// curves, until both density steps are below 1e-10 relative (the error after that is rounding).
/// Within 1e-3 T_c of the critical point, where it fails from the ancillaries, it starts from the
/// isotherm's loop (Maxwell's equal areas of a cubic about its middle). Throws NoSolutionError
/// outside [T_min, T_c), NumericalError if it does not converge: within about 1e-8 T_c of the
/// critical point (3e-7 for helium), where the rounding of the two conditions over their vanishing
/// Jacobian exceeds 1e-6 of the densities (the checks then use the isotherm's loop).
struct SaturationState {
  double temperature_K = 0.0;
  double pressure_Pa = 0.0;
  double liquid_density_kg_per_m3 = 0.0;   // rho'
  double vapour_density_kg_per_m3 = 0.0;   // rho''
};
SaturationState SaturationFromTemperature(const Fluid& fluid, double temperature_K);

/// What is wrong with a state, if anything, and a message that names the fluid and the state.
enum class Validity {
  kValid,
  kNotPositive,              // p, rho or T <= 0 (or not a number)
  kBelowMinimumTemperature,  // below the triple point (helium: lambda point)
  kAboveMaximumTemperature,  // above the published range
  kAboveMaximumPressure,     // above the published range
  kTwoPhase,                 // (rho, T) inside the saturation dome
  kCondensed,                // (p, T) at or above the saturation pressure: no gas at that state
};
struct ValidityViolation {
  Validity kind = Validity::kValid;
  std::string message;
};

/// A (p, T) as a gas: the range, and below T_c the vapour pressure. The vapour-pressure ancillary
/// decides when p is more than 1 % from it (its stated error is below 0.01 %); closer, the
/// phase-equilibrium solve does. Within 1e-3 T_c of the critical point the ancillaries decide
/// nothing (helium's are 0.35 % off in p and 6 % in density there): the phase equilibrium does,
/// started from the isotherm's loop where it does not converge from the ancillaries; where it
/// does not converge at all (the dome narrower than 1e-6 of rho_c), the loop itself (p at its
/// middle); and where the isotherm has no loop, the equation has no dome: every p is a gas.
std::optional<ValidityViolation> CheckPressureTemperature(const Fluid& fluid, double pressure_Pa,
                                                          double temperature_K);
/// A (rho, T): the range (p from the equation), and below T_c the dome rho'' < rho < rho'. The
/// density ancillaries decide more than 2 % away from rho'' and rho' (their stated errors are below
/// 0.25 %), the phase-equilibrium solve closer, and always within 1e-3 T_c of the critical point
/// (as for (p, T)). A compressed liquid (rho >= rho') is valid.
std::optional<ValidityViolation> CheckDensityTemperature(const Fluid& fluid, double density_kg_per_m3,
                                                         double temperature_K);

/// Viscosity and thermal conductivity: nitrogen and argon by Lemmon & Jacobsen (2004) (dilute +
/// residual, and for the conductivity the critical enhancement), helium by Arp et al. (1998) and
/// Hands & Arp (1981) (models/helium_transport.hpp). Throws NoSolutionError for a fluid without
/// transport data.
struct TransportProperties {
  double viscosity_Pa_s = 0.0;
  double thermal_conductivity_W_per_mK = 0.0;
};
TransportProperties TransportFromDensityTemperature(const Fluid& fluid, double density_kg_per_m3,
                                                    double temperature_K);

}  // namespace coldgas
