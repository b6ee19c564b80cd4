#pragma once
/// The plant: the blocks of sim/blocks/ composed into the one system the integrator advances.
/// Tank -> feed -> nozzles -> (thrust) attitude and (outflow) tank; the wall exchanges heat with
/// the tank's gas and the structure. The plant is constant over a replay (parameters derived once
/// from the scenario and the sizing); what changes is the context it is bound to (sim/context.hpp):
/// its right-hand side and witnesses read the bound context's mode and held state.
///
///   jet (N_b/2 nozzles flowing):  dm/dt = -(N_b/2) a mdot - l,  m c_v dT/dt = (h - u - rho u_rho) dm/dt + Q_wall
///                                 attitude under +-(N_b/2) a F R_a (or the nozzles' r x a F) + tau_d
///   coast:                        the tank still but for the wall and the leak (the perfect gas's
///                                 leak without the wall in closed form: LeakCoastInClosedForm);
///                                 the attitude under tau_d
///   rest:                         the attitude held ("reset") or under tau_d ("free"); the tank
///                                 re-warmed by the wall, or by Newton's law ("relaxation"), and leaking
/// a(t) is the valve's open fraction (sim/blocks/valve.hpp; 1 with instantaneous valves), l the
/// leak (sim/blocks/leak.hpp; none without tank.leak_rate_scc_per_s).
///
/// Witnesses, in this order (simultaneous events are taken in it): the feed's regulator_dropout,
/// mass_floor, thrust_cutoff, lowest_temperature (the reference gas only; sim/blocks/feed.hpp); closed loop's turn_stopped (the rate about the axis falling through
/// zero in the second jet; with a closing ramp, the rate the ramp would leave: see
/// BrakingWitness); the wall's convection_turbulent; with a timeline's hold or detumble
/// (activity_witnesses), the activity's three, one per body axis (a detumble's momentum floor, with
/// a closing ramp the momentum the ramp would leave: FloorMomentum; a hold's firing region:
/// ActivityWitness).
///
/// A hold's or a detumble's jet or coast (context.activity active, sim/context.hpp ActivityJets):
/// the couples about the firing body axes instead of the correction's, the tank's outflow that
/// many jets', the activity's disturbance at the mission time (AttitudeBlock::ActivityRates).

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "models/hold_coast.hpp"
#include "models/reference_gas.hpp"
#include "models/tank.hpp"
#include "sim/block.hpp"
#include "sim/blocks/attitude.hpp"
#include "sim/blocks/feed.hpp"
#include "sim/blocks/leak.hpp"
#include "sim/blocks/nozzle.hpp"
#include "sim/blocks/tank.hpp"
#include "sim/blocks/valve.hpp"
#include "sim/blocks/wall.hpp"
#include "sim/context.hpp"
#include "sim/ode_integrator.hpp"
#include "sim/records.hpp"

namespace coldgas::sim {

/// Plant::LeakCoastInClosedForm's series up to this z (2^-24).
inline constexpr double kLeakCoastSeriesLimit = 0x1p-24;

/// Plant::RampInClosedForm's series (RampPowerMinusOne, RampLogOfRemainder) up to this drawn
/// fraction d (2^-14; d ~ 1e-6 on the default's ramps).
inline constexpr double kRampSeriesLimit = 0x1p-14;

/// (1 - d)^p - 1 for d in [0, 1), p in [0, 1] (the ramp's mass and temperature ratios less one:
/// p = 1/s and (k-1)/s). Up to kRampSeriesLimit the binomial series through d^4,
///   -p d [1 - c_1 d (1 - c_2 d (1 - c_3 d))],  c_n = (p - n)/(n + 1) (each in [-n/(n+1), 0]),
/// whose first omitted term is c_1 c_2 c_3 c_4 d^4 <= d^4/5 <= 2^-56/5 (3e-18) relative; beyond
/// it libm's expm1(p log1p(-d)). On the chain of the ramp's closed form libm's pair was ~20 ns.
inline double RampPowerMinusOne(double d, double p) {
  if (d > kRampSeriesLimit) return std::expm1(p * std::log1p(-d));
  const double c1 = 0.5 * (p - 1.0), c2 = (p - 2.0) * (1.0 / 3.0), c3 = 0.25 * (p - 3.0);
  return -p * d * (1.0 - c1 * d * (1.0 - c2 * d * (1.0 - c3 * d)));
}

/// ln(1 - d) for d in [0, 1): up to kRampSeriesLimit its series through d^4,
/// -d (1 + d (1/2 + d (1/3 + d/4))), whose first omitted term is d^4/5 relative (3e-18); beyond
/// it libm's log1p(-d).
inline double RampLogOfRemainder(double d) {
  if (d > kRampSeriesLimit) return std::log1p(-d);
  return -d * (1.0 + d * (0.5 + d * (1.0 / 3.0 + 0.25 * d)));
}

template <TankEquationOfState Gas>
class Plant final : public OdeSystem {
 public:
  TankBlock<Gas> tank;
  FeedBlock feed;
  NozzleBlock<Gas> nozzle;
  std::optional<WallBlock<Gas>> wall;       // tank.heat_transfer = "wall"
  std::unique_ptr<AttitudeBlock> attitude;  // one axis or three
  ValveBlock valve;                         // the jets' ramps (instantaneous: the report)
  std::optional<LeakBlock> leak;            // tank.leak_rate_scc_per_s > 0
  bool free_rest = false;                   // simulation.rest_attitude = "free"
  bool relaxation = false;                  // simulation.rewarming = "relaxation" (without the wall)
  double rewarming_time_constant_s = 0.0;
  std::optional<double> turn_rate_scale_rad_per_s;  // closed loop: turn_stopped's scale (its witness)
  bool activity_witnesses = false;  // a timeline's hold or detumble: activity_x.. (sim/profiles/hold.hpp, detumble.hpp)
  static constexpr int kActivityWitnesses = 3;
  StateLayout layout;
  /// The Jacobian's bandwidths for CVODE BDF's banded solver (the conducting wall's layout,
  /// sim/blocks/wall.hpp; -1: dense).
  int upper_bandwidth = -1, lower_bandwidth = -1;
  std::vector<WitnessSlot> witnesses;

  /// The witnesses' table from the blocks (after the states are declared).
  void DeclareWitnesses() {
    witnesses.clear();
    // lowest_temperature only with a floor (the reference gas): the perfect gas's table as it was.
    feed_witnesses_ = feed.lowest_temperature_K > 0.0 ? FeedBlock::kWitnessCount : FeedBlock::kLowestTemperature;
    for (int i = 0; i < feed_witnesses_; ++i) {
      const FeedBlock::Event& e = FeedBlock::kEvents[static_cast<std::size_t>(i)];
      witnesses.push_back({{e.name, e.direction}, WitnessOwner::kFeed, i});
    }
    control_witness_ = wall_witness_ = -1;
    if (turn_rate_scale_rad_per_s) {
      control_witness_ = static_cast<int>(witnesses.size());
      witnesses.push_back({{"turn_stopped", -1}, WitnessOwner::kControl, 0});
    }
    if (wall) {
      wall_witness_ = static_cast<int>(witnesses.size());
      witnesses.push_back({{"convection_turbulent", 0}, WitnessOwner::kWall, 0});
    }
    activity_witness_ = -1;
    if (activity_witnesses) {
      // Per body axis: a detumble's momentum floor, or a hold's firing region (ActivityJets::Watch).
      activity_witness_ = static_cast<int>(witnesses.size());
      static constexpr std::array<const char*, 3> kNames = {"activity_x", "activity_y", "activity_z"};
      for (int i = 0; i < kActivityWitnesses; ++i) {
        witnesses.push_back({{kNames[static_cast<std::size_t>(i)], 0}, WitnessOwner::kActivity, i});
      }
    }
    for (std::size_t i = 0; i < witnesses.size(); ++i) owners_[i] = witnesses[i].owner;
    watched_.fill(false);
  }
  std::vector<WitnessDeclaration> WitnessDeclarations() const {
    std::vector<WitnessDeclaration> declarations;
    for (const WitnessSlot& slot : witnesses) declarations.push_back(slot.declaration);
    return declarations;
  }

  void Bind(ReplayContext& context) { context_ = &context; }

  /// The mode from here on (into the bound context), and the witnesses it watches.
  void SetMode(const Mode& mode) {
    context_->mode = mode;
    watched_.fill(false);
    const bool jet = mode.phase == Phase::kFirstJet || mode.phase == Phase::kSecondJet;
    if (jet) {
      // The feed's witnesses are the table's first (DeclareWitnesses). Without a floor (the
      // perfect gas) only three are declared and the fourth, false, is the next owner's slot, set
      // below.
      const std::array<bool, FeedBlock::kWitnessCount> fed = feed.Watched(mode.feed);
      std::copy(fed.begin(), fed.end(), watched_.begin());
    }
    WatchConvectionSide();
    WatchActivity(mode.phase);
    if (!jet) return;
    if (context_->activity.active) return;  // an activity's jet: the correction's control is not in it
    // The control watches the second jet until its valve is told to close (its closing ramp is the
    // jet's end), not while the driver's minimum on-time holds it (ValveState::held).
    if (control_witness_ >= 0) {
      watched_[static_cast<std::size_t>(control_witness_)] = mode.phase == Phase::kSecondJet &&
                                                             context_->valve.ramp != ValveState::Ramp::kClosing &&
                                                             !context_->valve.held;
    }
  }
  bool WatchesAny() const { return std::find(watched_.begin(), watched_.end(), true) != watched_.end(); }
  /// A regulated jet that cannot reach p_f: its dropout witness not evaluated.
  void UnwatchRegulatorDropout() { watched_[FeedBlock::kRegulatorDropout] = false; }
  /// A jet that cannot reach the tank's mass floor: its witness not evaluated.
  void UnwatchMassFloor() { watched_[FeedBlock::kMassFloor] = false; }
  /// Only the feed's witnesses (the control's still end their phase).
  void UnwatchFeed() { std::fill_n(watched_.begin(), feed_witnesses_, false); }

  // The wall's side of Ra = 1e9 (sim/blocks/wall.hpp), held over a jet or coast.
  /// Holds the side the state x is on, and watches for its crossing (convection_turbulent).
  void HoldConvectionSide(const double* x) {
    if (!(wall->inner.coefficient_scale > 0.0) || context_->hold_tank) return;  // no exchange integrated: nothing to switch
    context_->convection_side =
        wall->Rayleigh(tank, *context_, x) >= kTurbulentRayleigh ? NusseltSide::kTurbulent : NusseltSide::kSubTurbulent;
    WatchConvectionSide();
  }
  /// The handler of convection_turbulent: the other side.
  void SwitchConvectionSide() {
    context_->convection_side =
        context_->convection_side == NusseltSide::kTurbulent ? NusseltSide::kSubTurbulent : NusseltSide::kTurbulent;
  }
  /// The side chattered: it stays as it is, unwatched, until the phase's end.
  void FreezeConvectionSide() {
    context_->convection_side_frozen = true;
    WatchConvectionSide();
  }
  /// The phase's end: h is NaturalConvectionNusselt's again, unwatched.
  void ReleaseConvectionSide() {
    context_->convection_side = NusseltSide::kAsIs;
    context_->convection_side_frozen = false;
    WatchConvectionSide();
  }

  double Pressure(const double* x) const { return tank.Pressure(x); }

  /// Thrust and mass flow of one nozzle fed as `state` from the tank state x, the valve open.
  NozzleFlow JetFlow(Feed state, const double* x) const { return nozzle.Flow(feed, tank, state, x); }
  /// The valve's open fraction at local time t in the context's ramp.
  double ValveFraction(const ReplayContext& context, double t) const { return valve.Fraction(context.valve, t); }

  /// The tank (and wall) at x.
  TankState Tank(const double* x) const {
    TankState state{tank.Pressure(x), x[tank.temperature], x[tank.mass]};
    if (wall) state.wall_temperature_K = wall->MeanTemperature_K(x);
    if (wall && wall->conducting()) {
      const std::pair<double, double> surfaces = wall->Surfaces(context_, x[tank.temperature], x);
      state.wall_inner_temperature_K = surfaces.first;
      state.wall_outer_temperature_K = surfaces.second;
    }
    return state;
  }

  /// The tank and attitude at x as the outside world reads them, in the mode (feed, phase), at
  /// local time t (a jet's thrust and mass flow through the valve's fraction then).
  EventState Observe(const ReplayContext& context, const double* x, Feed state, Phase phase, double t) const {
    EventState observed;
    observed.tank = Tank(x);
    const std::pair<double, double> axis = AxisAngleAndRate(context, x);
    observed.angle_rad = axis.first;
    observed.rate_rad_per_s = axis.second;
    if (phase == Phase::kFirstJet || phase == Phase::kSecondJet) {
      const NozzleFlow flow = JetFlow(state, x);
      observed.thrust_N = flow.thrust_N;
      observed.mass_flow_kg_per_s = flow.mass_flow_kg_per_s;
      if (context.valve.ramp != ValveState::Ramp::kOpen) {
        const double a = ValveFraction(context, t);
        observed.thrust_N *= a;
        observed.mass_flow_kg_per_s *= a;
      }
    }
    return observed;
  }
  /// The angle and rate a record reads: psi and omega, or in three axes the twist of the
  /// correction's rotation about the axis and omega . a.
  std::pair<double, double> AxisAngleAndRate(const ReplayContext& context, const double* x) const {
    const AxisMotion motion = attitude->Motion(context, x);
    return {motion.twist_rad, motion.axis_rate_rad_per_s};
  }

  /// Whether the stop witness of the context's jet is at or past zero at (t, x): closed loop's
  /// turn_stopped, or any firing axis's momentum floor of a detumble's jet (sim/jets.hpp
  /// FlyJetUntilStopped: at a jet's open command without an opening ramp, and at the end of the
  /// driver's minimum on-time).
  bool StopReached(ReplayContext& context, double t, const double* x) {
    Bind(context);
    const ActivityJets& jets = context.activity;
    if (jets.active) {
      if (jets.watch != ActivityJets::Watch::kMomentumFloor || activity_witness_ < 0) return false;
      if (valve.timing.closing_time_s != 0.0) floor_momentum_ = FloorMomentum(t, x);
      for (int i = 0; i < kActivityWitnesses; ++i) {
        if (jets.couple_sign[static_cast<std::size_t>(i)] != 0.0 && ActivityWitness(i, x) <= 0.0) return true;
      }
      return false;
    }
    return control_witness_ >= 0 && BrakingWitness(t, x) <= 0.0;
  }

  /// A valve's ramp of the bound context's jet from t0 to t1 in closed form (x into x), where it is
  /// one: the perfect gas, no wall (adiabatic), the regulated feed through the isothermal
  /// regulator, one axis, not an activity's jet. False (x unchanged) elsewhere. On the ramp a(t)
  /// is linear in t and, with q = 0 in m c_v dT/dt = R T dm/dt, T m^(1-k) is constant
  /// (models/equation_of_state.hpp, the isentropic expansion), so the jets' flow, the design's
  /// (simulation.mass_flow = "design": mdot_0 constant, s = 1 below) or the choked
  /// (N_b/2) a mdot_0 (T/T_0)^(-1/2) (models/nozzle.hpp DesignPointFlow at T_0 = T) is
  /// (N_b/2) a mdot_0 (m/m_0)^(-(k-1)/2) and
  ///   dm/dt = -(N_b/2) mdot_0 a(t) (m/m_0)^(-(k-1)/2)  ->  (m/m_0)^s = 1 - s (N_b/2) mdot_0 A / m_0,
  /// s = (k+1)/2, A = int a dt = h (a_0 + a_1)/2;
  /// T = T_0 (m/m_0)^(k-1). The thrust is the design point's, a constant (DesignPointFlow), so the
  /// attitude is AttitudeBlock::RampInClosedForm's cubic. The leak (l = mdot_l p/p_ref, p ~ m^k on
  /// the isentrope) over the ramp is the trapezoid of l at both ends of the jets' closed form, its
  /// gas taken from the jets' m_1 (first order in l: exact with the design flow, which does not
  /// depend on m): the trapezoid's error h^3 l''/12 and the leak's effect on the choked flow
  /// (d mdot/dm) l h^2 are ~1e-18 kg on the default's ramps (l ~ 1e-9 kg/s against mdot ~ 1e-3
  /// kg/s, h of milliseconds; mpmath against RK4 in 2000 steps), 1e-2 of the mass's last digit.
  bool RampInClosedForm(double t0, double t1, double* x) const {
    if constexpr (!std::is_same_v<Gas, IdealGas>) {
      return false;
    } else {
      const ReplayContext& context = *context_;
      const bool jet = context.mode.phase == Phase::kFirstJet || context.mode.phase == Phase::kSecondJet;
      const bool isenthalpic = nozzle.isenthalpic && nozzle.law.choked_at_gas_temperature;  // T_0 not T
      if (!jet || wall || isenthalpic || context.activity.active || context.activity.selected_nozzles > 0 ||
          context.mode.feed != Feed::kRegulated || tank.Outside(x)) {
        return false;
      }
      const double h = t1 - t0, a0 = ValveFraction(context, t0), a1 = ValveFraction(context, t1);
      const NozzleFlow flow = nozzle.Flow(feed, tank, Feed::kRegulated, x);
      const double m0 = x[tank.mass], temperature0 = x[tank.temperature], k = tank.gas.heat_capacity_ratio;
      const double inverse_m0 = leak ? 1.0 / m0 : 0.0;  // the leak's (below), off the chain of the closed form
      const double s = nozzle.law.choked_at_gas_temperature ? 0.5 * (k + 1.0) : 1.0;
      const double drawn = s * nozzle.nozzles_per_jet * flow.mass_flow_kg_per_s * (0.5 * (a0 + a1) * h) / m0;
      if (!(drawn < 1.0)) return false;  // the tank emptied on the ramp: the integrator's (its events)
      if (!attitude->RampInClosedForm(h, context.mode.phase == Phase::kFirstJet ? 0 : 1, flow.thrust_N * a0,
                                      flow.thrust_N * a1, x)) {
        return false;
      }
      // m_1/m_0 = (1 - drawn)^(1/s), T_1/T_0 = (1 - drawn)^((k-1)/s): RampPowerMinusOne's series
      const double inverse_s = 1.0 / s;
      double mass_kg = m0 + m0 * RampPowerMinusOne(drawn, inverse_s);
      double temperature_K = temperature0 + temperature0 * RampPowerMinusOne(drawn, (k - 1.0) * inverse_s);
      if (leak) {  // m_1 = the jets' m_1 - the leak's gas; ln(m_1/m_0) less leaked/m_1 (its square < 1e-20)
        // l_0 = c m_0 T_0 (Leak), l_1 = l_0 (m_1/m_0)^k = l_0 e^y, y = k ln(m_1/m_0) of the jets:
        // e^y to second order, 1 + y + y^2/2, where |y| <= 1/2 (y ~ -2e-6 on the default's ramps).
        // Its error y^3/6 of l_1 is y^3/12 of the trapezoid h (l_0 + l_1)/2, |y| times the
        // trapezoid's own (y^2/12 relative for l ~ e^(y t/h): h^3 l''/12 against h l), so the
        // leak is no less exact for it; libm's exp on this chain was ~15 ns a ramp.
        const double flow0 = leak->per_kg_kelvin * (m0 * temperature0);
        const double jets_log_ratio = RampLogOfRemainder(drawn) * inverse_s;  // ln(m_1/m_0) of the jets alone
        const double y = k * jets_log_ratio;
        const double growth = std::abs(y) <= 0.5 ? 1.0 + y * (1.0 + 0.5 * y) : std::exp(y);
        const double leaked_kg = 0.5 * h * (flow0 + flow0 * growth);
        // leaked/m_1 with the jets' m_1 = m_0 e^r: (leaked/m_0) e^(-r), e^(-r) to second order
        // where |r| <= 2^-10 (its error r^3/6 < 2e-10 of a term below 1e-9 of ln(m_1/m_0)), so
        // that it does not wait for the mass's expm1 and a division. T = T_0 (m_1/m_0)^(k-1) is the
        // jets' T times e^(-(k-1) leaked/m_1) = 1 - (k-1) leaked/m_1 (its square < 1e-20),
        // beside the jets' expm1 rather than after it.
        const double r = jets_log_ratio;
        const double per_kg = std::abs(r) <= 0x1p-10 ? inverse_m0 * (1.0 - r * (1.0 - 0.5 * r)) : 1.0 / mass_kg;
        temperature_K -= temperature_K * ((k - 1.0) * (leaked_kg * per_kg));
        mass_kg -= leaked_kg;
        x[leak->leaked] += leaked_kg;
      }
      x[tank.mass] = mass_kg;
      x[tank.temperature] = temperature_K;
      return true;
    }
  }

  /// Whether the bound context's coast has its tank in closed form (LeakCoastInClosedForm): the
  /// perfect gas, no wall (adiabatic), a leak, the tank not held by another closed form already
  /// (the wall's coast, a hold's coast), and no watched witness that reads the tank (the feed's;
  /// none is watched in a coast, the attitude's witnesses are the integrator's as ever).
  bool LeakCoastHasClosedForm() const {
    if constexpr (!std::is_same_v<Gas, IdealGas>) {
      return false;
    } else {
      const ReplayContext& context = *context_;
      if (!leak || wall || context.mode.phase != Phase::kCoast || context.hold_tank) return false;
      // The feed's witnesses are the table's first feed_witnesses_ (DeclareWitnesses): none may read
      // the tank here.
      for (int i = 0; i < feed_witnesses_; ++i) {
        if (watched_[static_cast<std::size_t>(i)]) return false;
      }
      return true;
    }
  }

  /// A coast's tank over duration_s in closed form (x into x; LeakCoastHasClosedForm): the valves
  /// shut, the leak l = c m T (Leak: c = mdot_0 R / (V p_0)) the only outflow, and the perfect
  /// gas's first law without heat, dT/dt = (k-1) T (dm/dt)/m (models/equation_of_state.hpp
  /// TankTemperatureRate), so the gas left expands on its isentrope as in a jet: T m^(1-k) =
  /// T_0 m_0^(1-k) (the report's isentropic tank, fig. 2.5 and eq. 2.38; RampInClosedForm's).
  /// Then dm/dt = -c T_0 m_0^(1-k) m^k, and d(m^(1-k))/dt = (k-1) c T_0 m_0^(1-k): with
  /// z = (k-1) c T_0 t
  ///   m = m_0 (1 + z)^(-1/(k-1)),  T = T_0 (m/m_0)^(k-1) = T_0 / (1 + z),
  /// the leaked gas m_0 - m = m_0 f(z), f = 1 - (1 + z)^(-a), a = 1/(k-1). Exact but for rounding:
  /// z is ~6e-12 over the default's coast, where f is its series a z [1 - (a+1) z/2 (1 - (a+2) z/3)]
  /// up to z = 2^-24 (the next term's (a+1)(a+2)(a+3) z^3/24 relative, below 1e-17 over
  /// gas.heat_capacity_ratio's [1.01, 1.7]; two calls of libm's log1p and expm1, ~30 ns, spared),
  /// beyond it -expm1(-a log1p(z)).
  void LeakCoastInClosedForm(double duration_s, double* x) const {
    if constexpr (std::is_same_v<Gas, IdealGas>) {
      const double k = tank.gas.heat_capacity_ratio, m0 = x[tank.mass], temperature0 = x[tank.temperature];
      const double z = (k - 1.0) * leak->per_kg_kelvin * temperature0 * duration_s;  // c, Leak's
      const double a = 1.0 / (k - 1.0);
      const double f = z <= kLeakCoastSeriesLimit ? a * z * (1.0 - 0.5 * (a + 1.0) * z * (1.0 - (a + 2.0) / 3.0 * z))
                                                  : -std::expm1(-a * std::log1p(z));
      const double leaked_kg = m0 * f;
      x[tank.mass] = m0 - leaked_kg;
      x[tank.temperature] = temperature0 - temperature0 * (z / (1.0 + z));
      x[leak->leaked] += leaked_kg;
    }
  }

  /// The leak at the tank state x [kg/s] (a leak declared): the perfect gas's c m T (Leak).
  double LeakFlow(const double* x) const {
    if constexpr (std::is_same_v<Gas, IdealGas>) {
      return leak->per_kg_kelvin * (x[tank.mass] * x[tank.temperature]);
    } else {
      return leak->Flow(tank.Pressure(x));
    }
  }

  /// Why the last right-hand side was refused (a state outside the equation of state's validity), or "".
  const std::string& invalid_state() const { return invalid_state_; }
  /// Whether that state was the tank gas inside the two-phase dome (the model's limit: Simulator::RunPhase).
  bool refused_in_dome() const { return refused_in_dome_; }
  void ClearInvalidState() {
    invalid_state_.clear();
    refused_in_dome_ = false;
  }

  int Derivatives(double t, const double* x, double* xdot) override {
    const ReplayContext& context = *context_;
    switch (context.mode.phase) {
      case Phase::kFirstJet:
      case Phase::kSecondJet: {
        if (tank.Outside(x)) return 1;  // a trial step too far: retry smaller
        const NozzleFlow flow = nozzle.Flow(feed, tank, context.mode.feed, x, &outlet_guess_);
        double outflow_kg_per_s = nozzle.nozzles_per_jet * flow.mass_flow_kg_per_s;
        if (context.activity.active) outflow_kg_per_s *= context.activity.Firing();  // a couple per firing axis
        if (context.activity.selected_nozzles > 0) {  // "explicit": the selected nozzles
          outflow_kg_per_s = context.activity.selected_nozzles * flow.mass_flow_kg_per_s;
        }
        double thrust_N = flow.thrust_N;
        if (context.valve.ramp != ValveState::Ramp::kOpen) {  // on a ramp: the flow and thrust through a(t)
          const double a = ValveFraction(context, t);
          outflow_kg_per_s *= a;
          thrust_N *= a;
        }
        TankRates rates;
        if (PerfectGasLeakWithoutWall()) {
          rates = LeakingJetTankRates(x, outflow_kg_per_s, xdot);
        } else {
          if (leak) outflow_kg_per_s += Leak(x, xdot);
          const double heating = wall ? wall->Terms(tank, context, x, outflow_kg_per_s, xdot) : 0.0;  // adiabatic: 0
          if (!std::isfinite(heating)) return Refuse(x);
          rates = tank.Rates(x, outflow_kg_per_s, heating);
        }
        if (!std::isfinite(rates.temperature_K_per_s)) return Refuse(x);  // outside the equation of state
        xdot[tank.mass] = rates.mass_kg_per_s;
        xdot[tank.temperature] = rates.temperature_K_per_s;
        if (context.activity.active) {  // a hold's pulse, a detumble's jet
          attitude->ActivityRates(context, t, x, thrust_N, xdot);
        } else {
          attitude->JetRates(context, x, context.mode.phase == Phase::kFirstJet ? 0 : 1, thrust_N, xdot);
        }
        return 0;
      }
      case Phase::kCoast: {
        // Valves shut: the tank is still but for the leak; the attitude coasts under the disturbance alone.
        xdot[tank.mass] = 0.0;
        xdot[tank.temperature] = 0.0;
        if (context.activity.active) {  // a hold's coast (three axes)
          attitude->ActivityRates(context, t, x, 0.0, xdot);
        } else {
          attitude->DisturbedRates(context, x, xdot);
        }
        if (context.hold_tank) {  // a closed form holds the tank, the wall and the leak (sim/rests.hpp)
          if (wall) wall->Hold(xdot);
          if (leak) xdot[leak->leaked] = 0.0;
          return 0;
        }
        if (wall) return WallRest(x, xdot);
        if (leak) return LeakingRest(x, xdot);
        return 0;
      }
      case Phase::kRest: {
        // Between corrections the attitude is held (the next correction starts at rest) and the
        // tank re-warms at constant volume towards T_i (Newton's law, time constant tau).
        // simulation.rest_attitude = "free": the attitude moves under the disturbance alone.
        // The leak: integrated with the wall and while relaxing; otherwise the rest's closed form
        // takes it (sim/rests.hpp), the tank held here.
        std::fill(xdot, xdot + layout.size(), 0.0);
        if (free_rest) attitude->DisturbedRates(context, x, xdot);
        if (wall) return context.hold_tank ? 0 : WallRest(x, xdot);
        if (relaxation && context.relaxing) {
          const double heating = NewtonWallHeating(tank.initial_temperature_K, x[tank.temperature], rewarming_time_constant_s);
          const double outflow_kg_per_s = leak ? Leak(x, xdot) : 0.0;
          const TankRates rates = tank.Rates(x, outflow_kg_per_s, heating);
          if (leak) xdot[tank.mass] = rates.mass_kg_per_s;
          xdot[tank.temperature] = rates.temperature_K_per_s;
          if (!std::isfinite(xdot[tank.temperature])) return Refuse(x);
        }
        return 0;
      }
    }
    return -1;
  }

  /// The isenthalpic outlet's Newton start is the last outlet state: a step taken again (the
  /// integrator's one-step phase handing over to ARKODE) starts from the one the first started from.
  void SaveScratch() override { saved_outlet_guess_ = outlet_guess_; }
  void RestoreScratch() override { outlet_guess_ = saved_outlet_guess_; }

  int Witnesses(double t, const double* x, double* g) override {
    const std::size_t count = witnesses.size();
    // A hold's coast: the pointing error and the rate once for the three axes' witnesses.
    if (activity_witness_ >= 0 && context_->activity.watch == ActivityJets::Watch::kDeadband &&
        watched_[static_cast<std::size_t>(activity_witness_)]) {
      hold_error_ = attitude->HoldError(*context_, x);
      hold_rate_ = attitude->BodyRate(x);
    }
    // A detumble's jet with a closing ramp: the momentum that ramp leaves, once for the three axes
    // (where any of them is watched: not on the closing ramp itself).
    if (activity_witness_ >= 0 && context_->activity.watch == ActivityJets::Watch::kMomentumFloor &&
        valve.timing.closing_time_s != 0.0) {
      const auto first = watched_.begin() + activity_witness_;
      if (std::find(first, first + kActivityWitnesses, true) != first + kActivityWitnesses) {
        floor_momentum_ = FloorMomentum(t, x);
      }
    }
    for (std::size_t i = 0; i < count; ++i) g[i] = watched_[i] ? Value(static_cast<int>(i), t, x) : 1.0;
    return 0;
  }

 private:
  /// The witness's value at (t, x); the feed's four are its own (FeedBlock::Value).
  double Value(int witness, double t, const double* x) const {
    switch (owners_[static_cast<std::size_t>(witness)]) {
      case WitnessOwner::kFeed: return feed.Value(witness, tank, x);
      case WitnessOwner::kControl: return BrakingWitness(t, x) / *turn_rate_scale_rad_per_s;
      case WitnessOwner::kWall: return wall->Rayleigh(tank, *context_, x) / kTurbulentRayleigh - 1.0;
      case WitnessOwner::kActivity: return ActivityWitness(witness - activity_witness_, x);
    }
    return 1.0;
  }

  /// Closed loop's turn_stopped, before its scale: the rate about the axis the turn is left with
  /// if the second jet's valve is told to close now. Instantaneous valves: the rate itself. With
  /// a closing time t_c the jet brakes on while it closes from the fraction a it is at, over a t_c
  /// at the falling fraction a - s/t_c: the rate changes by A_F a^2 t_c / 2 + A_d a t_c, A_F the
  /// axis acceleration of the open jet's thrust now and A_d the disturbance's (the state's, held
  /// over the ramp: exact in one axis with the regulated thrust, which is constant; elsewhere
  /// the ramp's few milliseconds of change in thrust and in the gyroscopic terms are left out,
  /// and the turn stops within that of zero rate, the correction's angle still found by the
  /// braking replay, sim/profiles/closed_loop.hpp).
  double BrakingWitness(double t, const double* x) const {
    const double rate = attitude->AxisState(*context_, x).second;
    if (valve.timing.closing_time_s == 0.0) return rate;
    const double a = ValveFraction(*context_, t);
    const double closing_s = a * valve.timing.closing_time_s;
    const double thrust_N = JetFlow(context_->mode.feed, x).thrust_N;
    const double disturbance = attitude->AxisAcceleration(*context_, x, 1, 0.0);
    const double jet = attitude->AxisAcceleration(*context_, x, 1, thrust_N) - disturbance;
    return rate + jet * a * closing_s / 2.0 + disturbance * closing_s;
  }

  /// A detumble's jet with a closing time t_c: the body momentum H (body frame) the jet leaves if
  /// its valve is told to close now, as BrakingWitness's rate: closing from the fraction a over
  /// a t_c, the couples' torque T (the jet's at the open valve's thrust now) at the falling
  /// fraction and the rest of dH/dt (the disturbances, - omega x H) held: H + T a^2 t_c / 2 +
  /// (dH/dt - T) a t_c. Exact in one axis with the regulated (constant) thrust and a constant
  /// disturbance; in three axes the ramp's few milliseconds of change in omega x H are left out.
  std::array<double, 3> FloorMomentum(double t, const double* x) const {
    std::array<double, 3> h = attitude->BodyMomentum(x);
    const double a = ValveFraction(*context_, t);
    const double closing_s = a * valve.timing.closing_time_s;
    const double thrust_N = JetFlow(context_->mode.feed, x).thrust_N;
    const std::array<double, 3> shut = attitude->ActivityMomentumRate(*context_, t, x, 0.0);
    const std::array<double, 3> open = attitude->ActivityMomentumRate(*context_, t, x, thrust_N);
    for (std::size_t i = 0; i < 3; ++i) h[i] += (open[i] - shut[i]) * a * closing_s / 2.0 + shut[i] * closing_s;
    return h;
  }

  /// The activity's witnesses (ActivityJets::Watch), local 0-2 per body axis i:
  ///   kMomentumFloor  the part of |H_i| above I_ii omega_th, the couple braking it (sign s_i against
  ///                   H_i): (-s_i H_i - floor_i) / scale_i, falling through zero;
  ///   kDeadband       the law's firing region (models/hold_coast.hpp FiringRegionWitness), rising
  ///                   through zero.
  double ActivityWitness(int local, const double* x) const {
    const ActivityJets& jets = context_->activity;
    const std::size_t axis = static_cast<std::size_t>(local);
    if (jets.watch == ActivityJets::Watch::kMomentumFloor) {
      const double h_Nms = valve.timing.closing_time_s == 0.0 ? attitude->BodyMomentum(x)[axis] : floor_momentum_[axis];
      return (-jets.couple_sign[axis] * h_Nms - jets.floor_Nms[axis]) / jets.scale_Nms[axis];
    }
    const DeadbandLaw law{jets.deadband_rad, jets.rate_limit_rad_per_s};
    return FiringRegionWitness(law, {hold_error_[axis], hold_rate_[axis]});  // Witnesses took them at x
  }

  /// The activity's witnesses in the mode: a detumble's jet its firing axes' floors, a hold's coast
  /// every axis's region.
  void WatchActivity(Phase phase) {
    if (activity_witness_ < 0 || !context_->activity.active) return;
    const ActivityJets& jets = context_->activity;
    const bool jet = phase == Phase::kFirstJet || phase == Phase::kSecondJet;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t first = static_cast<std::size_t>(activity_witness_) + i;
      // A detumble's jet until its valve is told to close (the floor then predicted, FloorMomentum),
      // not while the driver's minimum on-time holds it.
      if (jets.watch == ActivityJets::Watch::kMomentumFloor) {
        watched_[first] = jet && jets.couple_sign[i] != 0.0 && context_->valve.ramp != ValveState::Ramp::kClosing &&
                          !context_->valve.held;
      }
      if (jets.watch == ActivityJets::Watch::kDeadband) watched_[first] = phase == Phase::kCoast;
    }
  }

  /// The leak at x into xdot (its ledger state), returned as the tank's outflow [kg/s]. The
  /// perfect gas: mdot_0 p/p_0 = (mdot_0 R / (V p_0)) m T, the coefficient worked out once
  /// (LeakBlock::per_kg_kelvin): two dependent divisions fewer on the chain of the stages'
  /// right-hand sides (~30 cycles each call; the leak's rounding differs by ulps of the leak), and
  /// the coefficient's own division (~13 cycles, which the state's product waited for) none.
  double Leak(const double* x, double* xdot) const {
    const double flow_kg_per_s = LeakFlow(x);
    xdot[leak->leaked] = flow_kg_per_s;
    return flow_kg_per_s;
  }

  /// Whether the tank is the perfect gas's without the wall, with a leak (LeakingJetTankRates).
  bool PerfectGasLeakWithoutWall() const {
    if constexpr (std::is_same_v<Gas, IdealGas>) return leak && !wall;
    return false;
  }
  /// A jet's tank rates with the jets' outflow and the leak (into xdot, its ledger), for the perfect
  /// gas without the wall: the first law's (k-1) T (dm/dt)/m split into the jets' term and the
  /// leak's, whose m cancels, -(k-1) c T^2 (the leak c m T, Leak): computed beside the jets'
  /// division instead of before it, the chain from a stage's state to its rates is the jets'
  /// alone (the leak's product and sum were ~8 cycles on it; its rounding differs by ulps of the
  /// leak's term, ~1e-9 of dT/dt).
  TankRates LeakingJetTankRates(const double* x, double jets_kg_per_s, double* xdot) const {
    TankRates rates = tank.Rates(x, jets_kg_per_s, 0.0);
    rates.mass_kg_per_s -= Leak(x, xdot);
    if constexpr (std::is_same_v<Gas, IdealGas>) {
      const double temperature_K = x[tank.temperature];
      rates.temperature_K_per_s -= (tank.gas.heat_capacity_ratio - 1.0) * leak->per_kg_kelvin * (temperature_K * temperature_K);
    }
    return rates;
  }

  /// Valves shut, no wall: the tank loses the leak alone (its gas expanding as in a jet).
  int LeakingRest(const double* x, double* xdot) {
    if (tank.Outside(x)) return 1;
    const TankRates rates = tank.Rates(x, Leak(x, xdot), 0.0);
    if (!std::isfinite(rates.temperature_K_per_s)) return Refuse(x);
    xdot[tank.mass] = rates.mass_kg_per_s;
    xdot[tank.temperature] = rates.temperature_K_per_s;
    return 0;
  }

  void WatchConvectionSide() {
    if (wall_witness_ < 0) return;
    watched_[static_cast<std::size_t>(wall_witness_)] =
        context_->convection_side != NusseltSide::kAsIs && !context_->convection_side_frozen;
  }

  /// Valves shut (coast, rest): the gas and the wall exchange heat at constant volume (the gas
  /// losing the leak, if any).
  int WallRest(const double* x, double* xdot) {
    if (tank.Outside(x)) return 1;
    const double outflow_kg_per_s = leak ? Leak(x, xdot) : 0.0;
    const double heating = wall->Terms(tank, *context_, x, outflow_kg_per_s, xdot);
    if (!std::isfinite(heating)) return Refuse(x);
    const TankRates rates = tank.Rates(x, outflow_kg_per_s, heating);
    if (leak) xdot[tank.mass] = rates.mass_kg_per_s;
    xdot[tank.temperature] = rates.temperature_K_per_s;
    if (!std::isfinite(xdot[tank.temperature])) return Refuse(x);
    return 0;
  }

  /// A state outside the equation of state's validity: say which (for the error the integrator
  /// will end with if no smaller step avoids it) and ask for a smaller step. Never throws.
  int Refuse(const double* x) {
    try {
      std::optional<std::string> problem = tank.Problem(x);
      refused_in_dome_ = problem && tank.InDome(x);
      const Mode& mode = context_->mode;
      const bool jet = mode.phase == Phase::kFirstJet || mode.phase == Phase::kSecondJet;
      if (!problem && jet && nozzle.isenthalpic && nozzle.law.choked_at_gas_temperature) {
        const double inlet_pressure_Pa = mode.feed == Feed::kRegulated ? feed.feed.regulated_pressure_Pa
                                                                        : feed.InletPressure(mode.feed, tank.Pressure(x));
        problem = OutletStateProblem(tank.gas, x[tank.mass], x[tank.temperature], tank.volume_m3, inlet_pressure_Pa);
      }
      invalid_state_ = problem.value_or("a state outside the equation of state's validity");
    } catch (...) {
      invalid_state_ = "a state outside the equation of state's validity";
      refused_in_dome_ = false;
    }
    return 1;
  }

  static constexpr std::size_t kMaxWitnesses = 9;
  ReplayContext* context_ = nullptr;
  std::array<bool, kMaxWitnesses> watched_{};        // per witness: evaluated in this mode
  std::array<WitnessOwner, kMaxWitnesses> owners_{};  // per witness: whose it is
  int feed_witnesses_ = FeedBlock::kWitnessCount;    // the feed's, the table's first (DeclareWitnesses)
  int control_witness_ = -1;                          // turn_stopped's index, if declared
  int wall_witness_ = -1;                             // convection_turbulent's index, if declared
  int activity_witness_ = -1;                         // activity_x's index, if declared
  std::array<double, 3> hold_error_{}, hold_rate_{};  // a hold's coast: the state's, for its witnesses
  std::array<double, 3> floor_momentum_{};            // a detumble's jet with ramps: FloorMomentum at the state
  OutletGuess outlet_guess_;   // the last isenthalpic outlet state (a Newton start only)
  OutletGuess saved_outlet_guess_;  // SaveScratch's
  std::string invalid_state_;  // why the last right-hand side was refused
  bool refused_in_dome_ = false;  // that state: the tank gas inside the two-phase dome
};

}  // namespace coldgas::sim
