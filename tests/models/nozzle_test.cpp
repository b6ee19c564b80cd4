// The nozzle: eq. 4.2 (closed-form thrust) against its definition eq. 2.62 built from the
// isentropic relations, the vacuum thrust-coefficient limit, the inverse forms 4.2a/4.2b, the
// exit area 4.3, the divergent length 4.8 and the optimum of eq. 4.1 against a direct search.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "models/gas.hpp"
#include "models/nozzle.hpp"
#include "models/roots.hpp"

namespace coldgas {
namespace nozzle_test {

constexpr double k = 1.4, R = 296.76;
const double kTheta = 15.0 * std::numbers::pi / 180.0;

TEST(Nozzle, DivergenceFactorOfA15DegreeCone) {
  EXPECT_NEAR(DivergenceFactor(kTheta), 0.5 * (1.0 + std::cos(kTheta)), 1e-16);  // eq. D.13: 0.98296
  EXPECT_NEAR(DivergenceFactor(kTheta), 0.98296, 5e-6);
}

TEST(Nozzle, ClosedFormThrustEqualsMomentumPlusPressureThrust) {
  // eq. 2.62: F = lambda mdot v_s + (p_s - p_a) A_s, each term from the isentropic relations.
  const double lambda = DivergenceFactor(kTheta), ag = 1.5e-6, p0 = 4.83e5, t0 = 268.9;
  for (double pa : {0.0, 1000.0}) {
    for (double m : {1.5, 3.0, 11.4285}) {
      const double mdot = ChokedMassFlow(ag, p0, t0, k, R);
      const double ts = t0 * TemperatureRatio(m, k);
      const double vs = m * SoundSpeed(ts, k, R);
      const double as = ag * AreaRatio(m, k);
      const double definition = lambda * mdot * vs + (p0 * PressureRatio(m, k) - pa) * as;
      EXPECT_NEAR(NozzleThrust(ag, m, p0, pa, lambda, k), definition, 1e-12 * std::fabs(definition)) << "M = " << m;
    }
  }
}

TEST(Nozzle, VacuumThrustCoefficientTendsToItsLimit) {
  // C_F = F/(p0 A_g) -> sqrt(2k^2/(k-1) (2/(k+1))^((k+1)/(k-1))) = 1.8116 for k = 1.4, lambda = 1
  // (Sutton, Rocket Propulsion Elements, eq. 3-30 with p_e -> 0). At M = 1000 the exit velocity is
  // sqrt(1 - 1/J_2) = 1 - 2.5e-6 of its limit.
  const double limit = std::sqrt(2.0 * k * k / (k - 1.0) * std::pow(2.0 / (k + 1.0), (k + 1.0) / (k - 1.0)));
  EXPECT_NEAR(limit, 1.8116, 5e-5);
  EXPECT_NEAR(NozzleThrust(1.0, 1000.0, 1.0, 0.0, 1.0, k), limit, 1e-5);
}

TEST(Nozzle, InverseFormsRoundTrip) {
  const double lambda = DivergenceFactor(kTheta), ag = 1.39e-6, p0 = 3e5, pa = 500.0, m = 11.689;
  const double f = NozzleThrust(ag, m, p0, pa, lambda, k);
  EXPECT_NEAR(StagnationPressureForThrust(f, ag, m, pa, lambda, k), p0, 1e-9);        // eq. 4.2a
  EXPECT_NEAR(ThroatAreaForThrust(f, p0, m, pa, lambda, k), ag, 1e-12 * ag);          // eq. 4.2b
  EXPECT_NEAR(ExitAreaRatio(m, k), AreaRatio(m, k), 1e-12 * AreaRatio(m, k));          // eq. 4.3 = 2.61
}

TEST(Nozzle, DivergentLengthOfTheReportNozzle) {
  // eq. 4.8 by hand for D_g = 1.00 mm, D_s = 42.32 mm, theta = 15 deg: the report prints 77.064 mm
  // (case 1, with unrounded diameters).
  const double expected = (42.32e-3 - (1.625 - 0.625 * std::cos(kTheta)) * 1e-3) / (2.0 * std::tan(kTheta));
  EXPECT_NEAR(DivergentLength(1e-3, 42.32e-3, kTheta), expected, 1e-15);
  EXPECT_NEAR(DivergentLength(1e-3, 42.32e-3, kTheta) * 1e3, 77.064, 0.01);
}

// Golden-section search for the maximum of alpha(M_s) at fixed A_g, p_0b: independent of eq. 4.1.
double ArgmaxAlpha(const ThrusterParams& t, const SatelliteParams& s, double ag, double p0, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi;
  while (b - a > 1e-10 * b) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (AngularAcceleration(t, s, ag, c, p0, k) > AngularAcceleration(t, s, ag, d, p0, k)) b = d; else a = c;
  }
  return 0.5 * (a + b);
}

TEST(Nozzle, Equation41IsTheMaximumOfTheAngularAcceleration) {
  ThrusterParams thrusters;  // the report's: N_b = 4, e_b = 1 mm, m_b0 = 19.5 g, rho_b = 7920
  for (double pa : {0.0, 2000.0}) {
    SatelliteParams satellite;
    satellite.ambient_pressure_Pa = pa;
    const double ag = std::numbers::pi * 1.39e-3 * 1.39e-3 / 4.0, p0 = 3e5;
    const double best = ArgmaxAlpha(thrusters, satellite, ag, p0, 2.0, 40.0);
    // The root of eq. 4.1 is that maximum. alpha is flat there (alpha'' ~ 1e-4 alpha), so the
    // direct search locates it only to ~1e-5 relative; alpha itself agrees to 1e-12.
    const auto residual = [&](double m) { return OptimalExitMachResidual(thrusters, satellite, ag, m, p0, k); };
    const double root = FindRoot(residual, 2.0, 40.0, "eq. 4.1");
    EXPECT_NEAR(root, best, 1e-4 * best) << pa;
    EXPECT_GE(AngularAcceleration(thrusters, satellite, ag, root, p0, k),
              AngularAcceleration(thrusters, satellite, ag, best, p0, k) * (1.0 - 1e-12));
    EXPECT_LT(OptimalExitMachResidual(thrusters, satellite, ag, best * 0.99, p0, k) *
                  OptimalExitMachResidual(thrusters, satellite, ag, best * 1.01, p0, k), 0.0);
    if (pa > 0.0) {
      // eq. 4.1a gives back the p_0b for which this M_s is the optimum
      EXPECT_NEAR(StagnationPressureForOptimalMach(thrusters, satellite, ag, best, k), p0, 1e-4 * p0);
    }
  }
}

TEST(Nozzle, InertiaOfTheDivergentFollowsTheExitArea) {
  // eq. 3.19: I_b = K_1 A_s + K_2. The digest fits K_1/(I_s + N_b m_b0 R_a^2) = 0.760274 to the
  // printouts; its rounded e_b = 1.0 mm and m_b0 = 19.5 g give 0.7602717 (3 ppm below).
  ThrusterParams thrusters;
  SatelliteParams satellite;
  const NozzleInertiaConstants c = NozzleInertiaCoefficients(thrusters, satellite.thruster_arm_m, 1e-6);
  EXPECT_NEAR(c.k1 / (satellite.inertia_kgm2 + thrusters.count * thrusters.base_mass_kg * 0.25), 0.760274, 3e-6);
  EXPECT_NEAR(NozzleInertia(thrusters, 0.5, 1e-6, 3.0, k), c.k1 * 1e-6 * AreaRatio(3.0, k) + c.k2, 1e-15);
}

}  // namespace
}  // namespace coldgas
