// The tank over the mission: the closed forms 2.35-2.39 against a direct isentropic step-by-step
// recursion, and eq. 4.18/4.19 (which fold 2.45 into 2.40/2.41) against the same closed forms at
// n = N_c; the thin sphere against its defining relations.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "models/tank.hpp"

namespace coldgas {
namespace tank_test {

constexpr double k = 1.4;

TEST(Tank, ClosedFormEqualsTheCorrectionByCorrectionRecursion) {
  // Each correction: isentropic jet (p ~ rho^k at fixed V), then isochoric re-warming to T_i
  // (p ~ T at fixed mass). Built up correction by correction; 2.36-2.39 must agree at every n.
  const double m_i = 2.0207, m_s = 1.9803e-3, p_i = 159.284e5, t_i = 273.0;
  double p = p_i, m = m_i;
  for (int n = 1; n <= 1000; ++n) {
    const TankClosedForm cf = TankAfterCorrections(n, m_i, m_s, p_i, t_i, k);
    ASSERT_NEAR(cf.start_pressure_Pa, p, 1e-9 * p) << n;
    ASSERT_NEAR(cf.start_gas_mass_kg, m, 1e-12) << n;
    const double p_end = p * std::pow((m - m_s) / m, k);
    const double t_end = t_i * std::pow((m - m_s) / m, k - 1.0);
    ASSERT_NEAR(cf.end_pressure_Pa, p_end, 1e-9 * p_end) << n;
    ASSERT_NEAR(cf.end_temperature_K, t_end, 1e-12 * t_end) << n;
    m -= m_s;
    ASSERT_NEAR(cf.end_gas_mass_kg, m, 1e-12) << n;
    p = p_end * t_i / t_end;  // isochoric re-warming
  }
}

TEST(Tank, InitialPressureAndFinalTemperatureCloseTheMission) {
  // With m_s = m_i (1 - x_m)/N_c (eq. 2.45), the closed form's end of correction N_c is p_f, T_f.
  const double x_m = 0.02, p_f = 3.1256e5, t_i = 273.0, m_i = 2.0;
  const int n_c = 1000;
  const double p_i = InitialPressure(p_f, x_m, n_c, k);
  const TankClosedForm last = TankAfterCorrections(n_c, m_i, m_i * (1.0 - x_m) / n_c, p_i, t_i, k);
  EXPECT_NEAR(last.end_pressure_Pa, p_f, 1e-12 * p_f);
  EXPECT_NEAR(last.end_temperature_K, FinalTemperature(t_i, x_m, n_c, k), 1e-12 * t_i);
  EXPECT_NEAR(last.end_gas_mass_kg, x_m * m_i, 1e-14);
}

TEST(Tank, ThinSphereHoldsItsGasAtTheAllowableStress) {
  const TankParams tank;  // AISI 302: sigma_e 5.2e8, s 1.4, rho 7920
  const TankShell shell = SizeTankShell(tank, 2.0, 160e5, 273.0, 296.76, false);
  EXPECT_NEAR(shell.volume_m3, 2.0 * 296.76 * 273.0 / 160e5, 1e-15);                    // p V = m R T
  EXPECT_NEAR(std::numbers::pi / 6.0 * std::pow(shell.diameter_m, 3), shell.volume_m3, 1e-15);
  // Hoop stress of a thin sphere p D / (4 e) equals sigma_e / s
  EXPECT_NEAR(160e5 * shell.diameter_m / (4.0 * shell.wall_thickness_m), tank.yield_strength_Pa / tank.safety_factor, 1e-3);
  // Shell volume: exact pi/6 [(D+2e)^3 - D^3] less its third-order term 4/3 pi e^3 (eq. 3.29)
  const double d = shell.diameter_m, e = shell.wall_thickness_m;
  const double exact = std::numbers::pi / 6.0 * (std::pow(d + 2 * e, 3) - std::pow(d, 3));
  EXPECT_NEAR(shell.shell_mass_kg / tank.density_kg_per_m3, exact - 4.0 / 3.0 * std::numbers::pi * e * e * e, 1e-15);
  const TankShell first = SizeTankShell(tank, 2.0, 160e5, 273.0, 296.76, true);
  EXPECT_NEAR(first.shell_mass_kg, tank.density_kg_per_m3 * std::numbers::pi * e * d * d, 1e-12);
  EXPECT_NEAR(first.total_mass_kg, 2.0 + first.shell_mass_kg, 1e-15);
}

}  // namespace
}  // namespace coldgas
