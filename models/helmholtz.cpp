#include "models/helmholtz.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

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

namespace {

/// IdealAlpha; without kValue, a is not evaluated (NaN): no ln(delta), ln(tau), ln(1 - e^-x).
template <bool kValue>
AlphaDerivatives EvaluateIdeal(const IdealPart& ideal, double tau, double delta) {
  const double log_tau = kValue ? std::log(tau) : 0.0;
  AlphaDerivatives r;
  // ln(delta) + a1 + a2 tau + c ln(tau) + (b1 + b2 tau)
  r.a = kValue ? std::log(delta) + ideal.lead_a1 + ideal.lead_a2 * tau + ideal.log_tau_a * log_tau + ideal.offset_a1 +
                     ideal.offset_a2 * tau
               : std::numeric_limits<double>::quiet_NaN();
  r.t = (ideal.lead_a2 + ideal.offset_a2) * tau + ideal.log_tau_a;
  r.tt = -ideal.log_tau_a;
  for (const IdealPowerTerm& term : ideal.power) {  // n tau^t
    const bool integer = term.t == std::trunc(term.t) && std::fabs(term.t) < 64.0;  // nitrogen's -1, -2, -3
    const double a =
        term.n * (integer ? IntPow(tau, static_cast<int>(term.t)) : std::exp(term.t * (kValue ? log_tau : std::log(tau))));
    if constexpr (kValue) r.a += a;
    r.t += a * term.t;
    r.tt += a * term.t * (term.t - 1.0);
  }
  for (const PlanckEinsteinTerm& term : ideal.planck_einstein) {  // n ln(1 - exp(-theta tau))
    const double x = term.theta * tau;
    const double e = std::exp(-x);
    const double one_minus_e = x < 0.5 ? -std::expm1(-x) : 1.0 - e;  // 1 - e exact enough unless e ~ 1
    if constexpr (kValue) r.a += term.n * std::log1p(-e);
    r.t += term.n * x * e / one_minus_e;
    r.tt -= term.n * x * x * e / (one_minus_e * one_minus_e);
  }
  r.d = 1.0;
  r.dd = -1.0;
  r.dt = 0.0;
  return r;
}

}  // namespace

AlphaDerivatives IdealAlpha(const IdealPart& ideal, double tau, double delta) {
  return EvaluateIdeal<true>(ideal, tau, delta);
}

AlphaDerivatives IdealAlphaDerivatives(const IdealPart& ideal, double tau) {
  return EvaluateIdeal<false>(ideal, tau, 1.0);
}

namespace {

/// Two doubles in one SSE2 register (GCC's vector extension): +, * lane by lane, IEEE as scalars.
typedef double Pair __attribute__((vector_size(16)));
/// The two adjacent coefficients of a term from `first` on (n, n_d; n_d_d_minus_1, n_t; n_t_t_minus_1, n_t_d).
template <std::size_t kFirst>
Pair LoadPair(const GroupedPowerTerm& term) {
  Pair pair;
  std::memcpy(&pair, reinterpret_cast<const unsigned char*>(&term) + kFirst, sizeof pair);
  return pair;
}
static_assert(offsetof(GroupedPowerTerm, n_d) == offsetof(GroupedPowerTerm, n) + sizeof(double) &&
              offsetof(GroupedPowerTerm, n_t) == offsetof(GroupedPowerTerm, n_d_d_minus_1) + sizeof(double) &&
              offsetof(GroupedPowerTerm, n_t_d) == offsetof(GroupedPowerTerm, n_t_t_minus_1) + sizeof(double));

/// ResidualAlpha; with kDeltaOnly, only d (the pressure's), by the same operations (so the same
/// number to the bit) without the sums the others need.
template <bool kDeltaOnly>
AlphaDerivatives EvaluateResidual(const ResidualPart& residual, double tau, double delta) {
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

  // The distinct tau^t of the power terms.
  double tau_t[ResidualPart::kMaxPowerTerms];
  for (int k = 0; k < residual.tau_value_count; ++k) {
    const TauValue& value = residual.tau_values[static_cast<std::size_t>(k)];
    tau_t[k] = value.exponent.eighths >= 0 ? tau_powers[value.exponent.whole] * tau_eighths[value.exponent.eighths]
                                           : std::exp(value.t * log_tau);
  }

  AlphaDerivatives r;
  // Each term is a = n delta^d tau^t f; g = delta d(ln a)/d(delta), h = tau d(ln a)/d(tau). Then
  // delta a_d = a g, delta^2 a_dd = a (g^2 - g + delta dg/d(delta)), tau a_t = a h, and so on.
  // A power term has f = exp(-delta^l), g = d - l x (x = delta^l), delta dg/d(delta) = -l^2 x and
  // h = t. Over the terms of one l, with their x_i = n_i delta^d_i tau^t_i summed as
  //   S = sum x, S_d = sum x d, S_dd = sum x d (d - 1), S_t = sum x t, S_tt = sum x t (t - 1), S_td = sum x t d,
  // the group adds f S to a, f (S_d - l x S) to delta a_d,
  // f (S_dd - 2 l x S_d + (l^2 x^2 + l x - l^2 x) S) to delta^2 a_dd (g (g - 1) + delta dg/d(delta) expanded),
  // f S_t, f S_tt to tau a_t, tau^2 a_tt, and f (S_td - l x S_t) to delta tau a_dt.
  for (int group_index = 0; group_index < residual.group_count; ++group_index) {
    const PowerTermGroup& group = residual.groups[static_cast<std::size_t>(group_index)];
    // The six sums two at a time (SSE2 lanes: each lane the same multiply and add as one sum
    // alone, so the same numbers to the bit, in half the instructions).
    Pair sums_a{0.0, 0.0}, sums_b{0.0, 0.0}, sums_c{0.0, 0.0};  // (S, S_d), (S_dd, S_t), (S_tt, S_td)
    for (int i = group.begin; i < group.end; ++i) {
      const GroupedPowerTerm& term = residual.grouped[static_cast<std::size_t>(i)];
      const double x = delta_powers[term.d] * tau_t[term.tau_value];
      const Pair xx{x, x};
      sums_a += LoadPair<offsetof(GroupedPowerTerm, n)>(term) * xx;
      if constexpr (!kDeltaOnly) {
        sums_b += LoadPair<offsetof(GroupedPowerTerm, n_d_d_minus_1)>(term) * xx;
        sums_c += LoadPair<offsetof(GroupedPowerTerm, n_t_t_minus_1)>(term) * xx;
      }
    }
    const double sum = sums_a[0], sum_d = sums_a[1];
    const double sum_dd = sums_b[0], sum_t = sums_b[1], sum_tt = sums_c[0], sum_td = sums_c[1];
    const double f = exp_minus_delta_l[group.l];
    const double lx = group.l_real * delta_powers[group.l];  // 0 for l = 0
    r.d += f * (sum_d - lx * sum);
    if constexpr (kDeltaOnly) continue;
    r.a += f * sum;
    r.dd += f * (sum_dd - 2.0 * lx * sum_d + (lx * lx + lx - group.l_real * lx) * sum);
    r.t += f * sum_t;
    r.tt += f * sum_tt;
    r.dt += f * (sum_td - lx * sum_t);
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
    r.d += a * g;
    if constexpr (kDeltaOnly) continue;
    const double h = term.t - 2.0 * term.beta * tau * dt;    // tau d(ln a)/d(tau)
    r.a += a;
    r.dd += a * (g * g - term.d - 2.0 * term.eta * delta * delta);
    r.t += a * h;
    r.tt += a * (h * h - term.t - 2.0 * term.beta * tau * tau);
    r.dt += a * g * h;
  }
  return r;
}

}  // namespace

AlphaDerivatives ResidualAlpha(const ResidualPart& residual, double tau, double delta) {
  return EvaluateResidual<false>(residual, tau, delta);
}

double ResidualDeltaDerivative(const ResidualPart& residual, double tau, double delta) {
  return EvaluateResidual<true>(residual, tau, delta).d;
}

}  // namespace coldgas
