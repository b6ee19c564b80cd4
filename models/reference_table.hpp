#pragma once
/// The reference equation of state tabulated for one replay (gas.reference_evaluation =
/// "tabulated"): the reduced derivatives a state is made of (models/real_gas.hpp
/// ReducedDerivatives: d, dd, dt of the residual part, t, tt of the whole alpha) on a grid
/// uniform in delta = rho/rho_r (from 0) and in tau = T_r/T over the box of states the mission
/// can reach, built once at the replay's set-up from the direct equation; between the nodes
/// each is the tensor-product cubic Lagrange interpolant of its 4 x 4 nearest nodes (exact at
/// the nodes, continuous across cells). The state's properties follow from them by the direct
/// equation's own formulas (StateFromReducedDerivatives), so p, u, h, c_v, (dp/drho)_T, ... carry
/// only the interpolation error of the five numbers, which are O(1) in reduced units: p/(rho R T)
/// = 1 + d, u/(R T) = t, c_v/R = -tt.
///
/// Optionally the isenthalpic throttle's outlet at one pressure p_out (the regulated p_0b):
/// T_0(h) and rho_0(h) at p_out, on a grid uniform in h over the tank's enthalpies in the box,
/// each node the direct equation's (p, h) solve, interpolated by the same cubic in h.
///
/// Error (tests/models/reference_table_test.cpp, nitrogen, the default box): below 2e-9 relative
/// in p, u, h, c_v and 1e-6 K in T_0 against the direct equation, against Span et al. (2000)'s
/// own uncertainty of 2e-4 in density (so 2e-4 in p at given rho) and 3e-3 in c_v in this range.
/// A state outside the box (or a node the equation refuses) is not interpolated: the caller
/// evaluates the direct equation there.

#include <vector>

#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"

namespace coldgas {

/// The box: 0 <= rho <= max_density, min_temperature <= T <= max_temperature (clipped to
/// [T_c, T_max] of the equation, so every state inside is a single-phase state in range).
struct ReferenceTableRange {
  double max_density_kg_per_m3 = 0.0;
  double min_temperature_K = 0.0;
  double max_temperature_K = 0.0;
  double outlet_pressure_Pa = 0.0;  // > 0: the isenthalpic outlet at this p tabulated too
};

struct ReferenceTable {
  // The (delta, tau) grid: node (i, j) at delta = i delta_step, tau = tau_low + j tau_step.
  double delta_step = 0.0;
  int delta_nodes = 0;
  double tau_low = 0.0;
  double tau_step = 0.0;
  int tau_nodes = 0;
  std::vector<ReducedDerivatives> nodes;  // [j * delta_nodes + i]
  double max_delta = 0.0;                 // the box: delta <= max_delta, tau_low <= tau <= max_tau
  double max_tau = 0.0;
  double per_reducing_density_m3_per_kg = 0.0;  // 1/rho_r: delta = rho times this
  double per_tau_step = 0.0;                    // 1/tau_step
  // The outlet at outlet_pressure_Pa: node k at h = enthalpy_low + k enthalpy_step (NaN: no valid state).
  double outlet_pressure_Pa = 0.0;
  double enthalpy_low_J_per_kg = 0.0;
  double enthalpy_step_J_per_kg = 0.0;
  std::vector<double> outlet_temperature_K;
  std::vector<double> outlet_density_kg_per_m3;
};

/// The grid's steps: 64 nodes over delta in [0, 1] (rho_r); in tau 1/128 of the box's lowest tau
/// (about 2.2 K at 280 K whatever the fluid); the outlet every 2 kJ/kg (about 2 K of T_0 for nitrogen).
inline constexpr double kTableDeltaStep = 1.0 / 64.0;
inline constexpr double kTableTauRelativeStep = 1.0 / 128.0;
inline constexpr double kTableEnthalpyStep_J_per_kg = 2000.0;

/// Whether the box holds states the table can be built over: a positive density and a span of
/// temperature within the equation's, above 1.1 T_c (a box wholly colder, a tank near or in the
/// dome, is left to the direct equation, which says why such a state has no solution).
bool TableHasStates(const Fluid& fluid, const ReferenceTableRange& range);

/// The table over the range (4 nodes at least each way). Throws std::invalid_argument for a box
/// without states (TableHasStates false).
ReferenceTable BuildReferenceTable(const Fluid& fluid, const ReferenceTableRange& range);

/// The interpolated derivatives at (rho, T); false outside the box (reduced untouched).
bool InterpolateReduced(const ReferenceTable& table, const Fluid& fluid, double density_kg_per_m3,
                        double temperature_K, ReducedDerivatives& reduced);

/// The outlet at the table's outlet pressure and enthalpy h: T_0 and rho_0; false outside its
/// range, without an outlet table, or next to a node without a valid state.
bool InterpolateOutlet(const ReferenceTable& table, double enthalpy_J_per_kg, double& temperature_K,
                       double& density_kg_per_m3);

}  // namespace coldgas
