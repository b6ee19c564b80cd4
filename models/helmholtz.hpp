#pragma once
/// A generic Helmholtz-energy equation of state in reduced form (Span 2000, "Multiparameter
/// Equations of State", ch. 3): alpha = a/(R T) = alpha0(tau, delta) + alphar(tau, delta) with
/// tau = T_r/T and delta = rho/rho_r (molar). The term types are those of the reference
/// equations of nitrogen (Span et al. 2000), argon (Tegeler et al. 1999) and helium (Ortiz Vega
/// et al. 2023), as models/fluids/data/*.json write them in their `forms` block:
///
///   ideal     alpha0 = ln(delta) + a1 + a2 tau + c ln(tau) + sum n_i tau^t_i
///                      + sum n_i ln(1 - exp(-theta_i tau)) + (b1 + b2 tau)   [reference-state offset]
///   residual  alphar = sum n_i delta^d_i tau^t_i exp(-delta^l_i)            [power; no exp when l_i = 0]
///                    + sum n_i delta^d_i tau^t_i exp(-eta_i (delta - eps_i)^2 - beta_i (tau - gamma_i)^2)
///
/// Each evaluation returns the value and all derivatives up to second order (incl. the mixed one)
/// in one pass over the terms, without allocation. Exponents t that are multiples of 1/8 (every
/// nitrogen and argon term) are computed from square roots and products, not pow().

#include <span>

namespace coldgas {

struct IdealPowerTerm { double n; double t; };             // n tau^t
struct PlanckEinsteinTerm { double n; double theta; };      // n ln(1 - exp(-theta tau)), theta = v/T_r

struct IdealPart {
  double lead_a1 = 0.0;     // ln(delta) + a1 + a2 tau
  double lead_a2 = 0.0;
  double log_tau_a = 0.0;   // c ln(tau)
  std::span<const IdealPowerTerm> power{};
  std::span<const PlanckEinsteinTerm> planck_einstein{};
  double offset_a1 = 0.0;   // b1 + b2 tau: a reference-state shift of u, h, s only
  double offset_a2 = 0.0;
};

struct ResidualPowerTerm { double n; int d; double t; int l; };  // n delta^d tau^t exp(-delta^l)
struct GaussianTerm {
  double n; int d; double t; double eta; double beta; double gamma; double epsilon;
};

struct ResidualPart {
  std::span<const ResidualPowerTerm> power{};
  std::span<const GaussianTerm> gaussian{};
};

/// alpha and its reduced derivatives: d = delta alpha_delta, dd = delta^2 alpha_delta,delta,
/// t = tau alpha_tau, tt = tau^2 alpha_tau,tau, dt = delta tau alpha_delta,tau. The property
/// formulas only ever need these products, which stay finite as delta -> 0.
struct AlphaDerivatives {
  double a = 0.0;
  double d = 0.0;
  double dd = 0.0;
  double t = 0.0;
  double tt = 0.0;
  double dt = 0.0;
};

/// The ideal part at (tau, delta); its delta derivatives are those of ln(delta): d = 1, dd = -1, dt = 0.
AlphaDerivatives IdealAlpha(const IdealPart& ideal, double tau, double delta);

/// The residual part at (tau, delta), delta >= 0 (all zero at delta = 0).
AlphaDerivatives ResidualAlpha(const ResidualPart& residual, double tau, double delta);

}  // namespace coldgas
