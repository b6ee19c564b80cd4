// The replay's blocks (sim/blocks/) on plain parameter structs, without a scenario file: each
// block's rates against its model function or the closed form it stands for, and a plant composed
// of them by hand (tank + feed + nozzle + one axis, the default design's numbers) flying one
// correction against the report's closed forms. A wall built to chatter (its witness switching
// side after side at Ra = 1e9) ends its phase within the simulator's bound on work.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "models/attitude.hpp"
#include "models/feed.hpp"
#include "models/nozzle.hpp"
#include "models/real_gas.hpp"
#include "models/reference_gas.hpp"
#include "models/rigid_body.hpp"
#include "models/tank.hpp"
#include "models/wall_heat.hpp"
#include "sim/blocks/attitude.hpp"
#include "sim/blocks/feed.hpp"
#include "sim/blocks/leak.hpp"
#include "sim/blocks/nozzle.hpp"
#include "sim/blocks/tank.hpp"
#include "sim/blocks/wall.hpp"
#include "sim/plant.hpp"
#include "sim/profiles/open_loop.hpp"
#include "sim/recorders.hpp"
#include "sim/rests.hpp"
#include "sim/simulator.hpp"

namespace coldgas::sim {
namespace blocks_test {

// The default design (scenarios/default.toml sized: `coldgas size --json`), as plain numbers.
constexpr double kVolume_m3 = 0.010277816406354723;
constexpr double kInitialMass_kg = 2.0207188741392876;
constexpr double kTemperature_K = 273.0;
constexpr double kGasConstant = 296.76, kHeatCapacityRatio = 1.4;
constexpr double kRegulated_Pa = 3e5, kFinal_Pa = 312558.5681350121, kLineRatio = 1.0418618937833737;
constexpr double kThroatArea_m2 = 1.5165721750596108e-06, kExitMach = 11.68903335926676;
constexpr double kLambda = 0.9829629131445341, kThrust_N = 0.8, kMassFlow_kg_per_s = 0.0011050332609810003;
constexpr double kFiring_s = 0.44801840939581294, kCoast_s = 0.024330867701303993;
constexpr double kInertia_kgm2 = 9.7, kArm_m = 0.5, kNozzlesPerJet = 2.0;

double Relative(double value, double reference) { return std::abs(value - reference) / std::abs(reference); }
long double Ulp(double value) { return std::nextafter(value, INFINITY) - value; }

TankBlock<IdealGas> DefaultTank(StateLayout& layout) {
  TankBlock<IdealGas> tank;
  tank.gas = {kGasConstant, kHeatCapacityRatio};
  tank.volume_m3 = kVolume_m3;
  tank.initial_temperature_K = kTemperature_K;
  tank.initial_gas_mass_kg = kInitialMass_kg;
  tank.exhausted_mass_kg = 1e-9 * kInitialMass_kg;
  tank.Declare(layout, 1e-12 * kInitialMass_kg, 1e-12 * kTemperature_K);
  return tank;
}

FeedBlock DefaultFeed(const NozzleFlowLaw& law) {
  FeedBlock feed;
  feed.feed = {kRegulated_Pa, kFinal_Pa, kLineRatio};
  feed.cutoff_pressure_Pa = CutoffPressure(law);
  return feed;
}

NozzleFlowLaw DefaultLaw(double ambient_Pa, bool stagnation) {
  return MakeNozzleFlowLaw(kThroatArea_m2, kExitMach, ambient_Pa, kLambda, kHeatCapacityRatio, kGasConstant, kTemperature_K,
                           kRegulated_Pa, kThrust_N, kMassFlow_kg_per_s, stagnation);
}

// The tank: dm/dt = -outflow and, for the perfect gas, dT/dt = (k-1) T (dm/dt)/m + q (eq. 2.38's
// isentrope, and the wall's heating): the block's rates are these to the last bit (the same
// expression). The reference gas: m c_v dT/dt = (h - u - rho (du/drho)_T) dm/dt + q m c_v, from
// the reference equation's state at (m/V, T), to 1e-12 (the derivatives' rounding).
TEST(Blocks, TankRatesAreTheFirstLaw) {
  StateLayout layout;
  const TankBlock<IdealGas> tank = DefaultTank(layout);
  ASSERT_EQ(layout.size(), 2);
  const double x[2] = {1.5, 260.0};
  const TankRates rates = tank.Rates(x, 0.002, 0.01);
  EXPECT_EQ(rates.mass_kg_per_s, -0.002);
  EXPECT_EQ(rates.temperature_K_per_s, (kHeatCapacityRatio - 1.0) * 260.0 * -0.002 / 1.5 + 0.01);
  EXPECT_EQ(tank.Pressure(x), 1.5 * kGasConstant * 260.0 / kVolume_m3);
  EXPECT_TRUE(tank.Outside(std::array<double, 2>{0.0, 260.0}.data()));

  TankBlock<ReferenceGas> real;
  real.gas = ReferenceGas{&FluidOf(Gas::kNitrogen)};
  real.volume_m3 = kVolume_m3;
  StateLayout real_layout;
  real.Declare(real_layout, 1.0, 1.0);
  const TankRates r = real.Rates(x, 0.002, 0.01);
  const FluidState s = StateFromDensityTemperature(FluidOf(Gas::kNitrogen), 1.5 / kVolume_m3, 260.0);
  const double rho = 1.5 / kVolume_m3;
  const double expected = (s.enthalpy_J_per_kg - s.internal_energy_J_per_kg - rho * s.du_drho_at_constant_T_J_m3_per_kg2) *
                              -0.002 / (1.5 * s.cv_J_per_kgK) + 0.01;
  EXPECT_LT(Relative(r.temperature_K_per_s, expected), 1e-12);
}

// The feed: what each jet watches, the witnesses' values and the feed a jet gets at its start
// (models/feed.hpp), at the tank states either side of p_f and of the cutoff.
TEST(Blocks, FeedWitnessesAndTheFeedAJetGets) {
  const NozzleFlowLaw law = DefaultLaw(1.0, false);  // an ambient pressure: a cutoff p_0c > 0 (638 Pa)
  const FeedBlock feed = DefaultFeed(law);
  ASSERT_GT(feed.cutoff_pressure_Pa, 0.0);
  // (The fourth, lowest_temperature, is the reference gas's: none for the perfect gas.)
  EXPECT_EQ(feed.Watched(Feed::kRegulated), (std::array<bool, 4>{true, true, false, false}));
  EXPECT_EQ(feed.Watched(Feed::kUnregulated), (std::array<bool, 4>{false, true, true, false}));
  EXPECT_EQ(feed.Watched(Feed::kExhausted), (std::array<bool, 4>{false, false, false, false}));
  StateLayout layout;
  const TankBlock<IdealGas> tank = DefaultTank(layout);
  const double x[2] = {0.5, 270.0};
  const double p = tank.Pressure(x);
  EXPECT_EQ(feed.Value(FeedBlock::kRegulatorDropout, tank, x), p / kFinal_Pa - 1.0);
  EXPECT_EQ(feed.Value(FeedBlock::kMassFloor, tank, x), (0.5 - tank.exhausted_mass_kg) / kInitialMass_kg);
  EXPECT_EQ(feed.Value(FeedBlock::kThrustCutoff, tank, x), (p / kLineRatio - feed.cutoff_pressure_Pa) / kRegulated_Pa);
  EXPECT_EQ(feed.At(kFinal_Pa, false), Feed::kRegulated);
  ASSERT_LT(feed.cutoff_pressure_Pa * kLineRatio, 0.01 * kFinal_Pa);
  EXPECT_EQ(feed.At(0.5 * kFinal_Pa, false), Feed::kUnregulated);
  EXPECT_EQ(feed.At(0.999 * feed.cutoff_pressure_Pa * kLineRatio, false), Feed::kExhausted);
  EXPECT_EQ(feed.At(kFinal_Pa, true), Feed::kExhausted);
}

// The reference gas's floor (lowest_temperature): T/T_floor - 1, T_floor = 1.001 T_min (the
// nitrogen's triple point, 63.151 K), zero there and negative below; watched in unregulated jets,
// and in regulated ones only where p_f is below twice the vapour pressure at T_floor (a gas at
// T_floor is below it; nitrogen's triple point is at 12.523 kPa, Span et al. 2000, the ancillary
// curve there within 0.1 % of it; the default p_f is 3.1 bar); a tank at or below it counts as empty.
TEST(Blocks, FeedLowestTemperatureWitness) {
  const Fluid& nitrogen = FluidOf(Gas::kNitrogen);
  FeedBlock feed = DefaultFeed(DefaultLaw(0.0, false));
  feed.lowest_temperature_K = nitrogen.minimum_temperature_K * (1.0 + kLowestTemperatureMargin);
  feed.lowest_temperature_vapour_pressure_Pa = EvaluateAncillary(nitrogen.saturation_pressure, feed.lowest_temperature_K);
  EXPECT_NEAR(EvaluateAncillary(nitrogen.saturation_pressure, nitrogen.minimum_temperature_K), 12.523e3, 12.523);
  EXPECT_GT(feed.lowest_temperature_vapour_pressure_Pa, 12.523e3);  // p_sigma rises with T
  EXPECT_EQ(feed.Watched(Feed::kRegulated), (std::array<bool, 4>{true, true, false, false}));
  EXPECT_EQ(feed.Watched(Feed::kUnregulated), (std::array<bool, 4>{false, true, false, true}));
  EXPECT_EQ(feed.Watched(Feed::kExhausted), (std::array<bool, 4>{false, false, false, false}));
  FeedBlock low = feed;  // a regulator holding p_0b down to 20 kPa: the floor is within a regulated jet's reach
  low.feed.final_pressure_Pa = 2e4;
  EXPECT_TRUE(low.Watched(Feed::kRegulated)[FeedBlock::kLowestTemperature]);
  TankBlock<ReferenceGas> tank;
  tank.gas = ReferenceGas{&nitrogen};
  tank.volume_m3 = kVolume_m3;
  StateLayout layout;
  tank.Declare(layout, 1.0, 1.0);
  const double at_floor[2] = {1e-3, feed.lowest_temperature_K};
  EXPECT_EQ(feed.Value(FeedBlock::kLowestTemperature, tank, at_floor), 0.0);
  const double above[2] = {1e-3, 2.0 * feed.lowest_temperature_K};
  EXPECT_EQ(feed.Value(FeedBlock::kLowestTemperature, tank, above), 1.0);
  EXPECT_TRUE(feed.AtLowestTemperature(feed.lowest_temperature_K));
  EXPECT_FALSE(feed.AtLowestTemperature(std::nextafter(feed.lowest_temperature_K, 1e3)));
  EXPECT_FALSE(DefaultFeed(DefaultLaw(0.0, false)).AtLowestTemperature(1.0));  // the perfect gas: no floor
}

// The nozzle: the design point while regulated (F_e and the sized flow), the affine law off it
// at p_0 = p/(p_f/p_0b) (eq. 4.2, 4.45), nothing once exhausted; with the isenthalpic regulator
// and the stagnation flow, T_0 is the throttled gas's.
TEST(Blocks, NozzleFlowIsTheFlowLaw) {
  const NozzleFlowLaw law = DefaultLaw(0.0, true);
  const FeedBlock feed = DefaultFeed(law);
  StateLayout layout;
  const TankBlock<IdealGas> tank = DefaultTank(layout);
  NozzleBlock<IdealGas> nozzle;
  nozzle.law = law;
  nozzle.nozzles_per_jet = kNozzlesPerJet;
  const double x[2] = {0.02, 265.0};
  const NozzleFlow regulated = nozzle.Flow(feed, tank, Feed::kRegulated, x);
  EXPECT_EQ(regulated.thrust_N, DesignPointFlow(law, 265.0).thrust_N);
  EXPECT_EQ(regulated.mass_flow_kg_per_s, law.choked_flow_coefficient * kRegulated_Pa / std::sqrt(265.0));
  const NozzleFlow unregulated = nozzle.Flow(feed, tank, Feed::kUnregulated, x);
  const double p0 = tank.Pressure(x) / kLineRatio;
  EXPECT_EQ(unregulated.thrust_N, law.thrust_per_pressure_m2 * p0 - law.thrust_offset_N);
  EXPECT_EQ(unregulated.mass_flow_kg_per_s, law.choked_flow_coefficient * p0 / std::sqrt(265.0));
  EXPECT_EQ(nozzle.Flow(feed, tank, Feed::kExhausted, x).thrust_N, 0.0);

  NozzleBlock<ReferenceGas> throttled;
  throttled.law = law;
  throttled.isenthalpic = true;
  TankBlock<ReferenceGas> real;
  real.gas = ReferenceGas{&FluidOf(Gas::kNitrogen)};
  real.volume_m3 = kVolume_m3;
  StateLayout real_layout;
  real.Declare(real_layout, 1.0, 1.0);
  const double full[2] = {1.8, 273.0};
  const double t0 = IsenthalpicOutletTemperature(real.gas, 1.8, 273.0, kVolume_m3, kRegulated_Pa, nullptr);
  EXPECT_LT(t0, 273.0 - 10.0);  // Joule-Thomson: ~150 bar of nitrogen throttled to 3 bar cools by tens of K
  EXPECT_EQ(throttled.StagnationTemperature(real, full, kRegulated_Pa, nullptr), t0);
}

// The wall: C_w dT_w/dt = G (T_s - T_w) - H (T_w - T), H = s_h h A of models/wall_heat.hpp at
// the context's film, the ledger's rates and the gas's heating q = H (T_w - T)/(m c_v); the
// energy the two exchange cancels: C_w dT_w/dt + m c_v q = G (T_s - T_w) to rounding.
TEST(Blocks, WallRatesExchangeTheHeatTheyShould) {
  StateLayout layout;
  const TankBlock<IdealGas> tank = DefaultTank(layout);
  WallBlock<IdealGas> wall;
  wall.heat_capacity_J_per_K = 2600.0;
  wall.inner = {0.23, 0.27, 1.0};
  wall.wall_to_structure_W_per_K = 0.5;
  wall.structure_temperature_K = kTemperature_K;
  wall.transport = &FluidOf(Gas::kNitrogen);
  wall.perfect_gas_cp_J_per_kgK = kHeatCapacityRatio * kGasConstant / (kHeatCapacityRatio - 1.0);
  wall.perfect_gas_cv_J_per_kgK = kGasConstant / (kHeatCapacityRatio - 1.0);
  wall.Declare(layout, 1.0, 1.0);
  ASSERT_EQ(layout.size(), 6);
  std::vector<double> x = {1.9, 271.0, 272.5, 0.0, 0.0, 0.0};
  ReplayContext context;
  context.film = wall.Film(tank, x.data());
  std::vector<double> xdot(6, 0.0);
  const double heating = wall.Terms(tank, context, x.data(), 0.001, xdot.data());
  const double h = InnerConductance_W_per_K(wall.inner, context.film, NusseltSide::kAsIs, 272.5, 271.0);
  const double to_gas_W = h * (272.5 - 271.0);
  const double from_structure_W = 0.5 * (kTemperature_K - 272.5);
  EXPECT_EQ(xdot[2], (from_structure_W - to_gas_W) / 2600.0);
  EXPECT_EQ(xdot[3], from_structure_W);
  EXPECT_EQ(xdot[5], to_gas_W);
  const double gas_capacity = 1.9 * kGasConstant / (kHeatCapacityRatio - 1.0);
  EXPECT_LT(Relative(heating, to_gas_W / gas_capacity), 1e-15);
  EXPECT_LT(std::abs(2600.0 * xdot[2] + gas_capacity * heating - from_structure_W), 1e-12 * std::abs(to_gas_W));
  EXPECT_EQ(xdot[4], 1.9 * 0.0 + kHeatCapacityRatio * kGasConstant / (kHeatCapacityRatio - 1.0) * 271.0 * 0.001);
}

// The attitude: one axis, domega/dt = (+-(N_b/2) F R_a + tau_d)/I (eq. 2.1-2.5); three axes at
// rest, the couples about a give I domega/dt = (N_b/2) F R_a a + tau_d (Euler's equations with
// omega = 0); explicit nozzles integrate their net force in the inertial frame as the impulse.
TEST(Blocks, AttitudeRatesAreTheCouplesTorque) {
  SingleAxisBlock axis;
  axis.axis.inertia_kgm2 = kInertia_kgm2;
  axis.arm_m = kArm_m;
  axis.nozzles_per_jet = kNozzlesPerJet;
  axis.disturbance_torque_Nm = 1e-5;
  StateLayout layout;
  axis.Declare(layout, 1.0, 1.0, 1.0);
  const double x[2] = {0.01, 0.02};
  double xdot[2];
  ReplayContext context;
  axis.JetRates(context, x, 0, kThrust_N, xdot);
  EXPECT_EQ(xdot[0], 0.02);
  EXPECT_EQ(xdot[1], (kNozzlesPerJet * kThrust_N * kArm_m + 1e-5) / kInertia_kgm2);
  axis.JetRates(context, x, 1, kThrust_N, xdot);
  EXPECT_EQ(xdot[1], (-kNozzlesPerJet * kThrust_N * kArm_m + 1e-5) / kInertia_kgm2);

  RigidBodyBlock body;
  Eigen::Matrix3d inertia;
  inertia << 9.7, 0.2, -0.1, 0.2, 9.2, 0.05, -0.1, 0.05, 9.7;
  body.body = MakeRigidBody(inertia);
  body.correction_axis = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  body.couple_axis = body.correction_axis;  // thrusters.couple_axis = "correction" (the default)
  body.disturbance_body_Nm = Eigen::Vector3d(1e-6, 0.0, -2e-6);
  body.arm_m = kArm_m;
  body.nozzles_per_jet = kNozzlesPerJet;
  StateLayout body_layout;
  body.Declare(body_layout, 1.0, 1.0, 1.0);
  ASSERT_EQ(body_layout.size(), 6);
  const std::vector<double> at_rest(6, 0.0);
  std::vector<double> rates(6, 0.0);
  body.JetRates(context, at_rest.data(), 0, kThrust_N, rates.data());
  const Eigen::Vector3d torque = kNozzlesPerJet * kThrust_N * kArm_m * body.correction_axis + body.disturbance_body_Nm;
  const Eigen::Vector3d expected = inertia.inverse() * torque;
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(rates[3 + i] - expected[i]), 1e-15) << i;

  RigidBodyBlock nozzles = body;
  nozzles.explicit_layout = true;
  nozzles.jet_torque_per_N[0] = Eigen::Vector3d(0.0, 0.0, 1.0);
  nozzles.jet_force_per_N[0] = Eigen::Vector3d(0.0, 0.3, 0.0);
  StateLayout nozzle_layout;
  nozzles.Declare(nozzle_layout, 1.0, 1.0, 1.0);
  ASSERT_EQ(nozzle_layout.size(), 9);
  std::vector<double> state(9, 0.0), state_rates(9, 0.0);
  state[0] = 0.4;  // turned 0.4 rad about x: the body's y is the inertial (0, cos, sin)
  nozzles.JetRates(context, state.data(), 0, kThrust_N, state_rates.data());
  EXPECT_LT(std::abs(state_rates[6] - 0.0), 1e-16);
  EXPECT_LT(std::abs(state_rates[7] - 0.3 * kThrust_N * std::cos(0.4)), 1e-15);
  EXPECT_LT(std::abs(state_rates[8] - 0.3 * kThrust_N * std::sin(0.4)), 1e-15);
}

/// A plant composed by hand of a perfect-gas tank, the feed, the nozzles and one axis (the
/// default design at the design mass flow; no wall), as MakePlant composes it from a scenario.
std::unique_ptr<Plant<IdealGas>> DefaultPlant() {
  auto plant = std::make_unique<Plant<IdealGas>>();
  plant->tank = DefaultTank(plant->layout);
  plant->nozzle.law = DefaultLaw(0.0, false);
  plant->nozzle.nozzles_per_jet = kNozzlesPerJet;
  plant->feed = DefaultFeed(plant->nozzle.law);
  auto axis = std::make_unique<SingleAxisBlock>();
  axis->axis.inertia_kgm2 = kInertia_kgm2;
  axis->arm_m = kArm_m;
  axis->nozzles_per_jet = kNozzlesPerJet;
  axis->Declare(plant->layout, 1e-12 * 0.01745, 1e-12 * 0.0369, 0.0);
  plant->attitude = std::move(axis);
  plant->DeclareWitnesses();
  return plant;
}

// One correction of the hand-composed plant, flown by the open-loop profile on the simulator,
// against the report's closed forms for the perfect gas at the design flow (sec. 2.1-2.2): the
// angle alpha t_1 (t_1 + t_d), alpha = (N_b/2) F R_a / I (eq. 2.1-2.12); the gas N_b mdot t_1;
// the isentrope T = T_i (m/m_i)^(k-1) (eq. 2.38). The attitude is a polynomial in t the
// explicit method integrates exactly, and the gas linear in t: 1e-13 relative is rounding (the
// mass's ~1e-15 per step over a correction of 3 steps; T's power law to the tolerance 1e-12 of
// one step, a few steps each).
TEST(Blocks, AComposedPlantFliesTheReportsCorrection) {
  std::unique_ptr<Plant<IdealGas>> plant = DefaultPlant();
  MemoryRecorder recorder;
  SimulatorOptions options;
  Simulator<IdealGas> simulator(*plant, options, recorder);
  Rests<IdealGas> rests(simulator, {});
  OpenLoopCorrection<IdealGas> correction(simulator, rests, kFiring_s, kCoast_s, true);
  ReplayContext context;
  context.x = {kInitialMass_kg, kTemperature_K, 0.0, 0.0};
  simulator.Reinit(context, 0.0);
  const CorrectionOutcome flown = FlyProfile(correction, simulator, rests, context, 0.0, 2.0 * kFiring_s + kCoast_s);
  EXPECT_TRUE(flown.regulated);
  EXPECT_EQ(flown.end_s, 2.0 * kFiring_s + kCoast_s);
  const double alpha = kNozzlesPerJet * kThrust_N * kArm_m / kInertia_kgm2;
  EXPECT_LT(Relative(context.x[2], alpha * kFiring_s * (kFiring_s + kCoast_s)), 1e-13);
  EXPECT_LT(std::abs(context.x[3]), 1e-13 * alpha * kFiring_s);
  const double mass_kg = kInitialMass_kg - 2.0 * kNozzlesPerJet * kMassFlow_kg_per_s * kFiring_s;
  EXPECT_LT(Relative(context.x[0], mass_kg), 1e-13);
  EXPECT_LT(Relative(context.x[1], kTemperature_K * std::pow(mass_kg / kInitialMass_kg, kHeatCapacityRatio - 1.0)), 1e-11);
  // The rest re-warms to T_i ("equilibrium").
  rests.Fly(context, flown.end_s, 63072.0);
  EXPECT_EQ(context.x[1], kTemperature_K);
}

// A profile written against the one interface (sim/profiles/profile.hpp) in a few lines, as a new
// activity would be: one jet commanded open for t_1, then done. The one driver (FlyProfile) asks
// it for its phases and tells it how each ended.
class OneJetProfile final : public ProfileOf<OneJetProfile, IdealGas, CorrectionOutcome> {
 public:
  explicit OneJetProfile(double firing_s) : firing_s_(firing_s) {}
  void Begin(ReplayContext&, double, double) {
    phases_ = 0;
    outcome_ = CorrectionOutcome{};
  }
  PlannedPhase NextPhase(ReplayContext&) {
    if (phases_ > 0) return {};  // done
    return {PlannedPhase::Kind::kJet, Phase::kFirstJet, 0.0, firing_s_};
  }
  void OnPhaseEnd(ReplayContext&, const PhaseEnded& ended) {
    ++phases_;
    outcome_.regulated = ended.regulated;
    outcome_.end_s = ended.end_s;
  }
  CorrectionOutcome End(ReplayContext&) { return outcome_; }
  int phases() const { return phases_; }

 private:
  double firing_s_;
  int phases_ = 0;
  CorrectionOutcome outcome_;
};

// That one-jet profile, run by the driver on the hand-composed plant, against the report's closed
// forms for the perfect gas at the design flow (sec. 2.1): after one jet of t_1 the rate alpha t_1
// and the angle alpha t_1^2 / 2, alpha = (N_b/2) F R_a / I (eq. 2.1); the gas N_b mdot t_1; the
// isentrope T = T_i (m/m_i)^(k-1) (eq. 2.38). Tolerances as the correction's above (the attitude a
// polynomial the explicit method integrates exactly, the gas linear in t: 1e-13 is rounding).
// Flown twice: Begin resets the schedule, the second jet starts where the first left the state
// (the rate 2 alpha t_1, the angle alpha (2 t_1)^2 / 2: the same acceleration on).
TEST(Blocks, AProfileWrittenAgainstTheInterfaceRunsThroughTheDriver) {
  std::unique_ptr<Plant<IdealGas>> plant = DefaultPlant();
  MemoryRecorder recorder;
  SimulatorOptions options;
  Simulator<IdealGas> simulator(*plant, options, recorder);
  Rests<IdealGas> rests(simulator, {});
  OneJetProfile profile(kFiring_s);
  ReplayContext context;
  context.x = {kInitialMass_kg, kTemperature_K, 0.0, 0.0};
  simulator.Reinit(context, 0.0);
  const double alpha = kNozzlesPerJet * kThrust_N * kArm_m / kInertia_kgm2;
  for (int n = 1; n <= 2; ++n) {
    // The first by the driver on the class, the second as the ledger holds a profile (Profile::Fly).
    CorrectionProfile<IdealGas>& held = profile;
    const CorrectionOutcome flown = n == 1 ? FlyProfile(profile, simulator, rests, context, 0.0, kFiring_s)
                                           : held.Fly(simulator, rests, context, 0.0, kFiring_s);
    EXPECT_EQ(profile.phases(), 1);
    EXPECT_TRUE(flown.regulated);
    EXPECT_EQ(flown.end_s, kFiring_s);
    const double t_s = n * kFiring_s;  // the jets' time so far, from rest
    EXPECT_LT(Relative(context.x[3], alpha * t_s), 1e-13) << "jet " << n;
    EXPECT_LT(Relative(context.x[2], 0.5 * alpha * t_s * t_s), 1e-13) << "jet " << n;
    const double mass_kg = kInitialMass_kg - n * kNozzlesPerJet * kMassFlow_kg_per_s * kFiring_s;
    EXPECT_LT(Relative(context.x[0], mass_kg), 1e-13) << "jet " << n;
    EXPECT_LT(Relative(context.x[1], kTemperature_K * std::pow(mass_kg / kInitialMass_kg, kHeatCapacityRatio - 1.0)),
              1e-11)
        << "jet " << n;
  }
}

// A coast's leaking tank in closed form (Plant::LeakCoastInClosedForm) against the solution of
// dm/dt = -c m T, dT/dt = (k-1) T (dm/dt)/m written out here in long double (x87's 64-bit
// mantissa, ~1e-19 relative): with z = (k-1) c T_0 t, m = m_0 (1 + z)^(-1/(k-1)) through
// expm1l(-log1pl(z)/(k-1)), T = T_0/(1 + z). At the default's z ~ 6e-12 (the 1e-3 scc/s leak over
// its 24 ms coast: the series), either side of the series' limit 2^-24, and z = 0.1 (libm's
// log1p and expm1). Tolerances: the leaked gas within 1e-15 relative (a few roundings of the
// series or of the two libm calls, ~1 ulp each), m and T within 2 ulps (their one subtraction),
// and the isentrope T m^(1-k) held to 1e-15.
TEST(Blocks, ALeakingCoastsClosedFormIsTheIsentropicDischarge) {
  std::unique_ptr<Plant<IdealGas>> plant = DefaultPlant();
  LeakBlock& leak = plant->leak.emplace();
  leak.Declare(plant->layout, 1e-12 * kInitialMass_kg);
  leak.per_kg_kelvin = 1.25e-9 / (kInitialMass_kg * kTemperature_K);  // mdot_0 = 1.25e-9 kg/s at (m_0, T_0)
  const double k = kHeatCapacityRatio;
  const long double a = 1.0L / (static_cast<long double>(k) - 1.0L);
  for (const double z : {6e-12, 0.99 * kLeakCoastSeriesLimit, 1.01 * kLeakCoastSeriesLimit, 0.1}) {
    SCOPED_TRACE(z);
    const double duration_s = z / ((k - 1.0) * leak.per_kg_kelvin * kTemperature_K);
    std::vector<double> x = {kInitialMass_kg, kTemperature_K, 0.0, 0.0, 0.0};
    plant->LeakCoastInClosedForm(duration_s, x.data());
    const long double zl = (static_cast<long double>(k) - 1.0L) * leak.per_kg_kelvin * kTemperature_K * duration_s;
    const long double leaked = -static_cast<long double>(kInitialMass_kg) * std::expm1l(-a * std::log1pl(zl));
    const long double mass = static_cast<long double>(kInitialMass_kg) - leaked;
    const long double temperature = static_cast<long double>(kTemperature_K) / (1.0L + zl);
    EXPECT_LT(std::abs(static_cast<long double>(x[4]) / leaked - 1.0L), 1e-15L);
    EXPECT_LE(std::abs(static_cast<long double>(x[0]) - mass), 2.0L * Ulp(kInitialMass_kg));
    EXPECT_LE(std::abs(static_cast<long double>(x[1]) - temperature), 2.0L * Ulp(kTemperature_K));
    const double isentrope = x[1] * std::pow(x[0], 1.0 - k), start = kTemperature_K * std::pow(kInitialMass_kg, 1.0 - k);
    EXPECT_LT(Relative(isentrope, start), 1e-15);
  }
}

// A rest's leak ("equilibrium": at T_i over the whole rest, sim/rests.hpp LeakAtConstantTemperature)
// on the hand-composed plant, against the exact solution m' = m exp(-u), u = t (mdot_0/p_0) R T/V,
// written out in long double (64-bit mantissa, 5e-20 relative): the leak's ledger (the state
// m_leak) is -m expm1l(-u), at the default's 1e-3 scc/s over a rest of the default mission (u =
// 3.9e-5), a short rest of 0.17 s (u = 1e-10) and a long one of 185 days (u = 1e-2). Tolerance 2e-15
// of the leak: u in double is 6 roundings (the rest's t_end - t_begin, mdot_0/p_0, R, T, V, t: 3
// ulps), expm1 and the product one and a half, 4.5 ulps = 1e-15 at most. Before the fix the ledger was m - m exp(-u): a rounding of m (2.2e-16 of
// 2 kg) against m u, 5e-12 of the leak at u = 4e-5 (seen failing), 1e-6 at u = 1e-10. The gas
// left within 2 ulps of m exp(-u) (its exp and product, 1.5 ulps), and m' + leak = m to 2 ulps.
TEST(Blocks, ARestsLeakKeepsItsDigits) {
  std::unique_ptr<Plant<IdealGas>> plant = DefaultPlant();
  LeakBlock& leak = plant->leak.emplace();
  leak.Declare(plant->layout, 1e-12 * kInitialMass_kg);
  leak.reference_mass_flow_kg_per_s = 1.25e-9;  // 1e-3 scc/s of nitrogen
  leak.reference_pressure_Pa = kInitialMass_kg * kGasConstant * kTemperature_K / kVolume_m3;
  MemoryRecorder recorder;
  SimulatorOptions options;
  Simulator<IdealGas> simulator(*plant, options, recorder);
  Rests<IdealGas> rests(simulator, {});
  const double correction_s = 2.0 * kFiring_s + kCoast_s;
  for (const double rest_s : {63072.0 - correction_s, 0.17, 1.6e7}) {
    SCOPED_TRACE(rest_s);
    ReplayContext context;
    context.x = {kInitialMass_kg, kTemperature_K, 0.0, 0.0, 0.0};
    rests.Fly(context, correction_s, correction_s + rest_s);
    const long double duration = static_cast<long double>(correction_s + rest_s) - correction_s;
    const long double u = static_cast<long double>(leak.reference_mass_flow_kg_per_s) / leak.reference_pressure_Pa *
                          kGasConstant * kTemperature_K / kVolume_m3 * duration;
    const long double leaked = -static_cast<long double>(kInitialMass_kg) * std::expm1l(-u);
    EXPECT_LT(std::abs(static_cast<long double>(context.x[4]) / leaked - 1.0L), 2e-15L) << "u = " << static_cast<double>(u);
    EXPECT_LE(std::abs(static_cast<long double>(context.x[0]) - kInitialMass_kg * std::exp(-u)), 2.0L * Ulp(kInitialMass_kg));
    EXPECT_LE(std::abs(static_cast<long double>(context.x[0]) + context.x[4] - kInitialMass_kg), 2.0L * Ulp(kInitialMass_kg));
    EXPECT_EQ(context.x[1], kTemperature_K);
  }
}

// The reference gas's rest (models/leak.hpp IsothermalLeakOver: Simpson's rule on ln m) against
// the exact solution of dm/dt = -k p(m, T) at constant T: the leak L with int_0^L ds / (k p(m - s))
// = t, the integral by 8-point Gauss-Legendre in long double (p smooth over the 1e-10..1e-2 of m
// leaked: its error far below 1e-19), L by Newton. p is the equation's in double (~1e-16 relative
// noise, averaged by the quadrature). Nitrogen at 273 K, 2.02 kg in the default tank (160 bar,
// d ln z / d ln m ~ 0.3), the default leak over a rest (u = 4e-5, one piece), a long rest (1e-2,
// 100 pieces) and a short one (1e-7). Tolerance 4e-15 of the leak: the rounding of the rates
// (~1e-16 each, the pressure's) and of the pieces' sum; Simpson's error ~3e-4 u^3 per piece of
// decay u (3.3e-13 measured with pieces of 1e-3: why they are 1e-4). The gas left within 2 ulps of
// m per piece (each an exp and a product). The midpoint rule of before, m - m exp(-h k z(m_mid)),
// erred 2.4e-11 at u = 4e-5, 1.4e-8 at 1e-2 and 1e-9 at 1e-7 (its truncation and its difference
// of masses): seen failing.
TEST(Blocks, ARealGasRestsLeakIsTheExactSolution) {
  const ReferenceGas gas{&FluidOf(Gas::kNitrogen)};
  const double p0 = TankPressure(gas, kInitialMass_kg, kTemperature_K, kVolume_m3);
  const double per_Pa = 1.25e-9 / p0;
  const auto inverse_flow = [&](long double m) {
    return 1.0L / (static_cast<long double>(per_Pa) * TankPressure(gas, static_cast<double>(m), kTemperature_K, kVolume_m3));
  };
  // 8-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz and Stegun Table 25.4).
  const long double nodes[4] = {0.183434642495649804939L, 0.525532409916328985818L, 0.796666477413626739592L,
                                0.960289856497536231684L};
  const long double weights[4] = {0.362683783378361982965L, 0.313706645877887287338L, 0.222381034453374470544L,
                                  0.101228536290376259153L};
  const auto time_to_leak = [&](long double leaked) {  // int_0^L ds / (k p(m - s))
    long double sum = 0.0L;
    for (int i = 0; i < 4; ++i) {
      for (const long double sign : {-1.0L, 1.0L}) {
        sum += weights[i] * inverse_flow(kInitialMass_kg - 0.5L * leaked * (1.0L + sign * nodes[i]));
      }
    }
    return 0.5L * leaked * sum;
  };
  const double first_rate = per_Pa * p0 / kInitialMass_kg;
  for (const double u : {3.9e-5, 1e-2, 1e-7}) {
    SCOPED_TRACE(u);
    const double duration_s = u / first_rate;
    const IsothermalLeak got = IsothermalLeakOver(gas, kVolume_m3, kTemperature_K, kInitialMass_kg, per_Pa, duration_s);
    long double leaked = kInitialMass_kg * static_cast<long double>(u);
    for (int i = 0; i < 6; ++i) {
      leaked -= (time_to_leak(leaked) - duration_s) / inverse_flow(kInitialMass_kg - leaked);
    }
    EXPECT_LT(std::abs(static_cast<long double>(got.leaked_kg) / leaked - 1.0L), 4e-15L);
    const long double pieces = std::max(1.0, std::ceil(u / kLeakPieceDecay));
    EXPECT_LE(std::abs(static_cast<long double>(got.left_kg) - (kInitialMass_kg - leaked)), 2.0L * pieces * Ulp(kInitialMass_kg));
  }
}

// The ramp's series (RampPowerMinusOne, RampLogOfRemainder) against long double's expm1l and
// log1pl (64-bit mantissa, 2^-64 = 5e-20 relative: a reference for a double) either side of
// kRampSeriesLimit, for the exponents the ramp takes, 1/s and (k-1)/s with s = (k+1)/2 (choked)
// or 1 (design), at k = 1.01, 1.4 and 1.7 (gas.heat_capacity_ratio's range). Below the limit the
// series' truncation is below 3e-18 (its first omitted term, d^4/5), and rounding is all that
// is left either side: measured at most 2.3e-16 relative (1 ulp of 2^-52 = 2.2e-16) over these
// cases, the bound 2 ulps (4.5e-16). A coefficient off by one part in 40 in the last term (c_3 =
// 0.2375 (p - 3), or the log's 1/4 as 0.2375) errs 2.9e-15 (2.7e-15) at 0.99 of the limit: seen failing.
TEST(Blocks, TheRampsSeriesIsTheBinomialPowerAndTheLog) {
  for (const double k : {1.01, 1.4, 1.7}) {
    for (const double s : {0.5 * (k + 1.0), 1.0}) {
      for (const double p : {1.0 / s, (k - 1.0) / s}) {
        for (const double d : {1e-6, 0.99 * kRampSeriesLimit, kRampSeriesLimit, 1.01 * kRampSeriesLimit, 0.1}) {
          SCOPED_TRACE(testing::Message() << "k " << k << " s " << s << " p " << p << " d " << d);
          const long double log = std::log1pl(-static_cast<long double>(d));
          const long double power = std::expm1l(static_cast<long double>(p) * log);
          EXPECT_LT(std::abs(RampPowerMinusOne(d, p) / power - 1.0L), 4.5e-16L);
          EXPECT_LT(std::abs(RampLogOfRemainder(d) / log - 1.0L), 4.5e-16L);
        }
      }
    }
  }
}

// A wall built to chatter: an inner coefficient 1000 times the correlation pins the gas to a wall
// that holds its temperature, and a film whose density puts Ra = 1e9 at the temperature
// difference the jet's cooling holds there: each side of the correlation's jump (+24 % in h)
// drives Ra back across it (a sliding mode). The simulator switches the side at each crossing, then (after
// kMaxConvectionSwitchesPerPhase) holds it: the phase ends, within its bound of roots, the side
// frozen once (before, such a jet returned root after root without end).
TEST(Blocks, AChatteringWitnessIsHeldWithinTheBoundOnWork) {
  std::unique_ptr<Plant<IdealGas>> plant = std::make_unique<Plant<IdealGas>>();
  plant->tank = DefaultTank(plant->layout);
  plant->nozzle.law = DefaultLaw(0.0, false);
  plant->nozzle.nozzles_per_jet = kNozzlesPerJet;
  plant->feed = DefaultFeed(plant->nozzle.law);
  auto axis = std::make_unique<SingleAxisBlock>();
  axis->axis.inertia_kgm2 = kInertia_kgm2;
  axis->arm_m = kArm_m;
  axis->nozzles_per_jet = kNozzlesPerJet;
  axis->Declare(plant->layout, 1e-12 * 0.01745, 1e-12 * 0.0369, 0.0);
  plant->attitude = std::move(axis);
  WallBlock<IdealGas>& wall = plant->wall.emplace();
  wall.heat_capacity_J_per_K = 1e9;  // the wall holds its temperature: all the heat the gas takes is the jet's cooling
  wall.inner = {0.23, 0.27, 1000.0};
  wall.structure_temperature_K = kTemperature_K;
  wall.transport = &FluidOf(Gas::kNitrogen);
  wall.perfect_gas_cp_J_per_kgK = kHeatCapacityRatio * kGasConstant / (kHeatCapacityRatio - 1.0);
  wall.perfect_gas_cv_J_per_kgK = kGasConstant / (kHeatCapacityRatio - 1.0);
  wall.Declare(plant->layout, 1e-12 * kTemperature_K, 1e-12 * 1.5e5);
  plant->DeclareWitnesses();

  ReplayContext context;
  context.x.assign(static_cast<std::size_t>(plant->layout.size()), 0.0);
  context.x[0] = kInitialMass_kg, context.x[1] = kTemperature_K, context.x[4] = kTemperature_K;
  context.film = wall.Film(plant->tank, context.x.data());
  // The jet cools the gas at (k-1) T mdot/m; pinned, T_w - T = m c_v |dT/dt| / H. The film's
  // density sets Ra = 1e9 at that difference with H of the turbulent side's h at Ra = 1e9
  // (Nu = 130), between the two sides' pinned differences (the sub-turbulent Nu = 104.9 holds a
  // larger one): so each side puts Ra on the other's.
  const double cooling_K_per_s =
      (kHeatCapacityRatio - 1.0) * kTemperature_K * kNozzlesPerJet * kMassFlow_kg_per_s / kInitialMass_kg;
  const double gas_capacity = kInitialMass_kg * wall.perfect_gas_cv_J_per_kgK;
  const double conductance = 1000.0 * 117.0 * context.film.thermal_conductivity_W_per_mK / 0.27 * 0.23;
  const double difference_K = gas_capacity * cooling_K_per_s / conductance;
  const double rayleigh = InnerRayleigh(context.film, kTemperature_K + difference_K, kTemperature_K, 0.27);
  context.film.density_kg_per_m3 *= std::sqrt(1e9 / rayleigh);  // Ra ~ rho^2
  // The jet starts at 5 % over that difference (Ra > 1e9: the turbulent side held), as pinned as it stays.
  context.x[4] = kTemperature_K + 1.05 * difference_K;
  SimulatorOptions options;
  MemoryRecorder recorder;
  Simulator<IdealGas> simulator(*plant, options, recorder);
  simulator.Reinit(context, 0.0);
  simulator.RunPhase(context, Phase::kFirstJet, 0.0, kFiring_s);
  EXPECT_EQ(simulator.phase_end_s(), kFiring_s);
  EXPECT_EQ(simulator.ledger().convection_freezes, 1);
  EXPECT_EQ(simulator.ledger().convection_switches, kMaxConvectionSwitchesPerPhase);
  EXPECT_LE(simulator.counters().reinitialisations, kMaxRootsPerPhase + 2);
}

}  // namespace
}  // namespace coldgas::sim
