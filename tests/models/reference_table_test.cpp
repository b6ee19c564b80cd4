// The reference equation tabulated for a replay (models/reference_table.hpp) against the direct
// equation, over the box of the default mission (nitrogen loaded at 160 bar and 273 K: rho up to
// ~190 kg/m3, T from 233 K to 293 K) and the same box for helium and argon; and the tabulated
// gas in the replay's functions (models/reference_gas.hpp) against the direct gas.
//
// Tolerances: 1e-8 relative in p, u, h and c_v, 5e-8 in c_p, (dp/drho)_T and (dp/dT)_rho, 2e-8
// of R T in rho (du/drho)_T (whose value crosses zero); 1e-6 K in the outlet's T_0. Measured
// maxima (printed) are 2-5 times below: the cubic's error, ~h^4/24 of the fourth derivatives at
// h = 1/64 in delta and 1/128 of tau, largest at the dense end. Against the equation's own
// uncertainty (Span et al. 2000, nitrogen: 0.02 % in density, so 2e-4 in p at given rho; 0.3 %
// in c_v; Tegeler et al. 1999 for argon and Ortiz Vega et al. 2023 for helium are of the same
// order) these are more than three orders smaller.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "models/real_gas.hpp"
#include "models/reference_gas.hpp"
#include "models/reference_table.hpp"
#include "models/wall_heat.hpp"
#include "tests/models/ideal_gas_fluid.hpp"

namespace coldgas {
namespace reference_table_test {

double Relative(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

ReferenceTableRange DefaultBox(const Fluid& fluid) {
  ReferenceTableRange range;
  range.max_density_kg_per_m3 = 1.01 * DensityFromPressureTemperature(fluid, 160e5, 273.0);
  range.min_temperature_K = 233.0;
  range.max_temperature_K = 293.0;
  range.outlet_pressure_Pa = 3e5;
  return range;
}

TEST(ReferenceTable, StatesWithinTolerancesOfTheDirectEquation) {
  for (const Fluid* fluid : {&Nitrogen(), &Helium(), &Argon()}) {
    SCOPED_TRACE(std::string(fluid->name));
    const ReferenceTableRange range = DefaultBox(*fluid);
    const ReferenceTable table = BuildReferenceTable(*fluid, range);
    double worst_p = 0.0, worst_u = 0.0, worst_h = 0.0, worst_cv = 0.0, worst_cp = 0.0, worst_slopes = 0.0, worst_du = 0.0;
    // Off the nodes: 97 x 89 points (coprime with the grid), from near 0 to the box's corner.
    for (int i = 1; i <= 97; ++i) {
      const double rho = range.max_density_kg_per_m3 * i / 97.0 * 0.999;
      for (int j = 0; j <= 88; ++j) {
        const double t = range.min_temperature_K + (range.max_temperature_K - range.min_temperature_K) * j / 88.0;
        ReducedDerivatives reduced;
        ASSERT_TRUE(InterpolateReduced(table, *fluid, rho, t, reduced)) << rho << " kg/m3, " << t << " K";
        const FluidState a = StateFromReducedDerivatives(*fluid, rho, t, reduced);
        const FluidState b = StateWithoutEntropy(*fluid, rho, t);
        worst_p = std::max(worst_p, Relative(a.pressure_Pa, b.pressure_Pa));
        worst_u = std::max(worst_u, Relative(a.internal_energy_J_per_kg, b.internal_energy_J_per_kg));
        worst_h = std::max(worst_h, Relative(a.enthalpy_J_per_kg, b.enthalpy_J_per_kg));
        worst_cv = std::max(worst_cv, Relative(a.cv_J_per_kgK, b.cv_J_per_kgK));
        worst_cp = std::max(worst_cp, Relative(a.cp_J_per_kgK, b.cp_J_per_kgK));
        worst_slopes = std::max({worst_slopes, Relative(a.dp_drho_at_constant_T_m2_per_s2, b.dp_drho_at_constant_T_m2_per_s2),
                                 Relative(a.dp_dT_at_constant_rho_Pa_per_K, b.dp_dT_at_constant_rho_Pa_per_K)});
        const double rt = fluid->SpecificGasConstant_J_per_kgK() * t;
        worst_du = std::max(worst_du, std::fabs(rho * (a.du_drho_at_constant_T_J_m3_per_kg2 - b.du_drho_at_constant_T_J_m3_per_kg2)) / rt);
      }
    }
    EXPECT_LT(worst_p, 1e-8);
    EXPECT_LT(worst_u, 1e-8);
    EXPECT_LT(worst_h, 1e-8);
    EXPECT_LT(worst_cv, 1e-8);
    EXPECT_LT(worst_cp, 5e-8);
    EXPECT_LT(worst_slopes, 5e-8);
    EXPECT_LT(worst_du, 2e-8);
    std::printf("%s: p %.2g u %.2g h %.2g cv %.2g cp %.2g slopes %.2g du %.2g\n", fluid->name.data(), worst_p, worst_u,
                worst_h, worst_cv, worst_cp, worst_slopes, worst_du);
  }
}

// At a node the interpolant is the node: the direct equation's derivatives to the bit there.
TEST(ReferenceTable, ExactAtTheNodes) {
  const Fluid& fluid = Nitrogen();
  const ReferenceTable table = BuildReferenceTable(fluid, DefaultBox(fluid));
  const int j = 7, i = 11;
  const ReducedDerivatives& node = table.nodes[static_cast<std::size_t>(j * table.delta_nodes + i)];
  const ReducedDerivatives direct = ReducedDerivativesAt(fluid, table.tau_low + j * table.tau_step, i * table.delta_step);
  EXPECT_EQ(node.d, direct.d);
  EXPECT_EQ(node.tt, direct.tt);
}

// Outside the box nothing is interpolated (the replay evaluates the direct equation there).
TEST(ReferenceTable, NothingOutsideTheBox) {
  const Fluid& fluid = Nitrogen();
  const ReferenceTableRange range = DefaultBox(fluid);
  const ReferenceTable table = BuildReferenceTable(fluid, range);
  ReducedDerivatives reduced;
  EXPECT_FALSE(InterpolateReduced(table, fluid, 1.02 * range.max_density_kg_per_m3, 273.0, reduced));
  EXPECT_FALSE(InterpolateReduced(table, fluid, 10.0, 200.0, reduced));
  EXPECT_FALSE(InterpolateReduced(table, fluid, 10.0, 320.0, reduced));
  EXPECT_TRUE(InterpolateReduced(table, fluid, 10.0, 273.0, reduced));
}

// The tabulated gas in the replay's functions: the tank's p, its temperature rate, the
// isenthalpic outlet at the tabulated pressure (the 1-D table) and at another (Newton on the
// table), T after a heat: within the tolerances above of the direct gas's (the rate, a ratio of
// them, 2e-8).
TEST(ReferenceTable, TabulatedGasAgainstTheDirectGas) {
  const Fluid& fluid = Nitrogen();
  const ReferenceGas direct{&fluid};
  ReferenceGas tabulated{&fluid};
  tabulated.table = std::make_shared<const ReferenceTable>(BuildReferenceTable(fluid, DefaultBox(fluid)));
  const double volume = 0.01;
  double worst_p = 0.0, worst_rate = 0.0, worst_outlet_K = 0.0, worst_other_outlet_K = 0.0, worst_heat_K = 0.0;
  for (int i = 1; i <= 40; ++i) {
    const double mass = 1.8 * i / 40.0;  // up to 180 kg/m3
    for (const double t : {250.0, 263.3, 273.0, 281.7}) {
      worst_p = std::max(worst_p, Relative(TankPressure(tabulated, mass, t, volume), TankPressure(direct, mass, t, volume)));
      worst_rate = std::max(worst_rate, Relative(TankTemperatureRate(tabulated, mass, t, volume, -1e-3, 0.0),
                                                 TankTemperatureRate(direct, mass, t, volume, -1e-3, 0.0)));
      worst_outlet_K = std::max(worst_outlet_K, std::fabs(IsenthalpicOutletTemperature(tabulated, mass, t, volume, 3e5) -
                                                          IsenthalpicOutletTemperature(direct, mass, t, volume, 3e5)));
      worst_other_outlet_K =
          std::max(worst_other_outlet_K, std::fabs(IsenthalpicOutletTemperature(tabulated, mass, t, volume, 2e5) -
                                                   IsenthalpicOutletTemperature(direct, mass, t, volume, 2e5)));
      worst_heat_K = std::max(worst_heat_K, std::fabs(TankTemperatureAfterHeat(tabulated, mass, t, volume, 50.0, t) -
                                                      TankTemperatureAfterHeat(direct, mass, t, volume, 50.0, t)));
    }
  }
  EXPECT_LT(worst_p, 1e-8);
  EXPECT_LT(worst_rate, 2e-8);  // a ratio of the quantities above: their errors add
  EXPECT_LT(worst_outlet_K, 1e-6);
  EXPECT_LT(worst_other_outlet_K, 1e-6);
  EXPECT_LT(worst_heat_K, 1e-6);
  std::printf("p %.2g rate %.2g outlet %.2g K other outlet %.2g K heat %.2g K\n", worst_p, worst_rate, worst_outlet_K,
              worst_other_outlet_K, worst_heat_K);
}

// The wall's film (models/wall_heat.hpp RealGasFilm) with the table: rho, c_p and beta within
// the tolerances of c_p and the slopes above (beta is a ratio of the slopes: 1e-7), mu and k
// (the direct correlations at the table's density) within 1e-8.
TEST(ReferenceTable, FilmAgainstTheDirectFilm) {
  const Fluid& fluid = Nitrogen();
  const ReferenceTable table = BuildReferenceTable(fluid, DefaultBox(fluid));
  double worst_density = 0.0, worst_cp = 0.0, worst_beta = 0.0, worst_transport = 0.0;
  for (const double p : {1e5, 20e5, 80e5, 150e5}) {
    for (const double t : {245.0, 268.4, 281.0}) {
      const double guess = 1.0001 * DensityFromPressureTemperature(fluid, p, t);
      const FilmProperties a = RealGasFilm(fluid, p, t, guess, &table);
      const FilmProperties b = RealGasFilm(fluid, p, t, guess);
      worst_density = std::max(worst_density, Relative(a.density_kg_per_m3, b.density_kg_per_m3));
      worst_cp = std::max(worst_cp, Relative(a.cp_J_per_kgK, b.cp_J_per_kgK));
      worst_beta = std::max(worst_beta, Relative(a.expansion_coefficient_per_K, b.expansion_coefficient_per_K));
      worst_transport = std::max({worst_transport, Relative(a.viscosity_Pa_s, b.viscosity_Pa_s),
                                  Relative(a.thermal_conductivity_W_per_mK, b.thermal_conductivity_W_per_mK)});
    }
  }
  EXPECT_LT(worst_density, 1e-8);
  EXPECT_LT(worst_cp, 5e-8);
  EXPECT_LT(worst_beta, 1e-7);
  EXPECT_LT(worst_transport, 1e-8);
  std::printf("film: rho %.2g cp %.2g beta %.2g transport %.2g\n", worst_density, worst_cp, worst_beta, worst_transport);
}

}  // namespace
}  // namespace coldgas
