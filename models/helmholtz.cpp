#include "models/helmholtz.hpp"

#include <cmath>

namespace coldgas {
namespace {

// x^n for integer n (negative allowed) by repeated squaring: exact for the small exponents of
// the equations, and several times cheaper than std::pow.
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

// x^0, x^1, ..., x^31, each product computed once, on first use.
class PowerTable {
 public:
  explicit PowerTable(double x) : x_(x) { powers_[0] = 1.0; }
  double operator[](int k) {
    if (k >= kSize) return IntPow(x_, k);
    while (filled_ <= k) {
      powers_[filled_] = powers_[filled_ - 1] * x_;
      ++filled_;
    }
    return powers_[k];
  }

 private:
  static constexpr int kSize = 32;
  double x_;
  int filled_ = 1;
  double powers_[kSize];
};

// tau^t for one tau and many t. When 8t is a non-negative integer, tau^t = tau^q tau^(r/8) with
// tau^(1/8), tau^(1/4), tau^(1/2) from three square roots (computed on first use); other
// exponents take exp(t ln tau).
class TauPowers {
 public:
  explicit TauPowers(double tau) : tau_(tau), integer_(tau) {}

  double Pow(double t) {
    double value = 1.0;
    return InEighths(t, value) ? value : std::exp(t * LogTau());
  }

  // tau^t into `value` when 8t is a non-negative integer; false (value untouched) otherwise.
  bool InEighths(double t, double& value) {
    const double t8 = 8.0 * t;
    if (!(t8 >= 0.0 && t8 < 1e6)) return false;
    const int k = static_cast<int>(t8);
    if (k != t8) return false;
    const int q = k / 8, r = k % 8;
    value = r == 0 ? integer_[q] : integer_[q] * Eighth(r);
    return true;
  }

  double LogTau() {
    if (!have_log_) {
      log_tau_ = std::log(tau_);
      have_log_ = true;
    }
    return log_tau_;
  }

 private:
  double Eighth(int r) {  // tau^(r/8), r = 1..7
    if (!have_eighths_) {
      const double half = std::sqrt(tau_), quarter = std::sqrt(half), eighth = std::sqrt(quarter);
      eighths_[1] = eighth;
      eighths_[2] = quarter;
      eighths_[3] = quarter * eighth;
      eighths_[4] = half;
      eighths_[5] = half * eighth;
      eighths_[6] = half * quarter;
      eighths_[7] = half * quarter * eighth;
      have_eighths_ = true;
    }
    return eighths_[r];
  }

  double tau_;
  PowerTable integer_;
  double log_tau_ = 0.0;
  bool have_log_ = false;
  bool have_eighths_ = false;
  double eighths_[8] = {1.0};
};

// exp(-delta^l) for the few l of the power terms, each computed once per evaluation.
class ExpMinusDeltaPowers {
 public:
  double Get(int l, double delta_l) {
    if (l >= kCached) return std::exp(-delta_l);
    if (!(have_ & (1u << l))) {
      values_[l] = std::exp(-delta_l);
      have_ |= 1u << l;
    }
    return values_[l];
  }

 private:
  static constexpr int kCached = 8;
  unsigned have_ = 0;
  double values_[kCached] = {};
};

}  // namespace

AlphaDerivatives IdealAlpha(const IdealPart& ideal, double tau, double delta) {
  TauPowers tau_powers(tau);
  const double log_tau = tau_powers.LogTau();
  AlphaDerivatives r;
  // ln(delta) + a1 + a2 tau + c ln(tau) + (b1 + b2 tau)
  r.a = std::log(delta) + ideal.lead_a1 + ideal.lead_a2 * tau + ideal.log_tau_a * log_tau +
        ideal.offset_a1 + ideal.offset_a2 * tau;
  r.t = (ideal.lead_a2 + ideal.offset_a2) * tau + ideal.log_tau_a;
  r.tt = -ideal.log_tau_a;
  for (const IdealPowerTerm& term : ideal.power) {  // n tau^t
    const bool integer = term.t == std::trunc(term.t) && std::fabs(term.t) < 64.0;  // nitrogen's -1, -2, -3
    const double a = term.n * (integer ? IntPow(tau, static_cast<int>(term.t)) : tau_powers.Pow(term.t));
    r.a += a;
    r.t += a * term.t;
    r.tt += a * term.t * (term.t - 1.0);
  }
  for (const PlanckEinsteinTerm& term : ideal.planck_einstein) {  // n ln(1 - exp(-theta tau))
    const double x = term.theta * tau;
    const double e = std::exp(-x);
    const double one_minus_e = -std::expm1(-x);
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
  TauPowers tau_powers(tau);
  PowerTable delta_powers(delta);
  ExpMinusDeltaPowers exp_minus_delta_powers;
  AlphaDerivatives r;
  // Each term is a = n delta^d tau^t f; g = delta d(ln a)/d(delta), h = tau d(ln a)/d(tau). Then
  // delta a_d = a g, delta^2 a_dd = a (g^2 - g + delta g_delta delta), tau a_t = a h, and so on.
  for (const ResidualPowerTerm& term : residual.power) {
    double a = term.n * delta_powers[term.d] * tau_powers.Pow(term.t);
    double g = term.d;
    double g_slope = 0.0;  // delta * dg/d(delta) = -l^2 delta^l
    if (term.l != 0) {
      const double delta_l = delta_powers[term.l];
      a *= exp_minus_delta_powers.Get(term.l, delta_l);
      g -= term.l * delta_l;
      g_slope = -static_cast<double>(term.l * term.l) * delta_l;
    }
    r.a += a;
    r.d += a * g;
    r.dd += a * (g * (g - 1.0) + g_slope);
    r.t += a * term.t;
    r.tt += a * term.t * (term.t - 1.0);
    r.dt += a * term.t * g;
  }
  for (const GaussianTerm& term : residual.gaussian) {
    const double dd = delta - term.epsilon, dt = tau - term.gamma;
    double exponent = -term.eta * dd * dd - term.beta * dt * dt;
    double tau_t = 1.0;
    if (!tau_powers.InEighths(term.t, tau_t)) exponent += term.t * tau_powers.LogTau();  // one exp, not two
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
