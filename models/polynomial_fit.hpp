#pragma once
/// Least-squares polynomial fits, for exporting coldgas's thrust and Isp laws to tools that take
/// polynomials (cli/export_command.cpp: Basilisk's blow-down in the fuel mass; GMAT's form
/// holds coldgas's laws exactly and needs no fit). Pure functions.
///
/// The fit is made in the scaled variable u = (x - centre)/half_width in [-1, 1] (normal
/// equations well conditioned for the low degrees used here) and then expanded back into plain
/// powers of x, the form the receiving tools evaluate.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace coldgas {

/// y ~ sum_i coefficients[i] x^i (ascending powers).
struct PolynomialFit {
  std::vector<double> coefficients;  // ascending: c0 + c1 x + c2 x^2 ...
  double worst_relative_error = 0.0;  // max |fit - y|/|y| over the points fitted
  double x_min = 0.0;
  double x_max = 0.0;
};

/// sum_i c[i] x^i, Horner.
inline double EvaluatePolynomial(const std::vector<double>& ascending, double x) {
  double value = 0.0;
  for (auto c = ascending.rbegin(); c != ascending.rend(); ++c) value = value * x + *c;
  return value;
}

/// The least-squares polynomial of `degree` through the points (x, y); needs more distinct x than
/// degree. Throws std::invalid_argument otherwise.
inline PolynomialFit FitPolynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  const std::size_t n = static_cast<std::size_t>(degree) + 1;
  if (x.size() != y.size() || x.size() < n) throw std::invalid_argument("polynomial fit: too few points");
  PolynomialFit fit;
  fit.x_min = *std::min_element(x.begin(), x.end());
  fit.x_max = *std::max_element(x.begin(), x.end());
  const double centre = 0.5 * (fit.x_max + fit.x_min);
  const double half_width = 0.5 * (fit.x_max - fit.x_min);
  if (!(half_width > 0.0)) throw std::invalid_argument("polynomial fit: the points span no range");
  // Normal equations A^T A a = A^T y in u, solved by Gaussian elimination with partial pivoting.
  std::vector<std::vector<double>> m(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double u = (x[k] - centre) / half_width;
    std::vector<double> powers(n, 1.0);
    for (std::size_t i = 1; i < n; ++i) powers[i] = powers[i - 1] * u;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) m[i][j] += powers[i] * powers[j];
      m[i][n] += powers[i] * y[k];
    }
  }
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r) {
      if (std::abs(m[r][col]) > std::abs(m[pivot][col])) pivot = r;
    }
    std::swap(m[col], m[pivot]);
    if (m[col][col] == 0.0) throw std::invalid_argument("polynomial fit: singular system (too few distinct points)");
    for (std::size_t r = 0; r < n; ++r) {
      if (r == col) continue;
      const double factor = m[r][col] / m[col][col];
      for (std::size_t j = col; j <= n; ++j) m[r][j] -= factor * m[col][j];
    }
  }
  std::vector<double> in_u(n);
  for (std::size_t i = 0; i < n; ++i) in_u[i] = m[i][n] / m[i][i];
  // Back to powers of x: u = (x - centre)/h, so u^i = sum_j binom(i, j) x^j (-centre)^(i-j) / h^i.
  fit.coefficients.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double binomial = 1.0;  // binom(i, j), j from 0
    for (std::size_t j = 0; j <= i; ++j) {
      fit.coefficients[j] += in_u[i] * binomial * std::pow(-centre, static_cast<double>(i - j)) /
                             std::pow(half_width, static_cast<double>(i));
      binomial = binomial * static_cast<double>(i - j) / static_cast<double>(j + 1);
    }
  }
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double error = std::abs(EvaluatePolynomial(fit.coefficients, x[k]) - y[k]) / std::abs(y[k]);
    fit.worst_relative_error = std::max(fit.worst_relative_error, error);
  }
  return fit;
}

}  // namespace coldgas
