#include "models/wall_conduction.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "models/errors.hpp"

namespace coldgas {

WallShape SlabWallShape(double area_m2) { return {area_m2, 0.0, 0.0}; }

WallShape LongCylinderWallShape(double inner_diameter_m, double length_m) {
  // A = pi (D + 2x) L
  return {std::numbers::pi * inner_diameter_m * length_m, 2.0 * std::numbers::pi * length_m, 0.0};
}

WallShape SphereWallShape(double inner_diameter_m) {
  // A = pi (D + 2x)^2
  constexpr double pi = std::numbers::pi;
  return {pi * inner_diameter_m * inner_diameter_m, 4.0 * pi * inner_diameter_m, 4.0 * pi};
}

WallShape FlatEndedCylinderWallShape(double inner_diameter_m, double length_m) {
  // A = pi (D + 2x)(L + 2x) + pi/2 (D + 2x)^2 = pi (D L + D^2/2) + pi (4 D + 2 L) x + 6 pi x^2,
  // d/dx of V(x) = pi/4 (D + 2x)^2 (L + 2x) (models/blowdown.cpp, CylinderGeometry).
  constexpr double pi = std::numbers::pi;
  const double d = inner_diameter_m, l = length_m;
  return {pi * (d * l + 0.5 * d * d), pi * (4.0 * d + 2.0 * l), 6.0 * pi};
}

double InverseAreaIntegral_per_m(const WallShape& s, double x1, double x2) {
  const double h = x2 - x1;
  if (s.a2 == 0.0) {
    if (s.a1_m == 0.0) return h / s.a0_m2;
    return std::log1p(s.a1_m * h / s.Area_m2(x1)) / s.a1_m;  // ln(A(x2)/A(x1))/a1
  }
  // With u = 2 a2 x + a1 and the discriminant q = a1^2 - 4 a0 a2, the antiderivative of 1/A is
  // -(2/sqrt q) atanh(sqrt q / u) (q > 0), (2/sqrt(-q)) atan(u/sqrt(-q)) (q < 0), -2/u (q = 0: a
  // sphere). Between the ends, by the difference formulas of atanh and atan, with no cancellation
  // (every form tends to the double root's 2 du/(u1 u2) as q -> 0, the cylinder with L -> D).
  const double q = s.a1_m * s.a1_m - 4.0 * s.a0_m2 * s.a2;
  const double u1 = 2.0 * s.a2 * x1 + s.a1_m;
  const double du = 2.0 * s.a2 * h;
  const double u1u2 = u1 * (u1 + du);
  if (q > 0.0) {
    const double r = std::sqrt(q);
    return 2.0 * std::atanh(r * du / (u1u2 - q)) / r;
  }
  if (q < 0.0) {
    const double r = std::sqrt(-q);
    return 2.0 * std::atan(r * du / (u1u2 - q)) / r;
  }
  return 2.0 * du / u1u2;
}

double ShellVolume_m3(const WallShape& s, double x1, double x2) {
  return (x2 - x1) * (s.a0_m2 + s.a1_m * 0.5 * (x1 + x2) + s.a2 * (x1 * x1 + x1 * x2 + x2 * x2) / 3.0);
}

double SeriesResistance_K_per_W(const WallShape& shape, std::span<const WallLayer> layers) {
  double resistance = 0.0, depth = 0.0;
  for (const WallLayer& layer : layers) {
    resistance += InverseAreaIntegral_per_m(shape, depth, depth + layer.thickness_m) / layer.conductivity_W_per_mK;
    depth += layer.thickness_m;
  }
  return resistance;
}

ConductionWall DiscretiseWall(const WallShape& shape, std::span<const WallLayer> layers, int cells_per_layer) {
  ConductionWall wall;
  const std::size_t nodes = layers.size() * static_cast<std::size_t>(cells_per_layer) + 1;
  wall.depth_m.reserve(nodes);
  wall.capacity_J_per_K.assign(nodes, 0.0);
  wall.depth_m.push_back(0.0);
  double start = 0.0;
  for (const WallLayer& layer : layers) {
    const double rho_c = layer.density_kg_per_m3 * layer.specific_heat_J_per_kgK;
    for (int i = 1; i <= cells_per_layer; ++i) {
      // faces at start + t i/n (the last exactly at the layer's outer face)
      const double x1 = wall.depth_m.back();
      const double x2 = i == cells_per_layer ? start + layer.thickness_m
                                             : start + layer.thickness_m * static_cast<double>(i) / cells_per_layer;
      const double middle = 0.5 * (x1 + x2);
      const std::size_t node = wall.depth_m.size() - 1;
      wall.capacity_J_per_K[node] += rho_c * ShellVolume_m3(shape, x1, middle);
      wall.capacity_J_per_K[node + 1] += rho_c * ShellVolume_m3(shape, middle, x2);
      wall.conductance_W_per_K.push_back(layer.conductivity_W_per_mK / InverseAreaIntegral_per_m(shape, x1, x2));
      wall.depth_m.push_back(x2);
    }
    start += layer.thickness_m;
    wall.interface_nodes.push_back(static_cast<int>(wall.depth_m.size()) - 1);
  }
  wall.inner_area_m2 = shape.Area_m2(0.0);
  wall.outer_area_m2 = shape.Area_m2(wall.depth_m.back());
  return wall;
}

void ConductionRates(const ConductionWall& wall, std::span<const double> t, double inner_heat_in_W,
                     double outer_heat_in_W, std::span<double> rate) {
  const std::size_t n = t.size();
  for (std::size_t i = 0; i < n; ++i) rate[i] = 0.0;
  rate[0] = inner_heat_in_W;
  rate[n - 1] += outer_heat_in_W;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double flow_W = wall.conductance_W_per_K[i] * (t[i] - t[i + 1]);  // from node i to i + 1
    rate[i] -= flow_W;
    rate[i + 1] += flow_W;
  }
  for (std::size_t i = 0; i < n; ++i) rate[i] /= wall.capacity_J_per_K[i];
}

double WallHeatContent_J(const ConductionWall& wall, std::span<const double> t) {
  double sum = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) sum += wall.capacity_J_per_K[i] * t[i];
  return sum;
}

double WallMeanTemperature_K(const ConductionWall& wall, std::span<const double> t) {
  double capacity = 0.0;
  for (const double c : wall.capacity_J_per_K) capacity += c;
  return WallHeatContent_J(wall, t) / capacity;
}

namespace {

/// The symmetric tridiagonal S = C^(-1/2) K C^(-1/2) of the chain (gas first, then the nodes):
/// diagonal d, off-diagonal e (e[j] between j and j + 1), and sqrt(C).
struct RestChain {
  std::vector<double> d, e, root_capacity;
  int size() const { return static_cast<int>(d.size()); }
};

/// The number of eigenvalues of S below sigma (the Sturm count: the negative pivots of the
/// LDL^T factorisation of S - sigma I, a zero pivot replaced by -pivmin as LAPACK's dstebz does).
int SturmCount(const RestChain& s, double sigma, double pivmin) {
  int count = 0;
  double q = 1.0;
  for (int j = 0; j < s.size(); ++j) {
    const std::size_t n = static_cast<std::size_t>(j);
    q = s.d[n] - sigma - (j > 0 ? s.e[n - 1] * s.e[n - 1] / q : 0.0);
    if (std::abs(q) < pivmin) q = -pivmin;
    if (q < 0.0) ++count;
  }
  return count;
}

/// Solves (S - sigma I) x = b in place by Gaussian elimination with partial pivoting (LAPACK's
/// dgtsv), a pivot below `pivmin` replaced by it (eps |S|, as LAPACK's dlagtf perturbs them:
/// inverse iteration wants the near-singular solve, not an overflow).
void ShiftedSolve(const RestChain& s, double sigma, double pivmin, std::vector<double>& b,
                  std::vector<double>& diag, std::vector<double>& upper, std::vector<double>& upper2) {
  const std::size_t m = s.d.size();
  diag.assign(m, 0.0);
  upper.assign(m, 0.0);
  upper2.assign(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) diag[j] = s.d[j] - sigma;
  for (std::size_t j = 0; j + 1 < m; ++j) upper[j] = s.e[j];
  const std::vector<double>& lower = s.e;  // the row below's subdiagonal (read only)
  for (std::size_t j = 0; j + 1 < m; ++j) {
    if (std::abs(diag[j]) >= std::abs(lower[j])) {
      if (std::abs(diag[j]) < pivmin) diag[j] = pivmin;
      const double f = lower[j] / diag[j];
      diag[j + 1] -= f * upper[j];
      b[j + 1] -= f * b[j];
      upper2[j] = 0.0;
    } else {  // swap rows j and j + 1
      const double f = diag[j] / lower[j];
      diag[j] = lower[j];
      const double t = diag[j + 1];
      diag[j + 1] = upper[j] - f * t;
      if (j + 2 < m) {
        upper2[j] = upper[j + 1];
        upper[j + 1] = -f * upper2[j];
      }
      upper[j] = t;
      std::swap(b[j], b[j + 1]);
      b[j + 1] -= f * b[j];
    }
  }
  if (std::abs(diag[m - 1]) < pivmin) diag[m - 1] = pivmin;
  for (std::size_t k = m; k-- > 0;) {
    double v = b[k];
    if (k + 1 < m) v -= upper[k] * b[k + 1];
    if (k + 2 < m) v -= upper2[k] * b[k + 2];
    b[k] = v / diag[k];
  }
}

/// u <- sum over the modes of exp(-mu t) v (v . u), the modes with mu t <= kRelaxedModeExponent.
void RelaxModes(const RestChain& s, double time_s, std::vector<double>& u) {
  const int m = s.size();
  double norm = 0.0;
  for (int j = 0; j < m; ++j) {
    const std::size_t n = static_cast<std::size_t>(j);
    norm = std::max(norm, std::abs(s.d[n]) + (j > 0 ? std::abs(s.e[n - 1]) : 0.0) + (j + 1 < m ? std::abs(s.e[n]) : 0.0));
  }
  const double epsilon = std::numeric_limits<double>::epsilon();
  const double pivmin = std::numeric_limits<double>::min() / epsilon * std::max(1.0, norm * norm);
  const double threshold = time_s > 0.0 ? kRelaxedModeExponent / time_s : HUGE_VAL;
  const int slow = threshold >= norm ? m : SturmCount(s, threshold, pivmin);
  std::vector<double> result(static_cast<std::size_t>(m), 0.0);
  if (slow > kMaxSlowModes) {
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(s.d.data(), m);
    const Eigen::VectorXd e = Eigen::Map<const Eigen::VectorXd>(s.e.data(), m - 1);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
    solver.computeFromTridiagonal(d, e, Eigen::ComputeEigenvectors);
    const Eigen::Map<const Eigen::VectorXd> u0(u.data(), m);
    Eigen::Map<Eigen::VectorXd> out(result.data(), m);
    for (int j = 0; j < m; ++j) {
      const double mu = std::max(0.0, solver.eigenvalues()[j]);
      if (mu * time_s > kRelaxedModeExponent) continue;
      const auto v = solver.eigenvectors().col(j);
      out += std::exp(-mu * time_s) * v.dot(u0) * v;
    }
    u = std::move(result);
    return;
  }
  // The slow modes, ascending: each eigenvalue isolated by bisection on the Sturm count (its
  // interval holding it alone, to 1e-2 of it), then the Rayleigh quotient iteration from the
  // interval's middle, held inside it (cubic: ~3 solves to the accuracy a count has, ~eps |S|),
  // the vector orthogonalised against the slower ones (as LAPACK's dstein for close eigenvalues).
  std::vector<std::vector<double>> vectors;
  std::vector<double> diag, upper, upper2;
  const double floor = 4.0 * epsilon * norm;
  const auto at = [](int j) { return static_cast<std::size_t>(j); };
  // Every count narrows every slow eigenvalue's interval (as LAPACK's dstebz): below sigma the
  // first `count`, above it the others. An interval spanning decades is cut at its geometric
  // middle (at a sixteenth of its top while its bottom is 0).
  std::vector<double> lows(at(slow), -floor), highs(at(slow), threshold);
  std::vector<int> low_counts(at(slow), 0), high_counts(at(slow), slow);
  const auto narrow = [&](double sigma) {
    const int count = SturmCount(s, sigma, pivmin);
    for (int j = 0; j < slow; ++j) {
      if (j < count && sigma < highs[at(j)]) {
        highs[at(j)] = sigma;
        high_counts[at(j)] = count;
      }
      if (j >= count && sigma > lows[at(j)]) {
        lows[at(j)] = sigma;
        low_counts[at(j)] = count;
      }
    }
  };
  for (int k = 0; k < slow; ++k) {
    for (int step = 0; step < 400; ++step) {
      const double lo = lows[at(k)], hi = highs[at(k)];
      if (hi - lo <= floor) break;
      if (low_counts[at(k)] == k && high_counts[at(k)] == k + 1 && hi - lo <= 1e-2 * hi) break;
      narrow(lo <= 0.0 ? hi / 16.0 : hi > 4.0 * lo ? std::sqrt(lo * hi) : 0.5 * (lo + hi));
    }
    const double lo = lows[at(k)], hi = highs[at(k)];
    double sigma = 0.5 * (lo + hi);
    std::vector<double> v(at(m), 1.0);
    for (int j = 0; j < m; ++j) v[at(j)] += 1e-3 * j;  // not orthogonal to any mode
    for (int iteration = 0; iteration < 8; ++iteration) {
      ShiftedSolve(s, sigma, epsilon * norm, v, diag, upper, upper2);
      double largest = 0.0;
      for (const double c : v) largest = std::max(largest, std::abs(c));
      for (double& c : v) c /= largest;
      for (const std::vector<double>& w : vectors) {
        double dot = 0.0;
        for (int j = 0; j < m; ++j) dot += w[at(j)] * v[at(j)];
        for (int j = 0; j < m; ++j) v[at(j)] -= dot * w[at(j)];
      }
      double length = 0.0;
      for (const double c : v) length += c * c;
      length = std::sqrt(length);
      for (double& c : v) c /= length;
      // The Rayleigh quotient v . S v.
      double quotient = 0.0;
      for (int j = 0; j < m; ++j) {
        double sv = s.d[at(j)] * v[at(j)];
        if (j > 0) sv += s.e[at(j - 1)] * v[at(j - 1)];
        if (j + 1 < m) sv += s.e[at(j)] * v[at(j + 1)];
        quotient += v[at(j)] * sv;
      }
      if (!(quotient > lo && quotient < hi)) quotient = sigma;  // held in the isolating interval
      const bool converged = iteration >= 1 && std::abs(quotient - sigma) <= floor;
      sigma = quotient;
      if (converged) break;
    }
    const double mu = std::max(0.0, sigma);
    double dot = 0.0;
    for (int j = 0; j < m; ++j) dot += v[at(j)] * u[at(j)];
    const double weight = std::exp(-mu * time_s) * dot;
    for (int j = 0; j < m; ++j) result[at(j)] += weight * v[at(j)];
    vectors.push_back(std::move(v));
  }
  u = std::move(result);
}

}  // namespace

WallRelaxation RelaxGasAndConductingWall(const ConductionWall& wall, double gas_heat_capacity_J_per_K,
                                         double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                                         double structure_temperature_K, double gas_temperature_K,
                                         std::span<double> nodes_K, double time_s) {
  // The chain: the gas (without exchange, H = 0, the gas is left out: it keeps its temperature),
  // then the nodes; conductance k_j from j to j + 1, G to the structure from the last.
  const bool gas = gas_to_wall_W_per_K > 0.0;
  const std::size_t nodes = nodes_K.size();
  const std::size_t first = gas ? 1 : 0;
  const std::size_t m = nodes + first;
  std::vector<double> capacity(m), link(m, 0.0);  // link[j]: from j to j + 1 (the last: G)
  if (gas) {
    capacity[0] = gas_heat_capacity_J_per_K;
    link[0] = gas_to_wall_W_per_K;
  }
  for (std::size_t i = 0; i < nodes; ++i) {
    capacity[first + i] = wall.capacity_J_per_K[i];
    link[first + i] = i + 1 < nodes ? wall.conductance_W_per_K[i] : wall_to_structure_W_per_K;
  }
  RestChain s;
  s.d.resize(m);
  s.e.resize(m - 1);
  s.root_capacity.resize(m);
  for (std::size_t j = 0; j < m; ++j) s.root_capacity[j] = std::sqrt(capacity[j]);
  for (std::size_t j = 0; j < m; ++j) {
    s.d[j] = (link[j] + (j > 0 ? link[j - 1] : 0.0)) / capacity[j];
    if (j + 1 < m) s.e[j] = -link[j] / (s.root_capacity[j] * s.root_capacity[j + 1]);
  }
  std::vector<double> u(m);
  if (gas) u[0] = s.root_capacity[0] * (gas_temperature_K - structure_temperature_K);
  for (std::size_t i = 0; i < nodes; ++i) u[first + i] = s.root_capacity[first + i] * (nodes_K[i] - structure_temperature_K);
  RelaxModes(s, time_s, u);
  WallRelaxation result;
  result.gas_temperature_K = gas ? structure_temperature_K + u[0] / s.root_capacity[0] : gas_temperature_K;
  double wall_heat_J = 0.0, wall_capacity = 0.0;
  std::vector<double> end(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    end[i] = structure_temperature_K + u[first + i] / s.root_capacity[first + i];
    wall_heat_J += wall.capacity_J_per_K[i] * (end[i] - nodes_K[i]);
    wall_capacity += wall.capacity_J_per_K[i];
  }
  result.heat_to_gas_J = gas_heat_capacity_J_per_K * (result.gas_temperature_K - gas_temperature_K);
  if (wall_to_structure_W_per_K == 0.0) {
    // Insulated: sum C T is kept; the rounding of the modes' sum shifted off every temperature.
    const double shift_K = -(wall_heat_J + result.heat_to_gas_J) / (wall_capacity + (gas ? gas_heat_capacity_J_per_K : 0.0));
    for (double& t : end) t += shift_K;
    if (gas) result.gas_temperature_K += shift_K;
    result.heat_to_gas_J = gas_heat_capacity_J_per_K * (result.gas_temperature_K - gas_temperature_K);
    wall_heat_J = -result.heat_to_gas_J;
  }
  result.heat_from_structure_J = wall_to_structure_W_per_K == 0.0 ? 0.0 : wall_heat_J + result.heat_to_gas_J;
  std::copy(end.begin(), end.end(), nodes_K.begin());
  result.wall_temperature_K = nodes_K[0];
  return result;
}

namespace {

/// The pieces of RelaxGasAndWallPiecewise's rule (HeldConductancePieces, models/wall_heat.hpp) over
/// a wall whose state relaxes with the gas under a held H: the conducting wall's nodes, the
/// reduced wall's modes. `relax(H, piece_s, gas_K, state)` relaxes the state over one piece (state
/// overwritten), `conductance_at(state, gas_K, inner_K)` is H there with T_0 into inner_K. The end
/// state and the heats summed; the pieces (wall_K: T_0) and each piece's starting state into
/// `pieces` and `piece_states`, both cleared first.
template <class Relax, class ConductanceAt>
WallRelaxation RelaxPiecewise(double gas_heat_capacity_J_per_K, double gas_temperature_K, std::span<double> state,
                              double t_begin_s, double t_end_s, const Relax& relax,
                              const ConductanceAt& conductance_at, std::vector<WallRelaxationPiece>& pieces,
                              std::vector<double>& piece_states) {
  WallRelaxation end;
  end.gas_temperature_K = gas_temperature_K;
  pieces.clear();
  piece_states.clear();
  std::vector<double> trial_state(state.begin(), state.end());
  double inner_K = 0.0;
  HeldConductancePieces schedule(t_begin_s, t_end_s);  // the lumped wall's rule (models/wall_heat.hpp)
  while (!schedule.done()) {
    const double h0 = conductance_at(state, end.gas_temperature_K, inner_K);
    if (!(h0 >= 0.0) || !std::isfinite(h0)) {
      throw NumericalError(fmt::format("no wall-gas conductance (h A = {} W/K) at T = {} K, T_0 = {} K", h0,
                                       end.gas_temperature_K, inner_K));
    }
    const double piece_s = schedule.Trial(h0, gas_heat_capacity_J_per_K);
    std::copy(state.begin(), state.end(), trial_state.begin());
    const WallRelaxation trial = relax(h0, piece_s, end.gas_temperature_K, std::span<double>(trial_state));
    double trial_inner_K = 0.0;
    const double h1 = conductance_at(trial_state, trial.gas_temperature_K, trial_inner_K);
    if (!schedule.Accept(h0, h1)) continue;
    const double conductance = 0.5 * (h0 + h1);
    pieces.push_back({schedule.start_s(), end.gas_temperature_K, inner_K, conductance});
    piece_states.insert(piece_states.end(), state.begin(), state.end());
    const WallRelaxation piece = h1 == h0 ? trial : relax(conductance, piece_s, end.gas_temperature_K, state);
    if (h1 == h0) std::copy(trial_state.begin(), trial_state.end(), state.begin());
    end.gas_temperature_K = piece.gas_temperature_K;
    end.wall_temperature_K = piece.wall_temperature_K;
    end.heat_to_gas_J += piece.heat_to_gas_J;
    end.heat_from_structure_J += piece.heat_from_structure_J;
    schedule.Advance();
  }
  if (pieces.empty()) conductance_at(state, end.gas_temperature_K, end.wall_temperature_K);
  return end;
}

}  // namespace

WallRelaxation RelaxGasAndConductingWallPiecewise(
    const ConductionWall& wall, double gas_heat_capacity_J_per_K, double wall_to_structure_W_per_K,
    double structure_temperature_K, double gas_temperature_K, std::span<double> nodes_K, double t_begin_s,
    double t_end_s, const std::function<double(double wall_K, double gas_K)>& conductance_W_per_K,
    std::vector<WallRelaxationPiece>& pieces, std::vector<double>& piece_nodes_K) {
  const auto relax = [&](double conductance, double time_s, double gas_K, std::span<double> nodes) {
    return RelaxGasAndConductingWall(wall, gas_heat_capacity_J_per_K, conductance, wall_to_structure_W_per_K,
                                     structure_temperature_K, gas_K, nodes, time_s);
  };
  // H at the inner surface T_0, the first node.
  const auto conductance_at = [&](std::span<const double> nodes, double gas_K, double& inner_K) {
    inner_K = nodes[0];
    return conductance_W_per_K(nodes[0], gas_K);
  };
  return RelaxPiecewise(gas_heat_capacity_J_per_K, gas_temperature_K, nodes_K, t_begin_s, t_end_s, relax,
                        conductance_at, pieces, piece_nodes_K);
}

}  // namespace coldgas

namespace coldgas {

ReducedWall ReduceWall(const ConductionWall& wall, double wall_to_structure_W_per_K, double fastest_kept_s) {
  const int n = wall.nodes();
  Eigen::VectorXd d(n), e(std::max(n - 1, 0)), root(n);
  for (int i = 0; i < n; ++i) root[i] = std::sqrt(wall.capacity_J_per_K[static_cast<std::size_t>(i)]);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double links = (i > 0 ? wall.conductance_W_per_K[k - 1] : 0.0) +
                         (i + 1 < n ? wall.conductance_W_per_K[k] : wall_to_structure_W_per_K);
    d[i] = links / wall.capacity_J_per_K[k];
    if (i + 1 < n) e[i] = -wall.conductance_W_per_K[k] / (root[i] * root[i + 1]);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  solver.computeFromTridiagonal(d, e, Eigen::ComputeEigenvectors);  // ascending
  ReducedWall reduced;
  for (const double c : wall.capacity_J_per_K) reduced.capacity_J_per_K += c;
  for (int j = 0; j < n; ++j) {
    // Insulated (G = 0): the slowest mode is the uniform wall's, exactly 0.
    const double rate = j == 0 && wall_to_structure_W_per_K == 0.0 ? 0.0 : std::max(0.0, solver.eigenvalues()[j]);
    const auto v = solver.eigenvectors().col(j);
    const double inner = v[0] / root[0], outer = v[n - 1] / root[n - 1];
    const bool kept = j == 0 || rate * fastest_kept_s <= 1.0;
    if (!kept) {
      reduced.inner_resistance_K_per_W += inner * inner / rate;
      reduced.outer_resistance_K_per_W += inner * outer / rate;
      reduced.slowest_dropped_s = std::max(reduced.slowest_dropped_s, 1.0 / rate);
      continue;
    }
    double heat = 0.0, peak = 0.0;
    for (int i = 0; i < n; ++i) {
      heat += root[i] * v[i];
      peak = std::max(peak, std::abs(v[i]) / root[i]);
    }
    reduced.rate_per_s.push_back(rate);
    reduced.inner_gain.push_back(inner);
    reduced.outer_gain.push_back(outer);
    reduced.heat_gain.push_back(heat);
    reduced.peak_K.push_back(peak);
    reduced.kept_capacity_J_per_K += heat * heat;
  }
  return reduced;
}

namespace {

/// y <- exp(-(D + rho b b^T) t) y for D = diag(d), d ascending, rho >= 0, by the eigenpairs alive
/// at t (mu t <= kRelaxedModeExponent) of the secular equation
///   g(mu) = 1 + rho sum_k b_k^2 / (d_k - mu) = 0
/// (G. H. Golub, "Some modified matrix eigenvalue problems", SIAM Review 15, 1973; J. R. Bunch,
/// C. P. Nielsen, D. C. Sorensen, Numer. Math. 31, 1978): with the d_k distinct and every b_k != 0
/// the eigenvalues interlace, mu_i in (d_i, d_(i+1)) and the last in (d_n, d_n + rho |b|^2), each
/// vector (D - mu_i)^-1 b. A b_k of 0 leaves e_k an eigenvector (d_k); equal d's (G = 0: the gas's
/// 0 and the insulated wall's uniform mode) are rotated first so that all but one of their b's
/// are 0 (the deflation of LAPACK's dlaed2). Each root is found from the nearer end of its
/// interval (mu = d_origin + tau, the differences d_k - d_origin exact, as dlaed4 does) by
/// Newton's steps held inside the bracket that every evaluation narrows (bisection where a step
/// leaves it). A mode whose mu_i >= d_i has e^(-d_i t) < e^-50 is not computed.
/// Its scratch: on the stack up to kInlineModes + 1 components (the replay's walls keep ~5 modes).
///
/// A rest's pieces (RelaxGasAndReducedWallPiecewise) solve the same D and b with rho = H' alone
/// changing, by < 20 % from one solve to the next: each keeps its roots in `last`, and the next
/// starts each root from that one moved along its slope, dmu/drho = 1 / (rho g'(mu)) (g = 0
/// implicitly: dg/drho = -1/rho there), its origin the pole nearer the start (~3 evaluations of g
/// a root instead of ~5 from the interval's middle). A step below kSecularAcceptedStep of tau ends
/// the iteration with it taken: the iteration converges at least quadratically (Bunch, Nielsen
/// and Sorensen), so the next one would be within ~(1e-8)^2 of it, under the rounding.
constexpr std::size_t kInlineModes = 31;
constexpr double kSecularAcceptedStep = 1e-8;
struct SecularRoots {
  double rho = 0.0;       // of the last solve (0: none)
  std::size_t coupled = 0;  // its coupled components
  std::size_t roots = 0;  // the roots it computed
  std::array<double, kInlineModes + 1> mu, slope;  // each root and its dmu/drho
};

void RelaxDiagonalPlusRankOne(std::span<const double> d, std::span<double> b, double rho, double t,
                              std::span<double> y, SecularRoots* last = nullptr) {
  const std::size_t n = d.size();
  const double epsilon = std::numeric_limits<double>::epsilon();
  std::array<double, 4 * (kInlineModes + 1)> stack;  // written before it is read
  std::array<std::size_t, kInlineModes + 1> stack_active;
  std::vector<double> heap;
  std::vector<std::size_t> heap_active;
  const bool inline_scratch = n <= kInlineModes + 1;
  if (!inline_scratch) {
    heap.resize(4 * n);
    heap_active.resize(n);
  }
  double* const scratch = inline_scratch ? stack.data() : heap.data();
  std::size_t* const active = inline_scratch ? stack_active.data() : heap_active.data();
  double* const out = scratch;
  double* const delta = scratch + n;
  double* const v = scratch + 2 * n;
  double* const weight = scratch + 3 * n;  // rho b_k^2 of the coupled components
  std::size_t m = 0;  // active[0 .. m): the coupled components, ascending d, distinct
  // The deflation: equal d's rotated (Givens) so that the first of them carries their b.
  struct Rotation {
    std::size_t head, zeroed;
    double c, s;
  };
  std::vector<Rotation> rotations;  // empty but where G = 0
  for (std::size_t k = 0; k < n; ++k) {
    if (rho == 0.0 || b[k] == 0.0) continue;
    if (m > 0 && d[k] == d[active[m - 1]]) {
      const std::size_t h = active[m - 1];
      const double r = std::hypot(b[h], b[k]), c = b[h] / r, s = b[k] / r;
      const double yh = y[h], yk = y[k];
      y[h] = c * yh + s * yk;
      y[k] = -s * yh + c * yk;
      b[h] = r;
      b[k] = 0.0;
      rotations.push_back({h, k, c, s});
      continue;
    }
    active[m++] = k;
  }
  // The decoupled components (e_k an eigenvector): e^(-d_k t).
  for (std::size_t k = 0, next = 0; k < n; ++k) {
    if (next < m && active[next] == k) {
      ++next;
      continue;
    }
    y[k] = d[k] * t > kRelaxedModeExponent ? 0.0 : std::exp(-d[k] * t) * y[k];
  }
  double norm_b = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const double bk = b[active[k]];
    norm_b += bk * bk;
    weight[k] = rho * bk * bk;
    out[k] = 0.0;
  }
  const bool warm = last != nullptr && last->rho > 0.0 && last->coupled == m && inline_scratch;
  std::size_t roots = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double left = d[active[i]];
    if (left * t > kRelaxedModeExponent) break;  // mu_i >= d_i: dead, and every later one
    const bool last_root = i + 1 == m;
    const double gap = last_root ? rho * norm_b : d[active[i + 1]] - left;
    // About the origin (delta_k = d_k - origin) g = 1 + psi + phi, psi the terms of the poles at
    // or left of the interval (<= i), phi those right of it.
    struct Split {
      double psi, psi_slope, phi, phi_slope;
    };
    const auto evaluate = [&](double tau) {
      Split split{0.0, 0.0, 0.0, 0.0};
      for (std::size_t k = 0; k <= i; ++k) {
        const double q = 1.0 / (delta[k] - tau);
        const double term = weight[k] * q;
        split.psi += term;
        split.psi_slope += term * q;
      }
      for (std::size_t k = i + 1; k < m; ++k) {
        const double q = 1.0 / (delta[k] - tau);
        const double term = weight[k] * q;
        split.phi += term;
        split.phi_slope += term * q;
      }
      return split;
    };
    // The origin at the nearer pole: the last solve's root moved along its slope says which, or
    // g at the middle (the half that holds the root).
    double origin = left, lo = 0.0, hi = gap, tau = 0.5 * gap;
    bool right_origin = false;
    bool started = false;
    if (warm && i < last->roots) {
      const double start = last->mu[i] + last->slope[i] * (rho - last->rho);
      if (start > left && start < left + gap) {
        started = true;
        right_origin = !last_root && start - left > 0.5 * gap;
        tau = right_origin ? start - d[active[i + 1]] : start - left;
      }
    }
    for (std::size_t k = 0; k < m; ++k) delta[k] = d[active[k]] - left;
    if (!started && !last_root) {
      const Split middle = evaluate(0.5 * gap);
      right_origin = 1.0 + middle.psi + middle.phi < 0.0;
      tau = right_origin ? -0.5 * gap : 0.5 * gap;
    }
    if (right_origin) {
      origin = d[active[i + 1]];
      for (std::size_t k = 0; k < m; ++k) delta[k] = d[active[k]] - origin;
      lo = -gap;
      hi = 0.0;
    }
    // The iteration of Bunch, Nielsen and Sorensen: psi and phi each replaced by the rational
    // a + c / (delta_pole - x) with their value and slope at tau, the two-pole equation solved
    // (a quadratic; one pole for the last root), held inside the bracket (bisection where it is not).
    const double pole_left = delta[i], pole_right = last_root ? 0.0 : delta[i + 1];
    double g_slope = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const Split at = evaluate(tau);
      g_slope = at.psi_slope + at.phi_slope;
      const double g = 1.0 + at.psi + at.phi;
      if (g == 0.0) break;
      if (g < 0.0) lo = tau; else hi = tau;
      const double c1 = at.psi_slope * (pole_left - tau) * (pole_left - tau);
      const double a = 1.0 + at.psi - c1 / (pole_left - tau) +
                       (last_root ? 0.0 : at.phi - at.phi_slope * (pole_right - tau));
      double next = 0.0;
      if (last_root) {
        next = pole_left + c1 / a;
      } else {
        const double c2 = at.phi_slope * (pole_right - tau) * (pole_right - tau);
        // a (L - x)(R - x) + c1 (R - x) + c2 (L - x) = 0: a x^2 - B x + C = 0.
        const double bq = a * (pole_left + pole_right) + c1 + c2;
        const double cq = a * pole_left * pole_right + c1 * pole_right + c2 * pole_left;
        const double discriminant = std::max(0.0, bq * bq - 4.0 * a * cq);
        const double q = 0.5 * (bq + std::copysign(std::sqrt(discriminant), bq));
        const double x1 = q / a, x2 = q != 0.0 ? cq / q : x1;
        next = x1 > pole_left && x1 < pole_right ? x1 : x2;
      }
      // Converged where the step is at the rounding of tau (g then at its own rounding, either sign).
      const double step = std::abs(next - tau);
      if (step <= 2.0 * epsilon * std::max(std::abs(next), std::abs(tau))) break;
      if (!(next > lo && next < hi)) {
        next = 0.5 * (lo + hi);
      } else if (step <= kSecularAcceptedStep * std::abs(next)) {
        tau = next;
        break;
      }
      tau = next;
      if (hi - lo <= 2.0 * epsilon * std::max(std::abs(lo), std::abs(hi))) break;
    }
    const double mu = origin + tau;
    if (last != nullptr && inline_scratch) {
      last->mu[i] = mu;
      last->slope[i] = g_slope > 0.0 ? 1.0 / (rho * g_slope) : 0.0;
    }
    ++roots;
    double length = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      v[k] = b[active[k]] / (delta[k] - tau);
      length += v[k] * v[k];
    }
    length = std::sqrt(length);
    double dot = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
      v[k] /= length;
      dot += v[k] * y[active[k]];
    }
    const double relaxed = std::exp(-std::max(0.0, mu) * t) * dot;
    for (std::size_t k = 0; k < m; ++k) out[k] += relaxed * v[k];
  }
  if (last != nullptr) {
    last->rho = inline_scratch ? rho : 0.0;
    last->coupled = m;
    last->roots = roots;
  }
  for (std::size_t k = 0; k < m; ++k) y[active[k]] = out[k];
  // The rotations undone, the last first.
  for (auto r = rotations.rbegin(); r != rotations.rend(); ++r) {
    const double yh = y[r->head], yk = y[r->zeroed];
    y[r->head] = r->c * yh - r->s * yk;
    y[r->zeroed] = r->s * yh + r->c * yk;
  }
}

/// RelaxGasAndReducedWall, its roots kept in `last` for the next solve of the same rest (or none).
WallRelaxation RelaxReducedRemembering(const ReducedWall& wall, double gas_heat_capacity_J_per_K,
                                       double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                                       double structure_temperature_K, double gas_temperature_K,
                                       std::span<double> modes, double time_s, SecularRoots* last) {
  const int k = wall.modes();
  const bool gas = gas_to_wall_W_per_K > 0.0;
  const double effective_W_per_K = gas_to_wall_W_per_K / (1.0 + wall.inner_resistance_K_per_W * gas_to_wall_W_per_K);
  const double root_gas = std::sqrt(gas_heat_capacity_J_per_K);
  const std::size_t m = static_cast<std::size_t>(k) + 1;
  std::array<double, 3 * (kInlineModes + 1)> stack;  // written before it is read
  std::vector<double> heap;
  if (m > kInlineModes + 1) heap.resize(3 * m);
  double* const scratch = m > kInlineModes + 1 ? heap.data() : stack.data();
  const std::span<double> d(scratch, m), b(scratch + m, m), out(scratch + 2 * m, m);
  d[0] = 0.0;
  b[0] = 1.0 / root_gas;
  out[0] = root_gas * (gas_temperature_K - structure_temperature_K);
  for (std::size_t j = 0; j + 1 < m; ++j) {
    d[j + 1] = wall.rate_per_s[j];
    b[j + 1] = -wall.inner_gain[j];
    out[j + 1] = modes[j];
  }
  RelaxDiagonalPlusRankOne(d, b, gas ? effective_W_per_K : 0.0, time_s, out, last);
  WallRelaxation result;
  result.gas_temperature_K = gas ? structure_temperature_K + out[0] / root_gas : gas_temperature_K;
  double wall_heat_J = 0.0;
  for (int j = 0; j < k; ++j) {
    const std::size_t s = static_cast<std::size_t>(j);
    wall_heat_J += wall.heat_gain[s] * (out[s + 1] - modes[s]);
  }
  result.heat_to_gas_J = gas_heat_capacity_J_per_K * (result.gas_temperature_K - gas_temperature_K);
  if (wall_to_structure_W_per_K == 0.0) {
    // Insulated: the sum of the heats is kept; the rounding shifted off every temperature (the
    // gas's and the uniform wall's, ReducedWallUniform).
    const double shift_K = -(wall_heat_J + result.heat_to_gas_J) / (wall.capacity_J_per_K + (gas ? gas_heat_capacity_J_per_K : 0.0));
    const double scale = shift_K * wall.capacity_J_per_K / wall.kept_capacity_J_per_K;
    for (std::size_t j = 0; j + 1 < m; ++j) out[j + 1] += wall.heat_gain[j] * scale;
    if (gas) result.gas_temperature_K += shift_K;
    result.heat_to_gas_J = gas_heat_capacity_J_per_K * (result.gas_temperature_K - gas_temperature_K);
    wall_heat_J = -result.heat_to_gas_J;
  }
  result.heat_from_structure_J = wall_to_structure_W_per_K == 0.0 ? 0.0 : wall_heat_J + result.heat_to_gas_J;
  for (std::size_t j = 0; j + 1 < m; ++j) modes[j] = out[j + 1];
  const double modal_K = structure_temperature_K + ReducedWallSum(wall.inner_gain, modes.data());
  result.wall_temperature_K =
      modal_K + wall.inner_resistance_K_per_W * effective_W_per_K * (result.gas_temperature_K - modal_K);
  return result;
}

}  // namespace

void ReducedWallUniform(const ReducedWall& wall, double excess_K, std::span<double> modes) {
  const double scale = excess_K * wall.capacity_J_per_K / wall.kept_capacity_J_per_K;
  for (std::size_t j = 0; j < modes.size(); ++j) modes[j] = wall.heat_gain[j] * scale;
}

WallRelaxation RelaxGasAndReducedWall(const ReducedWall& wall, double gas_heat_capacity_J_per_K,
                                      double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                                      double structure_temperature_K, double gas_temperature_K,
                                      std::span<double> modes, double time_s) {
  return RelaxReducedRemembering(wall, gas_heat_capacity_J_per_K, gas_to_wall_W_per_K, wall_to_structure_W_per_K,
                                 structure_temperature_K, gas_temperature_K, modes, time_s, nullptr);
}

WallRelaxation RelaxGasAndReducedWallPiecewise(
    const ReducedWall& wall, double gas_heat_capacity_J_per_K, double wall_to_structure_W_per_K,
    double structure_temperature_K, double gas_temperature_K, std::span<double> modes, double t_begin_s,
    double t_end_s, const std::function<InnerExchange(double wall_K, double gas_K)>& exchange,
    std::vector<WallRelaxationPiece>& pieces, std::vector<double>& piece_modes) {
  SecularRoots last;  // the pieces' D and b are the same: each solve starts from the last one's roots
  const auto relax = [&](double conductance, double time_s, double gas_K, std::span<double> state) {
    return RelaxReducedRemembering(wall, gas_heat_capacity_J_per_K, conductance, wall_to_structure_W_per_K,
                                   structure_temperature_K, gas_K, state, time_s, &last);
  };
  // H at the state (T_0 from the modes by ReducedInnerTemperature_K), and T_0.
  const auto conductance_at = [&](std::span<const double> state, double gas_K, double& inner_K) {
    const double modal_K = structure_temperature_K + ReducedWallSum(wall.inner_gain, state.data());
    double conductance = 0.0;
    inner_K = ReducedInnerTemperature_K(modal_K, wall.inner_resistance_K_per_W, gas_K, exchange(modal_K, gas_K), conductance);
    return conductance;
  };
  return RelaxPiecewise(gas_heat_capacity_J_per_K, gas_temperature_K, modes, t_begin_s, t_end_s, relax,
                        conductance_at, pieces, piece_modes);
}

}  // namespace coldgas
