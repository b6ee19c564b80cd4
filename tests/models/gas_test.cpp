// Isentropic relations against exact values for k = 1.4 (the textbook tables, e.g. NACA Report
// 1135 or Anderson, Modern Compressible Flow, app. A, are these closed forms rounded to 4-5 digits;
// the exact rational values are used so the tolerances can be tight).

#include <cmath>

#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/gas.hpp"

namespace coldgas {
namespace gas_test {

constexpr double k = 1.4;

TEST(Gas, IsentropicRatiosAtMach2) {
  // T0/T = 1 + 0.2*4 = 1.8 exactly; p/p0 = 1.8^-3.5; rho/rho0 = 1.8^-2.5 (table: 0.5556, 0.1278, 0.2300)
  EXPECT_NEAR(TemperatureRatio(2.0, k), 1.0 / 1.8, 1e-15);
  EXPECT_NEAR(PressureRatio(2.0, k), std::pow(1.8, -3.5), 1e-15);
  EXPECT_NEAR(PressureRatio(2.0, k), 0.1278, 5e-5);  // table value, 4 digits
  EXPECT_NEAR(DensityRatio(2.0, k), 0.2300, 5e-5);
}

TEST(Gas, AreaRatioExactValues) {
  // A/A* at M = 2: (1/2)(1.8/1.2)^3 = 27/16; at M = 0.5: 2 (2.1/2.4)^3 = 1.33984375
  EXPECT_NEAR(AreaRatio(2.0, k), 27.0 / 16.0, 1e-14);
  EXPECT_NEAR(AreaRatio(0.5, k), 1.33984375, 1e-14);
  EXPECT_DOUBLE_EQ(AreaRatio(1.0, k), 1.0);
}

TEST(Gas, MachFromAreaRatioOnBothBranchesTo1e12) {
  EXPECT_NEAR(MachFromAreaRatio(27.0 / 16.0, k, true, "test"), 2.0, 2e-12);
  EXPECT_NEAR(MachFromAreaRatio(1.33984375, k, false, "test"), 0.5, 1e-12);
  // The report's exit Mach numbers: round trip at M = 11.6891 (case 8)
  EXPECT_NEAR(MachFromAreaRatio(AreaRatio(11.6891, k), k, true, "test"), 11.6891, 11.6891 * 1e-12);
}

TEST(Gas, AreaRatioBelowOneHasNoFlow) {
  try {
    MachFromAreaRatio(0.9, k, true, "eq. 4.3b");
    FAIL() << "expected NoSolutionError";
  } catch (const NoSolutionError& e) {
    EXPECT_EQ(e.equation(), "eq. 4.3b");
    EXPECT_NE(std::string(e.what()).find("below 1"), std::string::npos);
  }
}

TEST(Gas, ChokedMassFlowMatchesThroatState) {
  // mdot = rho* A c* with rho* = rho0 (2/(k+1))^(1/(k-1)), c* = sqrt(k R T0 2/(k+1)); and the
  // familiar 0.0404 s sqrt(K)/m of air (R = 287) in mdot = 0.0404 A p0 / sqrt(T0).
  const double area = 1e-6, p0 = 3e5, t0 = 267.8, R = 296.76;
  const double rho_star = p0 / (R * t0) * std::pow(2.0 / 2.4, 2.5);
  const double c_star = std::sqrt(k * R * t0 * 2.0 / 2.4);
  EXPECT_NEAR(ChokedMassFlow(area, p0, t0, k, R), rho_star * area * c_star, 1e-15);
  EXPECT_NEAR(ChokedMassFlow(1.0, 1.0, 1.0, k, 287.0), 0.0404, 5e-5);
}

TEST(Gas, SoundSpeedOfNitrogen) {
  // c = sqrt(1.4 * 296.76 * 273) = 337.03 m/s
  EXPECT_NEAR(SoundSpeed(273.0, k, 296.76), std::sqrt(1.4 * 296.76 * 273.0), 1e-12);
}

}  // namespace
}  // namespace coldgas
