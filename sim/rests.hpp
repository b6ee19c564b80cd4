#pragma once
/// The rests between corrections (valves shut, report fig. 2.5, 4-5), on the simulator:
///   "equilibrium"   nothing moves; the gas is back at T_i at the rest's end (the report)
///   "relaxation"    Newton re-warming integrated for at most kRelaxedTimeConstants time constants
///   the wall        gas and wall relax as a linear system, in closed form over pieces
///                   (models/wall_heat.hpp RelaxGasAndWallPiecewise; the reduced conducting
///                   wall's gas and kept modes by the secular equation, models/wall_conduction.hpp
///                   RelaxGasAndReducedWallPiecewise; every node a state, the gas and nodes a
///                   chain by its slow modes, RelaxGasAndConductingWallPiecewise); or integrated
///                   (the reference)
///   "free"          (simulation.rest_attitude) the attitude integrated under the disturbance
/// and the open loop's coast with the lumped wall, solved as a rest is (ClosedFormWallCoast; the
/// conducting wall's coasts are integrated, sim/mission.cpp ClosedFormWallCoasts). A coast without
/// the wall that leaks has its own closed form, the perfect gas's isentropic discharge
/// (sim/plant.hpp LeakCoastInClosedForm, taken by the simulator in the coast's phase).
///
/// The leak (tank.leak_rate_scc_per_s, sim/blocks/leak.hpp) in each:
///   "equilibrium"   the rest is at T_i (the model's re-warmed tank): the gas leaks at T_i over
///                   the whole rest, in closed form (models/leak.hpp: the perfect gas's
///                   exponential m exp(-t mdot_0 R T_i / (p_0 V)), exact; the reference gas's
///                   Simpson rule on ln m, within 1e-15 of the leak; the leaked gas -m expm1(-u),
///                   not m - m exp(-u), which kept ~12 of its digits at u ~ 4e-5);
///   "relaxation"    integrated with the re-warming (the plant's rest), then at T_i in closed form
///                   for what is left of the rest;
///   the wall        the closed form's (LeakAtWallRestEnd): the gas leaks at the relaxation's end
///                   temperature over the whole rest (the gas is within its relaxation's few
///                   time constants of it, ~1e3 s of a rest of ~6e4 s), the flow work of the gas
///                   pushed out, R T dm for the perfect gas, supplied by the wall so that the
///                   gas keeps that temperature and the energy ledger closes; against the
///                   integrated rest (ReplayOptions::integrate_wall_rests) the default mission's
///                   end of life differs by ~1e-9 relative in mass (tests/sim/valve_leak_test.cpp);
///   integrated      (the wall's reference, a free rest relaxing) in the plant's right-hand side.

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/leak.hpp"
#include "models/reference_gas.hpp"
#include "models/wall_conduction.hpp"
#include "models/wall_heat.hpp"
#include "sim/context.hpp"
#include "sim/simulator.hpp"

namespace coldgas::sim {

/// A relaxing rest is integrated for at most this many re-warming time constants: past them
/// T - T_i has decayed by e^-40 = 4e-18, below the resolution of T_i in a double, so T is T_i.
/// (Integrating a short tau over a whole rest of ~1e4-1e5 tau would only make the explicit
/// method crawl at its stability limit.)
inline constexpr double kRelaxedTimeConstants = 40.0;

/// How the rests are flown, fixed for a replay.
struct RestOptions {
  bool free_attitude = false;         // simulation.rest_attitude = "free"
  bool integrate_wall_rests = false;  // ReplayOptions::integrate_wall_rests: the closed forms' reference
};

template <TankEquationOfState Gas>
class Rests {
 public:
  Rests(Simulator<Gas>& simulator, const RestOptions& options) : simulator_(simulator), options_(options) {}

  /// The rest over [t_begin, t_end] of the correction's local time.
  void Fly(ReplayContext& context, double t_begin, double t_end) {
    Plant<Gas>& plant = simulator_.plant();
    std::vector<double>& x = context.x;
    const bool full_output = simulator_.options().full_output;
    if (plant.wall && !options_.integrate_wall_rests) {
      ClosedFormWallRest(context, t_begin, t_end);
      return;
    }
    if (options_.free_attitude) {
      FreeRest(context, t_begin, t_end);
      return;
    }
    if (plant.wall) {
      // ReplayOptions::integrate_wall_rests (the closed form's reference): the rest integrated at
      // the scenario's tolerance, the correction's film as there.
      simulator_.RunPhase(context, Phase::kRest, t_begin, t_end);
      return;
    }
    if (plant.relaxation) {
      const double relaxed_until = std::min(t_end, t_begin + kRelaxedTimeConstants * plant.rewarming_time_constant_s);
      if (relaxed_until > t_begin) simulator_.RunPhase(context, Phase::kRest, t_begin, relaxed_until);
      if (relaxed_until < t_end) {
        x[static_cast<std::size_t>(plant.tank.temperature)] = plant.tank.initial_temperature_K;
        LeakAtConstantTemperature(context, plant.tank.initial_temperature_K, t_end - relaxed_until);
        if (full_output) simulator_.RecordSample(context, t_end, x);
      }
      return;
    }
    // "equilibrium": nothing moves during the rest; the gas is back at T_i at its end (fig. 2.5, 4-5),
    // and the leak has taken its gas at T_i.
    plant.Bind(context);
    plant.SetMode(Mode{Phase::kRest, Feed::kRegulated});
    if (full_output) simulator_.RecordSample(context, t_begin, x);
    x[static_cast<std::size_t>(plant.tank.temperature)] = plant.tank.initial_temperature_K;
    LeakAtConstantTemperature(context, plant.tank.initial_temperature_K, t_end - t_begin);
    if (full_output) simulator_.RecordSample(context, t_end, x);
  }

  /// Open loop with the wall: the coast's tank and wall in closed form, as a rest's (the valves are
  /// shut; one piece over the default's 24 ms coast), the attitude integrated with the tank held;
  /// samples (output = "full") from the closed form. Its seven right-hand sides a correction each
  /// took a Helmholtz evaluation for a heat that moves the gas by ~1e-5 K. (Closed loop integrates
  /// its coasts: their trials end where the braking starts.)
  void ClosedFormWallCoast(ReplayContext& context, double t_begin, double t_end) {
    const WallRelaxation coast = PlanWallRest(context, t_begin, t_end, "coast");
    context.hold_tank = true;
    simulator_.RunPhase(context, Phase::kCoast, t_begin, t_end);
    context.hold_tank = false;
    EndClosedFormWall(context, coast, "coast", t_end - t_begin);
  }

 private:
  /// A rest with the wall in closed form: the valves are shut, so gas and wall exchange heat at
  /// constant volume, a linear system once the film's properties are held (the correction's, as
  /// the integrated rest holds them) and with them the gas's m c_v at the rest's start (for the
  /// reference gas c_v(rho, T) moves by ~1e-4 relative over the rest's ~0.1 K: the heat flows'
  /// history carries that, the gas's end state does not, below). The heats are the closed form's,
  /// summed over the pieces, and the gas's end state is the one with the heat it took: T from
  /// m u(rho, T_end) = m u(rho, T_start) + Q (the reference equation's inversion; for the perfect
  /// gas the closed form's own T), so the energy ledger closes to rounding. The attitude: held
  /// ("reset"), or integrated with the tank held ("free"). Samples (output = "full") at the rest's
  /// eighths, or the free rest's steps, evaluate the closed form at their time.
  void ClosedFormWallRest(ReplayContext& context, double t_begin, double t_end) {
    Plant<Gas>& plant = simulator_.plant();
    const bool full_output = simulator_.options().full_output;
    const WallRelaxation rest = PlanWallRest(context, t_begin, t_end, "rest");
    if (options_.free_attitude) {
      context.hold_tank = true;
      FreeRest(context, t_begin, t_end);
      context.hold_tank = false;
    } else {
      plant.Bind(context);
      plant.SetMode(Mode{Phase::kRest, Feed::kRegulated});
      if (full_output) {
        for (int i = 0; i < kFullOutputSamplesPerPhase; ++i) {
          simulator_.RecordSample(context, t_begin + i * (t_end - t_begin) / kFullOutputSamplesPerPhase, context.x);
        }
      }
    }
    EndClosedFormWall(context, rest, "rest", t_end - t_begin);
    if (full_output && !options_.free_attitude) simulator_.RecordSample(context, t_end, context.x);
  }

  /// The closed-form rest's pieces (into the simulator, for the samples), and the rest's end
  /// (temperatures of the closed form, heats summed over the pieces).
  WallRelaxation PlanWallRest(ReplayContext& context, double t_begin, double t_end, const char* phase_name) {
    const Plant<Gas>& plant = simulator_.plant();
    const WallBlock<Gas>& wall = *plant.wall;
    const std::vector<double>& x = context.x;
    const double mass_kg = x[static_cast<std::size_t>(plant.tank.mass)];
    const double gas_K = x[static_cast<std::size_t>(plant.tank.temperature)];
    const double wall_K = x[static_cast<std::size_t>(wall.temperature)];
    const double capacity_J_per_K =
        TankEnergyTerms(plant.tank.gas, mass_kg, gas_K, plant.tank.volume_m3).heat_capacity_J_per_K;
    if (!(capacity_J_per_K > 0.0)) {
      throw NumericalError(fmt::format("correction {}, {}: no heat capacity for the gas at m = {} kg, T = {} K",
                                       context.correction, phase_name, mass_kg, gas_K));
    }
    simulator_.SetWallRestCapacity(capacity_J_per_K);
    std::vector<WallRelaxationPiece>& pieces = simulator_.wall_rest();
    const auto conductance = [&](double wall_temperature_K, double gas_temperature_K) {
      return wall.Conductance_W_per_K(context, wall_temperature_K, gas_temperature_K);
    };
    try {
      if (wall.reduced) {
        // The gas and the reduced wall's modes a linear system over each piece (models/wall_conduction.hpp).
        const std::span<const double> modes = wall.Nodes(x.data());
        rest_nodes_K_.assign(modes.begin(), modes.end());
        const auto exchange = [&](double modal_K, double gas_temperature_K) {
          return wall.Exchange(context, modal_K, gas_temperature_K);
        };
        const WallRelaxation end = RelaxGasAndReducedWallPiecewise(
            *wall.reduced, capacity_J_per_K, wall.wall_to_structure_W_per_K, wall.structure_temperature_K, gas_K,
            rest_nodes_K_, t_begin, t_end, exchange, pieces, simulator_.wall_rest_nodes());
        simulator_.ledger().rest_pieces += static_cast<long>(pieces.size());
        return end;
      }
      if (wall.conducting()) {
        // The nodes and the gas a linear chain over each piece (models/wall_conduction.hpp), the
        // nodes' end into rest_nodes_K_ (EndClosedFormWall), each piece's start for the samples.
        const std::span<const double> nodes = wall.Nodes(x.data());
        rest_nodes_K_.assign(nodes.begin(), nodes.end());
        const WallRelaxation end = RelaxGasAndConductingWallPiecewise(
            *wall.conduction, capacity_J_per_K, wall.wall_to_structure_W_per_K, wall.structure_temperature_K, gas_K,
            rest_nodes_K_, t_begin, t_end, conductance, pieces, simulator_.wall_rest_nodes());
        simulator_.ledger().rest_pieces += static_cast<long>(pieces.size());
        return end;
      }
      const WallRelaxation end = RelaxGasAndWallPiecewise(
          capacity_J_per_K, wall.heat_capacity_J_per_K, wall.wall_to_structure_W_per_K, wall.structure_temperature_K,
          gas_K, wall_K, t_begin, t_end, conductance, pieces);
      simulator_.ledger().rest_pieces += static_cast<long>(pieces.size());
      return end;
    } catch (const NumericalError& error) {
      throw NumericalError(fmt::format("correction {}, {}: {}", context.correction, phase_name, error.what()));
    }
  }

  /// The tank and the wall at the end of a closed-form rest or coast of `duration_s`: the gas in
  /// the state with the heat it took, the wall's temperature, the ledger's heats; then the leak.
  void EndClosedFormWall(ReplayContext& context, const WallRelaxation& end, const char* phase_name, double duration_s) {
    const Plant<Gas>& plant = simulator_.plant();
    const WallBlock<Gas>& wall = *plant.wall;
    std::vector<double>& x = context.x;
    simulator_.wall_rest().clear();
    const auto at = [](int index) { return static_cast<std::size_t>(index); };
    const double mass_kg = x[at(plant.tank.mass)];
    try {
      x[at(plant.tank.temperature)] = TankTemperatureAfterHeat(plant.tank.gas, mass_kg, x[at(plant.tank.temperature)],
                                                               plant.tank.volume_m3, end.heat_to_gas_J,
                                                               end.gas_temperature_K);
    } catch (const NoSolutionError& error) {
      throw NumericalError(
          fmt::format("correction {}, {}: the gas after the wall's heat: {}", context.correction, phase_name, error.what()));
    }
    if (wall.conducting()) {
      std::copy(rest_nodes_K_.begin(), rest_nodes_K_.end(), x.begin() + wall.temperature);
    } else {
      x[at(wall.temperature)] = end.wall_temperature_K;
    }
    x[at(wall.heat_to_gas)] += end.heat_to_gas_J;
    x[at(wall.structure_heat)] += end.heat_from_structure_J;
    if (plant.leak) LeakAtWallRestEnd(context, phase_name, duration_s);
  }

  /// The leak over `duration_s` at the constant temperature T (the tank held there): the closed
  /// form (models/leak.hpp) into the gas and the leak's ledger; the gas leaked (its own digits,
  /// IsothermalLeak, not the difference of the masses). Nothing without a leak.
  double LeakAtConstantTemperature(ReplayContext& context, double temperature_K, double duration_s) {
    const Plant<Gas>& plant = simulator_.plant();
    if (!plant.leak || !(duration_s > 0.0)) return 0.0;
    std::vector<double>& x = context.x;
    const auto at = [](int index) { return static_cast<std::size_t>(index); };
    const IsothermalLeak leak = IsothermalLeakOver(plant.tank.gas, plant.tank.volume_m3, temperature_K,
                                                   x[at(plant.tank.mass)], plant.leak->PerPascal(), duration_s);
    x[at(plant.tank.mass)] = leak.left_kg;
    x[at(plant.leak->leaked)] += leak.leaked_kg;
    return leak.leaked_kg;
  }

  /// The wall's closed-form rest or coast with the leak: the gas leaks at the relaxation's end
  /// temperature over the whole piece, the wall supplying the flow work so that the gas keeps it,
  ///   Q = m' u(rho', T) - m u(rho, T) + h(rho, T) (m - m'),   (R T (m - m') for the perfect gas)
  /// the leaked gas carrying its enthalpy h out (the ledger's H_out), the wall cooled by Q / C_w.
  void LeakAtWallRestEnd(ReplayContext& context, const char* phase_name, double duration_s) {
    const Plant<Gas>& plant = simulator_.plant();
    const WallBlock<Gas>& wall = *plant.wall;
    std::vector<double>& x = context.x;
    const auto at = [](int index) { return static_cast<std::size_t>(index); };
    const double mass_kg = x[at(plant.tank.mass)];
    const double temperature_K = x[at(plant.tank.temperature)];
    const TankEnergy before = TankEnergyTerms(plant.tank.gas, mass_kg, temperature_K, plant.tank.volume_m3);
    const double leaked_kg = LeakAtConstantTemperature(context, temperature_K, duration_s);
    const double left_kg = x[at(plant.tank.mass)];
    const TankEnergy after = TankEnergyTerms(plant.tank.gas, left_kg, temperature_K, plant.tank.volume_m3);
    const double carried_J = before.enthalpy_J_per_kg * leaked_kg;
    const double heat_J = after.internal_energy_J - before.internal_energy_J + carried_J;
    if (!std::isfinite(heat_J)) {
      throw NumericalError(fmt::format("correction {}, {}: the leak's state at m = {} kg, T = {} K is outside the "
                                       "equation of state",
                                       context.correction, phase_name, left_kg, temperature_K));
    }
    x[at(wall.enthalpy_out)] += carried_J;
    x[at(wall.heat_to_gas)] += heat_J;
    // The conducting wall: every node cooled alike (its sum C_i T_i by the heat; the leak's
    // ~1e-9 of the gas a rest against its internal differences of ~1e-2 of the rest's change).
    if (wall.reduced) {  // the same uniform cooling by its modes (models/wall_conduction.hpp ReducedWallUniform)
      std::vector<double> cooling(static_cast<std::size_t>(wall.nodes()));
      ReducedWallUniform(*wall.reduced, -heat_J / wall.heat_capacity_J_per_K, cooling);
      for (int j = 0; j < wall.nodes(); ++j) x[at(wall.temperature + j)] += cooling[at(j)];
      return;
    }
    for (int i = 0; i < wall.nodes(); ++i) x[at(wall.temperature + i)] -= heat_J / wall.heat_capacity_J_per_K;
  }

  /// simulation.rest_attitude = "free": the whole rest integrated, the attitude under the
  /// disturbance (and the re-warming as in the reset rest: "relaxation" for at most
  /// kRelaxedTimeConstants time constants, then T = T_i; "equilibrium": T = T_i at the end). In
  /// three axes the rest is cut into pieces, each turning the body by at most 0.5 rad (the
  /// rotation vector is re-based at each, far from its singularity at 2 pi): |omega|
  /// sqrt(I_max / I_min) t + |I^-1 tau_d| t^2 / 2 <= 0.5, the rate's growth bounded by the
  /// disturbance and its transfer between the axes by the energy.
  void FreeRest(ReplayContext& context, double t_begin, double t_end) {
    const Plant<Gas>& plant = simulator_.plant();
    std::vector<double>& x = context.x;
    const bool relaxation = plant.relaxation && !plant.wall;
    double relaxed_until = t_begin;
    if (relaxation) relaxed_until = std::min(t_end, t_begin + kRelaxedTimeConstants * plant.rewarming_time_constant_s);
    const std::size_t temperature = static_cast<std::size_t>(plant.tank.temperature);
    context.relaxing = true;
    for (double t = t_begin; t < t_end;) {
      if (t >= relaxed_until && relaxation) {
        x[temperature] = plant.tank.initial_temperature_K;
        context.relaxing = false;
      }
      double piece = (t < relaxed_until ? relaxed_until : t_end) - t;
      piece = plant.attitude->FreeRestPiece(x.data(), piece);
      const double t_next = piece < t_end - t ? t + piece : t_end;
      simulator_.RunPhase(context, Phase::kRest, t, t_next);
      t = t_next;
    }
    context.relaxing = true;
    if (plant.wall) return;  // the wall re-warmed the gas (simulation.rewarming unused)
    x[temperature] = plant.tank.initial_temperature_K;  // "equilibrium", or past the relaxation
    // The leak where the tank was held: the whole rest at T_i ("equilibrium"), or past the relaxation.
    LeakAtConstantTemperature(context, plant.tank.initial_temperature_K, t_end - (relaxation ? relaxed_until : t_begin));
  }

  Simulator<Gas>& simulator_;
  RestOptions options_;
  std::vector<double> rest_nodes_K_;  // the conducting wall's nodes at the closed-form rest's end
};

}  // namespace coldgas::sim
