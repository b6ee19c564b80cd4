// The reference real gas as the replay uses it (models/reference_gas.hpp): the tank's first law
// gives the isentropic expansion, the isenthalpic throttle gives T(p, h) of the equation of state
// and the Joule-Thomson coefficient integrated along the isenthalp, and every refused state says
// which it is.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/errors.hpp"
#include "models/real_gas.hpp"
#include "models/reference_gas.hpp"
#include "models/roots.hpp"
#include "tests/models/ideal_gas_fluid.hpp"

namespace coldgas {
namespace reference_gas_test {

const ReferenceGas kNitrogen{&Nitrogen()};

double Entropy(const Fluid& fluid, double density, double temperature) {
  return StateFromDensityTemperature(fluid, density, temperature).entropy_J_per_kgK;
}

// dT/dm of the adiabatic tank: the rate for dm/dt = -1 kg/s is -dT/dm.
double TemperaturePerMass(const ReferenceGas& gas, double mass, double temperature, double volume) {
  return -TankTemperatureRate(gas, mass, temperature, volume, -1.0, 0.0);
}

// The first law of the rigid adiabatic tank, m c_v dT = (p/rho - rho (du/drho)_T) dm, is the
// isentropic expansion of the gas left: integrated (RK4, 4000 steps) from 200 bar, 273 K down to
// 40 % of the mass, s stays at its start. Tolerance: 1e-9 of the entropy change an isothermal
// expansion to the same density would have (250-2000 J/(kg K)): RK4's error at steps of 1.5e-4 m
// is ~1e-16 relative per step. Leaving out the rho (du/drho)_T term (the perfect gas's energy
// balance with the real p) moves s by 8-110 J/(kg K) (measured): 7 orders above.
TEST(ReferenceGasTank, AdiabaticExpansionIsIsentropic) {
  for (const Fluid* fluid : {&Nitrogen(), &Helium(), &Argon()}) {
    SCOPED_TRACE(std::string(fluid->name));
    const ReferenceGas gas{fluid};
    const double volume = 0.01;
    const double t0 = 273.0;
    const double m0 = TankMassAtPressure(gas, 200e5, t0, volume);
    const double s0 = Entropy(*fluid, m0 / volume, t0);
    const double m_end = 0.4 * m0;
    const double scale = std::fabs(Entropy(*fluid, m_end / volume, t0) - s0);
    const int steps = 4000;
    const double h = (m_end - m0) / steps;
    double m = m0, t = t0;
    double worst = 0.0;
    for (int i = 0; i < steps; ++i) {
      const double k1 = TemperaturePerMass(gas, m, t, volume);
      const double k2 = TemperaturePerMass(gas, m + 0.5 * h, t + 0.5 * h * k1, volume);
      const double k3 = TemperaturePerMass(gas, m + 0.5 * h, t + 0.5 * h * k2, volume);
      const double k4 = TemperaturePerMass(gas, m + h, t + h * k3, volume);
      t += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
      m += h;
      worst = std::max(worst, std::fabs(Entropy(*fluid, m / volume, t) - s0));
    }
    ASSERT_TRUE(std::isfinite(t));
    EXPECT_LT(worst, 1e-9 * scale) << "s0 = " << s0 << ", isothermal change " << scale;
    // The same end state from the entropy inversion of the equation of state (1e-9 relative: the
    // inversion's own tolerance is 1e-9 on the step, its error ~1e-18).
    EXPECT_NEAR(t, TemperatureFromDensityEntropy(*fluid, m / volume, s0, t), 1e-9 * t);
    EXPECT_LT(t, 0.85 * t0);  // a real expansion: the test is not trivially satisfied
  }
}

// The perfect gas written as a Helmholtz fluid: the same first law gives (k-1) T (dm/dt)/m, the
// IdealGas rate, to rounding (1e-14 relative: a few operations in another order).
TEST(ReferenceGasTank, PerfectGasFluidGivesTheIdealGasRate) {
  const Fluid ideal = test_fluids::IdealGasFluid(296.76, 1.4);
  const ReferenceGas as_fluid{&ideal};
  const IdealGas perfect{296.76, 1.4};
  for (double t : {80.0, 200.0, 273.0, 400.0}) {
    const double m = 1.7, v = 0.012, mdot = -2.5e-3;
    EXPECT_NEAR(TankTemperatureRate(as_fluid, m, t, v, mdot, 0.01), TankTemperatureRate(perfect, m, t, v, mdot, 0.01),
                1e-14 * std::fabs(TankTemperatureRate(perfect, m, t, v, mdot, 0.01)));
    EXPECT_NEAR(TankPressure(as_fluid, m, t, v), TankPressure(perfect, m, t, v), 1e-14 * TankPressure(perfect, m, t, v));
    // Isenthalpic throttling of a perfect gas is isothermal (h = c_p T): the Newton solve gives T.
    EXPECT_NEAR(IsenthalpicOutletTemperature(as_fluid, m, t, v, 3e5), t, 1e-12 * t);
  }
}

// h(p_0, T_0) = h_tank: the outlet temperature against the equation's own h(p, T), found here by
// Brent's method on T with rho(p, T) from the density inversion (an independent path: no 2-D
// Newton). Nitrogen from 158 bar, 273 K (the default design's p_i) to 3 bar (its p_0b).
// Tolerances: 1e-10 K (Brent to 1e-12 relative in T; the 2-D Newton's error ~1e-18); and the
// enthalpy at the outlet equals the tank's to 1e-12 relative.
TEST(IsenthalpicRegulator, OutletTemperatureInvertsTheEquationOfState) {
  const Fluid& n2 = Nitrogen();
  const double volume = 0.01, t_tank = 273.0, p_tank = 158e5, p_out = 3e5;
  const double mass = TankMassAtPressure(kNitrogen, p_tank, t_tank, volume);
  const double h_tank = StateFromDensityTemperature(n2, mass / volume, t_tank).enthalpy_J_per_kg;
  const double t_out = IsenthalpicOutletTemperature(kNitrogen, mass, t_tank, volume, p_out);
  const auto enthalpy_at = [&](double t) {
    return StateFromDensityTemperature(n2, DensityFromPressureTemperature(n2, p_out, t), t).enthalpy_J_per_kg;
  };
  const double t_brent = FindRoot([&](double t) { return enthalpy_at(t) - h_tank; }, 150.0, 300.0, "h(p_0, T) = h_tank");
  EXPECT_NEAR(t_out, t_brent, 1e-10);
  EXPECT_NEAR(enthalpy_at(t_out), h_tank, 1e-12 * std::fabs(h_tank));
  // Joule-Thomson cooling of some tens of kelvin (issue 9): nitrogen from 158 bar at 273 K.
  EXPECT_GT(t_tank - t_out, 20.0);
  EXPECT_LT(t_tank - t_out, 40.0);
  EXPECT_NEAR(TemperatureFromPressureEnthalpy(n2, p_out, h_tank, 250.0), t_brent, 1e-10);
}

// Along the isenthalp dT/dp = mu_JT(p, T): integrated by RK4 from the tank state, the outlet
// temperature is the solve's. Small drops (0.1, 1 and 10 bar from 150 bar, 280 K; 40 steps
// each) and the whole drop to 3 bar (2000 steps). Tolerance 1e-9 K: RK4's error at these steps is
// below 1e-11 K (mu_JT changes by ~1e-3 of itself per bar). For the smallest drop, also the
// first-order T + mu_JT dp, good to O(dp^2): 1e-4 K at 0.1 bar.
TEST(IsenthalpicRegulator, OutletTemperatureIsTheJouleThomsonCoefficientIntegrated) {
  const Fluid& n2 = Nitrogen();
  const auto mu = [&](double p, double t) {
    return StateFromDensityTemperature(n2, DensityFromPressureTemperature(n2, p, t), t).joule_thomson_K_per_Pa;
  };
  const double volume = 0.01, t_tank = 280.0, p_tank = 150e5;
  const double mass = TankMassAtPressure(kNitrogen, p_tank, t_tank, volume);
  struct Drop { double p_out; int steps; };
  for (const Drop drop : {Drop{149.9e5, 40}, Drop{149e5, 40}, Drop{140e5, 40}, Drop{3e5, 2000}}) {
    SCOPED_TRACE(drop.p_out);
    double t = t_tank;
    const double h = (drop.p_out - p_tank) / drop.steps;
    for (int i = 0; i < drop.steps; ++i) {
      const double p = p_tank + i * h;
      const double k1 = mu(p, t);
      const double k2 = mu(p + 0.5 * h, t + 0.5 * h * k1);
      const double k3 = mu(p + 0.5 * h, t + 0.5 * h * k2);
      const double k4 = mu(p + h, t + h * k3);
      t += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
    }
    const double t_out = IsenthalpicOutletTemperature(kNitrogen, mass, t_tank, volume, drop.p_out);
    EXPECT_NEAR(t_out, t, 1e-9);
    EXPECT_LT(t_out, t_tank);  // nitrogen cools on throttling here (mu_JT > 0)
  }
  const double t_small = IsenthalpicOutletTemperature(kNitrogen, mass, t_tank, volume, 149.9e5);
  EXPECT_NEAR(t_small, t_tank + mu(p_tank, t_tank) * (149.9e5 - p_tank), 1e-4);
}

// A warm start (the last outlet state) gives the same temperature as a cold one, to the Newton
// solve's error (1e-12 relative).
TEST(IsenthalpicRegulator, WarmStartGivesTheSameOutlet) {
  const double volume = 0.01, t_tank = 273.0;
  const double mass = TankMassAtPressure(kNitrogen, 158e5, t_tank, volume);
  OutletGuess guess;
  const double cold = IsenthalpicOutletTemperature(kNitrogen, mass, t_tank, volume, 3e5, &guess);
  EXPECT_GT(guess.temperature_K, 0.0);
  const double warm = IsenthalpicOutletTemperature(kNitrogen, 0.999 * mass, t_tank - 0.05, volume, 3e5, &guess);
  const double warm_cold = IsenthalpicOutletTemperature(kNitrogen, 0.999 * mass, t_tank - 0.05, volume, 3e5);
  EXPECT_NEAR(warm, warm_cold, 1e-12 * warm);
  EXPECT_NE(cold, warm);
}

// States outside the equation's validity: NaN from the rate (never a silent number), and a
// message that names the state and what is wrong.
TEST(ReferenceGasValidity, RefusedStatesAreNamed) {
  const double volume = 0.01;
  // Below the triple point (63.151 K).
  EXPECT_TRUE(std::isnan(TankTemperatureRate(kNitrogen, 0.1, 50.0, volume, -1e-3, 0.0)));
  auto problem = TankStateProblem(kNitrogen, 0.1, 50.0, volume);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("triple point"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("50 K"), std::string::npos) << *problem;
  // Inside the dome: 100 K at 100 kg/m3 (saturated vapour 31 kg/m3, liquid 690 kg/m3).
  EXPECT_TRUE(std::isnan(TankTemperatureRate(kNitrogen, 1.0, 100.0, volume, -1e-3, 0.0)));
  problem = TankStateProblem(kNitrogen, 1.0, 100.0, volume);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("two-phase dome"), std::string::npos) << *problem;
  // Above the pressure limit (2200 MPa): 1400 kg/m3 at 1000 K.
  EXPECT_TRUE(std::isnan(TankTemperatureRate(kNitrogen, 14.0, 1000.0, volume, -1e-3, 0.0)));
  problem = TankStateProblem(kNitrogen, 14.0, 1000.0, volume);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("above the validity limit"), std::string::npos) << *problem;
  // A valid state has none.
  EXPECT_FALSE(TankStateProblem(kNitrogen, 1.5, 273.0, volume).has_value());
  EXPECT_TRUE(std::isfinite(TankTemperatureRate(kNitrogen, 1.5, 273.0, volume, -1e-3, 0.0)));
  // Throttling into the dome: nitrogen at 130 K and 100 bar, to 1 bar, ends two-phase (h below
  // the saturated vapour's at 1 bar, 77 K): no outlet state, and the message says so.
  const double mass = TankMassAtPressure(kNitrogen, 100e5, 130.0, volume);
  EXPECT_TRUE(std::isnan(IsenthalpicOutletTemperature(kNitrogen, mass, 130.0, volume, 1e5)));
  problem = OutletStateProblem(kNitrogen, mass, 130.0, volume, 1e5);
  ASSERT_TRUE(problem.has_value());
  EXPECT_NE(problem->find("no valid single-phase state"), std::string::npos) << *problem;
  EXPECT_THROW(TemperatureFromPressureEnthalpy(Nitrogen(), 1e5,
                                               StateFromDensityTemperature(Nitrogen(), mass / volume, 130.0).enthalpy_J_per_kg,
                                               100.0),
               NoSolutionError);
}

}  // namespace
}  // namespace coldgas
