// The mission replay: a hybrid system (continuous tank + attitude, discrete phase + feed) driven
// through the integrator (CVODE or ARKODE), one correction at a time in its own local time.
#include "sim/mission.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/gas.hpp"
#include "models/nozzle.hpp"

namespace coldgas::sim {

namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr int kWitnessCount = 2;
/// With output = "full", the fewest samples (integrator steps) a phase is resolved with: a
/// one-step method would otherwise cross a jet in one step, and its series would be two points.
constexpr double kFullOutputStepsPerPhase = 8.0;
/// A relaxing rest is integrated for at most this many re-warming time constants (see Rest()).
constexpr double kRelaxedTimeConstants = 40.0;

/// The constant plant the replay integrates: everything derived once from the scenario and the
/// sizing, never changed during the replay.
struct Plant {
  // Gas and tank
  double gas_constant_J_per_kgK = 0.0;  // R
  double k = 0.0;
  double tank_volume_m3 = 0.0;          // V, eq. 4.53
  double initial_temperature_K = 0.0;   // T_i
  double initial_gas_mass_kg = 0.0;     // m_i
  double exhausted_mass_kg = 0.0;       // the mass floor
  // Feed: regulator and line
  double regulated_pressure_Pa = 0.0;   // p_0b
  double final_pressure_Pa = 0.0;       // p_f: the tank pressure below which the regulator drops out
  double feed_line_ratio = 0.0;         // p_f / p_0b (eq. 4.9)
  // Nozzles: N_b/2 flow in each jet
  double nozzles_per_jet = 0.0;
  double design_thrust_N = 0.0;         // F_e at p_0b
  double design_mass_flow_kg_per_s = 0.0;
  bool stagnation_mass_flow = false;
  double choked_flow_coefficient = 0.0; // mdot = C p_0 / sqrt(T_0), eq. 4.45
  double thrust_per_pressure_m2 = 0.0;  // F = a p_0 - b (eq. 4.2 is affine in p_0b)
  double thrust_offset_N = 0.0;         // b = p_a A_g J_1 J_2^(k/(k-1)-1/2)/M_s, 0 with p_a = 0
  double cutoff_pressure_Pa = 0.0;      // p_0 where F = 0: below it the jet makes no thrust
  // Attitude
  double arm_m = 0.0;                   // R_a
  double inertia_kgm2 = 0.0;            // I_s or I_t
  double disturbance_torque_Nm = 0.0;
  // Re-warming
  bool relaxation = false;
  double rewarming_time_constant_s = 0.0;

  double Pressure(const double* y) const {
    return y[StateIndex::kGasMass] * gas_constant_J_per_kgK * y[StateIndex::kGasTemperature] / tank_volume_m3;
  }
};

/// Thrust and mass flow of one nozzle.
struct NozzleFlow {
  double thrust_N = 0.0;
  double mass_flow_kg_per_s = 0.0;
};

NozzleFlow JetFlow(const Plant& plant, Feed feed, const double* y) {
  const double temperature_K = y[StateIndex::kGasTemperature];
  switch (feed) {
    case Feed::kExhausted:
      return {};
    case Feed::kRegulated: {
      // The regulator holds p_0b: constant thrust (app. A); mdot either the sized constant
      // (the report's assumption) or choked from p_0b at the tank temperature.
      const double mass_flow = plant.stagnation_mass_flow
                                   ? plant.choked_flow_coefficient * plant.regulated_pressure_Pa / std::sqrt(temperature_K)
                                   : plant.design_mass_flow_kg_per_s;
      return {plant.design_thrust_N, mass_flow};
    }
    case Feed::kUnregulated: {
      // Straight from the tank through the Fanno line: p_0 = p_tank / (p_f/p_0b).
      const double stagnation_pressure_Pa = plant.Pressure(y) / plant.feed_line_ratio;
      const double thrust = plant.thrust_per_pressure_m2 * stagnation_pressure_Pa - plant.thrust_offset_N;
      // In "design" mode the sized mdot is scaled by p_0/p_0b (choked flow is linear in p_0 at
      // the temperature the sizing assumed); in "stagnation" mode it is choked at T_tank.
      const double mass_flow =
          plant.stagnation_mass_flow
              ? plant.choked_flow_coefficient * stagnation_pressure_Pa / std::sqrt(temperature_K)
              : plant.design_mass_flow_kg_per_s * stagnation_pressure_Pa / plant.regulated_pressure_Pa;
      return {thrust, mass_flow};
    }
  }
  return {};
}

enum class Witness { kNone, kRegulatorDropout, kMassFloor, kThrustCutoff };

/// The right-hand side and the event witnesses of the current mode.
class MissionSystem final : public OdeSystem {
 public:
  explicit MissionSystem(const Plant& plant) : plant_(plant) {}

  void SetMode(const Mode& mode) {
    mode_ = mode;
    witnesses_ = {Witness::kNone, Witness::kNone};
    if (mode.phase != Phase::kFirstJet && mode.phase != Phase::kSecondJet) return;
    if (mode.feed == Feed::kRegulated) witnesses_ = {Witness::kRegulatorDropout, Witness::kMassFloor};
    if (mode.feed == Feed::kUnregulated) {
      witnesses_ = {Witness::kMassFloor, plant_.cutoff_pressure_Pa > 0.0 ? Witness::kThrustCutoff : Witness::kNone};
    }
  }
  void DisableWitnesses() { witnesses_ = {Witness::kNone, Witness::kNone}; }
  const Mode& mode() const { return mode_; }
  Witness witness(int index) const { return witnesses_[static_cast<std::size_t>(index)]; }

  int Derivatives(double, const double* y, double* ydot) override {
    const double mass_kg = y[StateIndex::kGasMass];
    const double temperature_K = y[StateIndex::kGasTemperature];
    ydot[StateIndex::kGasMass] = 0.0;
    ydot[StateIndex::kGasTemperature] = 0.0;
    ydot[StateIndex::kAngle] = y[StateIndex::kRate];
    ydot[StateIndex::kRate] = plant_.disturbance_torque_Nm / plant_.inertia_kgm2;
    switch (mode_.phase) {
      case Phase::kFirstJet:
      case Phase::kSecondJet: {
        if (!(mass_kg > 0.0) || !(temperature_K > 0.0)) return 1;  // a trial step too far: retry smaller
        const NozzleFlow flow = JetFlow(plant_, mode_.feed, y);
        const double sign = mode_.phase == Phase::kFirstJet ? 1.0 : -1.0;
        // Isentropic expansion at fixed volume (fig. 2.5, 1-2 and 3-4): T ~ m^(k-1).
        const double mass_rate = -plant_.nozzles_per_jet * flow.mass_flow_kg_per_s;
        ydot[StateIndex::kGasMass] = mass_rate;
        ydot[StateIndex::kGasTemperature] = (plant_.k - 1.0) * temperature_K * mass_rate / mass_kg;
        // The couple: torque (N_b/2) F R_a, eq. 2.1-2.5.
        const double torque = sign * plant_.nozzles_per_jet * flow.thrust_N * plant_.arm_m + plant_.disturbance_torque_Nm;
        ydot[StateIndex::kRate] = torque / plant_.inertia_kgm2;
        return 0;
      }
      case Phase::kCoast:
        return 0;
      case Phase::kRest:
        // Between corrections the attitude is held (the next correction starts at rest) and the
        // tank re-warms at constant volume towards T_i (Newton's law, time constant tau).
        ydot[StateIndex::kAngle] = 0.0;
        ydot[StateIndex::kRate] = 0.0;
        if (plant_.relaxation) {
          ydot[StateIndex::kGasTemperature] = (plant_.initial_temperature_K - temperature_K) / plant_.rewarming_time_constant_s;
        }
        return 0;
    }
    return -1;
  }

  int Witnesses(double, const double* y, double* g) override {
    for (int i = 0; i < kWitnessCount; ++i) g[i] = Value(witnesses_[static_cast<std::size_t>(i)], y);
    return 0;
  }

 private:
  double Value(Witness witness, const double* y) const {
    switch (witness) {
      case Witness::kNone:
        return 1.0;
      case Witness::kRegulatorDropout:  // p - p_f, scaled
        return plant_.Pressure(y) / plant_.final_pressure_Pa - 1.0;
      case Witness::kMassFloor:  // m - m_floor, scaled
        return (y[StateIndex::kGasMass] - plant_.exhausted_mass_kg) / plant_.initial_gas_mass_kg;
      case Witness::kThrustCutoff:  // p_0 - p_0(F = 0), scaled
        return (plant_.Pressure(y) / plant_.feed_line_ratio - plant_.cutoff_pressure_Pa) / plant_.regulated_pressure_Pa;
    }
    return 1.0;
  }

  const Plant& plant_;
  Mode mode_;
  std::array<Witness, kWitnessCount> witnesses_{Witness::kNone, Witness::kNone};
};

Plant MakePlant(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design) {
    Plant plant;
  plant.gas_constant_J_per_kgK = params.gas.gas_constant_J_per_kgK;
  plant.k = params.gas.heat_capacity_ratio;
  plant.tank_volume_m3 = design.tank_volume_m3;
  plant.initial_temperature_K = params.satellite.temperature_K;
  plant.initial_gas_mass_kg = design.initial_gas_mass_kg;
  plant.exhausted_mass_kg = kExhaustedMassFraction * design.initial_gas_mass_kg;
  plant.regulated_pressure_Pa = design.stagnation_pressure_Pa;
  plant.final_pressure_Pa = design.final_pressure_Pa;
  plant.feed_line_ratio = design.feed_line_stagnation_ratio;
  plant.nozzles_per_jet = 0.5 * params.thrusters.count;
  plant.design_thrust_N = design.thrust_N;
  plant.design_mass_flow_kg_per_s = design.mass_flow_kg_per_s;
  plant.stagnation_mass_flow = simulation.mass_flow == MassFlowModel::kStagnation;
  // eq. 4.45 is linear in p_0 and goes as 1/sqrt(T_0): one evaluation gives the coefficient.
  plant.choked_flow_coefficient =
      ChokedMassFlow(design.throat_area_m2, design.stagnation_pressure_Pa, plant.initial_temperature_K, plant.k,
                     plant.gas_constant_J_per_kgK) *
      std::sqrt(plant.initial_temperature_K) / design.stagnation_pressure_Pa;
  // eq. 4.2 is affine in p_0b: F = a p_0 - b; two evaluations give a and b.
  const auto thrust_at = [&](double stagnation_pressure_Pa) {
    return NozzleThrust(design.throat_area_m2, design.exit_mach, stagnation_pressure_Pa,
                        params.satellite.ambient_pressure_Pa, design.thrust_coefficient_factor, plant.k);
  };
  plant.thrust_offset_N = -thrust_at(0.0);
  plant.thrust_per_pressure_m2 = (thrust_at(design.stagnation_pressure_Pa) + plant.thrust_offset_N) / design.stagnation_pressure_Pa;
  plant.cutoff_pressure_Pa = plant.thrust_offset_N > 0.0 ? plant.thrust_offset_N / plant.thrust_per_pressure_m2 : 0.0;
  plant.arm_m = params.satellite.thruster_arm_m;
  plant.inertia_kgm2 = simulation.inertia == InertiaModel::kWithNozzles ? design.total_inertia_kgm2 : params.satellite.inertia_kgm2;
  plant.disturbance_torque_Nm = simulation.disturbance_torque_Nm;
  plant.relaxation = simulation.rewarming == RewarmingModel::kRelaxation;
  plant.rewarming_time_constant_s = simulation.rewarming_time_constant_s;
  return plant;
}

/// Stops with the offending numbers when the sizing handed over something no replay can use.
void CheckDesign(const SystemParams& params, const SizingResult& design, double interval_s) {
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
}

/// Drives the integrator through the phases of the corrections and fills the ledger.
class Replay {
 public:
  Replay(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design, MissionRecorder& recorder, const ReplayOptions& options)
      : params_(params),
        simulation_(simulation),
        design_(design),
        recorder_(recorder),
        plant_(MakePlant(params, simulation, design)),
        system_(plant_),
        integrator_(system_, MakeIntegratorOptions(params, simulation, design, options)),
        full_output_(simulation.output == OutputLevel::kFull),
        interval_s_(CorrectionInterval(params, simulation)) {
    const int directions[kWitnessCount] = {-1, -1};  // every witness is falling
    integrator_.Reinit(0.0, StateVector{plant_.initial_gas_mass_kg, plant_.initial_temperature_K, 0.0, 0.0});
    integrator_.SetRoots(kWitnessCount, directions);
  }

  MissionResult Run();

 private:
  static IntegratorOptions MakeIntegratorOptions(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design,
                                                 const ReplayOptions& options) {
    // Absolute tolerance: each state's natural scale times the scenario's factor.
    const double angle_scale_rad = params.mission.correction_angle_rad;
    const double rate_scale_rad_per_s = angle_scale_rad / (design.firing_time_s + design.coast_time_s);  // peak rate
    const double factor = simulation.absolute_tolerance_scale;
    IntegratorOptions integrator;
    integrator.relative_tolerance = simulation.relative_tolerance;
    integrator.absolute_tolerance[StateIndex::kGasMass] = factor * design.initial_gas_mass_kg;
    integrator.absolute_tolerance[StateIndex::kGasTemperature] = factor * params.satellite.temperature_K;
    integrator.absolute_tolerance[StateIndex::kAngle] = factor * angle_scale_rad;
    integrator.absolute_tolerance[StateIndex::kRate] = factor * rate_scale_rad_per_s;
    integrator.method = options.method.value_or(simulation.integrator);
    return integrator;
  }

  Feed FeedAt(const StateVector& y) const {
    const double pressure_Pa = plant_.Pressure(y.data());
    if (y[StateIndex::kGasMass] <= plant_.exhausted_mass_kg) return Feed::kExhausted;
    if (pressure_Pa >= plant_.final_pressure_Pa) return Feed::kRegulated;
    if (pressure_Pa / plant_.feed_line_ratio <= plant_.cutoff_pressure_Pa) return Feed::kExhausted;
    return Feed::kUnregulated;
  }

  TankState Tank(const StateVector& y) const {
    return {plant_.Pressure(y.data()), y[StateIndex::kGasTemperature], y[StateIndex::kGasMass]};
  }

  EventState Observe(const StateVector& y, Feed feed, Phase phase) const {
    EventState state;
    state.tank = Tank(y);
    state.angle_rad = y[StateIndex::kAngle];
    state.rate_rad_per_s = y[StateIndex::kRate];
    if (phase == Phase::kFirstJet || phase == Phase::kSecondJet) {
      const NozzleFlow flow = JetFlow(plant_, feed, y.data());
      state.thrust_N = flow.thrust_N;
      state.mass_flow_kg_per_s = flow.mass_flow_kg_per_s;
    }
    return state;
  }

  void RecordSample(double local_time_s, const StateVector& y) {
    const Mode& mode = system_.mode();
    const EventState observed = Observe(y, mode.feed, mode.phase);
    Sample sample;
    sample.time_s = correction_start_s_ + local_time_s;
    sample.tank = observed.tank;
    sample.attitude_angle_rad = observed.angle_rad;
    sample.attitude_rate_rad_per_s = observed.rate_rad_per_s;
    sample.thrust_N = observed.thrust_N;
    sample.phase = mode.phase;
    sample.correction = correction_;
    recorder_.OnSample(sample);
  }

  StepOutcome Integrate(double t_end) {
    if (!full_output_) return integrator_.IntegrateTo(t_end);
    for (;;) {
      const StepOutcome outcome = integrator_.Step(t_end);
      RecordSample(outcome.t, integrator_.state());
      if (outcome.kind != StepOutcome::Kind::kStep) return outcome;
    }
  }

  /// One phase from t_begin to its scheduled end t_end, with its events. Returns false when the
  /// feed was not regulated throughout (a jet only).
  bool RunPhase(Phase phase, double t_begin, double t_end, StateVector& y);
  bool IntegratePhase(Phase phase, double t_begin, double t_end, StateVector& y);
  void HandleEvent(Witness witness, double t, const StateVector& y);
  void Rest(double t_begin, double t_end, StateVector& y);

  const SystemParams& params_;
  const SimulationParams& simulation_;
  const SizingResult& design_;
  MissionRecorder& recorder_;
  Plant plant_;
  MissionSystem system_;
  OdeIntegrator integrator_;
  bool full_output_;
  double interval_s_;
  int correction_ = 0;             // n of the correction running
  double correction_start_s_ = 0;  // its global start time
  MissionResult result_;
};

bool Replay::RunPhase(Phase phase, double t_begin, double t_end, StateVector& y) {
  try {
    return IntegratePhase(phase, t_begin, t_end, y);
  } catch (const NumericalError& error) {
    // The integrator's message has the local time and the state; add where in the mission.
    throw NumericalError(fmt::format("correction {} (starting at t = {} s), phase {} [{} s, {} s]: {}", correction_,
                                     correction_start_s_, PhaseName(phase), t_begin, t_end, error.what()));
  }
}

bool Replay::IntegratePhase(Phase phase, double t_begin, double t_end, StateVector& y) {
  const bool jet = phase == Phase::kFirstJet || phase == Phase::kSecondJet;
  Mode mode{phase, jet ? FeedAt(y) : Feed::kRegulated};
  bool regulated = mode.feed == Feed::kRegulated;
  system_.SetMode(mode);
  if (full_output_) RecordSample(t_begin, y);
  double t = t_begin;
  while (true) {
    // First step (one-step methods only; CVODE picks its own): the rest of the phase, which the
    // solution is smooth enough to cross in one step. With output = "full" the steps are the
    // samples: at most a 1/kFullOutputStepsPerPhase of the phase, so the series resolves it.
    // A relaxing rest starts with one time constant: its solution changes on that scale.
    const double rest_of_phase = phase == Phase::kRest ? std::min(t_end - t, plant_.rewarming_time_constant_s) : t_end - t;
    const double max_step = full_output_ ? (t_end - t_begin) / kFullOutputStepsPerPhase : 0.0;
    integrator_.Reinit(t, y, max_step > 0.0 ? std::min(rest_of_phase, max_step) : rest_of_phase, max_step);
    integrator_.SetStopTime(t_end);
    const StepOutcome outcome = Integrate(t_end);
    y = integrator_.state();
    t = outcome.t;
    if (outcome.kind == StepOutcome::Kind::kStopTime) break;
    const Witness witness = system_.witness(outcome.root);
    if (t_end - t <= kSimultaneousEventTime_s) {
      // Simultaneous with the valve closing: finish the jet as it was (see kSimultaneousEventTime_s).
      system_.DisableWitnesses();
      continue;
    }
    HandleEvent(witness, t, y);
    if (system_.mode().feed != Feed::kRegulated) regulated = false;
  }
  return regulated;
}

void Replay::HandleEvent(Witness witness, double t, const StateVector& y) {
  Mode mode = system_.mode();
  EventRecord event;
  event.kind = witness == Witness::kRegulatorDropout ? EventKind::kRegulatorDropout : EventKind::kTankExhausted;
  event.correction = correction_;
  event.phase = mode.phase;
  event.local_time_s = t;
  event.time_s = correction_start_s_ + t;
  event.before = Observe(y, mode.feed, mode.phase);
  // The handler: only the mode changes; the state is continuous through both events.
  mode.feed = witness == Witness::kRegulatorDropout ? Feed::kUnregulated : Feed::kExhausted;
  if (mode.feed == Feed::kUnregulated && FeedAt(y) == Feed::kExhausted) mode.feed = Feed::kExhausted;
  system_.SetMode(mode);
  event.after = Observe(y, mode.feed, mode.phase);
  recorder_.OnEvent(event);
  ++result_.events;
  if (event.kind == EventKind::kRegulatorDropout && !result_.regulator_dropout_time_s) result_.regulator_dropout_time_s = event.time_s;
  if (mode.feed == Feed::kExhausted && !result_.tank_exhausted_time_s) result_.tank_exhausted_time_s = event.time_s;
}

void Replay::Rest(double t_begin, double t_end, StateVector& y) {
  if (plant_.relaxation) {
    // Newton re-warming, integrated for at most kRelaxedTimeConstants time constants: past them
    // T - T_i has decayed by e^-40 = 4e-18, below the resolution of T_i in a double, so T is T_i.
    // (Integrating a short tau over a whole rest of ~1e4-1e5 tau would only make the explicit
    // method crawl at its stability limit.)
    const double relaxed_until = std::min(t_end, t_begin + kRelaxedTimeConstants * plant_.rewarming_time_constant_s);
    if (relaxed_until > t_begin) RunPhase(Phase::kRest, t_begin, relaxed_until, y);
    if (relaxed_until < t_end) {
      y[StateIndex::kGasTemperature] = plant_.initial_temperature_K;
      if (full_output_) RecordSample(t_end, y);
    }
    return;
  }
  // "equilibrium": nothing moves during the rest; the gas is back at T_i at its end (fig. 2.5, 4-5).
  system_.SetMode(Mode{Phase::kRest, Feed::kRegulated});
  if (full_output_) RecordSample(t_begin, y);
  y[StateIndex::kGasTemperature] = plant_.initial_temperature_K;
  if (full_output_) RecordSample(t_end, y);
}

MissionResult Replay::Run() {
  const int scheduled = ScheduledCorrections(params_, simulation_);
  const int design_corrections = params_.mission.corrections;  // N_c
  const bool until_depleted = simulation_.continue_until_depleted;
  const int cap = std::max(scheduled, 100 * design_corrections);  // keeps "until depleted" finite
  const double firing_s = design_.firing_time_s;
  const double coast_s = design_.coast_time_s;
  const double correction_s = 2.0 * firing_s + coast_s;  // eq. 2.12
  const double target_deg = params_.mission.correction_angle_rad * kDegreesPerRadian;

  result_.correction_interval_s = interval_s_;
  result_.end_of_life_correction = std::min(design_corrections, scheduled);
  bool all_supported = true;
  StateVector y{plant_.initial_gas_mass_kg, plant_.initial_temperature_K, 0.0, 0.0};
  for (int n = 1;; ++n) {
    correction_ = n;
    correction_start_s_ = (n - 1) * interval_s_;
    // Each correction starts at rest (sec. 2.1).
    y[StateIndex::kAngle] = 0.0;
    y[StateIndex::kRate] = 0.0;
    CorrectionRecord row;
    row.index = n;
    row.start_time_s = correction_start_s_;
    row.start = Tank(y);
    row.firing_time_s = firing_s;
    row.coast_time_s = coast_s;

    bool regulated = RunPhase(Phase::kFirstJet, 0.0, firing_s, y);
    if (coast_s > 0.0) RunPhase(Phase::kCoast, firing_s, firing_s + coast_s, y);
    regulated = RunPhase(Phase::kSecondJet, firing_s + coast_s, correction_s, y) && regulated;

    row.end = Tank(y);
    row.achieved_angle_rad = y[StateIndex::kAngle];
    row.end_rate_rad_per_s = y[StateIndex::kRate];
    row.gas_used_kg = row.start.gas_mass_kg - row.end.gas_mass_kg;
    row.regulated = regulated;
    recorder_.OnCorrection(row);

    result_.corrections_simulated = n;
    all_supported = all_supported && regulated;
    if (all_supported) result_.corrections_supported = n;
    const double achieved_deg = row.achieved_angle_rad * kDegreesPerRadian;
    const double error_deg = std::abs(achieved_deg - target_deg);
    result_.max_correction_error_deg = std::max(result_.max_correction_error_deg, error_deg);
    if (regulated && all_supported) {
      result_.max_supported_correction_error_deg = std::max(result_.max_supported_correction_error_deg, error_deg);
    }
    result_.final_angle_deg = achieved_deg;
    if (n == result_.end_of_life_correction) {
      result_.end_of_life = row.end;
    }

    // Past the schedule only while "until depleted" and the corrections still hold.
    const bool more = n < scheduled || (until_depleted && regulated && n < cap);
    if (!more) break;
    Rest(correction_s, interval_s_, y);
  }
  result_.counters = integrator_.counters();
  return result_;
}

}  // namespace

double CorrectionInterval(const SystemParams& params, const SimulationParams& simulation) {
  if (simulation.correction_interval_s) return *simulation.correction_interval_s;
  return params.mission.duration_s / params.mission.corrections;
}

int ScheduledCorrections(const SystemParams& params, const SimulationParams& simulation) {
  return simulation.corrections.value_or(params.mission.corrections);
}

MissionResult ReplayMission(const SystemParams& params, const SimulationParams& simulation, const SizingResult& design, MissionRecorder& recorder,
                            const ReplayOptions& options) {
  CheckDesign(params, design, CorrectionInterval(params, simulation));
  Replay replay(params, simulation, design, recorder, options);
  return replay.Run();
}

}  // namespace coldgas::sim
