// The reference equations of state next to the critical point (issue 20 item 9): the density of
// the gas from (p, T) on a grid around each fluid's critical point, without the phase-equilibrium
// solve (which does not converge within about 1e-5 T_c of it, and for helium's equation there is
// no dome left there to converge to).
//
// The grid: T = T_c (1 + s) and p = p_c (1 + s), s in 0, +-1e-12, +-1e-9, ... +-1e-3, and the
// critical constants as the papers print them (nitrogen 126.192 K, 3.3958 MPa; helium 5.1953 K,
// 0.22832 MPa; argon 150.687 K, 4.863 MPa), which are not the stored doubles (nitrogen's T_c is
// 126.19200000000001, helium's 5.1953000000000005). Per state:
//  - it is a gas (CheckPressureTemperature) when T >= T_c, and when p is below p_e (1 - 7 (1 -
//    T/T_c)), p_e the equation's own critical pressure: the vapour pressure falls from it with the
//    slope T_c/p_c dp_s/dT = 6.1 (nitrogen), 4.0 to 4.4 (helium), 5.9 (argon) within 1e-3 T_c, so
//    such a p is under it. p_e is p_c for nitrogen and argon; helium's equation has its critical
//    point at its reducing density, 17383.7 mol/m3, where p = 228322.79 Pa on T_c, 1.44e-5 below
//    the p_c it gives at the published 18130 mol/m3 (its isotherm is that flat there);
//  - a state refused is one below T_c at or above the vapour pressure (kCondensed), never a
//    numerical failure;
//  - every gas state solves: rho with p(rho, T) = p to 1e-12 relative (the Newton step stops
//    below 1e-12 in rho and dp/drho is smallest here, so p is matched closer than that), a
//    (rho, T) that CheckDensityTemperature accepts, and T(rho, u) that returns T to 1e-9;
//  - rho is continuous: it increases with p along each isotherm and falls with T along each
//    isobar, and on the critical isotherm it tends to the critical density: an analytic equation
//    of state has p - p_c ~ (rho - rho_c)^3 there (the classical exponent delta = 3), so
//    |rho/rho(p_c) - 1| <= 5 |p/p_c - 1|^(1/3). The amplitude is largest, 3.6 (nitrogen), 3.3
//    (argon), 2.7 (helium), at 1e-6 to 1e-5 of p_c; closer, rho is linear in p (the stored T_c is
//    not the equation's to the last digit: (dp/drho)_T is 4e-12 of its ideal-gas value there, not
//    0), and the amplitude falls to 3e-4 at 1e-12.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"

namespace coldgas {
namespace critical_point_test {

struct CriticalCase {
  const Fluid& fluid;
  double printed_temperature_K;
  double printed_pressure_Pa;
  double equation_critical_pressure_Pa;  // p_e above
};

std::vector<double> Offsets() {
  std::vector<double> s = {0.0};
  for (const double e : {1e-12, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3}) {
    s.push_back(e);
    s.push_back(-e);
  }
  std::sort(s.begin(), s.end());
  return s;
}

std::vector<double> Around(double value, double printed) {
  std::vector<double> values;
  for (const double s : Offsets()) values.push_back(value * (1.0 + s));
  values.push_back(printed);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

TEST(CriticalPoint, EveryGasStateAroundTheCriticalPointSolvesAndIsContinuous) {
  const CriticalCase cases[] = {
      {Nitrogen(), 126.192, 3.3958e6, Nitrogen().critical_pressure_Pa},
      {Helium(), 5.1953, 0.22832e6, 228322.79},
      {Argon(), 150.687, 4.863e6, Argon().critical_pressure_Pa},
  };
  for (const CriticalCase& c : cases) {
    const Fluid& f = c.fluid;
    const std::vector<double> temperatures = Around(f.critical_temperature_K, c.printed_temperature_K);
    const std::vector<double> pressures = Around(f.critical_pressure_Pa, c.printed_pressure_Pa);
    std::map<std::pair<int, int>, double> density;  // (T index, p index) -> rho of the gas states
    int gas = 0, condensed = 0;
    double worst_p = 0.0;
    for (int i = 0; i < static_cast<int>(temperatures.size()); ++i) {
      const double t = temperatures[i];
      const double below = 1.0 - t / f.critical_temperature_K;  // > 0 below T_c
      for (int j = 0; j < static_cast<int>(pressures.size()); ++j) {
        const double p = pressures[j];
        SCOPED_TRACE(testing::Message() << f.name << " at " << std::setprecision(17) << t << " K and " << p << " Pa");
        const std::optional<ValidityViolation> violation = CheckPressureTemperature(f, p, t);
        if (t >= f.critical_temperature_K || p < c.equation_critical_pressure_Pa * (1.0 - 7.0 * below)) {
          EXPECT_FALSE(violation.has_value()) << violation->message;
        }
        if (violation) {
          EXPECT_EQ(violation->kind, Validity::kCondensed) << violation->message;
          EXPECT_LT(t, f.critical_temperature_K);
          EXPECT_THROW(DensityFromPressureTemperature(f, p, t), NoSolutionError);
          ++condensed;
          continue;
        }
        double rho = 0.0;
        try {
          rho = DensityFromPressureTemperature(f, p, t);
        } catch (const std::exception& error) {
          ADD_FAILURE() << error.what();
          continue;
        }
        const double p_error = std::fabs(PressureFromDensityTemperature(f, rho, t) / p - 1.0);
        EXPECT_LE(p_error, 1e-12);
        worst_p = std::max(worst_p, p_error);
        const std::optional<ValidityViolation> as_density = CheckDensityTemperature(f, rho, t);
        EXPECT_FALSE(as_density.has_value()) << as_density->message;
        try {
          const FluidState s = StateFromDensityTemperature(f, rho, t);
          EXPECT_NEAR(TemperatureFromDensityEnergy(f, rho, s.internal_energy_J_per_kg) / t, 1.0, 1e-9);
        } catch (const std::exception& error) {
          ADD_FAILURE() << "T(rho, u) at " << rho << " kg/m3: " << error.what();
        }
        density[{i, j}] = rho;
        ++gas;
      }
    }
    // Continuity: monotone along isotherms and isobars, within the solve's own tolerance (its last
    // Newton step is below 1e-12 of rho, and next to the critical point Newton converges linearly,
    // so rho is within a few 1e-12 of the root; neighbours one rounding of T apart differ less).
    constexpr double kSolveTolerance = 1e-11;
    for (const auto& [index, rho] : density) {
      const auto next_p = density.find({index.first, index.second + 1});
      if (next_p != density.end()) {
        EXPECT_GE(next_p->second, rho * (1.0 - kSolveTolerance)) << f.name << ": rho falls with p at " << temperatures[index.first] << " K, "
                                       << pressures[index.second] << " Pa";
      }
      const auto next_t = density.find({index.first + 1, index.second});
      if (next_t != density.end()) {
        EXPECT_LE(next_t->second, rho * (1.0 + kSolveTolerance)) << f.name << ": rho rises with T at " << temperatures[index.first] << " K, "
                                       << pressures[index.second] << " Pa";
      }
    }
    // On the critical isotherm rho tends to the critical point's.
    const int i_c = static_cast<int>(std::find(temperatures.begin(), temperatures.end(), f.critical_temperature_K) -
                                     temperatures.begin());
    const int j_c = static_cast<int>(std::find(pressures.begin(), pressures.end(), f.critical_pressure_Pa) -
                                     pressures.begin());
    ASSERT_TRUE(density.contains({i_c, j_c})) << f.name;
    const double rho_c = density[{i_c, j_c}];
    double worst_amplitude = 0.0;
    for (int j = 0; j < static_cast<int>(pressures.size()); ++j) {
      if (j == j_c || !density.contains({i_c, j})) continue;
      const double dp = std::fabs(pressures[j] / f.critical_pressure_Pa - 1.0);
      const double amplitude = std::fabs(density[{i_c, j}] / rho_c - 1.0) / std::cbrt(dp);
      EXPECT_LE(amplitude, 5.0) << f.name << " at " << pressures[j] << " Pa";
      worst_amplitude = std::max(worst_amplitude, amplitude);
    }
    std::printf("%s: %d gas states, %d condensed; worst |p(rho, T)/p - 1| %.2g; on the critical isotherm "
                "|rho/rho_c - 1| <= %.3g |p/p_c - 1|^(1/3)\n",
                std::string(f.name).c_str(), gas, condensed, worst_p, worst_amplitude);
  }
}

// The states the issue names: a gas just below the critical pressure at the printed T_c.
TEST(CriticalPoint, TheIssuesStatesSolve) {
  for (const auto& [fluid, p, t] : {std::tuple{&Nitrogen(), 3.38e6, 126.192}, {&Nitrogen(), 3.38e6, 126.19195},
                                    {&Helium(), 2.27e5, 5.1953}}) {
    SCOPED_TRACE(testing::Message() << fluid->name << " " << p << " Pa " << t << " K");
    EXPECT_FALSE(CheckPressureTemperature(*fluid, p, t).has_value());
    const double rho = DensityFromPressureTemperature(*fluid, p, t);
    EXPECT_NEAR(PressureFromDensityTemperature(*fluid, rho, t) / p, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace coldgas
