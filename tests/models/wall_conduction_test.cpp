// models/wall_conduction: the wall of layers by the method of lines.
//  - The shapes' areas and the closed-form resistances against the textbook's (slab t/(k A),
//    cylinder ln(r2/r1)/(2 pi k L), sphere (1/r1 - 1/r2)/(4 pi k)); the flat-ended cylinder's
//    against a Gauss-Legendre quadrature, and its wall volume against models/blowdown.cpp's.
//  - Steady conduction through two layers (a liner and an overwrap) with films on both sides: the
//    discretised wall's steady state carries the heat of the analytic series resistance, and its
//    interface temperature is the analytic one, to 1e-12 (the conductances are exact resistances).
//  - The rates conserve the wall's heat: sum C_i dT_i/dt = Q_in + Q_out to rounding.
//  - A step change of the inner surface's temperature (the outer insulated) against the exact
//    solutions of H. S. Carslaw, J. C. Jaeger, "Conduction of Heat in Solids", 2nd ed., Oxford
//    (1959): the slab (ch. III), the hollow cylinder (ch. VII, the Bessel series) and the hollow
//    sphere (ch. IX, by u = r T the slab's equation). The semi-discrete system is solved exactly
//    (its generalised eigenvectors, no time-step error), so what is left is the grid's: the error
//    falls as the square of the cell, the order the scheme states (ratio 4 per halving).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "models/blowdown.hpp"
#include "models/wall_conduction.hpp"

namespace coldgas {
namespace wall_conduction_test {

constexpr double kPi = std::numbers::pi;

/// Gauss-Legendre quadrature of f on [a, b], n points (nodes by Newton on P_n, to rounding).
double GaussLegendre(const std::function<double(double)>& f, double a, double b, int n = 64) {
  double sum = 0.0;
  for (int i = 1; i <= n; ++i) {
    double x = std::cos(kPi * (i - 0.25) / (n + 0.5));
    double dp = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    sum += w * f(0.5 * (a + b) + 0.5 * (b - a) * x);
  }
  return 0.5 * (b - a) * sum;
}

TEST(WallConduction, ClosedFormResistancesAreTheTextbooks) {
  const double k = 16.0, d = 0.273, t = 0.025, l = 1.524;
  const WallLayer layer{"steel", t, 7800.0, 500.0, k};
  const double r1 = 0.5 * d, r2 = r1 + t;
  EXPECT_NEAR(SeriesResistance_K_per_W(SlabWallShape(2.0), {&layer, 1}) / (t / (k * 2.0)), 1.0, 1e-14);
  EXPECT_NEAR(SeriesResistance_K_per_W(LongCylinderWallShape(d, l), {&layer, 1}) /
                  (std::log(r2 / r1) / (2.0 * kPi * k * l)), 1.0, 1e-13);
  EXPECT_NEAR(SeriesResistance_K_per_W(SphereWallShape(d), {&layer, 1}) / ((1.0 / r1 - 1.0 / r2) / (4.0 * kPi * k)),
              1.0, 1e-13);
  // The flat-ended cylinder (two real roots of A; and L = D, the double root) by quadrature.
  for (const double length : {l, d, 0.1}) {
    const WallShape shape = FlatEndedCylinderWallShape(d, length);
    const double quadrature = GaussLegendre([&](double x) { return 1.0 / (k * shape.Area_m2(x)); }, 0.0, t);
    EXPECT_NEAR(SeriesResistance_K_per_W(shape, {&layer, 1}) / quadrature, 1.0, 1e-13) << length;
    const VesselGeometry vessel = CylinderGeometry(length, d, t, VesselOrientation::kVertical);
    EXPECT_NEAR(ShellVolume_m3(shape, 0.0, t) / vessel.wall_volume_m3, 1.0, 1e-13);
    EXPECT_NEAR(shape.Area_m2(0.0) / vessel.inner_area_m2, 1.0, 1e-15);
    EXPECT_NEAR(shape.Area_m2(t) / vessel.outer_area_m2, 1.0, 1e-15);
  }
  const VesselGeometry sphere = SphereGeometry(d, t);
  EXPECT_NEAR(ShellVolume_m3(SphereWallShape(d), 0.0, t) / sphere.wall_volume_m3, 1.0, 1e-13);
  // A thin cell deep in the wall: the log1p/atanh forms keep their digits (against quadrature).
  const WallShape shape = FlatEndedCylinderWallShape(d, l);
  const double x1 = 0.02, x2 = 0.02 + 1e-6;
  EXPECT_NEAR(InverseAreaIntegral_per_m(shape, x1, x2) /
                  GaussLegendre([&](double x) { return 1.0 / shape.Area_m2(x); }, x1, x2, 8), 1.0, 1e-14);
}

/// The steady temperatures of the discretised wall with films h_in A_in to T_gas and
/// h_out A_out to T_amb (a tridiagonal system, solved densely here: it is small).
Eigen::VectorXd SteadyState(const ConductionWall& wall, double h_in, double t_gas, double h_out, double t_amb) {
  const int n = wall.nodes();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (int i = 0; i + 1 < n; ++i) {
    const double g = wall.conductance_W_per_K[static_cast<std::size_t>(i)];
    a(i, i) += g, a(i + 1, i + 1) += g, a(i, i + 1) -= g, a(i + 1, i) -= g;
  }
  a(0, 0) += h_in * wall.inner_area_m2;
  b(0) += h_in * wall.inner_area_m2 * t_gas;
  a(n - 1, n - 1) += h_out * wall.outer_area_m2;
  b(n - 1) += h_out * wall.outer_area_m2 * t_amb;
  return a.partialPivLu().solve(b);
}

// A COPV-like wall (a 7 mm HDPE liner in a 17 mm CFRP overwrap, the KIT tank's) and a steel-lined
// sphere: the heat through the steady wall is (T_gas - T_amb)/(1/(h_in A_in) + R_1 + R_2 +
// 1/(h_out A_out)) with R_j the textbook's layer resistances, and the interface where the first
// layer's drop puts it; to 1e-12 relative for any number of cells.
TEST(WallConduction, SteadyConductionThroughTwoLayersIsTheSeriesResistance) {
  const WallLayer liner{"liner", 0.007, 945.0, 1584.0, 0.385};
  const WallLayer overwrap{"overwrap", 0.017, 1360.0, 1020.0, 0.5};
  const std::vector<WallLayer> layers = {liner, overwrap};
  const double d = 0.18, l = 0.7466, h_in = 350.0, h_out = 8.0, t_gas = 180.0, t_amb = 293.15;
  const double r0 = 0.5 * d, r1 = r0 + liner.thickness_m, r2 = r1 + overwrap.thickness_m;
  struct Shape {
    const char* name;
    WallShape shape;
    double r_liner, r_overwrap;  // textbook resistances
  };
  const Shape shapes[] = {
      {"long cylinder", LongCylinderWallShape(d, l), std::log(r1 / r0) / (2 * kPi * liner.conductivity_W_per_mK * l),
       std::log(r2 / r1) / (2 * kPi * overwrap.conductivity_W_per_mK * l)},
      {"sphere", SphereWallShape(d), (1 / r0 - 1 / r1) / (4 * kPi * liner.conductivity_W_per_mK),
       (1 / r1 - 1 / r2) / (4 * kPi * overwrap.conductivity_W_per_mK)},
  };
  for (const Shape& s : shapes) {
    for (const int cells : {1, 3, 20}) {
      SCOPED_TRACE(testing::Message() << s.name << ", " << cells << " cells a layer");
      const ConductionWall wall = DiscretiseWall(s.shape, layers, cells);
      ASSERT_EQ(wall.nodes(), 2 * cells + 1);
      ASSERT_EQ(wall.interface_nodes, (std::vector<int>{cells, 2 * cells}));
      const double film_in = 1.0 / (h_in * wall.inner_area_m2), film_out = 1.0 / (h_out * wall.outer_area_m2);
      const double heat_W = (t_amb - t_gas) / (film_in + s.r_liner + s.r_overwrap + film_out);
      const Eigen::VectorXd temperature = SteadyState(wall, h_in, t_gas, h_out, t_amb);
      EXPECT_NEAR(h_in * wall.inner_area_m2 * (temperature(0) - t_gas) / heat_W, 1.0, 1e-12);
      EXPECT_NEAR(h_out * wall.outer_area_m2 * (t_amb - temperature(wall.nodes() - 1)) / heat_W, 1.0, 1e-12);
      const double interface_K = t_gas + heat_W * (film_in + s.r_liner);
      EXPECT_NEAR(temperature(cells), interface_K, 1e-12 * interface_K);
      EXPECT_NEAR(SeriesResistance_K_per_W(s.shape, layers) / (s.r_liner + s.r_overwrap), 1.0, 1e-13);
    }
  }
}

TEST(WallConduction, RatesConserveTheWallsHeat) {
  const std::vector<WallLayer> layers = {{"liner", 0.003, 2700.0, 900.0, 160.0}, {"overwrap", 0.01, 1550.0, 900.0, 0.7}};
  const ConductionWall wall = DiscretiseWall(SphereWallShape(0.3), layers, 7);
  std::vector<double> t(static_cast<std::size_t>(wall.nodes())), rate(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 200.0 + 7.0 * std::sin(0.9 * static_cast<double>(i));
  ConductionRates(wall, t, -350.0, 25.0, rate);
  double sum = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) sum += wall.capacity_J_per_K[i] * rate[i];
  EXPECT_NEAR(sum, -325.0, 1e-10);
  // Capacities sum to the layers' rho c V.
  double capacity = 0.0;
  for (const double c : wall.capacity_J_per_K) capacity += c;
  const WallShape shape = SphereWallShape(0.3);
  EXPECT_NEAR(capacity / (2700.0 * 900.0 * ShellVolume_m3(shape, 0.0, 0.003) +
                          1550.0 * 900.0 * ShellVolume_m3(shape, 0.003, 0.013)), 1.0, 1e-13);
}

// ---------------------------------------------------------------------------------------------
// The step change: the wall at 0 (in units of the step), its inner surface held at 1 from t = 0,
// its outer face insulated; one layer of diffusivity kappa, thickness l.

/// The semi-discrete solution at time t at every node but the held one (node 0): exact in time.
std::vector<double> DiscreteStep(const ConductionWall& wall, double time_s) {
  const int n = wall.nodes() - 1;  // nodes 1..N
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) c(i) = wall.capacity_J_per_K[static_cast<std::size_t>(i + 1)];
  for (int i = 0; i < wall.nodes() - 1; ++i) {
    const double g = wall.conductance_W_per_K[static_cast<std::size_t>(i)];
    // between node i and i + 1 (unknowns i - 1 and i)
    k(i, i) += g;
    if (i > 0) k(i - 1, i - 1) += g, k(i - 1, i) -= g, k(i, i - 1) -= g;
  }
  // C dT/dt = -K T + g_0 e_1: steady T = 1; the deviation v = T - 1 obeys C dv/dt = -K v, v(0) = -1.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eigen(k, c.asDiagonal().toDenseMatrix());
  const Eigen::MatrixXd& v = eigen.eigenvectors();  // V^T C V = I
  const Eigen::VectorXd start = -Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd modal = v.transpose() * (c.asDiagonal() * start);
  Eigen::VectorXd decayed = modal;
  for (int i = 0; i < n; ++i) decayed(i) *= std::exp(-eigen.eigenvalues()(i) * time_s);
  const Eigen::VectorXd deviation = v * decayed;
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = 1.0 + deviation(i);
  return t;
}

/// The root of f in [a, b] (f(a), f(b) of opposite signs), by bisection to rounding.
double Bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 1e-15 * std::abs(b); ++i) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm < 0.0) == (fa < 0.0)) {
      a = m, fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/// C&J ch. III: 0 < x < l, T(0) = 1, dT/dx(l) = 0:
///   T = 1 - sum 4/((2n+1) pi) sin((2n+1) pi x/(2 l)) exp(-kappa (2n+1)^2 pi^2 t/(4 l^2)).
double SlabStep(double x, double t, double kappa, double l) {
  double sum = 0.0;
  for (int n = 0; n < 400; ++n) {
    const double m = (2.0 * n + 1.0) * kPi / (2.0 * l);
    sum += 4.0 / ((2.0 * n + 1.0) * kPi) * std::sin(m * x) * std::exp(-kappa * m * m * t);
  }
  return 1.0 - sum;
}

/// A series solution sum_n c_n X_n(r) exp(-kappa beta_n^2 t), its modes computed once.
struct Series {
  std::vector<double> beta, coefficient;
  std::function<double(double beta, double r)> mode;
  double Sum(double r, double t, double kappa) const {
    double sum = 0.0;
    for (std::size_t n = 0; n < beta.size(); ++n) sum += coefficient[n] * mode(beta[n], r) * std::exp(-kappa * beta[n] * beta[n] * t);
    return sum;
  }
};

/// C&J ch. IX: a < r < b, T(a) = 1, dT/dr(b) = 0. With v = r (T - 1): v_t = kappa v_rr, v(a) = 0,
/// b v_r(b) = v(b), v(r, 0) = -r; eigenfunctions sin(beta (r - a)) with tan(beta l) = b beta
/// (l = b - a): one root z = beta l in (0, pi/2), then one in each (n pi, n pi + pi/2).
Series SphereModes(double a, double b) {
  const double l = b - a, c = b / l;
  Series series;
  series.mode = [a](double beta, double r) { return std::sin(beta * (r - a)); };
  for (int n = 0; n < 300; ++n) {
    const double low = n == 0 ? 1e-9 : n * kPi, high = n * kPi + 0.5 * kPi - 1e-12;
    const double z = Bisect([&](double x) { return std::sin(x) - c * x * std::cos(x); }, low, high);
    const double beta = z / l;
    const double norm = 0.5 * l - std::sin(2.0 * z) / (4.0 * beta);  // int_a^b sin^2
    const double moment = std::sin(z) / (beta * beta) - l * std::cos(z) / beta + a * (1.0 - std::cos(z)) / beta;  // int r sin
    series.beta.push_back(beta);
    series.coefficient.push_back(-moment / norm);
  }
  return series;
}

/// C&J ch. VII: a < r < b, T(a) = 1, dT/dr(b) = 0: v = T - 1 = sum c_n U0(beta_n r) e^(-kappa beta^2 t),
/// U0(beta r) = J0(beta r) Y0(beta a) - J0(beta a) Y0(beta r), U0'(beta b) = 0 (J1 Y0(beta a) - J0(beta a) Y1 = 0 at
/// beta b), c_n = -int r U0 dr / int r U0^2 dr (by quadrature): the first 60 modes.
Series CylinderModes(double a, double b) {
  Series series;
  series.mode = [a](double beta, double x) {
    return std::cyl_bessel_j(0.0, beta * x) * std::cyl_neumann(0.0, beta * a) -
           std::cyl_bessel_j(0.0, beta * a) * std::cyl_neumann(0.0, beta * x);
  };
  const auto condition = [&](double beta) {
    return std::cyl_bessel_j(1.0, beta * b) * std::cyl_neumann(0.0, beta * a) -
           std::cyl_bessel_j(0.0, beta * a) * std::cyl_neumann(1.0, beta * b);
  };
  const double step = 0.05 * kPi / (b - a);
  for (double lo = 0.5 * step; series.beta.size() < 60; lo += step) {
    if ((condition(lo) < 0.0) == (condition(lo + step) < 0.0)) continue;
    const double beta = Bisect(condition, lo, lo + step);
    const double moment = GaussLegendre([&](double x) { return x * series.mode(beta, x); }, a, b, 96);
    const double norm = GaussLegendre([&](double x) { return x * series.mode(beta, x) * series.mode(beta, x); }, a, b, 96);
    series.beta.push_back(beta);
    series.coefficient.push_back(-moment / norm);
  }
  return series;
}

struct StepCase {
  const char* name;
  std::function<WallShape()> shape;
  std::function<double(double r, double t)> exact;  // at depth x, as radius a + x for the curved ones
};

// Steel (kappa = k/(rho c) = 16/(7800*500) = 4.1e-6 m2/s), 25 mm on a 273 mm bore (the Haque
// vessel's), at Fourier numbers kappa t/l^2 = 0.05 and 0.3 (early, the front inside the wall;
// late, the outer face warming). Errors: the largest over the nodes.
TEST(WallConduction, StepChangeConvergesAtSecondOrderToCarslawAndJaeger) {
  const double k = 16.0, rho = 7800.0, c = 500.0, l = 0.025, d = 0.273, length = 1.524;
  const double kappa = k / (rho * c), a = 0.5 * d, b = a + l;
  const WallLayer layer{"steel", l, rho, c, k};
  const Series sphere = SphereModes(a, b), cylinder = CylinderModes(a, b);
  const StepCase cases[] = {
      {"slab", [] { return SlabWallShape(1.0); }, [&](double x, double t) { return SlabStep(x, t, kappa, l); }},
      {"cylinder", [&] { return LongCylinderWallShape(d, length); },
       [&](double x, double t) { return 1.0 + cylinder.Sum(a + x, t, kappa); }},
      {"sphere", [&] { return SphereWallShape(d); },
       [&](double x, double t) { return 1.0 + sphere.Sum(a + x, t, kappa) / (a + x); }},
  };
  for (const StepCase& s : cases) {
    for (const double fourier : {0.05, 0.3}) {
      const double time_s = fourier * l * l / kappa;
      std::vector<double> errors;
      for (const int cells : {10, 20, 40, 80}) {
        const ConductionWall wall = DiscretiseWall(s.shape(), {&layer, 1}, cells);
        const std::vector<double> numeric = DiscreteStep(wall, time_s);
        double worst = 0.0;
        for (std::size_t i = 0; i < numeric.size(); ++i) {
          worst = std::max(worst, std::abs(numeric[i] - s.exact(wall.depth_m[i + 1], time_s)));
        }
        errors.push_back(worst);
      }
      std::printf("%-8s Fo = %.2f: max error %.3e %.3e %.3e %.3e (10-80 cells), ratios %.3f %.3f %.3f\n", s.name,
                  fourier, errors[0], errors[1], errors[2], errors[3], errors[0] / errors[1], errors[1] / errors[2],
                  errors[2] / errors[3]);
      // Second order: each halving divides the error by 4 (within 10 %), and 80 cells are within
      // 1e-4 of the step (the scheme's error, not the series': its terms are summed to 1e-16).
      for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
        EXPECT_NEAR(errors[i] / errors[i + 1], 4.0, 0.4) << s.name << " Fo " << fourier << " halving " << i;
      }
      EXPECT_LT(errors.back(), 1e-4) << s.name;
    }
  }
}


// RelaxGasAndConductingWall (the mission's closed-form rest with the conducting wall): the gas
// and the nodes against the matrix exponential of the same linear system computed another way,
// Eigen's Pade approximant with scaling and squaring of A = -C^-1 K (Higham 2005, Eigen's
// unsupported MatrixFunctions: no eigenvectors, no symmetry used), on the COPV's two layers
// (0.8 mm aluminium, 1.38 mm carbon/epoxy, 20 cells each: the cells' modes from ~2e-5 s to
// seconds, the gas's and the wall's to the structure ~1e3 s) from a wall left by a jet (a
// gradient through it) and a gas 0.1 K colder, at times from 1 ms (every mode alive: the whole
// decomposition) to 1e7 s (only the slowest alive, then none: the equilibrium). Agreement 1e-8 K
// on deviations of 0.1 K (measured 7.2e-10 K at 3000 s, 1e-12 K or less elsewhere): either
// method's eigenvalues are as accurate as |S| allows, ~eps |S| = 2e-11 /s (the liner's cells,
// |S| ~ 1.7e5 /s), an error in the exponent of the slowest mode (mu ~ 1.7e-4 /s, amplitude
// ~0.1 K) of at most 0.1 K x 2e-11 /s x max_t t e^(-mu t) = 0.1 K x 2e-11 / (e mu) = 4e-9 K; and
// the Pade form's squarings (~2^30 for |A t| ~ 5e8) add theirs. A missing mode, a wrong capacity
// or a sign moves them by 1e-3 K or more.
// And the heats close: the gas's C_g dT, the structure's sum C dT + C_g dT.
TEST(WallConduction, ConductingRestIsTheMatrixExponential) {
  const WallShape sphere = SphereWallShape(0.2712);
  const std::vector<WallLayer> layers = {{"liner", 0.8e-3, 2700.0, 896.0, 167.0},
                                         {"overwrap", 1.377e-3, 1560.0, 1020.0, 0.5}};
  const ConductionWall wall = DiscretiseWall(sphere, layers, 20);
  const int nodes = wall.nodes();
  const double gas_capacity = 1500.0, h = 1.2, g = 0.5, ts = 273.0;
  std::vector<double> start(static_cast<std::size_t>(nodes));
  for (int i = 0; i < nodes; ++i) start[static_cast<std::size_t>(i)] = 273.0 - 0.02 * std::exp(-0.3 * i);
  const double gas0 = 272.9;
  const int m = nodes + 1;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd c(m);
  c[0] = gas_capacity;
  for (int i = 0; i < nodes; ++i) c[i + 1] = wall.capacity_J_per_K[static_cast<std::size_t>(i)];
  const auto link = [&](int a, int b, double conductance) {
    k(a, a) += conductance;
    k(b, b) += conductance;
    k(a, b) -= conductance;
    k(b, a) -= conductance;
  };
  link(0, 1, h);
  for (int i = 0; i + 1 < nodes; ++i) link(i + 1, i + 2, wall.conductance_W_per_K[static_cast<std::size_t>(i)]);
  k(m - 1, m - 1) += g;
  const Eigen::MatrixXd a = -(c.cwiseInverse().asDiagonal() * k);
  Eigen::VectorXd x0(m);
  x0[0] = gas0 - ts;
  for (int i = 0; i < nodes; ++i) x0[i + 1] = start[static_cast<std::size_t>(i)] - ts;
  for (const double t : {1e-3, 0.1, 10.0, 300.0, 3000.0, 3e4, 1e5, 1e7}) {
    const Eigen::VectorXd expected = (a * t).exp() * x0;
    std::vector<double> relaxed = start;
    const WallRelaxation r = RelaxGasAndConductingWall(wall, gas_capacity, h, g, ts, gas0, relaxed, t);
    double worst = std::abs(r.gas_temperature_K - ts - expected[0]);
    for (int i = 0; i < nodes; ++i) worst = std::max(worst, std::abs(relaxed[static_cast<std::size_t>(i)] - ts - expected[i + 1]));
    double wall_heat = 0.0;
    for (int i = 0; i < nodes; ++i) {
      wall_heat += wall.capacity_J_per_K[static_cast<std::size_t>(i)] *
                   (relaxed[static_cast<std::size_t>(i)] - start[static_cast<std::size_t>(i)]);
    }
    std::printf("t = %g s: gas %.12f K, T_0 %.12f K; worst against exp(A t) %.3e K\n", t, r.gas_temperature_K,
                relaxed[0], worst);
    EXPECT_LT(worst, 1e-8) << t;
    EXPECT_EQ(r.wall_temperature_K, relaxed[0]);
    EXPECT_NEAR(r.heat_to_gas_J, gas_capacity * (r.gas_temperature_K - gas0), 1e-12 * gas_capacity);
    EXPECT_NEAR(r.heat_from_structure_J, wall_heat + r.heat_to_gas_J, 1e-9);
  }
  // Past every mode: the equilibrium, T_s everywhere, to the bit.
  std::vector<double> relaxed = start;
  EXPECT_EQ(RelaxGasAndConductingWall(wall, gas_capacity, h, g, ts, gas0, relaxed, 1e9).gas_temperature_K, ts);
  for (const double t : relaxed) EXPECT_EQ(t, ts);
}

// Insulated (G = 0): nothing from the structure, sum C T of gas and wall kept to rounding, and
// the long rest's end the capacity-weighted mean everywhere; without exchange (H = 0) the gas
// keeps its temperature and the wall relaxes to its own mean.
TEST(WallConduction, ConductingRestInsulatedKeepsItsHeat) {
  const ConductionWall wall = DiscretiseWall(SphereWallShape(0.27), std::vector<WallLayer>{{"shell", 2.89e-3, 7920.0, 500.0, 15.1}}, 20);
  const int nodes = wall.nodes();
  std::vector<double> start(static_cast<std::size_t>(nodes));
  for (int i = 0; i < nodes; ++i) start[static_cast<std::size_t>(i)] = 273.0 + 0.01 * i;
  const double gas_capacity = 1500.0, gas0 = 272.5;
  double wall_capacity = 0.0, wall_heat = 0.0;
  for (int i = 0; i < nodes; ++i) {
    wall_capacity += wall.capacity_J_per_K[static_cast<std::size_t>(i)];
    wall_heat += wall.capacity_J_per_K[static_cast<std::size_t>(i)] * start[static_cast<std::size_t>(i)];
  }
  const double mean = (wall_heat + gas_capacity * gas0) / (wall_capacity + gas_capacity);
  for (const double t : {1.0, 1e3, 1e8}) {
    std::vector<double> relaxed = start;
    const WallRelaxation r = RelaxGasAndConductingWall(wall, gas_capacity, 1.0, 0.0, 273.0, gas0, relaxed, t);
    EXPECT_EQ(r.heat_from_structure_J, 0.0);
    double heat = gas_capacity * r.gas_temperature_K;
    for (int i = 0; i < nodes; ++i) heat += wall.capacity_J_per_K[static_cast<std::size_t>(i)] * relaxed[static_cast<std::size_t>(i)];
    EXPECT_NEAR(heat, wall_heat + gas_capacity * gas0, 1e-12 * heat) << t;
    if (t == 1e8) {
      EXPECT_NEAR(r.gas_temperature_K, mean, 1e-9);
      for (const double node : relaxed) EXPECT_NEAR(node, mean, 1e-9);
    }
  }
  std::vector<double> relaxed = start;
  const WallRelaxation r = RelaxGasAndConductingWall(wall, gas_capacity, 0.0, 0.0, 273.0, gas0, relaxed, 1e8);
  EXPECT_EQ(r.gas_temperature_K, gas0);
  EXPECT_EQ(r.heat_to_gas_J, 0.0);
  for (const double node : relaxed) EXPECT_NEAR(node, wall_heat / wall_capacity, 1e-9);
}

// The reduced wall's inner surface (ReducedInnerTemperature_K: from H and its exponent at T_m
// alone) against the root of T_0 = T_m + R_0 H(T_0) (T - T_0) for H = c |T_0 - T|^n, the root
// r = (T - T_0)/(T - T_m) of r = 1/(1 + x r^n) found by iterating it in long double (the map's
// slope n x r^n / (1 + x r^n) < 1e-3: 20 iterations are the root to its rounding). The series is
// the root's to O(x^3): its error is at most 0.25 x^3 relative in H (measured 0.247 x^3 at n =
// 1/3, 0.16 and 0.11 at 1/4 and 1/5; 0 for n = 0, H constant), bounded by 0.3 x^3 + 4 eps; T_0 -
// T_m = R_0 q within the same fraction of itself. The shipped walls' x is at most 4e-4; a series
// without its second-order term misses by n (n + 1)/2 x^2, 1e2-1e4 times the bound.
TEST(WallConduction, ReducedInnerSurfaceIsTheRootOfItsImplicitEquation) {
  const double epsilon = std::numeric_limits<double>::epsilon();
  for (const double n : {0.0, 0.2, 0.25, 1.0 / 3.0}) {
    for (const double x : {1e-5, 4e-4, 2e-3}) {
      for (const double difference_K : {3.0, -0.5}) {  // T - T_m: the gas warmer or colder than the wall
        const double modal_K = 272.0, gas_K = modal_K + difference_K, resistance_K_per_W = 1e-5;
        const double h_modal = x / resistance_K_per_W;  // H at T_m
        long double r = 1.0L;
        for (int i = 0; i < 20; ++i) r = 1.0L / (1.0L + static_cast<long double>(x) * std::pow(r, static_cast<long double>(n)));
        const long double h_root = static_cast<long double>(h_modal) * std::pow(r, static_cast<long double>(n));
        const long double inner_root = static_cast<long double>(gas_K) - r * static_cast<long double>(difference_K);
        double conductance = 0.0;
        const double inner_K = ReducedInnerTemperature_K(modal_K, resistance_K_per_W, gas_K, InnerExchange{h_modal, n}, conductance);
        const double bound = 0.3 * x * x * x + 4.0 * epsilon;
        EXPECT_LE(static_cast<double>(std::abs(conductance - h_root) / h_root), bound) << n << " " << x;
        const double shift = static_cast<double>(inner_root) - modal_K;  // R_0 q
        EXPECT_NEAR(inner_K - modal_K, shift, bound * std::abs(shift) + 4.0 * epsilon * modal_K) << n << " " << x;
      }
    }
  }
}

// A rest of the reduced wall (RelaxGasAndReducedWallPiecewise: each secular solve starting from
// the last one's roots, moved along dmu/drho) is its pieces each solved from scratch
// (RelaxGasAndReducedWall, the roots from their intervals' middles), piece by piece: the gas and
// the modes at every piece's end within 1e-13 K (the roots to their rounding, ~eps relative,
// through e^(-mu t) with mu t <= 50: ~1e-14 of the ~1 K the rest moves them; measured 1.2e-15
// K, and 8.6e-12 K with a step of 1e-3 of tau taken as converged). The COPV's two
// layers (5 kept modes), H ~ |T_0 - T|^(1/3) above a floor, so that H changes over the rest's
// pieces and both the trials and the mean-H solves start from the last root; a wrong root or a
// start in the wrong interval misses by the rest's whole change.
TEST(WallConduction, ReducedRestFromTheLastRootsIsTheRestSolvedFromScratch) {
  const std::vector<WallLayer> layers = {{"liner", 0.8e-3, 2700.0, 896.0, 167.0}, {"overwrap", 1.38e-3, 1560.0, 1020.0, 0.5}};
  const ConductionWall conducting = DiscretiseWall(SphereWallShape(0.3), layers, 20);
  const double structure_W_per_K = 0.1, structure_K = 273.0, gas_capacity = 1500.0;
  const ReducedWall wall = ReduceWall(conducting, structure_W_per_K, 0.045);
  ASSERT_GE(wall.modes(), 3);
  std::vector<double> modes(static_cast<std::size_t>(wall.modes()));
  ReducedWallUniform(wall, -0.2, modes);
  const std::vector<double> start = modes;
  const auto exchange = [](double wall_K, double gas_K) {
    const double h = 2.0 * std::cbrt(std::abs(wall_K - gas_K));
    return h > 0.5 ? InnerExchange{h, 1.0 / 3.0} : InnerExchange{0.5, 0.0};
  };
  std::vector<WallRelaxationPiece> pieces;
  std::vector<double> piece_modes;
  const WallRelaxation end = RelaxGasAndReducedWallPiecewise(wall, gas_capacity, structure_W_per_K, structure_K, 268.0,
                                                             modes, 0.0, 6e4, exchange, pieces, piece_modes);
  ASSERT_GE(pieces.size(), 5U);
  const std::size_t k = start.size();
  int changing = 0;
  double largest_K = 0.0;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (p > 0 && pieces[p].conductance_W_per_K != pieces[p - 1].conductance_W_per_K) ++changing;
    std::vector<double> relaxed(piece_modes.begin() + static_cast<std::ptrdiff_t>(p * k),
                                piece_modes.begin() + static_cast<std::ptrdiff_t>((p + 1) * k));
    const double until = p + 1 < pieces.size() ? pieces[p + 1].start_s : 6e4;
    const WallRelaxation scratch = RelaxGasAndReducedWall(wall, gas_capacity, pieces[p].conductance_W_per_K, structure_W_per_K,
                                                          structure_K, pieces[p].gas_K, relaxed, until - pieces[p].start_s);
    const double gas_K = p + 1 < pieces.size() ? pieces[p + 1].gas_K : end.gas_temperature_K;
    EXPECT_NEAR(scratch.gas_temperature_K, gas_K, 1e-13) << p;
    largest_K = std::max(largest_K, std::abs(scratch.gas_temperature_K - gas_K));
    for (std::size_t j = 0; j < k; ++j) {
      const double mode = p + 1 < pieces.size() ? piece_modes[(p + 1) * k + j] : modes[j];
      // a mode's temperature on the inner surface: w_j z_j
      EXPECT_NEAR(wall.inner_gain[j] * relaxed[j], wall.inner_gain[j] * mode, 1e-13) << p << " " << j;
      largest_K = std::max(largest_K, std::abs(wall.inner_gain[j] * (relaxed[j] - mode)));
    }
  }
  std::printf("reduced rest of %zu pieces against each piece from scratch: within %.3e K\n", pieces.size(), largest_K);
  EXPECT_GE(changing, 3);  // H changed over the rest: the solves started from the last roots
  EXPECT_GT(end.gas_temperature_K - 268.0, 1.0);  // the rest moved the gas towards T_s
}

}  // namespace
}  // namespace coldgas
