#pragma once
/// The wall block (tank.heat_transfer = "wall"): the sized shell as one temperature T_w, between
/// the gas inside and the structure held at T_i, and the running integrals of the energy ledger.
///   Q_wall = s_h h A_in (T_w - T)       h: natural convection inside (models/wall_heat.hpp,
///                                       Geankoplis Nu = C Ra^n on L = D_r, never below the gas
///                                       sphere's conduction floor), the film held a correction
///   m_r c_w dT_w/dt = G (T_i - T_w) - Q_wall
/// States: T_w, then the ledger: heat from the structure, enthalpy carried out by the jets, heat
/// into the gas (each since t = 0). Its witness convection_turbulent, Ra/1e9 - 1 either way, is
/// watched while a phase holds one side of the correlation's jump (sim/simulator.hpp).
///
/// The conducting wall (tank.wall_model = "conduction"): the wall's layers (the sized sphere's,
/// or [[tank.wall_layer]]) on the sized sphere's inner diameter, discretised by
/// models/wall_conduction.hpp into nodes T_0 (the inner surface) .. T_N (the outer), each a state:
///   C_0 dT_0/dt = -Q_wall + G_0 (T_1 - T_0),    Q_wall = s_h h A_in (T_0 - T), h at the inner surface
///   C_N dT_N/dt = G_(N-1) (T_(N-1) - T_N) + G (T_i - T_N)
/// (sum C_i = the layers' rho c V; one layer's equals the lumped m_r c_w of the metal sphere). Its
/// states are laid out for a banded Jacobian (DeclareConducting): H_out and Q_wall, then whatever
/// the plant puts between (the leak, the attitude), the tank's m and T, the nodes, Q_structure.
/// `temperature` is node 0 (the surface the gas sees: the film, Ra and h read it).
///
/// The reduced conducting wall (the default for tank.wall_model = "conduction"; every node a state
/// is ReplayOptions::wall_method_of_lines, its reference): the same nodes by their modes
/// (models/wall_conduction.hpp ReduceWall), those slower than kReducedWallFastestModeFraction of
/// the firing time t_1 states z_j (in the lumped wall's place: T_w's index is the first mode's),
/// the faster ones at their steady response to q = -Q_wall, so that the inner surface
///   T_0 = T_m + R_0 H (T - T_0),  T_m = T_s + sum_j w_j z_j,   dz_j/dt = -lambda_j z_j + w_j q
/// is solved for T_0 at each right-hand side (ReducedInnerTemperature_K: from H and its exponent
/// at T_m, a power of |T_0 - T| on its branch, to O((R_0 H)^3)). The film and the side of
/// Ra = 1e9 are read at T_m (the modes' surface: the side is then a function of the state alone,
/// not of the h it selects; T_0 - T_m = R_0 q is ~1e-5 of T_0 - T on the default's COPV).

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "models/equation_of_state.hpp"
#include "models/fluids/fluid.hpp"
#include "models/reference_gas.hpp"
#include "models/wall_conduction.hpp"
#include "models/wall_heat.hpp"
#include "sim/block.hpp"
#include "sim/blocks/tank.hpp"
#include "sim/context.hpp"

namespace coldgas::sim {

/// The reduced conducting wall keeps the modes whose time constant is at least this fraction of
/// the design's firing time t_1 (0.045 s on the default: 5 of the COPV's 41, 4 of the steel
/// shell's 21); the faster ones are taken at their steady response (models/wall_conduction.hpp
/// ReduceWall). The kept ones are then not stiff in a jet (Dormand-Prince's stability reaches
/// 3.3 time constants, the jets' steps are ~t_1/3), and the dropped ones lag q by less than
/// this fraction of a jet.
inline constexpr double kReducedWallFastestModeFraction = 0.1;
/// The kept modes' absolute tolerance is this many times the temperatures' (of T_i), on the
/// mode's largest node temperature: 1e-9 T_i = 2.7e-7 K at the default's factor, below the
/// reduction's own error at the inner surface (the dropped modes' lag, ~1e-6 K late in life:
/// tests/sim/wall_conduction_mission_test.cpp), and the gas sees a mode's error through its
/// exchange over a jet, H t_1 / C_g < 1e-3 (the gas's time constant against its wall is ~10^3 s
/// to the end of life's ~10^2 s), so by less than its own tolerance. At the temperatures' own
/// tolerance the modes' transients at each jet's start took ~20 steps a correction, at this ~9
/// (the lumped wall's: 6.5), the comparison with the method of lines unchanged (the gas within
/// 5.4e-8 K against 3.5e-8 K).
inline constexpr double kReducedWallModeToleranceScale = 1e3;

/// The film at (p, T_film): the reference equation's (its density found from the tank's, T_film
/// being within ~0.1 K of the gas's; the table's where the gas has one), or the perfect gas's
/// with the transport correlations of the gas named (gas.name: nitrogen, helium or argon).
inline FilmProperties TankFilm(const ReferenceGas& gas, const Fluid*, double, double pressure_Pa,
                               double film_temperature_K, double tank_density_kg_per_m3) {
  return RealGasFilm(*gas.fluid, pressure_Pa, film_temperature_K, tank_density_kg_per_m3, gas.table.get());
}
inline FilmProperties TankFilm(const IdealGas&, const Fluid* transport, double perfect_gas_cp_J_per_kgK,
                               double pressure_Pa, double film_temperature_K, double) {
  return PerfectGasFilm(*transport, pressure_Pa, film_temperature_K, perfect_gas_cp_J_per_kgK);
}

/// The lumped wall of models/wall_heat.hpp (C_w = m_r c_w, G, T_s = T_i; the blowdown's vessel
/// has the same, models/blowdown.hpp WallOf) with the tank's inner wall and its states.
template <TankEquationOfState Gas>
struct WallBlock : LumpedWall {
  TankInnerWall inner;                    // A_in, D_r, s_h
  const Fluid* transport = nullptr;       // the perfect gas's film: the named gas's mu and k
  double perfect_gas_cp_J_per_kgK = 0.0;  // k R/(k-1), the perfect gas's film
  double perfect_gas_cv_J_per_kgK = 0.0;  // R/(k-1): the stiffness estimate's heat capacity
  std::optional<ConductionWall> conduction;  // tank.wall_model = "conduction": the nodes (else lumped)
  std::optional<ReducedWall> reduced;     // conduction, not ReplayOptions::wall_method_of_lines: the states are its modes
  double fastest_node_s = HUGE_VAL;       // conduction: min C_i / (G_(i-1) + G_i), without the surfaces' exchange
  int temperature = -1;                   // T_w [K]; conduction: T_0, the inner surface (the nodes follow it)
  int structure_heat = -1;                // heat from the structure into the wall since t = 0 [J]
  int enthalpy_out = -1;                  // enthalpy carried out by the jets since t = 0 [J]
  int heat_to_gas = -1;                   // heat from the wall into the gas since t = 0 [J]

  bool conducting() const { return conduction.has_value(); }
  /// The wall's temperature states: T_w, the nodes, or the reduced wall's modes.
  int nodes() const { return reduced ? reduced->modes() : conduction ? conduction->nodes() : 1; }
  /// The wall's states: T_w, the nodes T_0 .. T_N, or the modes z_j.
  std::span<const double> Nodes(const double* x) const {
    return {x + temperature, static_cast<std::size_t>(nodes())};
  }
  /// The mean temperature the records give as the wall's: T_w, or sum C_i T_i / sum C_i
  /// (reduced: T_s + sum_kept s_j z_j / C).
  double MeanTemperature_K(const double* x) const {
    if (reduced) return structure_temperature_K + ReducedWallSum(reduced->heat_gain, x + temperature) / reduced->capacity_J_per_K;
    return conduction ? WallMeanTemperature_K(*conduction, Nodes(x)) : x[temperature];
  }
  /// The reduced wall's T_m = T_s + sum_kept w_j z_j (the inner surface without the dropped modes).
  double ModalInnerTemperature_K(const double* x) const {
    return structure_temperature_K + ReducedWallSum(reduced->inner_gain, x + temperature);
  }
  /// The surface the film and Ra read: T_w, T_0, or the reduced wall's T_m.
  double FilmWallTemperature_K(const double* x) const { return reduced ? ModalInnerTemperature_K(x) : x[temperature]; }
  /// The reduced wall's inner surface T_0 and q = H (T - T_0) into it (ReducedInnerTemperature_K);
  /// without an exchange (s_h = 0, or T_m = T) T_m and 0.
  std::pair<double, double> ReducedInner(const ReplayContext& context, double modal_K, double gas_K) const {
    if (!(inner.coefficient_scale > 0.0) || modal_K == gas_K) return {modal_K, 0.0};
    double conductance_W_per_K = 0.0;
    const double inner_K = ReducedInnerTemperature_K(modal_K, reduced->inner_resistance_K_per_W, gas_K,
                                                     Exchange(context, modal_K, gas_K), conductance_W_per_K);
    return {inner_K, conductance_W_per_K * (gas_K - inner_K)};
  }
  /// The conducting wall's inner and outer surfaces at x (the context's film and side; none bound, before
  /// the replay starts: the reduced wall's T_m).
  std::pair<double, double> Surfaces(const ReplayContext* context, double gas_K, const double* x) const {
    if (!reduced) return {x[temperature], OuterTemperature_K(x)};
    const double modal_K = ModalInnerTemperature_K(x);
    const std::pair<double, double> inner_and_heat =
        context == nullptr ? std::pair<double, double>{modal_K, 0.0} : ReducedInner(*context, modal_K, gas_K);
    return {inner_and_heat.first, OuterTemperature_K(x, inner_and_heat.second)};
  }
  /// The outer surface: T_w, T_N, or the reduced wall's with q into the inner one.
  double OuterTemperature_K(const double* x, double inner_heat_in_W = 0.0) const {
    if (reduced) {
      return structure_temperature_K + ReducedWallSum(reduced->outer_gain, x + temperature) +
             reduced->outer_resistance_K_per_W * inner_heat_in_W;
    }
    return x[temperature + nodes() - 1];
  }
  /// The wall's states for a uniform wall at `temperature_K` (the start: with the gas).
  void Start(double* x, double temperature_K) const {
    if (reduced) {
      ReducedWallUniform(*reduced, temperature_K - structure_temperature_K,
                         std::span<double>(x + temperature, static_cast<std::size_t>(nodes())));
      return;
    }
    std::fill_n(x + temperature, nodes(), temperature_K);
  }

  void Declare(StateLayout& layout, double temperature_scale_K, double energy_scale_J) {
    temperature = layout.Add("T_w", temperature_scale_K);
    structure_heat = layout.Add("Q_structure", energy_scale_J);
    enthalpy_out = layout.Add("H_out", energy_scale_J);
    heat_to_gas = layout.Add("Q_wall", energy_scale_J);
  }
  /// The conducting wall's states, in two parts around the plant's others (see the header): the
  /// ledger's integrals of the gas first, the nodes and Q_structure after the tank.
  void DeclareConductingLedger(StateLayout& layout, double energy_scale_J) {
    enthalpy_out = layout.Add("H_out", energy_scale_J);
    heat_to_gas = layout.Add("Q_wall", energy_scale_J);
  }
  /// The reduced wall's modes in T_w's place (then Q_structure and the ledger, as the lumped
  /// wall's): z_j's scale kReducedWallModeToleranceScale times the temperature's over the mode's
  /// largest node temperature per unit z.
  void DeclareReduced(StateLayout& layout, double temperature_scale_K, double energy_scale_J) {
    for (int j = 0; j < reduced->modes(); ++j) {
      const int index = layout.Add("z_" + std::to_string(j + 1), kReducedWallModeToleranceScale * temperature_scale_K / reduced->peak_K[static_cast<std::size_t>(j)]);
      if (j == 0) temperature = index;
    }
    structure_heat = layout.Add("Q_structure", energy_scale_J);
    enthalpy_out = layout.Add("H_out", energy_scale_J);
    heat_to_gas = layout.Add("Q_wall", energy_scale_J);
  }
  void DeclareConductingNodes(StateLayout& layout, double temperature_scale_K, double energy_scale_J) {
    for (int i = 0; i < conduction->nodes(); ++i) {
      const int index = layout.Add("T_" + std::to_string(i), temperature_scale_K);
      if (i == 0) temperature = index;
    }
    structure_heat = layout.Add("Q_structure", energy_scale_J);
  }
  /// The conducting wall's nodes from its layers and cells per layer on the sphere of inner
  /// diameter D_r, with the fastest node's own time constant.
  void MakeConducting(double inner_diameter_m, std::span<const WallLayer> layers, int cells_per_layer) {
    conduction = DiscretiseWall(SphereWallShape(inner_diameter_m), layers, cells_per_layer);
    const ConductionWall& wall = *conduction;
    heat_capacity_J_per_K = 0.0;
    for (const double c : wall.capacity_J_per_K) heat_capacity_J_per_K += c;
    fastest_node_s = HUGE_VAL;
    for (int i = 0; i < wall.nodes(); ++i) {
      const std::size_t n = static_cast<std::size_t>(i);
      const double g = (i > 0 ? wall.conductance_W_per_K[n - 1] : 0.0) +
                       (i + 1 < wall.nodes() ? wall.conductance_W_per_K[n] : 0.0);
      if (g > 0.0) fastest_node_s = std::min(fastest_node_s, wall.capacity_J_per_K[n] / g);
    }
  }
  /// The conducting wall reduced to its modes slower than fastest_kept_s (after MakeConducting).
  void Reduce(double fastest_kept_s) { reduced = ReduceWall(*conduction, wall_to_structure_W_per_K, fastest_kept_s); }

  /// The film at the state x (the gas at the tank's pressure, (T_w + T)/2); throws NoSolutionError
  /// outside the equations' range.
  FilmProperties Film(const TankBlock<Gas>& tank, const double* x) const {
    return TankFilm(tank.gas, transport, perfect_gas_cp_J_per_kgK, tank.Pressure(x),
                    0.5 * (FilmWallTemperature_K(x) + x[tank.temperature]), x[tank.mass] / tank.volume_m3);
  }

  /// H = s_h h A_in [W/K] at wall T_w and gas T with the context's film and side.
  double Conductance_W_per_K(const ReplayContext& context, double wall_K, double gas_K) const {
    return InnerConductance_W_per_K(inner, context.film, context.convection_side, wall_K, gas_K);
  }
  /// H and its exponent in |T_w - T| (models/wall_heat.hpp InnerExchangeOf), the context's film and side.
  InnerExchange Exchange(const ReplayContext& context, double wall_K, double gas_K) const {
    return InnerExchangeOf(inner, context.film, context.convection_side, wall_K, gas_K);
  }
  /// Ra of the gas at its wall, the context's film.
  double Rayleigh(const TankBlock<Gas>& tank, const ReplayContext& context, const double* x) const {
    return InnerRayleigh(context.film, FilmWallTemperature_K(x), x[tank.temperature], inner.length_m);
  }

  /// The wall's rates into xdot (T_w and the ledger; outflow the jets' total mass flow) and the
  /// heating the wall gives the gas, q = Q_wall/(m c_v) [K/s]; NaN outside validity. Never throws.
  double Terms(const TankBlock<Gas>& tank, const ReplayContext& context, const double* x, double outflow_kg_per_s,
               double* xdot) const {
    const double mass_kg = x[tank.mass], temperature_K = x[tank.temperature];
    const double wall_K = x[temperature];
    const TankEnergy energy = TankEnergyTerms(tank.gas, mass_kg, temperature_K, tank.volume_m3);
    if (!(energy.heat_capacity_J_per_K > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    if (reduced) {
      const double into_wall_W = ReducedInner(context, ModalInnerTemperature_K(x), temperature_K).second;  // q
      const double from_structure_W = StructureToWallHeat_W(*this, OuterTemperature_K(x, into_wall_W));
      const ReducedWall& r = *reduced;
      for (int j = 0; j < r.modes(); ++j) {
        const std::size_t k = static_cast<std::size_t>(j);
        xdot[temperature + j] = r.inner_gain[k] * into_wall_W - r.rate_per_s[k] * x[temperature + j];
      }
      xdot[structure_heat] = from_structure_W;
      xdot[enthalpy_out] = energy.enthalpy_J_per_kg * outflow_kg_per_s;
      xdot[heat_to_gas] = -into_wall_W;
      return -into_wall_W / energy.heat_capacity_J_per_K;
    }
    double to_gas_W = 0.0;  // Q_wall
    if (inner.coefficient_scale > 0.0 && wall_K != temperature_K) {
      to_gas_W = Conductance_W_per_K(context, wall_K, temperature_K) * (wall_K - temperature_K);
    }
    const double from_structure_W = StructureToWallHeat_W(*this, OuterTemperature_K(x));
    if (conduction) {
      ConductionRates(*conduction, Nodes(x), -to_gas_W, from_structure_W,
                      std::span<double>(xdot + temperature, static_cast<std::size_t>(nodes())));
    } else {
      xdot[temperature] = WallTemperatureRate_K_per_s(*this, from_structure_W, to_gas_W);
    }
    xdot[structure_heat] = from_structure_W;
    xdot[enthalpy_out] = energy.enthalpy_J_per_kg * outflow_kg_per_s;
    xdot[heat_to_gas] = to_gas_W;
    return to_gas_W / energy.heat_capacity_J_per_K;
  }
  /// Nothing moves (a closed-form rest or coast holds the tank and the wall).
  void Hold(double* xdot) const {
    std::fill_n(xdot + temperature, nodes(), 0.0);
    xdot[structure_heat] = xdot[enthalpy_out] = xdot[heat_to_gas] = 0.0;
  }

  /// The fastest time constant of the exchange at x [s]: the gas against its wall, m c_v / H, or
  /// the wall against gas and structure, C_w / (H + G), H the conductance at x (the perfect gas's
  /// c_v = R/(k-1): an estimate of the scale, which is all stiffness asks). Infinite when nothing
  /// is exchanged.
  double FastestTimeConstant_s(const TankBlock<Gas>& tank, const ReplayContext& context, const double* x) const {
    const double conductance_W_per_K =
        inner.coefficient_scale > 0.0 ? Conductance_W_per_K(context, FilmWallTemperature_K(x), x[tank.temperature]) : 0.0;
    const double gas_J_per_K = x[tank.mass] * perfect_gas_cv_J_per_kgK;
    const double gas_s = conductance_W_per_K > 0.0 ? gas_J_per_K / conductance_W_per_K : HUGE_VAL;
    if (reduced) return std::min(gas_s, 1.0 / reduced->rate_per_s.back());  // the fastest kept mode
    if (conduction) {
      // The surfaces' nodes against their exchange and their neighbour, the inner nodes' own.
      const ConductionWall& wall = *conduction;
      const double inner_W_per_K = conductance_W_per_K + (wall.nodes() > 1 ? wall.conductance_W_per_K.front() : 0.0);
      const double outer_W_per_K = wall_to_structure_W_per_K + (wall.nodes() > 1 ? wall.conductance_W_per_K.back() : 0.0);
      const double inner_s = inner_W_per_K > 0.0 ? wall.capacity_J_per_K.front() / inner_W_per_K : HUGE_VAL;
      const double outer_s = outer_W_per_K > 0.0 ? wall.capacity_J_per_K.back() / outer_W_per_K : HUGE_VAL;
      return std::min({gas_s, inner_s, outer_s, fastest_node_s});
    }
    const double wall_W_per_K = conductance_W_per_K + wall_to_structure_W_per_K;
    const double wall_s = wall_W_per_K > 0.0 ? heat_capacity_J_per_K / wall_W_per_K : HUGE_VAL;
    return std::min(gas_s, wall_s);
  }
};

}  // namespace coldgas::sim
