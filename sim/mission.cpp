// The mission replay's façade and ledger: the plant built from the scenario and the sizing
// (sim/plant.hpp, its blocks in sim/blocks/), the correction's profile (sim/profiles/), the rests
// (sim/rests.hpp), flown correction after correction on the simulator (sim/simulator.hpp), each
// correction in its own local time; the ledger turns each into its row and the whole into the
// MissionResult.
#include "sim/mission.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/leak.hpp"
#include "models/reference_gas.hpp"
#include "models/thruster_selection.hpp"
#include "models/valve.hpp"
#include "models/wall_heat.hpp"
#include "sim/context.hpp"
#include "sim/plant.hpp"
#include "sim/plant_factory.hpp"
#include "sim/profiles/closed_loop.hpp"
#include "sim/profiles/detumble.hpp"
#include "sim/profiles/hold.hpp"
#include "sim/profiles/open_loop.hpp"
#include "sim/rests.hpp"
#include "sim/simulator.hpp"

namespace coldgas::sim {

namespace {

constexpr double kCorrectionErrorDegreesPerRadian = 180.0 / std::numbers::pi;

/// Stops with the offending numbers when the sizing handed over something no replay can use.
void CheckDesign(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design,
                 double interval_s) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw NoSolutionError("replay", what);
  };
  require(design.tank_volume_m3 > 0.0, fmt::format("tank volume {} m3 is not positive", design.tank_volume_m3));
  require(design.initial_gas_mass_kg > 0.0, fmt::format("initial gas mass {} kg is not positive", design.initial_gas_mass_kg));
  require(design.firing_time_s > 0.0, fmt::format("firing time {} s is not positive", design.firing_time_s));
  require(design.coast_time_s >= 0.0, fmt::format("coast time {} s is negative", design.coast_time_s));
  require(design.mass_flow_kg_per_s > 0.0, fmt::format("mass flow {} kg/s is not positive", design.mass_flow_kg_per_s));
  require(design.final_pressure_Pa > 0.0 && design.feed_line_stagnation_ratio > 0.0,
          fmt::format("final pressure {} Pa / feed-line ratio {} not positive", design.final_pressure_Pa,
                      design.feed_line_stagnation_ratio));
  require(params.thrusters.count >= 2, fmt::format("{} thrusters: a couple needs at least 2", params.thrusters.count));
  const double correction_s = 2.0 * design.firing_time_s + design.coast_time_s;
  if (interval_s < correction_s) {
    throw NoSolutionError("simulation.correction_interval_s",
                          fmt::format("the interval between corrections ({} s) is shorter than one correction, "
                                      "t_f = 2 t_1 + t_d = {} s (eq. 2.12)",
                                      interval_s, correction_s));
  }
  // The valve's closing ramp runs past each jet's close command (sim/jets.hpp).
  const ValveTiming valve{params.thrusters.valve_opening_time_s, params.thrusters.valve_closing_time_s};
  const double closing_s = ClosingDuration(valve, design.firing_time_s);
  if (closing_s > 0.0 && interval_s < correction_s + closing_s) {
    throw NoSolutionError("simulation.correction_interval_s",
                          fmt::format("the interval between corrections ({} s) is shorter than one correction with "
                                      "its last closing ramp, t_f + a_c t_c = {} s (eq. 2.12)",
                                      interval_s, correction_s + closing_s));
  }
  if (closing_s > design.coast_time_s && simulation.control == ControlMode::kOpenLoop) {
    throw NoSolutionError("eq. 2.12", fmt::format("the first jet's closing ramp (a_c t_c = {} s, "
                                                  "thrusters.valve_closing_time_s) outlasts the coast t_d = {} s: "
                                                  "the jets would overlap",
                                                  closing_s, design.coast_time_s));
  }
}

/// The equation of state's name, for a start state it has no solution for.
template <TankEquationOfState Gas>
std::string EquationName(const Gas& gas) {
  if constexpr (requires { gas.fluid->equation; }) {
    return std::string(gas.fluid->equation);
  } else {
    return "the perfect gas";
  }
}

/// The gas loaded at t = 0 (tank.fill): the sized m_i, or the gas the equation of state puts in V
/// at the sized p_i and the start temperature. A fill state outside the equation's validity is no
/// solution of the model for these variables (exit 3, as `properties` and `assess` say of it).
template <TankEquationOfState Gas>
double LoadedMass(const Gas& gas, const SystemParams& params, const SizingResult& design, double start_temperature_K) {
  if (params.tank.fill == TankFill::kMass) return design.initial_gas_mass_kg;
  try {
    return TankMassAtPressure(gas, design.initial_pressure_Pa, start_temperature_K, design.tank_volume_m3);
  } catch (const NoSolutionError& error) {
    throw NoSolutionError(error.equation(),
                          fmt::format("the tank at t = 0 (tank.fill = \"pressure\"): no gas state at the sized p_i = {} "
                                      "Pa and T = {} K: {}", design.initial_pressure_Pa, start_temperature_K, error.what()));
  }
}

/// gas.reference_evaluation = "tabulated": the box of states the replay's table covers. The
/// tank's density only falls from the loaded m/V (1 % above it for the rounding of the fill);
/// its temperature moves about the start's and T_i by the jets' expansion and the wall's heat
/// (a few kelvin a correction, re-warmed in the rests), the regulator's outlet below it by the
/// Joule-Thomson cooling (nitrogen from 180 bar: ~25 K): 40 K below and 20 K above. A state
/// outside the box (a tank left cold by a long relaxation, say) is evaluated directly.
ReferenceTableRange ReplayTableRange(const ReferenceGas& gas, const SystemParams& params, const SizingResult& design,
                                     const ReplayOptions& options) {
  const double start_temperature_K = options.initial_temperature_K.value_or(params.satellite.temperature_K);
  ReferenceTableRange range;
  range.max_density_kg_per_m3 = 1.01 * LoadedMass(gas, params, design, start_temperature_K) / design.tank_volume_m3;
  range.min_temperature_K = std::min(start_temperature_K, params.satellite.temperature_K) - 40.0;
  range.max_temperature_K = std::max(start_temperature_K, params.satellite.temperature_K) + 20.0;
  if (params.feed_line.regulator == RegulatorModel::kIsenthalpic) range.outlet_pressure_Pa = design.stagnation_pressure_Pa;
  return range;
}

/// The attitude block of the scenario: one axis (the report), or the rigid body in three axes.
std::unique_ptr<AttitudeBlock> MakeAttitude(const SystemParams& params, const SimulationParams& simulation,
                                            const SizingResult& design) {
  const double nozzles_per_jet = 0.5 * params.thrusters.count;
  const double inertia_kgm2 =
      simulation.inertia == InertiaModel::kWithNozzles ? design.total_inertia_kgm2 : params.satellite.inertia_kgm2;
  const Eigen::Vector3d correction_axis(simulation.correction_axis.data());
  if (simulation.attitude != AttitudeModel::kThreeAxis) {
    auto axis = std::make_unique<SingleAxisBlock>();
    axis->axis.inertia_kgm2 = inertia_kgm2;
    axis->arm_m = params.satellite.thruster_arm_m;
    axis->nozzles_per_jet = nozzles_per_jet;
    axis->disturbance_torque_Nm = simulation.disturbance_torque_Nm;
    if (const auto& body = simulation.disturbance_torque_body_Nm) {  // a body vector: its component along the axis
      axis->disturbance_torque_Nm = 0.0;
      for (std::size_t i = 0; i < 3; ++i) axis->disturbance_torque_Nm += (*body)[i] * simulation.correction_axis[i];
    }
    return axis;
  }
  auto rigid = std::make_unique<RigidBodyBlock>();
  // Default tensor: the single-axis inertia about every axis (docs/scenario-format.md).
  Eigen::Matrix3d inertia = inertia_kgm2 * Eigen::Matrix3d::Identity();
  if (const auto& tensor = simulation.inertia_tensor_kgm2) inertia = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>(tensor->data());
  rigid->body = MakeRigidBody(inertia);
  rigid->correction_axis = correction_axis;
  // thrusters.couple_axis: the couples torque along a (the report), or along I a, so that the
  // angular acceleration I^-1 tau is along a however the tensor's principal axes lie.
  rigid->couple_axis = simulation.couple_axis == CoupleAxis::kInertia ? Eigen::Vector3d((inertia * correction_axis).normalized())
                                                                      : correction_axis;
  rigid->disturbance_body_Nm = simulation.disturbance_torque_body_Nm
                                   ? Eigen::Vector3d(simulation.disturbance_torque_body_Nm->data())
                                   : Eigen::Vector3d(simulation.disturbance_torque_Nm * correction_axis);
  rigid->arm_m = params.satellite.thruster_arm_m;
  rigid->nozzles_per_jet = nozzles_per_jet;
  rigid->explicit_layout = simulation.layout == ThrusterLayout::kExplicit;
  for (const NozzleMount& nozzle : simulation.nozzles) {
    const Eigen::Vector3d position(nozzle.position_m.data());
    const Eigen::Vector3d direction(nozzle.direction.data());
    const int jet = nozzle.first_jet ? 0 : 1;
    rigid->jet_torque_per_N[jet] += position.cross(direction);  // r x F, F = thrust x d
    rigid->jet_force_per_N[jet] += direction;
    rigid->nozzle_torque_per_N.push_back(NozzleTorquePerNewton(nozzle.position_m, nozzle.direction));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(rigid->body.inertia_kgm2);
  rigid->rate_transfer = std::sqrt(principal.eigenvalues().maxCoeff() / principal.eigenvalues().minCoeff());
  rigid->disturbance_rad_per_s2 = (rigid->body.inverse_inertia_per_kgm2 * rigid->disturbance_body_Nm).norm();
  return rigid;
}

/// Whether the wall's rests are integrated: ReplayOptions::integrate_wall_rests (the closed forms'
/// reference); otherwise in closed form, the lumped wall's and the conducting wall's (sim/rests.hpp).
template <TankEquationOfState Gas>
bool IntegratesWallRests(const Plant<Gas>&, const ReplayOptions& options) {
  return options.integrate_wall_rests;
}
/// Whether the open loop's coasts with the wall are in closed form: the lumped wall's (one piece
/// over the default's 24 ms). The conducting wall's are integrated: its cells' modes, milliseconds
/// to seconds, are all alive over a coast, and the chain's whole decomposition would cost more
/// than the coast's BDF steps.
template <TankEquationOfState Gas>
bool ClosedFormWallCoasts(const Plant<Gas>& plant, const ReplayOptions& options) {
  return !options.integrate_wall_rests && !(plant.wall && plant.wall->conducting());
}

/// The plant the replay integrates, from the scenario and the sizing (constant over the replay),
/// its states declared with their absolute tolerances: each state's natural scale times the
/// scenario's factor (for omega, which starts every correction at 0, the peak rate).
template <TankEquationOfState Gas>
std::unique_ptr<Plant<Gas>> MakePlant(const Gas& gas, const SystemParams& params, const SimulationParams& simulation,
                                      const SizingResult& design, double start_temperature_K,
                                      bool wall_method_of_lines = false) {
  auto plant = std::make_unique<Plant<Gas>>();
  TankBlock<Gas>& tank = plant->tank;
  tank.gas = gas;
  tank.volume_m3 = design.tank_volume_m3;
  tank.initial_temperature_K = params.satellite.temperature_K;
  tank.initial_gas_mass_kg = LoadedMass(gas, params, design, start_temperature_K);
  tank.exhausted_mass_kg = kExhaustedMassFraction * tank.initial_gas_mass_kg;
  plant->feed.feed = {design.stagnation_pressure_Pa, design.final_pressure_Pa, design.feed_line_stagnation_ratio};
  plant->nozzle.nozzles_per_jet = 0.5 * params.thrusters.count;
  plant->nozzle.law = MakeNozzleFlowLaw(design.throat_area_m2, design.exit_mach, params.satellite.ambient_pressure_Pa,
                                        design.thrust_coefficient_factor, params.gas.heat_capacity_ratio,
                                        params.gas.gas_constant_J_per_kgK, params.satellite.temperature_K,
                                        design.stagnation_pressure_Pa, design.thrust_N, design.mass_flow_kg_per_s,
                                        simulation.mass_flow == MassFlowModel::kStagnation);
  plant->nozzle.isenthalpic = params.feed_line.regulator == RegulatorModel::kIsenthalpic;
  plant->feed.cutoff_pressure_Pa = CutoffPressure(plant->nozzle.law);
  if constexpr (std::is_same_v<Gas, ReferenceGas>) {  // the gas's floor (lowest_temperature, sim/blocks/feed.hpp)
    const Fluid& fluid = *gas.fluid;
    plant->feed.lowest_temperature_K = fluid.minimum_temperature_K * (1.0 + kLowestTemperatureMargin);
    plant->feed.lowest_temperature_vapour_pressure_Pa =
        EvaluateAncillary(fluid.saturation_pressure, plant->feed.lowest_temperature_K);
  }
  plant->attitude = MakeAttitude(params, simulation, design);
  plant->valve.timing = {params.thrusters.valve_opening_time_s, params.thrusters.valve_closing_time_s};
  plant->valve.min_on_time_s = params.thrusters.min_on_time_s;
  plant->free_rest = simulation.rest_attitude == RestAttitude::kFree;
  plant->relaxation = simulation.rewarming == RewarmingModel::kRelaxation;
  plant->rewarming_time_constant_s = simulation.rewarming_time_constant_s;
  const double angle_scale_rad = params.mission.correction_angle_rad;
  const double rate_scale_rad_per_s = angle_scale_rad / (design.firing_time_s + design.coast_time_s);  // peak rate
  if (simulation.control == ControlMode::kClosedLoop) plant->turn_rate_scale_rad_per_s = rate_scale_rad_per_s;
  if (params.tank.heat_transfer == TankHeatTransfer::kWall) {
    WallBlock<Gas>& wall = plant->wall.emplace();
    const double diameter_m = std::cbrt(6.0 * design.tank_volume_m3 / std::numbers::pi);  // V = pi D_r^3 / 6
    wall.heat_capacity_J_per_K = design.tank_mass_kg * params.tank.wall_specific_heat_J_per_kgK;
    wall.inner.area_m2 = std::numbers::pi * diameter_m * diameter_m;
    wall.inner.length_m = diameter_m;
    wall.inner.coefficient_scale = params.tank.inner_coefficient_scale;
    wall.wall_to_structure_W_per_K = params.tank.wall_to_structure_W_per_K;
    wall.structure_temperature_K = params.satellite.temperature_K;
    wall.transport = &FluidOf(*GasFromName(params.gas.name));  // the perfect gas's film: the named gas's mu and k (ReplayMission checked the name)
    wall.perfect_gas_cp_J_per_kgK =
        params.gas.heat_capacity_ratio * params.gas.gas_constant_J_per_kgK / (params.gas.heat_capacity_ratio - 1.0);
    wall.perfect_gas_cv_J_per_kgK = params.gas.gas_constant_J_per_kgK / (params.gas.heat_capacity_ratio - 1.0);
    if (params.tank.wall_model == TankWallModel::kConduction) {
      // The layers: [[tank.wall_layer]], or the sized tank's (a COPV's liner and overwrap, the
      // metal sphere's shell of rho_r, c_w and tank.wall_conductivity_W_per_mK).
      const std::vector<WallLayer> layers =
          !params.tank.wall_layers.empty()
              ? params.tank.wall_layers
              : SizedTankWallLayers(params.tank, design,
                                    {"shell", 0.0, params.tank.density_kg_per_m3, params.tank.wall_specific_heat_J_per_kgK,
                                     params.tank.wall_conductivity_W_per_mK});
      wall.MakeConducting(diameter_m, layers, params.tank.wall_cells_per_layer);
      // The nodes by their slow modes (sim/blocks/wall.hpp), or every node a state (the reference).
      if (!wall_method_of_lines) wall.Reduce(kReducedWallFastestModeFraction * design.firing_time_s);
    }
  }
  const double factor = simulation.absolute_tolerance_scale;
  // The impulse scales as a jet's: N_b/2 F_e t_1.
  const double impulse_scale_Ns = 0.5 * params.thrusters.count * design.thrust_N * design.firing_time_s;
  // The ledger's scale: the energy of the load, m_i c_p T_i.
  const double energy_scale_J = design.initial_gas_mass_kg * params.gas.cp_J_per_kgK * params.satellite.temperature_K;
  const auto declare_leak = [&] {
    if (!(params.tank.leak_rate_scc_per_s > 0.0)) return;
    // The leak (sim/blocks/leak.hpp): the key's standard cm^3/s at this equation of state's
    // standard density, proportional to p from the tank's pressure as loaded.
    LeakBlock& leak = plant->leak.emplace();
    const double standard_density = TankMassAtPressure(gas, kStandardPressure_Pa, kStandardTemperature_K, 1.0);
    leak.reference_mass_flow_kg_per_s = LeakMassFlow(params.tank.leak_rate_scc_per_s, standard_density);
    leak.reference_pressure_Pa = TankPressure(gas, tank.initial_gas_mass_kg, start_temperature_K, tank.volume_m3);
    if constexpr (std::is_same_v<Gas, IdealGas>) {
      leak.per_kg_kelvin =
          leak.reference_mass_flow_kg_per_s * tank.gas.gas_constant_J_per_kgK / (tank.volume_m3 * leak.reference_pressure_Pa);
    }
    leak.Declare(plant->layout, factor * design.initial_gas_mass_kg);
  };
  if (plant->wall && plant->wall->conducting() && !plant->wall->reduced) {
    // The conducting wall's order (sim/blocks/wall.hpp), for CVODE BDF's banded solver: H_out,
    // Q_wall, the leak, the attitude, m, T, T_0 .. T_N, Q_structure. Every rate then depends on
    // states at most mu = (index of T) columns after it (H_out and Q_wall on m and T, the
    // attitude's thrust on them) and ml before it: T_0 on m and T (2), Q_structure on T_N (1),
    // the three-axis attitude on its own states (rotation, rate, impulse: its size - 1).
    WallBlock<Gas>& wall = *plant->wall;
    wall.DeclareConductingLedger(plant->layout, factor * energy_scale_J);
    declare_leak();
    const int attitude_first = plant->layout.size();
    plant->attitude->Declare(plant->layout, factor * angle_scale_rad, factor * rate_scale_rad_per_s, factor * impulse_scale_Ns);
    const int attitude_size = plant->layout.size() - attitude_first;
    tank.Declare(plant->layout, factor * design.initial_gas_mass_kg, factor * params.satellite.temperature_K);
    wall.DeclareConductingNodes(plant->layout, factor * params.satellite.temperature_K, factor * energy_scale_J);
    plant->upper_bandwidth = tank.temperature;
    plant->lower_bandwidth = std::max(2, attitude_size - 1);
  } else {
    // The states, in the order of registration: the tank's gas, the attitude, the wall and its ledger.
    tank.Declare(plant->layout, factor * design.initial_gas_mass_kg, factor * params.satellite.temperature_K);
    plant->attitude->Declare(plant->layout, factor * angle_scale_rad, factor * rate_scale_rad_per_s, factor * impulse_scale_Ns);
    if (plant->wall && plant->wall->reduced) {
      plant->wall->DeclareReduced(plant->layout, factor * params.satellite.temperature_K, factor * energy_scale_J);
    } else if (plant->wall) {
      plant->wall->Declare(plant->layout, factor * params.satellite.temperature_K, factor * energy_scale_J);
    }
    declare_leak();
  }
  // A timeline's detumble brakes each axis to its momentum floor, a hold in three axes coasts to its
  // law's region (sim/profiles/detumble.hpp, hold.hpp): the activity's witnesses.
  plant->activity_witnesses = std::any_of(params.timeline.begin(), params.timeline.end(),
                                          [](const Maneuver& m) { return m.kind != ManeuverKind::kSlew; });
  plant->DeclareWitnesses();
  return plant;
}

Termination Terminate(int n, int scheduled, int cap, bool until_depleted, bool supported, bool closed_loop,
                      int design_corrections, std::string& message) {
  if (!until_depleted) {
    message = fmt::format("schedule completed: {} corrections replayed", n);
    return Termination::kScheduleCompleted;
  }
  if (!supported) {
    message = fmt::format(
        "design failed: correction {} {} ({} scheduled, continued until depleted)", n,
        closed_loop ? "did not stop the turn on its angle (closed loop)" : "was not regulated through both jets",
        scheduled);
    return Termination::kDesignFailed;
  }
  message = fmt::format(
      "correction cap reached: {} corrections (the larger of the schedule and 100 N_c = {}), every one {}; "
      "the design may support more",
      cap, 100 * design_corrections, closed_loop ? "stopped on its angle" : "regulated");
  return Termination::kCorrectionCap;
}

/// Why a correction was not supported, in one line: open loop, the regulator's dropout; closed loop,
/// where its turn stopped against delta psi and what the braking start's search met
/// (CorrectionOutcome::braking), with the physical reason where it can be stated: the disturbance
/// torque tau_d about the slew's axis against the couples' C = (N_b/2) F_e R_a (thrusters.layout =
/// "couples"). At constant thrust about one axis the first jet turns (C + tau_d) t_1^2 / (2 I) and
/// braking at once adds (C + tau_d)^2 t_1^2 / (2 I (C - tau_d)): past delta psi = C t_1 (t_1 + t_d) / I
/// (eq. 2.11) where tau_d / C > t_d / (2 t_1 + t_d); at tau_d >= C the braking cannot stop the turn,
/// at tau_d <= -C the first jet cannot start it.
std::string WhyNotSupported(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design,
                            bool closed_loop, const CorrectionRecord& row, const CorrectionOutcome& flown,
                            double angle_rad, double firing_s, double coast_s, const Eigen::Vector3d& axis) {
  const int n = row.index;
  if (!closed_loop) {
    return fmt::format("correction {} was not regulated through both jets: the tank fell below p_f = {:.6g} Pa "
                       "(the regulator's dropout) before its second jet ended",
                       n, design.final_pressure_Pa);
  }
  const double degrees = kCorrectionErrorDegreesPerRadian;
  const double error_rad = row.achieved_angle_rad - angle_rad;
  std::string out =
      flown.stopped
          ? fmt::format("correction {} stopped its turn at {:.9g} deg, {:.3g} deg {} delta psi = {:.9g} deg", n,
                        row.achieved_angle_rad * degrees, std::abs(error_rad) * degrees,
                        error_rad > 0.0 ? "past" : "short of", angle_rad * degrees)
          : fmt::format("correction {} did not stop its turn by the second jet's cap ({} of the interval; {:.9g} deg "
                        "turned, delta psi = {:.9g} deg)",
                        n, kSecondJetCap, row.achieved_angle_rad * degrees, angle_rad * degrees);
  switch (flown.braking) {
    case BrakingStart::kPastAtOnce:
      out += fmt::format(": braking as soon as its first jet ended already stops the turn {:.3g} deg past delta psi "
                         "(no later braking start stops it on its angle)",
                         flown.at_once_past_rad * degrees);
      break;
    case BrakingStart::kNotStoppedAtOnce:
      out += ": braking as soon as its first jet ended does not stop the turn by the second jet's cap";
      break;
    case BrakingStart::kCoastCap:
      out += fmt::format(": the coast reached its cap ({} of the interval) before braking could stop the turn on "
                         "delta psi",
                         kCoastCap);
      break;
    case BrakingStart::kSearchSpent:
      out += fmt::format(": the braking start's search spent its {} trials", kBrakingSearchIterations);
      break;
    case BrakingStart::kFound:
      break;
  }
  if (simulation.layout == ThrusterLayout::kCouples) {
    const Eigen::Vector3d body = simulation.disturbance_torque_body_Nm
                                     ? Eigen::Vector3d(simulation.disturbance_torque_body_Nm->data())
                                     : Eigen::Vector3d(simulation.disturbance_torque_Nm * axis);
    const double disturbance_Nm = body.dot(axis);
    const double couple_Nm = 0.5 * params.thrusters.count * design.thrust_N * params.satellite.thruster_arm_m;
    const double ratio = disturbance_Nm / couple_Nm;
    const double overshoot_ratio = coast_s / (2.0 * firing_s + coast_s);
    const bool past = flown.braking == BrakingStart::kPastAtOnce && ratio > overshoot_ratio;
    const bool unstoppable = flown.braking == BrakingStart::kNotStoppedAtOnce && ratio >= 1.0;
    const bool unstartable = ratio <= -1.0;
    if (past || unstoppable || unstartable) {
      out += fmt::format("; the disturbance torque {:.6g} N m about the slew's axis ({} the turn) is {:.4g} of the "
                         "couples' (N_b/2) F_e R_a = {:.6g} N m",
                         disturbance_Nm, disturbance_Nm > 0.0 ? "along" : "against", std::abs(ratio), couple_Nm);
      if (past) {
        out += fmt::format(", above t_d / (2 t_1 + t_d) = {:.4g}, where braking at once overshoots at full thrust",
                           overshoot_ratio);
      } else if (unstoppable) {
        out += ": the braking jet cannot slow the turn";
      } else {
        out += ": the first jet cannot start the turn";
      }
      return out;
    }
  }
  if (!flown.regulated) out += "; the regulator dropped out (the tank below p_f): the thrust fell with the tank pressure";
  return out;
}

/// The first correction not supported, as MissionResult records it: its angle against delta psi
/// (angle_rad) and WhyNotSupported's reason.
MissionResult::Unsupported UnsupportedOf(const SystemParams& params, const SimulationParams& simulation,
                                         const SizingResult& design, bool closed_loop, const CorrectionRecord& row,
                                         const CorrectionOutcome& flown, double angle_rad, double firing_s,
                                         double coast_s, const Eigen::Vector3d& axis) {
  return {row.index, row.achieved_angle_rad * kCorrectionErrorDegreesPerRadian,
          (row.achieved_angle_rad - angle_rad) * kCorrectionErrorDegreesPerRadian,
          WhyNotSupported(params, simulation, design, closed_loop, row, flown, angle_rad, firing_s, coast_s, axis)};
}

/// One correction (a slew): the attitude at its start, the wall's film, the profile flown from
/// its start (local time 0, mission time start_s; end_s the next event's start), and its row.
template <TankEquationOfState Gas>
struct SlewFlight {
  Plant<Gas>& plant;
  const SimulationParams& simulation;
  bool closed_loop;
  Simulator<Gas>& simulator;  // the profile's driver's (sim/profiles/profile.hpp FlyProfile)
  Rests<Gas>& rests;

  CorrectionRecord Fly(ReplayContext& context, CorrectionProfile<Gas>& profile, int n, double start_s, double end_s,
                       double firing_s, double coast_s, double angle_rad, double& leaked_before_kg,
                       CorrectionOutcome& flown) const {
    const auto leaked_kg = [&] { return plant.leak ? context.x[static_cast<std::size_t>(plant.leak->leaked)] : 0.0; };
    context.correction = n;
    context.correction_start_s = start_s;
    // Each correction starts at rest (sec. 2.1), or with rest_attitude = "free" where the rest
    // left it: the angle counts from there (psi = 0, or q_start = q), the rates are kept.
    plant.attitude->StartCorrection(context, context.x.data(), simulation.rest_attitude == RestAttitude::kFree && n > 1);
    if (plant.wall) {
      // The wall's film (tank.heat_transfer = "wall") at the correction's start, held over its
      // jets, coast and rest: over a correction the gas moves by ~0.1 K and ~1e-3 of its pressure,
      // the film's properties by ~1e-3, nothing against the correlation's ~20 %; the temperature
      // difference in Gr, and so h, still follows the state. (Nitrogen's transport correlations at
      // every right-hand side were ~90 % of a wall replay; at each phase's start ~20 % of it.)
      try {
        context.film = plant.wall->Film(plant.tank, context.x.data());
      } catch (const NoSolutionError& error) {
        throw NumericalError(fmt::format("correction {}: the tank wall's film at its start: {}", n, error.what()));
      }
    }
    CorrectionRecord row;
    row.index = n;
    row.start_time_s = context.correction_start_s;
    row.start = plant.Tank(context.x.data());
    row.firing_time_s = firing_s;
    row.coast_time_s = coast_s;

    flown = profile.Fly(simulator, rests, context, start_s, end_s);
    if (closed_loop) row.coast_time_s = flown.coast_time_s;

    row.end = plant.Tank(context.x.data());
    const AxisMotion motion = plant.attitude->Motion(context, context.x.data());
    row.achieved_angle_rad = motion.twist_rad;
    row.end_rate_rad_per_s = motion.axis_rate_rad_per_s;
    row.cross_axis_error_rad = motion.swing_rad;
    row.end_body_rate_rad_per_s = motion.body_rate_rad_per_s;
    // The couples make no net force (fig. 2.1): no delta-v, recorded when the mass is given;
    // "explicit": the net impulse of the correction over the mass.
    row.delta_v_m_per_s = std::numeric_limits<double>::quiet_NaN();
    if (simulation.satellite_mass_kg) row.delta_v_m_per_s = plant.attitude->ImpulseNorm(context.x.data()) / *simulation.satellite_mass_kg;
    row.gas_used_kg = row.start.gas_mass_kg - row.end.gas_mass_kg;
    row.leaked_gas_kg = leaked_kg() - leaked_before_kg;  // since the previous correction's end
    leaked_before_kg = leaked_kg();
    row.regulated = flown.regulated;
    row.supported = flown.regulated;  // open loop: the regulator held p_0b through both jets
    if (closed_loop) {
      // Closed loop: the turn was stopped at its angle (to 1e-9 of delta psi).
      row.supported = flown.stopped && std::abs(row.achieved_angle_rad - angle_rad) <= 1e-9 * angle_rad;
    }
    return row;
  }
};

/// The profile of [[maneuver]] entry `entry` (a hold or a detumble: sim/profiles/hold.hpp,
/// detumble.hpp) on the mission's simulator, built once per entry. Its Fly takes the mission's
/// context from mission time start_s to end_s (a hold's piece between slews; a detumble from its
/// start, until its threshold or end_s at the latest) and leaves it there; the outcome's end_s
/// says where it stopped.
template <TankEquationOfState Gas>
std::unique_ptr<ActivityProfile<Gas>> MakeActivityProfile(Simulator<Gas>& simulator, const RestOptions& rest_options,
                                                          const SimulationParams& simulation, const Maneuver& maneuver,
                                                          int entry) {
  if (maneuver.kind == ManeuverKind::kHold) {
    auto hold = std::make_unique<HoldProfile<Gas>>(simulator, rest_options, maneuver, entry, simulation.correction_axis);
    if (simulation.hold_trace_day) {  // the day's events into /hold_trace/
      const double day_start_s = *simulation.hold_trace_day * 86400.0;
      hold->Trace(day_start_s, day_start_s + 86400.0);
    }
    return hold;
  }
  return std::make_unique<DetumbleProfile<Gas>>(simulator, maneuver, entry, simulation.correction_axis);
}

/// The timeline's ledger ([[maneuver]], issue 21): the events in time order across the entries
/// (slew k of an entry at start + k interval, a detumble at its start; ties in file order), each
/// slew the report's correction (SlewFlight) by its entry's profile at its own t_1, t_d (the
/// budget's: the first slew entry's the design's), angle and axis; between the events the rests
/// of today (sim/rests.hpp), or where a hold's window covers the gap, the hold (paused by the
/// slews and the detumble, which are events). One /corrections/ row per slew. Per entry, the
/// replay's gas, pulses and worst pointing error beside the closed form (result.timeline).
/// Returns the closed loop's braking replays' counters (part of the work).
template <TankEquationOfState Gas>
std::vector<IntegratorCounters> FlyTimeline(const Gas& gas, const SystemParams& params, const SimulationParams& simulation,
                                            const SizingResult& design, const ReplayOptions& options,
                                            double start_temperature_K, Plant<Gas>& plant, Simulator<Gas>& simulator,
                                            Rests<Gas>& rests, ReplayContext& context, const SlewFlight<Gas>& slew,
                                            MissionRecorder& recorder, MissionResult& result) {
  const std::vector<Maneuver>& timeline = params.timeline;
  const bool closed_loop = simulation.control == ControlMode::kClosedLoop;
  const bool couples_along_inertia = simulation.couple_axis == CoupleAxis::kInertia;
  std::vector<BudgetLine> own_budget;
  if (options.timeline_budget == nullptr) own_budget = SizeTimeline(params, simulation.inertia_tensor_kgm2).budget;
  const std::vector<BudgetLine>& budget = options.timeline_budget != nullptr ? *options.timeline_budget : own_budget;
  const Eigen::Vector3d mission_axis(simulation.correction_axis.data());
  const bool integrate_wall_rests = IntegratesWallRests(plant, options);
  const RestOptions rest_options{simulation.rest_attitude == RestAttitude::kFree, integrate_wall_rests};
  // The closed forms of the design the replay flies, for each /hold/ day's budget.
  const BudgetInputs budget_inputs = TimelineBudgetInputs(params, design, simulation.inertia_tensor_kgm2);

  // Each slew entry's profile at its own timing, angle and axis; a hold's or detumble's flight.
  struct EntryFlight {
    double firing_s = 0.0, coast_s = 0.0, interval_s = 0.0;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    std::unique_ptr<CorrectionProfile<Gas>> slew;
    ClosedLoopCorrection<Gas>* closed = nullptr;
    std::unique_ptr<ActivityProfile<Gas>> activity;
  };
  std::vector<EntryFlight> flights(timeline.size());
  bool first_slew = true;
  for (std::size_t e = 0; e < timeline.size(); ++e) {
    const Maneuver& m = timeline[e];
    EntryFlight& f = flights[e];
    result.timeline.push_back({m.kind, static_cast<int>(e), 0, budget[e].gas_kg});
    if (m.kind != ManeuverKind::kSlew) {
      f.activity = MakeActivityProfile(simulator, rest_options, simulation, m, static_cast<int>(e));
      continue;
    }
    f.firing_s = first_slew ? design.firing_time_s : budget[e].firing_time_s;
    f.coast_s = first_slew ? design.coast_time_s : budget[e].coast_time_s;
    first_slew = false;
    f.interval_s = m.interval_s.value_or((params.mission.duration_s - m.start_s) / m.count);
    f.axis = Eigen::Vector3d(m.axis.data());
    if (closed_loop) {
      auto shadow = MakePlant(gas, params, simulation, design, start_temperature_K, options.wall_method_of_lines);
      if (f.axis != mission_axis) shadow->attitude->SetCorrectionAxis(f.axis, couples_along_inertia);
      auto closed = std::make_unique<ClosedLoopCorrection<Gas>>(simulator, std::move(shadow), context, f.firing_s,
                                                                m.angle_rad, f.interval_s);
      f.closed = closed.get();
      f.slew = std::move(closed);
    } else {
      f.slew = std::make_unique<OpenLoopCorrection<Gas>>(simulator, rests, f.firing_s, f.coast_s,
                                                          ClosedFormWallCoasts(plant, options));
    }
  }

  // The events: every slew and every detumble start, in time order (ties in file order).
  struct Event {
    double start_s;
    int entry;
    int k;  // the slew's index in its entry, from 0
  };
  std::vector<Event> events;
  for (std::size_t e = 0; e < timeline.size(); ++e) {
    const Maneuver& m = timeline[e];
    if (m.kind == ManeuverKind::kSlew) {
      for (int k = 0; k < m.count; ++k) events.push_back({m.start_s + k * flights[e].interval_s, static_cast<int>(e), k});
    } else if (m.kind == ManeuverKind::kDetumble) {
      events.push_back({m.start_s, static_cast<int>(e), 0});
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.start_s < b.start_s; });

  const double mission_s = params.mission.duration_s;
  // What a hold holds (the profiles' calling contract): the attitude the last activity commanded.
  // One axis, the pointing error psi - psi_commanded (psi counts from the last slew's start, which
  // commanded its delta psi; a detumble commands where it ends); three axes,
  // context.hold_reference (the last slew's start attitude turned by its delta psi about its
  // axis, or the attitude where a detumble ended; the identity before any).
  auto* const single_axis = dynamic_cast<SingleAxisBlock*>(plant.attitude.get());
  auto* const rigid_body = dynamic_cast<RigidBodyBlock*>(plant.attitude.get());
  double commanded_psi_rad = 0.0;  // one axis: still to take off psi before the next hold piece
  const auto hold_where_it_is = [&] {
    if (single_axis != nullptr) commanded_psi_rad = context.x[static_cast<std::size_t>(single_axis->angle)];
    if (rigid_body != nullptr) context.hold_reference = rigid_body->Attitude(context, context.x.data());
  };
  const auto hold_after_slew = [&](const Eigen::Vector3d& slew_axis, double angle_rad) {
    commanded_psi_rad = angle_rad;
    if (rigid_body != nullptr) {
      context.hold_reference =
          QuaternionProduct(context.correction_start_attitude, QuaternionOfRotationVector(angle_rad * slew_axis));
    }
  };
  const auto hand_over_to_hold = [&] {
    if (single_axis != nullptr) context.x[static_cast<std::size_t>(single_axis->angle)] -= commanded_psi_rad;
    commanded_psi_rad = 0.0;
  };
  // An activity the tank could not finish (its jets no longer regulated, the tank exhausted) ends
  // the timeline there.
  std::optional<std::string> ran_out;
  double ran_out_s = 0.0;
  // The leak's ledger (sim/blocks/leak.hpp): each row (a slew's, a hold's day, a detumble's) has
  // the gas leaked since the previous row's end, so that the rows' sum is the leak by the last one's.
  const auto leaked_kg = [&] { return plant.leak ? context.x[static_cast<std::size_t>(plant.leak->leaked)] : 0.0; };
  double leaked_before_kg = 0.0;
  const auto tally = [&](int e, ActivityOutcome outcome) {
    if (plant.leak) {  // the gap before the activity into its first row
      double rows_kg = outcome.leaked_gas_kg;
      for (const HoldDayRow& day : outcome.days) rows_kg += day.leaked_gas_kg;
      const double gap_kg = leaked_kg() - leaked_before_kg - rows_kg;
      if (outcome.days.empty()) {
        outcome.leaked_gas_kg += gap_kg;
      } else {
        outcome.days.front().leaked_gas_kg += gap_kg;
      }
      leaked_before_kg = leaked_kg();
    }
    EntryLedger& line = result.timeline[static_cast<std::size_t>(e)];
    // Each day's closed form over the row's span (the budget's, additive in the window); the
    // detumble's is its line.
    Maneuver window = timeline[static_cast<std::size_t>(e)];
    for (HoldDayRow& day : outcome.days) {
      window.start_s = day.start_s;
      window.end_s = day.start_s + day.duration_s;
      day.closed_form_gas_kg = HoldGas(budget_inputs, window);
    }
    if (outcome.kind == ManeuverKind::kDetumble) outcome.closed_form_gas_kg = budget[static_cast<std::size_t>(e)].gas_kg;
    line.count = 1;
    line.replay_gas_kg += outcome.gas_kg;
    line.pulses += outcome.pulses;
    for (const double angle_rad : outcome.max_abs_angle_rad) {
      line.worst_pointing_error_rad = std::max(line.worst_pointing_error_rad, angle_rad);
    }
    for (const double angle_rad : outcome.max_abs_angle_acquired_rad) {
      line.worst_pointing_error_acquired_rad = std::max(line.worst_pointing_error_acquired_rad, angle_rad);
    }
    line.time_outside_deadband_s += outcome.time_outside_deadband_s;
    recorder.OnActivity(outcome);
    if (!outcome.completed && !ran_out) {
      if (result.first_failed_entry < 0) result.first_failed_entry = e;
      ran_out = fmt::format("[[maneuver]] entry {} ({}) not finished at day {:.3f}: its jets no longer regulated "
                            "(the tank at its residual)", e, ManeuverKindName(outcome.kind), outcome.end_s / 86400.0);
      ran_out_s = outcome.end_s;
    }
  };
  // The gap [from_s, to_s] of mission time between activities: a hold where a hold's window covers
  // it (the first in file order), a rest elsewhere; the rests in the local time of the correction
  // the context is in (from context.correction_start_s).
  const auto fly_gap = [&](double from_s, double to_s) {
    std::vector<double> cuts{from_s, to_s};
    for (const Maneuver& m : timeline) {
      if (m.kind != ManeuverKind::kHold) continue;
      for (const double t : {m.start_s, m.end_s}) {
        if (t > from_s && t < to_s) cuts.push_back(t);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double a = cuts[i], b = cuts[i + 1];
      if (!(b > a)) continue;
      int hold = -1;
      for (std::size_t e = 0; e < timeline.size() && hold < 0; ++e) {
        const Maneuver& m = timeline[e];
        if (m.kind == ManeuverKind::kHold && m.start_s <= a && m.end_s >= b) hold = static_cast<int>(e);
      }
      if (ran_out) return;
      if (hold >= 0) {
        hand_over_to_hold();
        tally(hold, flights[static_cast<std::size_t>(hold)].activity->Fly(simulator, rests, context, a, b));
      } else {
        rests.Fly(context, a - context.correction_start_s, b - context.correction_start_s);
      }
    }
  };
  // A gap that no correction's rest started: the rests' local time from its start, the wall's film
  // at its start (before the first event, after a detumble, after the last event).
  const auto fly_gap_from = [&](double from_s, double to_s) {
    context.correction_start_s = from_s;
    if (plant.wall) context.film = plant.wall->Film(plant.tank, context.x.data());
    fly_gap(from_s, to_s);
  };
  const auto covered_by_hold = [&](double from_s, double to_s) {
    return std::any_of(timeline.begin(), timeline.end(), [&](const Maneuver& m) {
      return m.kind == ManeuverKind::kHold && m.start_s < to_s && m.end_s > from_s;
    });
  };

  bool all_supported = true;
  std::vector<TimedGas> spent;  // the closed forms flown, at the latest time each is spent (with a leak)
  double at_s = 0.0;  // the mission time the context has reached
  Eigen::Vector3d axis = mission_axis;
  int n = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& event = events[i];
    const Maneuver& m = timeline[static_cast<std::size_t>(event.entry)];
    EntryFlight& f = flights[static_cast<std::size_t>(event.entry)];
    EntryLedger& line = result.timeline[static_cast<std::size_t>(event.entry)];
    if (event.start_s > at_s) {  // before the first event, after a detumble
      fly_gap_from(at_s, event.start_s);
      if (ran_out) break;
    }
    const bool last = i + 1 == events.size();
    const double next_s = last ? mission_s : events[i + 1].start_s;
    if (m.kind == ManeuverKind::kDetumble) {
      context.correction_start_s = event.start_s;
      // The wall's film at the detumble's start (a detumble at t = 0 follows no gap that set it).
      if (plant.wall) context.film = plant.wall->Film(plant.tank, context.x.data());
      const ActivityOutcome outcome = f.activity->Fly(simulator, rests, context, event.start_s, next_s);
      // By its end (the budget's: start + DetumbleDuration, models/budget.hpp TimelineLeakGas).
      spent.push_back({event.start_s + DetumbleDuration(budget_inputs, m), budget[static_cast<std::size_t>(event.entry)].gas_kg});
      tally(event.entry, outcome);
      if (ran_out) break;
      hold_where_it_is();
      at_s = outcome.end_s;
      continue;
    }
    ++n;
    if (f.axis != axis) {  // the plant turns about this slew's axis from here
      axis = f.axis;
      plant.attitude->SetCorrectionAxis(axis, couples_along_inertia);
    }
    CorrectionOutcome flown;
    const double leaked_at_start_kg = leaked_kg();
    CorrectionRecord row = slew.Fly(context, *f.slew, n, event.start_s, next_s, f.firing_s, f.coast_s, m.angle_rad,
                                    leaked_before_kg, flown);
    const double leaked_in_slew_kg = leaked_kg() - leaked_at_start_kg;  // the leak's, not the jets' (0 without)
    // The slew's gas by its end, its last closing ramp's included (t_f + a_c t_c, the budget's).
    spent.push_back({event.start_s + budget[static_cast<std::size_t>(event.entry)].correction_time_s +
                         ClosingDuration(plant.valve.timing, f.firing_s),
                     budget[static_cast<std::size_t>(event.entry)].gas_per_slew_kg});
    row.entry = event.entry;
    row.closed_form_gas_kg = budget[static_cast<std::size_t>(event.entry)].gas_per_slew_kg;
    recorder.OnCorrection(row);
    result.corrections_simulated = n;
    if (all_supported && !row.supported && result.first_failed_entry < 0) result.first_failed_entry = event.entry;
    if (all_supported && !row.supported) {
      result.first_unsupported =
          UnsupportedOf(params, simulation, design, slew.closed_loop, row, flown, m.angle_rad, f.firing_s, f.coast_s, f.axis);
    }
    all_supported = all_supported && row.supported;
    if (all_supported) result.corrections_supported = n;
    const double error_rad = std::abs(row.achieved_angle_rad - m.angle_rad);
    result.max_correction_error_deg = std::max(result.max_correction_error_deg, error_rad * kCorrectionErrorDegreesPerRadian);
    if (all_supported) {
      result.max_supported_correction_error_deg =
          std::max(result.max_supported_correction_error_deg, error_rad * kCorrectionErrorDegreesPerRadian);
    }
    result.final_angle_deg = row.achieved_angle_rad * kCorrectionErrorDegreesPerRadian;
    result.max_cross_axis_error_deg =
        std::max(result.max_cross_axis_error_deg, row.cross_axis_error_rad * kCorrectionErrorDegreesPerRadian);
    if (simulation.satellite_mass_kg) {
      result.max_delta_v_m_per_s = std::max(result.max_delta_v_m_per_s.value_or(0.0), row.delta_v_m_per_s);
    }
    if (n <= result.end_of_life_correction) result.end_of_life = row.end;  // the last slew flown, if fewer
    ++line.count;
    line.replay_gas_kg += row.gas_used_kg - leaked_in_slew_kg;  // the jets' gas, as a hold's and a detumble's
    line.pulses += 2;  // the two jets
    line.worst_pointing_error_rad = std::max(line.worst_pointing_error_rad, error_rad);
    hold_after_slew(f.axis, m.angle_rad);
    // The rest to the next event: to this entry's next slew exactly one interval on (the report's
    // schedule), else to the next event's start; after the last, only a hold's window, or with a
    // leak the rest to the mission's end (the leak takes gas to the end).
    at_s = event.start_s + flown.end_s;
    const double rest_end_s = !last && events[i + 1].entry == event.entry
                                  ? f.interval_s
                                  : next_s - event.start_s;
    if (!covered_by_hold(at_s, event.start_s + rest_end_s)) {
      if (!last || (plant.leak && rest_end_s > flown.end_s)) rests.Fly(context, flown.end_s, rest_end_s);
    } else {
      fly_gap(at_s, event.start_s + rest_end_s);
      if (ran_out) break;
    }
    at_s = next_s;  // the gap to the next event flown
  }
  // A hold after the last event (a detumble), or with a leak the rest to the mission's end.
  if (!ran_out && at_s < mission_s && (covered_by_hold(at_s, mission_s) || plant.leak)) {
    fly_gap_from(at_s, mission_s);
  }
  if (plant.leak) result.leaked_gas_kg = leaked_kg();  // by the timeline's end (where it stopped)
  // A timeline the tank ended before slew N_c: its end of life is the last slew flown.
  result.end_of_life_correction = std::min(result.end_of_life_correction, n);
  // The end: the tank against the gas loaded less the closed forms of what was flown.
  MissionResult::TimelineEnd end;
  end.time_s = ran_out ? ran_out_s : mission_s;
  double closed_spent_kg = 0.0;
  for (std::size_t e = 0; e < timeline.size(); ++e) {
    const Maneuver& m = timeline[e];
    const EntryLedger& line = result.timeline[e];
    if (m.kind == ManeuverKind::kSlew) closed_spent_kg += line.count * budget[e].gas_per_slew_kg;
    if (m.kind == ManeuverKind::kDetumble && line.count > 0) closed_spent_kg += budget[e].gas_kg;
    if (m.kind == ManeuverKind::kHold && m.start_s < end.time_s) {
      Maneuver flown = m;
      flown.end_s = std::min(m.end_s, end.time_s);
      closed_spent_kg += flown.end_s == m.end_s ? budget[e].gas_kg : HoldGas(budget_inputs, flown);
    }
  }
  end.closed_form_gas_mass_kg = result.initial.gas_mass_kg - closed_spent_kg;
  if (plant.leak) {
    // With the leak, the budget's bound (models/budget.hpp TimelineLeakGas): the load decays as
    // m_0 exp(-mdot_0 t / m_0) at T_i, each closed form flown spent at the latest time it can be
    // (a slew's at its end, a hold's at its window's end or the timeline's, a detumble's at its end).
    for (std::size_t e = 0; e < timeline.size(); ++e) {
      const Maneuver& m = timeline[e];
      if (m.kind != ManeuverKind::kHold || !(m.start_s < end.time_s)) continue;
      Maneuver flown = m;
      flown.end_s = std::min(m.end_s, end.time_s);
      spent.push_back({flown.end_s, flown.end_s == m.end_s ? budget[e].gas_kg : HoldGas(budget_inputs, flown)});
    }
    for (TimedGas& g : spent) g.time_s = std::min(g.time_s, end.time_s);
    end.closed_form_gas_mass_kg = GasLeftWithLeak(result.initial.gas_mass_kg, plant.leak->reference_mass_flow_kg_per_s,
                                                  end.time_s, spent);
  }
  result.timeline_end = end;
  if (ran_out) {
    result.termination = Termination::kDesignFailed;
    result.termination_message = fmt::format("{}, after {} slews", *ran_out, n);
  } else {
    result.termination = Termination::kScheduleCompleted;
    result.termination_message = fmt::format("schedule completed: {} corrections replayed", n);
  }
  std::vector<IntegratorCounters> shadows;
  for (const EntryFlight& f : flights) {
    if (f.closed != nullptr) shadows.push_back(f.closed->counters());
  }
  return shadows;
}

/// The mission, correction after correction: the profile, the row, the rest; then the result.
template <TankEquationOfState Gas>
MissionResult Fly(const Gas& gas, const SystemParams& params, const SimulationParams& simulation,
                  const SizingResult& design, MissionRecorder& recorder, const ReplayOptions& options) {
  const double start_temperature_K = options.initial_temperature_K.value_or(params.satellite.temperature_K);
  std::unique_ptr<Plant<Gas>> plant = MakePlant(gas, params, simulation, design, start_temperature_K, options.wall_method_of_lines);
  const TankBlock<Gas>& tank = plant->tank;
  const bool closed_loop = simulation.control == ControlMode::kClosedLoop;
  const double interval_s = CorrectionInterval(params, simulation);

  ReplayContext context;
  context.x.assign(static_cast<std::size_t>(plant->layout.size()), 0.0);
  const auto at = [](int index) { return static_cast<std::size_t>(index); };
  context.x[at(tank.mass)] = tank.initial_gas_mass_kg;
  context.x[at(tank.temperature)] = start_temperature_K;
  // The wall starts at the gas's start temperature (both loaded together); the ledger at 0.
  if (plant->wall) {
    plant->wall->Start(context.x.data(), start_temperature_K);
  }
  // The start outside the equation of state's validity (the tank, or with the isenthalpic
  // regulator its gas throttled to p_0b) is no solution of the model for these variables (exit 3,
  // one classification for every command: issue 20 item 11), found before any phase.
  std::optional<std::string> start_problem = tank.Problem(context.x.data());
  if (!start_problem && plant->nozzle.isenthalpic && plant->nozzle.law.choked_at_gas_temperature) {
    start_problem = OutletStateProblem(tank.gas, context.x[at(tank.mass)], start_temperature_K, tank.volume_m3,
                                       plant->feed.feed.regulated_pressure_Pa);
  }
  if (start_problem) throw NoSolutionError(EquationName(tank.gas), "at t = 0, " + *start_problem);
  MissionResult result;
  result.initial = plant->Tank(context.x.data());

  SimulatorOptions simulator_options;
  simulator_options.integrator.relative_tolerance = simulation.relative_tolerance;
  simulator_options.integrator.method = options.method.value_or(simulation.integrator);
  simulator_options.integrator.one_step_phases = !options.every_step_by_arkode;
  simulator_options.integrator.upper_bandwidth = plant->upper_bandwidth;  // the conducting wall's band (MakePlant)
  simulator_options.integrator.lower_bandwidth = plant->lower_bandwidth;
  simulator_options.full_output = simulation.output == OutputLevel::kFull;
  simulator_options.closed_loop = closed_loop;
  simulator_options.open_ended_max_step_s = design.firing_time_s + design.coast_time_s;
  simulator_options.design_mass_flow_kg_per_s = design.mass_flow_kg_per_s;
  simulator_options.hold_convection_side = !options.evaluate_convection_as_is;
  simulator_options.watch_only_what_can_cross = !options.watch_every_witness;
  simulator_options.closed_form_ramps = !options.dormand_prince_ramps;
  simulator_options.closed_form_leak_coasts = !options.integrate_leak_coasts;
  Simulator<Gas> simulator(*plant, simulator_options, recorder);
  const bool integrate_wall_rests = IntegratesWallRests(*plant, options);
  Rests<Gas> rests(simulator, {simulation.rest_attitude == RestAttitude::kFree, integrate_wall_rests});
  std::unique_ptr<CorrectionProfile<Gas>> profile;
  ClosedLoopCorrection<Gas>* closed = nullptr;
  if (!params.timeline.empty()) {
    // A timeline: a profile per slew entry (FlyTimeline).
  } else if (closed_loop) {
    // The braking is predicted by a shadow of the replay that runs second jets only (its own
    // plant, nothing recorded).
    auto shadow = MakePlant(gas, params, simulation, design, start_temperature_K, options.wall_method_of_lines);
    auto closed_profile = std::make_unique<ClosedLoopCorrection<Gas>>(
        simulator, std::move(shadow), context, design.firing_time_s, params.mission.correction_angle_rad, interval_s);
    closed = closed_profile.get();
    profile = std::move(closed_profile);
  } else {
    profile = std::make_unique<OpenLoopCorrection<Gas>>(simulator, rests, design.firing_time_s, design.coast_time_s,
                                                        ClosedFormWallCoasts(*plant, options));
  }
  simulator.Reinit(context, 0.0);

  const int scheduled = ScheduledCorrections(params, simulation);
  const int design_corrections = params.mission.corrections;  // N_c
  const bool until_depleted = simulation.continue_until_depleted;
  const int cap = std::max(scheduled, 100 * design_corrections);  // keeps "until depleted" finite
  const double firing_s = design.firing_time_s;
  const double coast_s = design.coast_time_s;
  const double target_deg = params.mission.correction_angle_rad * kCorrectionErrorDegreesPerRadian;

  result.correction_interval_s = interval_s;
  result.end_of_life_correction = std::min(design_corrections, scheduled);
  bool all_supported = true;
  // The leak's ledger (sim/blocks/leak.hpp): the gas leaked by the last correction's end, and by
  // the end of the first correction not supported (the termination says whether the leak is why).
  const auto leaked_kg = [&] { return plant->leak ? context.x[at(plant->leak->leaked)] : 0.0; };
  double leaked_before_kg = 0.0;
  std::optional<std::pair<int, double>> first_failure_leak;  // (n, leaked by its end)
  const SlewFlight<Gas> slew{*plant, simulation, closed_loop, simulator, rests};
  std::vector<IntegratorCounters> shadows;  // the closed loop's braking replays: part of the work
  if (!params.timeline.empty()) {
    shadows = FlyTimeline(gas, params, simulation, design, options, start_temperature_K, *plant, simulator, rests,
                          context, slew, recorder, result);
  } else {
    for (int n = 1;; ++n) {
      CorrectionOutcome flown;
      const CorrectionRecord row = slew.Fly(context, *profile, n, (n - 1) * interval_s, n * interval_s, firing_s,
                                            coast_s, params.mission.correction_angle_rad, leaked_before_kg, flown);
      recorder.OnCorrection(row);

      result.corrections_simulated = n;
      if (all_supported && !row.supported && plant->leak) first_failure_leak = {n, leaked_kg()};
      if (all_supported && !row.supported) {
        result.first_unsupported = UnsupportedOf(params, simulation, design, closed_loop, row, flown,
                                                 params.mission.correction_angle_rad, firing_s, coast_s,
                                                 Eigen::Vector3d(simulation.correction_axis.data()));
      }
      all_supported = all_supported && row.supported;
      if (all_supported) result.corrections_supported = n;
      const double achieved_deg = row.achieved_angle_rad * kCorrectionErrorDegreesPerRadian;
      const double error_deg = std::abs(achieved_deg - target_deg);
      result.max_correction_error_deg = std::max(result.max_correction_error_deg, error_deg);
      if (all_supported) {
        result.max_supported_correction_error_deg = std::max(result.max_supported_correction_error_deg, error_deg);
      }
      result.final_angle_deg = achieved_deg;
      result.max_cross_axis_error_deg =
          std::max(result.max_cross_axis_error_deg, row.cross_axis_error_rad * kCorrectionErrorDegreesPerRadian);
      if (simulation.satellite_mass_kg) {
        result.max_delta_v_m_per_s = std::max(result.max_delta_v_m_per_s.value_or(0.0), row.delta_v_m_per_s);
      }
      if (n == result.end_of_life_correction) {
        result.end_of_life = row.end;
        result.leaked_gas_kg = leaked_kg();
      }

      // Past the schedule only while "until depleted" and the corrections still hold.
      if (n >= scheduled && !(until_depleted && row.supported && n < cap)) {
        result.termination = Terminate(n, scheduled, cap, until_depleted, row.supported, closed_loop, design_corrections,
                                       result.termination_message);
        // The leak is why a correction of the mission failed when it had taken more gas by then than
        // the sizing set aside for it over the whole mission (SizingResult::leaked_gas_kg).
        if (first_failure_leak && first_failure_leak->first <= design_corrections &&
            first_failure_leak->second > design.leaked_gas_kg) {
          result.termination_message += fmt::format(
              "; the leak is why: by the end of correction {}, the first not {}, it had taken {:.6g} kg, more than "
              "the {:.6g} kg the sizing budgets for it over the whole mission (tank.leak_rate_scc_per_s, "
              "as_built.leak_rate_scale)",
              first_failure_leak->first, closed_loop ? "stopped on its angle" : "regulated through both jets",
              first_failure_leak->second, design.leaked_gas_kg);
        }
        break;
      }
      rests.Fly(context, flown.end_s, interval_s);
    }
  }
  if (closed != nullptr) shadows.push_back(closed->counters());
  result.end_state = plant->Tank(context.x.data());
  result.counters = simulator.counters();
  for (const IntegratorCounters& shadow : shadows) {
    result.counters.steps += shadow.steps;
    result.counters.rhs_evaluations += shadow.rhs_evaluations;
    result.counters.root_evaluations += shadow.root_evaluations;
    result.counters.reinitialisations += shadow.reinitialisations;
    result.counters.one_step_phases += shadow.one_step_phases;
  }
  const SimulatorLedger& ledger = simulator.ledger();
  result.events = ledger.events;
  result.regulator_dropout_time_s = ledger.regulator_dropout_time_s;
  result.tank_exhausted_time_s = ledger.tank_exhausted_time_s;
  if (ledger.lowest_temperature_exhaustion) result.termination_message += "; " + *ledger.lowest_temperature_exhaustion;
  result.wall.convection_switches = ledger.convection_switches;
  result.wall.convection_freezes = ledger.convection_freezes;
  result.wall.stiff_phases = ledger.stiff_phases;
  result.wall.rest_pieces = ledger.rest_pieces;
  if (const auto& wall = plant->wall) {
    result.wall.wall_heat_capacity_J_per_K = wall->heat_capacity_J_per_K;
    result.wall.heat_from_structure_J = context.x[at(wall->structure_heat)];
    result.wall.enthalpy_out_J = context.x[at(wall->enthalpy_out)];
    result.wall.heat_to_gas_J = context.x[at(wall->heat_to_gas)];
    result.wall.final_state = plant->Tank(context.x.data());
  }
  return result;
}

}  // namespace

template <TankEquationOfState Gas>
std::unique_ptr<Plant<Gas>> MakeReplayPlant(const Gas& gas, const SystemParams& params,
                                            const SimulationParams& simulation, const SizingResult& design,
                                            double start_temperature_K) {
  return MakePlant(gas, params, simulation, design, start_temperature_K);
}
template std::unique_ptr<Plant<IdealGas>> MakeReplayPlant(const IdealGas&, const SystemParams&, const SimulationParams&,
                                                          const SizingResult&, double);
template std::unique_ptr<Plant<ReferenceGas>> MakeReplayPlant(const ReferenceGas&, const SystemParams&,
                                                              const SimulationParams&, const SizingResult&, double);

double CorrectionInterval(const SystemParams& params, const SimulationParams& simulation) {
  if (simulation.correction_interval_s) return *simulation.correction_interval_s;
  return params.mission.duration_s / params.mission.corrections;
}

int ScheduledCorrections(const SystemParams& params, const SimulationParams& simulation) {
  return simulation.corrections.value_or(params.mission.corrections);
}

MissionResult ReplayMission(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design,
                            MissionRecorder& recorder, const ReplayOptions& options) {
  // A timeline's slews fit their entries' intervals (the loader's RequireTimelineFits).
  CheckDesign(params, simulation, design,
              params.timeline.empty() ? CorrectionInterval(params, simulation) : std::numeric_limits<double>::infinity());
  if (params.tank.heat_transfer == TankHeatTransfer::kWall && !GasFromName(params.gas.name)) {
    throw NoSolutionError("tank.heat_transfer", fmt::format("the wall's inner convection needs the gas's transport "
                                                            "properties (nitrogen, helium or argon); the gas is '{}'",
                                                            params.gas.name));
  }
  // The tank's equation of state: the report's perfect gas, or the reference equation of the gas
  // (gas.model = "reference"; ReplayOptions::reference_fluid overrides which).
  if (options.reference_fluid != nullptr || params.gas.model == GasModel::kReference) {
    const Fluid* fluid = options.reference_fluid;
    if (fluid == nullptr) {
      const std::optional<coldgas::Gas> known = GasFromName(params.gas.name);
      if (!known) {
        throw NoSolutionError("gas.model", fmt::format("no reference equation of state for the gas '{}' (nitrogen, "
                                                       "helium or argon)",
                                                       params.gas.name));
      }
      fluid = &FluidOf(*known);
    }
    ReferenceGas gas{fluid};
    if (params.gas.reference_evaluation == ReferenceEvaluation::kTabulated) {
      // A box without states (a tank colder than 1.1 T_c) is left to the direct equation, whose
      // checks at t = 0 say why the state has no solution (exit 3), as without the table.
      const ReferenceTableRange range = ReplayTableRange(gas, params, design, options);
      if (TableHasStates(*fluid, range)) gas.table = std::make_shared<const ReferenceTable>(BuildReferenceTable(*fluid, range));
    }
    return Fly(gas, params, simulation, design, recorder, options);
  }
  const IdealGas gas{params.gas.gas_constant_J_per_kgK, params.gas.heat_capacity_ratio};
  return Fly(gas, params, simulation, design, recorder, options);
}

}  // namespace coldgas::sim
