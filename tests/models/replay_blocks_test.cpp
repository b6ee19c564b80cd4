// The time-domain blocks the replay is composed of, each alone: the tank behind its equation of
// state (models/equation_of_state.hpp, models/tank.hpp), the feed (models/feed.hpp), the nozzle
// off its design point (models/nozzle.hpp) and the single-axis attitude (models/attitude.hpp).
// Each is checked against a closed form of the report or an exact identity.
#include <gtest/gtest.h>

#include <cmath>

#include "models/attitude.hpp"
#include "models/equation_of_state.hpp"
#include "models/feed.hpp"
#include "models/gas.hpp"
#include "models/nozzle.hpp"
#include "models/tank.hpp"

namespace coldgas {
namespace replay_blocks_test {

const IdealGas kNitrogen{296.76, 1.4};

// p = m R T / V, the relation that sizes the tank (eq. 4.53): exact in doubles for these numbers
// up to one rounding per operation, so 1e-15 relative.
TEST(EquationOfState, IdealGasPressureIsMRTOverV) {
  const double m = 2.0, t = 273.0, v = 0.01;
  EXPECT_NEAR(TankPressure(kNitrogen, m, t, v) / (m * 296.76 * t / v), 1.0, 1e-15);
  static_assert(TankEquationOfState<IdealGas>);
}

// The first law at fixed volume with no wall heat is the isentrope T ~ m^(k-1) (eq. 2.38): along
// a blow-down at constant dm/dt, integrating dT/dt = (k-1) T (dm/dt)/m with a fine RK4 must land on
// T_0 (m/m_0)^(k-1) (tolerance 1e-12 relative: RK4's truncation error with 1000 steps on this
// smooth power law is ~1e-15, the roundings of 1000 steps ~1e-13). A wrong exponent (k instead of
// k-1) is off by 5 %.
TEST(EquationOfState, AdiabaticBlowDownIsTheIsentrope) {
  const double v = 0.01, mdot = -0.01, m0 = 2.0, t0 = 273.0, duration = 100.0;
  double m = m0, t = t0;
  const int steps = 1000;
  const double h = duration / steps;
  const auto f = [&](double mass, double temperature) { return TankBalance(kNitrogen, v, mass, temperature, -mdot, 0.0); };
  for (int i = 0; i < steps; ++i) {
    const TankRates k1 = f(m, t);
    const TankRates k2 = f(m + 0.5 * h * k1.mass_kg_per_s, t + 0.5 * h * k1.temperature_K_per_s);
    const TankRates k3 = f(m + 0.5 * h * k2.mass_kg_per_s, t + 0.5 * h * k2.temperature_K_per_s);
    const TankRates k4 = f(m + h * k3.mass_kg_per_s, t + h * k3.temperature_K_per_s);
    m += h / 6.0 * (k1.mass_kg_per_s + 2 * k2.mass_kg_per_s + 2 * k3.mass_kg_per_s + k4.mass_kg_per_s);
    t += h / 6.0 * (k1.temperature_K_per_s + 2 * k2.temperature_K_per_s + 2 * k3.temperature_K_per_s + k4.temperature_K_per_s);
  }
  EXPECT_NEAR(m, m0 + mdot * duration, 1e-12);  // linear: exact but for 1000 steps' roundings (~2e-16 each)
  EXPECT_NEAR(t / (t0 * std::pow(m / m0, 0.4)), 1.0, 1e-12);
}

// With no flow the tank only takes the wall's heating: dT/dt = q exactly, and Newton's law gives
// q = (T_w - T)/tau; the mass does not move.
TEST(Tank, AtRestOnlyTheWallHeats) {
  const double q = NewtonWallHeating(273.0, 263.0, 3600.0);
  EXPECT_EQ(q, 10.0 / 3600.0);
  const TankRates rates = TankBalance(kNitrogen, 0.01, 1.0, 263.0, 0.0, q);
  EXPECT_EQ(rates.mass_kg_per_s, 0.0);
  EXPECT_EQ(rates.temperature_K_per_s, q);
}

// The feed: p_0b while p_tank >= p_f; below, p_tank / (p_f/p_0b), which is continuous at p_f
// (the thrust does not jump at a dropout); exhausted when empty or at the nozzle's cutoff.
TEST(Feed, RegulatorHoldsDownToFinalPressureThenTheLineFeedsStraight) {
  const FeedSystem feed{3.0e5, 3.1e5, 3.1e5 / 3.0e5};
  EXPECT_EQ(FeedFor(feed, 3.2e5, false, 0.0), Feed::kRegulated);
  EXPECT_EQ(FeedFor(feed, 3.1e5, false, 0.0), Feed::kRegulated);
  EXPECT_EQ(FeedFor(feed, 3.0e5, false, 0.0), Feed::kUnregulated);
  EXPECT_EQ(FeedFor(feed, 3.0e5, true, 0.0), Feed::kExhausted);
  EXPECT_EQ(FeedFor(feed, 3.0e5, false, 2.0e5), Feed::kUnregulated);
  EXPECT_EQ(FeedFor(feed, 2.0e5, false, 2.0e5), Feed::kExhausted);  // p_0 = 1.94e5 <= cutoff
  EXPECT_EQ(NozzleInletPressure(feed, Feed::kRegulated, 9e9), 3.0e5);
  EXPECT_NEAR(NozzleInletPressure(feed, Feed::kUnregulated, 3.1e5) / 3.0e5, 1.0, 1e-15);  // continuous at p_f
  EXPECT_EQ(NozzleInletPressure(feed, Feed::kExhausted, 3.1e5), 0.0);
  EXPECT_EQ(RegulatorMargin(feed, 3.1e5), 0.0);
  EXPECT_LT(RegulatorMargin(feed, 3.0e5), 0.0);
  EXPECT_NEAR(CutoffMargin(feed, 3.1e5, 1.0e5), (3.0e5 - 1.0e5) / 3.0e5, 1e-15);
}

// The nozzle off design: F = a p_0 - b reproduces eq. 4.2 at any p_0 (it is affine in p_0:
// 1e-12 relative, the rounding of the two-point fit), vanishes at the cutoff pressure, and
// mdot = C p_0/sqrt(T_0) reproduces eq. 4.45. The design point gives the sized values exactly.
TEST(NozzleFlow, OffDesignFlowIsEquation42And445) {
  const double area = 1.5e-6, mach = 5.0, lambda = DivergenceFactor(0.2617993877991494), k = 1.4, r = 296.76;
  const double p0b = 3.0e5, t_ref = 268.0, pa = 50.0;
  const double thrust = NozzleThrust(area, mach, p0b, pa, lambda, k);
  const double mdot = ChokedMassFlow(area, p0b, t_ref, k, r);
  for (const bool choked : {false, true}) {
    const NozzleFlowLaw law = MakeNozzleFlowLaw(area, mach, pa, lambda, k, r, t_ref, p0b, thrust, mdot, choked);
    for (const double p0 : {1.0e5, 2.0e5, 2.9e5}) {
      const NozzleFlow flow = OffDesignFlow(law, p0, 250.0);
      EXPECT_NEAR(flow.thrust_N / NozzleThrust(area, mach, p0, pa, lambda, k), 1.0, 1e-12) << p0;
      const double expected_mdot = choked ? ChokedMassFlow(area, p0, 250.0, k, r) : mdot * p0 / p0b;
      EXPECT_NEAR(flow.mass_flow_kg_per_s / expected_mdot, 1.0, 1e-12) << p0;
    }
    EXPECT_NEAR(OffDesignFlow(law, CutoffPressure(law), 250.0).thrust_N / thrust, 0.0, 1e-12);
    const NozzleFlow design = DesignPointFlow(law, t_ref);
    EXPECT_EQ(design.thrust_N, thrust);
    EXPECT_NEAR(design.mass_flow_kg_per_s / mdot, 1.0, 1e-15);
  }
  // In vacuum the thrust is linear in p_0: no cutoff.
  const NozzleFlowLaw vacuum = MakeNozzleFlowLaw(area, mach, 0.0, lambda, k, r, t_ref, p0b, 0.8, mdot, false);
  EXPECT_EQ(CutoffPressure(vacuum), 0.0);
}

// The attitude: a bang-coast-bang profile of the couple turns the satellite by
// alpha t_1 (t_1 + t_d) (eq. 2.11) and leaves it at rest. Integrated exactly (the motion is
// piecewise quadratic): tolerance 1e-15 relative.
TEST(Attitude, BangCoastBangTurnsByEquation211) {
  const SingleAxis axis{9.7};
  const double nozzles = 2.0, thrust = 0.8, arm = 0.5, t1 = 0.448, td = 0.0243;
  const double alpha = AttitudeRates(axis, 0.0, JetTorque(1.0, nozzles, thrust, arm, 0.0)).rate_rad_per_s2;
  EXPECT_NEAR(alpha / (nozzles * thrust * arm / 9.7), 1.0, 1e-15);
  double psi = 0.0, omega = 0.0;
  const auto phase = [&](double torque, double duration) {
    const double a = AttitudeRates(axis, omega, torque).rate_rad_per_s2;
    psi += omega * duration + 0.5 * a * duration * duration;
    omega += a * duration;
  };
  phase(JetTorque(1.0, nozzles, thrust, arm, 0.0), t1);
  phase(0.0, td);
  phase(JetTorque(-1.0, nozzles, thrust, arm, 0.0), t1);
  EXPECT_NEAR(psi / (alpha * t1 * (t1 + td)), 1.0, 1e-15);
  EXPECT_NEAR(omega, 0.0, 1e-15);
  EXPECT_EQ(AttitudeRates(axis, 0.25, 0.0).angle_rad_per_s, 0.25);  // dpsi/dt = omega
}

}  // namespace
}  // namespace coldgas
