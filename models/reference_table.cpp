// The reference equation of state tabulated for one replay (models/reference_table.hpp).
#include "models/reference_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "models/reference_gas.hpp"

namespace coldgas {
namespace {

/// The 4-point cubic Lagrange stencil at x on the grid x0 + k step, k = 0..nodes-1: the first
/// node and the weights of it and the next three (the cell's two nodes and one either side; at
/// the grid's ends the stencil shifts inwards). False outside [x0, x0 + (nodes-1) step].
struct Stencil {
  int first = 0;
  double w[4] = {0.0, 0.0, 0.0, 0.0};
};
bool StencilAt(double x, double x0, double per_step, int nodes, Stencil& s) {
  const double u = (x - x0) * per_step;
  if (!(u >= 0.0 && u <= static_cast<double>(nodes - 1))) return false;
  const int cell = std::clamp(static_cast<int>(u), 1, nodes - 3);
  const double t = u - cell;  // the node `cell` at t = 0
  const double tp1 = t + 1.0, tm1 = t - 1.0, tm2 = t - 2.0;
  s.first = cell - 1;
  constexpr double kSixth = 1.0 / 6.0;
  s.w[0] = -t * tm1 * tm2 * kSixth;
  s.w[1] = tp1 * tm1 * tm2 * 0.5;
  s.w[2] = -tp1 * t * tm2 * 0.5;
  s.w[3] = tp1 * t * tm1 * kSixth;
  return true;
}

int NodesOver(double span, double step) { return std::max(4, static_cast<int>(std::ceil(span / step)) + 1); }

double MolarToMassDensity(const Fluid& fluid) { return fluid.molar_mass_kg_per_mol * fluid.reducing_density_mol_per_m3; }

}  // namespace

namespace {
// The box's temperatures: above T_c by 10 % (no dome, no critical region next to the box), below T_max.
double LowestTemperature_K(const Fluid& fluid, const ReferenceTableRange& range) {
  return std::max({range.min_temperature_K, 1.1 * fluid.critical_temperature_K, fluid.minimum_temperature_K});
}
double HighestTemperature_K(const Fluid& fluid, const ReferenceTableRange& range) {
  return std::min(range.max_temperature_K, fluid.maximum_temperature_K);
}
}  // namespace

bool TableHasStates(const Fluid& fluid, const ReferenceTableRange& range) {
  return range.max_density_kg_per_m3 > 0.0 && HighestTemperature_K(fluid, range) > LowestTemperature_K(fluid, range);
}

ReferenceTable BuildReferenceTable(const Fluid& fluid, const ReferenceTableRange& range) {
  if (!TableHasStates(fluid, range)) {
    throw std::invalid_argument("the tabulated equation of state needs a box of positive density and temperature span");
  }
  const double low_K = LowestTemperature_K(fluid, range);
  const double high_K = HighestTemperature_K(fluid, range);
  ReferenceTable table;
  table.per_reducing_density_m3_per_kg = 1.0 / MolarToMassDensity(fluid);
  table.max_delta = range.max_density_kg_per_m3 / MolarToMassDensity(fluid);
  table.tau_low = fluid.reducing_temperature_K / high_K;
  table.max_tau = fluid.reducing_temperature_K / low_K;
  table.delta_step = kTableDeltaStep;
  table.delta_nodes = NodesOver(table.max_delta, table.delta_step);
  table.tau_step = kTableTauRelativeStep * table.tau_low;
  table.per_tau_step = 1.0 / table.tau_step;
  table.tau_nodes = NodesOver(table.max_tau - table.tau_low, table.tau_step);
  table.nodes.resize(static_cast<std::size_t>(table.delta_nodes) * static_cast<std::size_t>(table.tau_nodes));
  for (int j = 0; j < table.tau_nodes; ++j) {
    const double tau = table.tau_low + j * table.tau_step;
    for (int i = 0; i < table.delta_nodes; ++i) {
      table.nodes[static_cast<std::size_t>(j * table.delta_nodes + i)] = ReducedDerivativesAt(fluid, tau, i * table.delta_step);
    }
  }
  if (!(range.outlet_pressure_Pa > 0.0)) return table;

  // The outlet: over the enthalpies of the box's states (h = R T (t + 1 + d) at its nodes).
  const double r = fluid.SpecificGasConstant_J_per_kgK();
  double h_low = std::numeric_limits<double>::infinity(), h_high = -h_low;
  for (int j = 0; j < table.tau_nodes; ++j) {
    const double temperature_K = fluid.reducing_temperature_K / (table.tau_low + j * table.tau_step);
    for (int i = 0; i < table.delta_nodes; ++i) {
      const ReducedDerivatives& n = table.nodes[static_cast<std::size_t>(j * table.delta_nodes + i)];
      const double h = r * temperature_K * (n.t + 1.0 + n.d);
      h_low = std::min(h_low, h);
      h_high = std::max(h_high, h);
    }
  }
  table.outlet_pressure_Pa = range.outlet_pressure_Pa;
  table.enthalpy_low_J_per_kg = h_low;
  table.enthalpy_step_J_per_kg = kTableEnthalpyStep_J_per_kg;
  const int count = NodesOver(h_high - h_low, table.enthalpy_step_J_per_kg);
  table.outlet_temperature_K.assign(static_cast<std::size_t>(count), std::numeric_limits<double>::quiet_NaN());
  table.outlet_density_kg_per_m3 = table.outlet_temperature_K;
  double temperature_guess_K = high_K, density_guess = 0.0;
  for (int k = count - 1; k >= 0; --k) {  // from the warm end, each node from the last one's state
    const double h = h_low + k * table.enthalpy_step_J_per_kg;
    const std::optional<FluidState> outlet =
        StateFromPressureEnthalpy(fluid, range.outlet_pressure_Pa, h, temperature_guess_K, density_guess);
    if (!outlet) continue;
    table.outlet_temperature_K[static_cast<std::size_t>(k)] = outlet->temperature_K;
    table.outlet_density_kg_per_m3[static_cast<std::size_t>(k)] = outlet->density_kg_per_m3;
    temperature_guess_K = outlet->temperature_K;
    density_guess = outlet->density_kg_per_m3;
  }
  return table;
}

bool InterpolateReduced(const ReferenceTable& table, const Fluid& fluid, double density_kg_per_m3,
                        double temperature_K, ReducedDerivatives& reduced) {
  const double delta = density_kg_per_m3 * table.per_reducing_density_m3_per_kg;
  const double tau = fluid.reducing_temperature_K / temperature_K;
  if (!(delta <= table.max_delta && tau <= table.max_tau)) return false;
  Stencil along_delta, along_tau;
  if (!StencilAt(delta, 0.0, 1.0 / kTableDeltaStep, table.delta_nodes, along_delta) ||
      !StencilAt(tau, table.tau_low, table.per_tau_step, table.tau_nodes, along_tau)) {
    return false;
  }
  ReducedDerivatives sum{};
  for (int j = 0; j < 4; ++j) {
    const ReducedDerivatives* row =
        &table.nodes[static_cast<std::size_t>((along_tau.first + j) * table.delta_nodes + along_delta.first)];
    ReducedDerivatives across{};
    for (int i = 0; i < 4; ++i) {
      const double w = along_delta.w[i];
      across.d += w * row[i].d;
      across.dd += w * row[i].dd;
      across.dt += w * row[i].dt;
      across.t += w * row[i].t;
      across.tt += w * row[i].tt;
    }
    const double w = along_tau.w[j];
    sum.d += w * across.d;
    sum.dd += w * across.dd;
    sum.dt += w * across.dt;
    sum.t += w * across.t;
    sum.tt += w * across.tt;
  }
  reduced = sum;
  return true;
}

bool InterpolateOutlet(const ReferenceTable& table, double enthalpy_J_per_kg, double& temperature_K,
                       double& density_kg_per_m3) {
  Stencil s;
  const int count = static_cast<int>(table.outlet_temperature_K.size());
  if (count < 4 ||
      !StencilAt(enthalpy_J_per_kg, table.enthalpy_low_J_per_kg, 1.0 / kTableEnthalpyStep_J_per_kg, count, s)) {
    return false;
  }
  double t = 0.0, rho = 0.0;
  for (int k = 0; k < 4; ++k) {
    t += s.w[k] * table.outlet_temperature_K[static_cast<std::size_t>(s.first + k)];
    rho += s.w[k] * table.outlet_density_kg_per_m3[static_cast<std::size_t>(s.first + k)];
  }
  if (!std::isfinite(t) || !std::isfinite(rho)) return false;  // a node without a valid state
  temperature_K = t;
  density_kg_per_m3 = rho;
  return true;
}

}  // namespace coldgas
