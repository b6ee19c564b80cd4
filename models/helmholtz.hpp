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
/// in one pass over the terms, without allocation. The factors the terms share (delta^k, tau^k,
/// exp(-delta^l)) are computed once per evaluation; exponents t that are multiples of 1/8 (every
/// nitrogen and argon term) come from three square roots and products, not pow(); the others
/// (helium) take one exp each, folded into the Gaussian's own exp.

#include <array>
#include <cstddef>
#include <span>
#include <stdexcept>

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

/// tau^t is taken as tau^q (tau^(1/8))^r when 8t is a non-negative integer below 256 (q = whole,
/// r = eighths), else as exp(t ln tau) (r = -1). Decoded once, when the term is built.
struct TauExponent {
  int whole = 0;
  int eighths = -1;
  constexpr explicit TauExponent(double t) {
    const double t8 = 8.0 * t;
    if (t8 >= 0.0 && t8 < 256.0 && t8 == static_cast<double>(static_cast<int>(t8))) {
      whole = static_cast<int>(t8) / 8;
      eighths = static_cast<int>(t8) % 8;
    }
  }
};

/// n delta^d tau^t exp(-delta^l) (no exp factor when l = 0); 0 <= d, l < 32. The last four
/// members are derived once, for the evaluation (ResidualPart's groups).
struct ResidualPowerTerm {
  constexpr ResidualPowerTerm(double n_, int d_, double t_, int l_)
      : n(n_), d(d_), t(t_), l(l_), tau(t_), d_real(d_), l_real(l_), t_t_minus_1(t_ * (t_ - 1.0)) {}
  double n;
  int d;
  double t;
  int l;
  TauExponent tau;
  double d_real;
  double l_real;
  double t_t_minus_1;
};

/// n delta^d tau^t exp(-eta (delta - epsilon)^2 - beta (tau - gamma)^2); 0 <= d < 32.
struct GaussianTerm {
  constexpr GaussianTerm(double n_, int d_, double t_, double eta_, double beta_, double gamma_, double epsilon_)
      : n(n_), d(d_), t(t_), eta(eta_), beta(beta_), gamma(gamma_), epsilon(epsilon_), tau(t_) {}
  double n;
  int d;
  double t;
  double eta;
  double beta;
  double gamma;
  double epsilon;
  TauExponent tau;
};

/// A power term as the evaluation sums it, inside its group of terms with the same l:
/// x = n delta^d tau^t times each of 1, d, d (d - 1), t, t (t - 1), t d (precomputed here),
/// tau^t the part's tau_values[tau_value].
struct GroupedPowerTerm {
  double n = 0.0;
  double n_d = 0.0;
  double n_d_d_minus_1 = 0.0;
  double n_t = 0.0;
  double n_t_t_minus_1 = 0.0;
  double n_t_d = 0.0;
  int d = 0;
  int tau_value = 0;
};
/// The power terms with one l: they share exp(-delta^l) and, in g = delta d(ln a)/d(delta) =
/// d - l delta^l, the l delta^l, so the group's sums over its terms (GroupedPowerTerm) are
/// multiplied once.
struct PowerTermGroup {
  int l = 0;
  double l_real = 0.0;
  int begin = 0;  // [begin, end) of ResidualPart::grouped
  int end = 0;
};
/// A distinct exponent t of the power terms, decoded as the terms' own.
struct TauValue {
  double t = 0.0;
  TauExponent exponent{0.0};
};

/// The residual terms and what an evaluation has to prepare for them (the highest powers of
/// delta and tau, the l of exp(-delta^l), whether any tau^t needs tau^(1/8) or ln tau), found
/// once when the part is built; and the power terms grouped by l, with their distinct tau^t
/// (nitrogen: 32 power terms, l = 0 to 4, 20 distinct t), which the evaluation sums.
struct ResidualPart {
  static constexpr int kMaxPower = 32;
  static constexpr int kMaxPowerTerms = 64;
  constexpr ResidualPart(std::span<const ResidualPowerTerm> power_terms, std::span<const GaussianTerm> gaussian_terms)
      : power(power_terms), gaussian(gaussian_terms) {
    if (power.size() > static_cast<std::size_t>(kMaxPowerTerms)) throw std::invalid_argument("more than 64 residual power terms");
    auto note_tau = [&](const TauExponent& e) {
      if (e.eighths < 0) {
        needs_log_tau = true;
      } else {
        max_tau_power = e.whole > max_tau_power ? e.whole : max_tau_power;
        needs_tau_eighths = needs_tau_eighths || e.eighths > 0;
      }
    };
    for (const ResidualPowerTerm& term : power) {
      max_delta_power = term.d > max_delta_power ? term.d : max_delta_power;
      max_delta_power = term.l > max_delta_power ? term.l : max_delta_power;
      max_l = term.l > max_l ? term.l : max_l;
      note_tau(term.tau);
      if (term.d < 0 || term.l < 0 || term.d >= kMaxPower || term.l >= kMaxPower) {
        throw std::invalid_argument("residual term exponent outside 0..31");
      }
    }
    for (const GaussianTerm& term : gaussian) {
      max_delta_power = term.d > max_delta_power ? term.d : max_delta_power;
      note_tau(term.tau);
      if (term.d < 0 || term.d >= kMaxPower) throw std::invalid_argument("residual term exponent outside 0..31");
    }
    // Groups in the order their l first appears, terms in their order within each.
    for (std::size_t i = 0; i < power.size(); ++i) {
      bool seen = false;
      for (int g = 0; g < group_count; ++g) seen = seen || groups[g].l == power[i].l;
      if (seen) continue;
      PowerTermGroup& group = groups[group_count++];
      group.l = power[i].l;
      group.l_real = power[i].l_real;
      group.begin = grouped_count;
      for (std::size_t j = i; j < power.size(); ++j) {
        if (power[j].l != group.l) continue;
        const ResidualPowerTerm& from = power[j];
        GroupedPowerTerm& term = grouped[grouped_count++];
        term.n = from.n;
        term.n_d = from.n * from.d_real;
        term.n_d_d_minus_1 = from.n * (from.d_real * (from.d_real - 1.0));
        term.n_t = from.n * from.t;
        term.n_t_t_minus_1 = from.n * from.t_t_minus_1;
        term.n_t_d = from.n * (from.t * from.d_real);
        term.d = from.d;
        term.tau_value = tau_value_count;
        for (int k = 0; k < tau_value_count; ++k) {
          if (tau_values[k].t == from.t) term.tau_value = k;
        }
        if (term.tau_value == tau_value_count) tau_values[tau_value_count++] = {from.t, from.tau};
      }
      group.end = grouped_count;
    }
  }
  std::span<const ResidualPowerTerm> power;
  std::span<const GaussianTerm> gaussian;
  int max_delta_power = 0;
  int max_tau_power = 0;
  int max_l = 0;
  bool needs_tau_eighths = false;
  bool needs_log_tau = false;
  std::array<PowerTermGroup, kMaxPowerTerms> groups{};
  int group_count = 0;
  std::array<GroupedPowerTerm, kMaxPowerTerms> grouped{};
  int grouped_count = 0;
  std::array<TauValue, kMaxPowerTerms> tau_values{};
  int tau_value_count = 0;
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
/// Its derivatives alone (a is NaN), the same numbers to the bit without the logarithms a needs.
AlphaDerivatives IdealAlphaDerivatives(const IdealPart& ideal, double tau);

/// The residual part at (tau, delta), delta >= 0 (all zero at delta = 0).
AlphaDerivatives ResidualAlpha(const ResidualPart& residual, double tau, double delta);
/// Its d = delta alphar_delta alone (the pressure's: p = rho R T (1 + d)), the same number to the
/// bit at about half the cost.
double ResidualDeltaDerivative(const ResidualPart& residual, double tau, double delta);

}  // namespace coldgas
