#include "models/helmholtz.hpp"

#include <cmath>

namespace coldgas {
namespace {

// x^n for integer n (negative allowed) by repeated squaring: for the small exponents of the
// ideal parts as accurate as std::pow, and several times cheaper.
double IntPow(double x, int n) {
  if (n < 0) return 1.0 / IntPow(x, -n);
  double result = 1.0;
  while (n > 0) {
    if (n & 1) result *= x;
    x *= x;
    n >>= 1;
  }
  return result;
}

}  // namespace

AlphaDerivatives IdealAlpha(const IdealPart& ideal, double tau, double delta) {
  const double log_tau = std::log(tau);
  AlphaDerivatives r;
  // ln(delta) + a1 + a2 tau + c ln(tau) + (b1 + b2 tau)
  r.a = std::log(delta) + ideal.lead_a1 + ideal.lead_a2 * tau + ideal.log_tau_a * log_tau +
        ideal.offset_a1 + ideal.offset_a2 * tau;
  r.t = (ideal.lead_a2 + ideal.offset_a2) * tau + ideal.log_tau_a;
  r.tt = -ideal.log_tau_a;
  for (const IdealPowerTerm& term : ideal.power) {  // n tau^t
    const bool integer = term.t == std::trunc(term.t) && std::fabs(term.t) < 64.0;  // nitrogen's -1, -2, -3
    const double a = term.n * (integer ? IntPow(tau, static_cast<int>(term.t)) : std::exp(term.t * log_tau));
    r.a += a;
    r.t += a * term.t;
    r.tt += a * term.t * (term.t - 1.0);
  }
  for (const PlanckEinsteinTerm& term : ideal.planck_einstein) {  // n ln(1 - exp(-theta tau))
    const double x = term.theta * tau;
    const double e = std::exp(-x);
    const double one_minus_e = x < 0.5 ? -std::expm1(-x) : 1.0 - e;  // 1 - e exact enough unless e ~ 1
    r.a += term.n * std::log1p(-e);
    r.t += term.n * x * e / one_minus_e;
    r.tt -= term.n * x * x * e / (one_minus_e * one_minus_e);
  }
  r.d = 1.0;
  r.dd = -1.0;
  r.dt = 0.0;
  return r;
}

AlphaDerivatives ResidualAlpha(const ResidualPart& residual, double tau, double delta) {
  // The factors the terms share, each computed once: delta^k, tau^k, tau^(r/8), exp(-delta^l).
  double delta_powers[ResidualPart::kMaxPower];
  delta_powers[0] = 1.0;
  for (int k = 1; k <= residual.max_delta_power; ++k) delta_powers[k] = delta_powers[k - 1] * delta;
  double tau_powers[ResidualPart::kMaxPower];
  tau_powers[0] = 1.0;
  for (int k = 1; k <= residual.max_tau_power; ++k) tau_powers[k] = tau_powers[k - 1] * tau;
  double tau_eighths[8] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  if (residual.needs_tau_eighths) {
    const double half = std::sqrt(tau), quarter = std::sqrt(half), eighth = std::sqrt(quarter);
    tau_eighths[1] = eighth;
    tau_eighths[2] = quarter;
    tau_eighths[3] = quarter * eighth;
    tau_eighths[4] = half;
    tau_eighths[5] = half * eighth;
    tau_eighths[6] = half * quarter;
    tau_eighths[7] = half * quarter * eighth;
  }
  const double log_tau = residual.needs_log_tau ? std::log(tau) : 0.0;
  double exp_minus_delta_l[ResidualPart::kMaxPower];
  exp_minus_delta_l[0] = 1.0;  // l = 0: no exp factor
  for (int l = 1; l <= residual.max_l; ++l) exp_minus_delta_l[l] = std::exp(-delta_powers[l]);

  AlphaDerivatives r;
  // Each term is a = n delta^d tau^t f; g = delta d(ln a)/d(delta), h = tau d(ln a)/d(tau). Then
  // delta a_d = a g, delta^2 a_dd = a (g^2 - g + delta dg/d(delta)), tau a_t = a h, and so on.
  for (const ResidualPowerTerm& term : residual.power) {
    const double tau_t = term.tau.eighths >= 0 ? tau_powers[term.tau.whole] * tau_eighths[term.tau.eighths]
                                               : std::exp(term.t * log_tau);
    const double delta_l = delta_powers[term.l];  // l = 0: g = d and no slope, as l multiplies it
    const double a = term.n * delta_powers[term.d] * tau_t * exp_minus_delta_l[term.l];
    const double g = term.d_real - term.l_real * delta_l;
    const double g_slope = -term.l_squared * delta_l;  // delta dg/d(delta)
    const double at = a * term.t;
    r.a += a;
    r.d += a * g;
    r.dd += a * (g * (g - 1.0) + g_slope);
    r.t += at;
    r.tt += a * term.t_t_minus_1;
    r.dt += at * g;
  }
  for (const GaussianTerm& term : residual.gaussian) {
    const double dd = delta - term.epsilon, dt = tau - term.gamma;
    double exponent = -term.eta * dd * dd - term.beta * dt * dt;
    double tau_t = 1.0;
    if (term.tau.eighths >= 0) {
      tau_t = tau_powers[term.tau.whole] * tau_eighths[term.tau.eighths];
    } else {
      exponent += term.t * log_tau;  // one exp, not two
    }
    const double a = term.n * delta_powers[term.d] * tau_t * std::exp(exponent);
    const double g = term.d - 2.0 * term.eta * delta * dd;   // delta d(ln a)/d(delta)
    const double h = term.t - 2.0 * term.beta * tau * dt;    // tau d(ln a)/d(tau)
    r.a += a;
    r.d += a * g;
    r.dd += a * (g * g - term.d - 2.0 * term.eta * delta * delta);
    r.t += a * h;
    r.tt += a * (h * h - term.t - 2.0 * term.beta * tau * tau);
    r.dt += a * g * h;
  }
  return r;
}

}  // namespace coldgas
