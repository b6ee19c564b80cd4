#pragma once
/// A vessel's wall of layers with transient 1-D conduction through them, as pure functions (the
/// method of lines: sim/blowdown.cpp integrates the node temperatures with the gas).
///
/// Geometry. The wall is the family of surfaces parallel to the inner one: at depth x into it the
/// surface's area is A(x) = a0 + a1 x + a2 x^2 = dV/dx, V(x) the volume it encloses (WallShape). It
/// is exact for a sphere (A = pi (D + 2x)^2), a long cylinder (A = pi (D + 2x) L) and a slab
/// (A constant), and for the flat-ended cylinder of models/blowdown.hpp (the outer cylinder
/// D + 2t by L + 2t: A = pi (D + 2x)(L + 2x) + pi/2 (D + 2x)^2) it carries the heat normal to the
/// side and to the ends at once, their corners the one approximation. Heat flows along x only.
///
/// Discretisation (vertex-centred finite volumes). Layer j (from the gas outward: thickness t_j,
/// rho_j, c_j, k_j) is split into n equal cells; the nodes sit on the cells' faces, so the inner
/// surface (node 0), every interface between layers and the outer surface (node N) are nodes and
/// their temperatures states. Node i holds the heat capacity of the half cells on either side
/// (each in its own layer's material), C_i = sum rho c integral A dx, and exchanges with its
/// neighbour through the exact conductance of the cell between them,
///   G_i = 1 / R_i,  R_i = integral_{x_i}^{x_i+1} dx / (k A(x))     (closed form, SeriesResistance)
/// (for a slab t/(k A), a cylinder ln(r2/r1)/(2 pi k L), a sphere (1/r1 - 1/r2)/(4 pi k)):
///   C_0 dT_0/dt = Q_in + G_0 (T_1 - T_0)
///   C_i dT_i/dt = G_(i-1) (T_(i-1) - T_i) + G_i (T_(i+1) - T_i)
///   C_N dT_N/dt = G_(N-1) (T_(N-1) - T_N) + Q_out
/// with Q_in the heat from the gas into the inner surface (-Q_wall of the blowdown) and Q_out from
/// the ambient into the outer one. Second order in the cell size (the step-change tests against
/// Carslaw and Jaeger's solutions: tests/models/wall_conduction_test.cpp); its steady state carries
/// exactly the series resistance's heat (the conductances are the exact resistances), and
/// sum C_i dT_i/dt = Q_in + Q_out to rounding (the conduction terms cancel pairwise).
/// The heat capacity of each layer is held constant (rho, c, k of the layer).

#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "models/wall_heat.hpp"

namespace coldgas {

/// A(x) = a0 + a1 x + a2 x^2, the area of the wall's surface at depth x [m2].
struct WallShape {
  double a0_m2 = 0.0;
  double a1_m = 0.0;
  double a2 = 0.0;
  double Area_m2(double depth_m) const { return a0_m2 + depth_m * (a1_m + depth_m * a2); }
};
WallShape SlabWallShape(double area_m2);
WallShape LongCylinderWallShape(double inner_diameter_m, double length_m);  // no ends
WallShape SphereWallShape(double inner_diameter_m);
WallShape FlatEndedCylinderWallShape(double inner_diameter_m, double length_m);

/// One layer of the wall, from the gas outward.
struct WallLayer {
  std::string name;  // for the records ("liner", "overwrap"); may be empty
  double thickness_m = 0.0;
  double density_kg_per_m3 = 0.0;
  double specific_heat_J_per_kgK = 0.0;
  double conductivity_W_per_mK = 0.0;
};

/// integral_{x1}^{x2} dx / A(x) [1/m], in closed form (log, atan or the double root's 1/x), each
/// written with log1p where the interval is thin against the depth.
double InverseAreaIntegral_per_m(const WallShape& shape, double depth1_m, double depth2_m);
/// integral_{x1}^{x2} A(x) dx [m3].
double ShellVolume_m3(const WallShape& shape, double depth1_m, double depth2_m);

/// The steady thermal resistance of the layers in series, sum_j integral dx/(k_j A) [K/W]
/// (without the surface films).
double SeriesResistance_K_per_W(const WallShape& shape, std::span<const WallLayer> layers);

/// The discretised wall.
struct ConductionWall {
  std::vector<double> depth_m;               // x_i of the N + 1 nodes, x_0 = 0
  std::vector<double> capacity_J_per_K;      // C_i
  std::vector<double> conductance_W_per_K;   // G_i between node i and i + 1 (N of them)
  std::vector<int> interface_nodes;          // the node of each layer's outer face (the last: N)
  double inner_area_m2 = 0.0;                // A(0)
  double outer_area_m2 = 0.0;                // A(t)
  int nodes() const { return static_cast<int>(depth_m.size()); }
};
/// cells_per_layer >= 1; every layer's thickness, rho, c and k > 0.
ConductionWall DiscretiseWall(const WallShape& shape, std::span<const WallLayer> layers, int cells_per_layer);

/// dT_i/dt of every node (temperatures and rates: nodes() each), given the heat into the inner
/// surface and into the outer one [W].
void ConductionRates(const ConductionWall& wall, std::span<const double> temperature_K, double inner_heat_in_W,
                     double outer_heat_in_W, std::span<double> rate_K_per_s);

/// sum_i C_i T_i [J]: the wall's heat content (relative to 0 K at constant capacities).
double WallHeatContent_J(const ConductionWall& wall, std::span<const double> temperature_K);
/// The capacity-weighted mean temperature sum C_i T_i / sum C_i [K].
double WallMeanTemperature_K(const ConductionWall& wall, std::span<const double> temperature_K);

}  // namespace coldgas

// ---------------------------------------------------------------------------------------------
// The conducting wall at rest in the mission replay (sim/rests.hpp): gas and nodes a linear system.

namespace coldgas {

/// A rest (valves shut) of the gas (heat capacity C_g) and the conducting wall, the conductance H
/// between the gas and the inner surface held: the chain gas - node 0 - ... - node N - structure
/// (held at T_s, through G at node N) is the linear system C dT/dt = -K (T - T_s), C the diagonal
/// of the capacities (C_g, C_0 .. C_N), K symmetric tridiagonal (H, the cells' G_i, G). With
/// u = C^(1/2) (T - T_s), du/dt = -S u, S = C^(-1/2) K C^(-1/2) symmetric tridiagonal and positive
/// semi-definite, so
///   u(t) = sum_j exp(-mu_j t) v_j (v_j . u(0))
/// over its eigenpairs (mu_j, v_j) (Golub and Van Loan, "Matrix Computations", 4th ed. 2013,
/// sec. 8.4-8.5: the Sturm count, bisection and inverse iteration of a symmetric tridiagonal
/// matrix). A mode with mu_j t > kRelaxedModeExponent has decayed to below e^-50 of |u(0)|, under
/// the resolution of a temperature in a double, and is left out: only the slow eigenpairs are
/// computed (counted by the Sturm sequence at kRelaxedModeExponent / t, each found by bisection
/// and its vector by inverse iteration), ~2 over a rest's piece of hundreds of seconds while the
/// cells' modes decay in milliseconds to seconds; the whole decomposition (Eigen's tridiagonal QL)
/// where more than kMaxSlowModes are slow (a short time). No mode slow: the equilibrium T = T_s.
/// The heats follow from the capacities exactly (as RelaxGasAndWall's): the gas took
/// C_g (T(t) - T(0)), the structure gave sum_i C_i (T_i(t) - T_i(0)) + C_g (T(t) - T(0)). With
/// G = 0 the structure gives nothing: the temperatures are shifted together by the rounding of
/// sum C T so that it is kept exactly.
/// nodes_K: the nodes at the start, overwritten with those at t; wall_temperature_K of the result
/// is the inner surface T_0.
inline constexpr double kRelaxedModeExponent = 50.0;
inline constexpr int kMaxSlowModes = 8;
WallRelaxation RelaxGasAndConductingWall(const ConductionWall& wall, double gas_heat_capacity_J_per_K,
                                         double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                                         double structure_temperature_K, double gas_temperature_K,
                                         std::span<double> nodes_K, double time_s);

/// RelaxGasAndConductingWall over the pieces of RelaxGasAndWallPiecewise (the same rule for H,
/// evaluated at the inner surface T_0 and the gas: `conductance(T_0, T)`), the end state and the
/// heats summed; the pieces into `pieces` (wall_K: T_0) and each piece's starting nodes into
/// `piece_nodes_K` (nodes() a piece), both cleared first. Throws NumericalError where the
/// conductance is not a finite number >= 0.
WallRelaxation RelaxGasAndConductingWallPiecewise(
    const ConductionWall& wall, double gas_heat_capacity_J_per_K, double wall_to_structure_W_per_K,
    double structure_temperature_K, double gas_temperature_K, std::span<double> nodes_K, double t_begin_s,
    double t_end_s, const std::function<double(double wall_K, double gas_K)>& conductance_W_per_K,
    std::vector<WallRelaxationPiece>& pieces, std::vector<double>& piece_nodes_K);

}  // namespace coldgas

// ---------------------------------------------------------------------------------------------
// The conducting wall reduced to its slow modes (the mission replay's default; sim/blocks/wall.hpp).

namespace coldgas {

/// The wall of ConductionWall against the structure (G at node N, held at T_s) with the heat q
/// into its inner surface as its input, by its modes. With u = C^(1/2) (T - T_s) the nodes'
/// equations are du/dt = -S u + C^(-1/2) e_0 q, S = C^(-1/2) K C^(-1/2) symmetric tridiagonal
/// (K: the cells' G_i and G), S = V diag(lambda) V^T (once per design: Eigen's tridiagonal QL,
/// Golub and Van Loan, "Matrix Computations", 4th ed. 2013, sec. 8.3). In the modes' coordinates
/// z = V^T u every mode is a first-order lag of q,
///   dz_j/dt = -lambda_j z_j + w_j q,            w_j = V_0j / sqrt(C_0),
/// and T_0 - T_s = sum_j w_j z_j, T_N - T_s = sum_j o_j z_j (o_j = V_Nj / sqrt(C_N)), the heat
/// content sum_i C_i (T_i - T_s) = sum_j s_j z_j (s_j = sum_i sqrt(C_i) V_ij). The modes slower
/// than `fastest_kept_s` are kept as states; the faster ones are taken at their steady response
/// to q, z_j = w_j q / lambda_j (the static correction of modal truncation, the "mode
/// acceleration" method: R. R. Craig, A. J. Kurdila, "Fundamentals of Structural Dynamics", 2nd
/// ed. 2006, sec. 14.4), so that
///   T_0 = T_s + sum_kept w_j z_j + R_0 q,   R_0 = sum_dropped w_j^2 / lambda_j
///   T_N = T_s + sum_kept o_j z_j + R_N q,   R_N = sum_dropped w_j o_j / lambda_j
/// exact at steady state (sum over all modes of w_j^2/lambda_j is the series resistance and 1/G)
/// and for any q slower than the dropped modes: a dropped mode lags q by its 1/lambda_j, so T_0
/// misses ~ (dq/dt) sum_dropped w_j^2 / lambda_j^2 (< R_0 dq/dt times the slowest dropped time
/// constant). The dropped modes hold no heat: the wall's heat content is sum_kept s_j z_j, whose
/// rate is q + G (T_s - T_N) exactly (s_j lambda_j = G o_j for every mode, 1^T K = G e_N^T, and
/// sum_kept s_j w_j = 1 - G R_N), so the energy ledger closes as with every node a state.
struct ReducedWall {
  std::vector<double> rate_per_s;     // lambda_j of the kept modes, ascending
  std::vector<double> inner_gain;     // w_j [K per unit z]
  std::vector<double> outer_gain;     // o_j
  std::vector<double> heat_gain;      // s_j [J/K per unit z]
  std::vector<double> peak_K;         // max_i |V_ij| / sqrt(C_i): the mode's largest node temperature per unit z
  double inner_resistance_K_per_W = 0.0;  // R_0
  double outer_resistance_K_per_W = 0.0;  // R_N
  double slowest_dropped_s = 0.0;     // 1 / lambda of the slowest dropped mode (0: none dropped)
  double capacity_J_per_K = 0.0;      // sum C_i
  double kept_capacity_J_per_K = 0.0;  // sum_kept s_j^2: the heat of the kept modes of a uniform wall 1 K above T_s
  int modes() const { return static_cast<int>(rate_per_s.size()); }
};
/// fastest_kept_s > 0: the modes with 1/lambda_j >= fastest_kept_s are kept (at least one).
ReducedWall ReduceWall(const ConductionWall& wall, double wall_to_structure_W_per_K, double fastest_kept_s);

/// sum_kept gain_j z_j.
inline double ReducedWallSum(std::span<const double> gain, const double* modes) {
  double sum = 0.0;
  for (std::size_t j = 0; j < gain.size(); ++j) sum += gain[j] * modes[j];
  return sum;
}
/// The modes of a uniform wall `excess_K` above T_s: z_j = s_j excess scaled so that the kept
/// modes hold the uniform wall's heat, C excess, exactly (the dropped modes' share of it,
/// sum_dropped s_j^2, is put on the kept ones).
void ReducedWallUniform(const ReducedWall& wall, double excess_K, std::span<double> modes);

/// The inner surface T_0 = T_m + R_0 H(T_0) (T - T_0) (T_m the kept modes' surface) from H and
/// its exponent n at T_m alone (`at_modal`, InnerExchangeOf(T_m, T)). With the film held h is a
/// power |T_w - T|^n on its branch, so H(T_0) = H_m r^n with r = (T - T_0)/(T - T_m) the root of
/// r = 1/(1 + x r^n), x = R_0 H_m; its series r = 1 - x + (1 + n) x^2, r^n = 1 - n x +
/// n (3n + 1)/2 x^2 + O(x^3) gives
///   H(T_0) = H_m / (1 + n x (1 - (n + 1) x / 2)),   T_0 = (T_m + R_0 H T) / (1 + R_0 H)
/// to O(x^3) relative: x is at most 5.3e-5 on the default's COPV, 4.0e-4 on its steel shell
/// (over the default mission), where H is the root's within 4e-14 and 1.6e-11 relative (against
/// the root of r = 1/(1 + x r^n) to 40 digits, n = 1/3), and T_0 - T_m = R_0 q within the same
/// fraction of itself (the fixed point it replaces took 2-3 evaluations of H for the rounding).
/// Without an exchange (H_m = 0) T_m. The conductance at T_0 into `conductance_W_per_K`.
inline double ReducedInnerTemperature_K(double modal_K, double inner_resistance_K_per_W, double gas_K,
                                        const InnerExchange& at_modal, double& conductance_W_per_K) {
  const double x = inner_resistance_K_per_W * at_modal.conductance_W_per_K;
  const double n = at_modal.exponent;
  conductance_W_per_K = at_modal.conductance_W_per_K / (1.0 + n * x * (1.0 - 0.5 * (n + 1.0) * x));
  const double rh = inner_resistance_K_per_W * conductance_W_per_K;
  return (modal_K + rh * gas_K) / (1.0 + rh);
}

/// A rest of the gas (C_g) and the reduced wall, H held: with q = H (T - T_0) and T_0 = T_m + R_0 q,
/// q = H' (T - T_m), H' = H / (1 + R_0 H), and in y = (sqrt(C_g) (T - T_s), z_kept)
///   dy/dt = -(Lambda + H' b b^T) y,   Lambda = diag(0, lambda_j),  b = (1/sqrt(C_g), -w_j)
/// symmetric positive semi-definite (a diagonal and a rank-one update), so y(t) = sum exp(-mu t)
/// v (v . y(0)) over its eigenpairs (Eigen's self-adjoint solver on the K + 1 of them). The heats
/// as RelaxGasAndConductingWall's (the gas's C_g dT, the structure's the wall's and the gas's
/// heat together; with G = 0 the temperatures are shifted together so that the sum is kept).
/// modes: the kept modes at the start, overwritten with those at t; wall_temperature_K of the
/// result is T_0 at t.
WallRelaxation RelaxGasAndReducedWall(const ReducedWall& wall, double gas_heat_capacity_J_per_K,
                                      double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                                      double structure_temperature_K, double gas_temperature_K,
                                      std::span<double> modes, double time_s);

/// RelaxGasAndReducedWall over the pieces of RelaxGasAndWallPiecewise (H at T_0 and the gas by
/// ReducedInnerTemperature_K from `exchange(T_m, T)`, InnerExchangeOf at the modes' surface), as
/// RelaxGasAndConductingWallPiecewise; each piece's starting modes into `piece_modes`. The pieces'
/// diagonal and rank-one vector are the same, H alone changes: each secular solve starts its roots
/// from the last solve's (moved along dmu/dH), as each piece solved from scratch to ~1e-15 K.
WallRelaxation RelaxGasAndReducedWallPiecewise(
    const ReducedWall& wall, double gas_heat_capacity_J_per_K, double wall_to_structure_W_per_K,
    double structure_temperature_K, double gas_temperature_K, std::span<double> modes, double t_begin_s,
    double t_end_s, const std::function<InnerExchange(double wall_K, double gas_K)>& exchange,
    std::vector<WallRelaxationPiece>& pieces, std::vector<double>& piece_modes);

}  // namespace coldgas
