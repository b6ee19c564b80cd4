// models/wall_heat: the inner natural-convection coefficient against values computed by hand from
// Geankoplis's Nu = C Ra^n (the arithmetic is written beside each), the film properties against
// the equation of state's own derivatives and the perfect-gas limits, and the lumped wall.
// Tolerances: 1e-12 relative where the same closed form is evaluated in another order (rounding
// only); looser ones are stated where a finite difference or a physical limit is compared.
#include <cmath>

#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"
#include "models/wall_heat.hpp"
#include "tests/models/ideal_gas_fluid.hpp"

namespace coldgas {
namespace wall_heat_test {

FilmProperties HandFilm() {
  FilmProperties film;
  film.density_kg_per_m3 = 100.0;
  film.cp_J_per_kgK = 1100.0;
  film.viscosity_Pa_s = 2e-5;
  film.thermal_conductivity_W_per_mK = 0.03;
  film.expansion_coefficient_per_K = 0.004;
  return film;
}

TEST(WallHeat, TurbulentRangeAgainstHandValues) {
  // nu = 2e-5/100 = 2e-7 m2/s; Gr = 9.80665 * 0.004 * 50 * 1.5^3 / (2e-7)^2 = 1.6548721875e14;
  // Pr = 1100 * 2e-5 / 0.03 = 0.733333; Ra = 1.2135729375e14 >= 1e9: Nu = 0.13 Ra^(1/3) = 6436.2363;
  // h = Nu * 0.03 / 1.5 = 128.72473 W/(m2 K).
  const NaturalConvection c = InnerNaturalConvection(HandFilm(), 300.0, 250.0, 1.5);
  EXPECT_NEAR(c.grashof / 1.6548721875e14, 1.0, 1e-12);
  EXPECT_NEAR(c.prandtl, 0.7333333333333334, 1e-15);
  EXPECT_NEAR(c.rayleigh / 1.2135729375e14, 1.0, 1e-12);
  EXPECT_NEAR(c.nusselt / 6436.236294453994, 1.0, 1e-12);
  EXPECT_NEAR(c.coefficient_W_per_m2K / 128.72472588907988, 1.0, 1e-12);
  // Only |T_w - T_g| counts: the gas warmer than the wall gives the same coefficient.
  EXPECT_EQ(InnerNaturalConvection(HandFilm(), 250.0, 300.0, 1.5).coefficient_W_per_m2K, c.coefficient_W_per_m2K);
}

TEST(WallHeat, LaminarAndLowRangesAgainstHandValues) {
  // L = 0.01 m, dT = 10 K: Ra = 7.1915433e6 in [1e4, 1e9): Nu = 0.59 Ra^(1/4) = 30.553259, h = 91.659776.
  const NaturalConvection laminar = InnerNaturalConvection(HandFilm(), 260.0, 250.0, 0.01);
  EXPECT_NEAR(laminar.rayleigh / 7191543.333333334, 1.0, 1e-12);
  EXPECT_NEAR(laminar.nusselt / 30.553258681388787, 1.0, 1e-12);
  EXPECT_NEAR(laminar.coefficient_W_per_m2K / 91.65977604416635, 1.0, 1e-12);
  // L = 1 mm, dT = 1 K: Ra = 719.15433 < 1e4: Nu = 1.36 Ra^(1/5) = 5.0687787, h = 152.06336.
  const NaturalConvection low = InnerNaturalConvection(HandFilm(), 251.0, 250.0, 0.001);
  EXPECT_NEAR(low.nusselt / 5.068778678050549, 1.0, 1e-12);
  EXPECT_NEAR(low.coefficient_W_per_m2K / 152.06336034151647, 1.0, 1e-12);
  // The range ends, on their upper side (Table 4.7-1's rows start there).
  EXPECT_DOUBLE_EQ(NaturalConvectionNusselt(1e9), 0.13 * 1e3);
  EXPECT_DOUBLE_EQ(NaturalConvectionNusselt(1e4), 0.59 * 10.0);
  EXPECT_EQ(NaturalConvectionNusselt(0.0), 0.0);  // no temperature difference, no convection
}

// The two sides of the turbulent jump, each extended past it (the replay holds one over its
// steps): each is NaturalConvectionNusselt on its side, to the bit, and at Ra = 1e9 they differ
// by Geankoplis's jump, 0.13 x 1000 against 0.59 x 1e9^(1/4) = 104.92: +23.9 %.
TEST(WallHeat, TurbulentAndSubTurbulentSidesAreTheCorrelationOnTheirSides) {
  for (const double rayleigh : {1e9, 2.5e9, 1e12}) EXPECT_EQ(TurbulentNusselt(rayleigh), NaturalConvectionNusselt(rayleigh));
  for (const double rayleigh : {0.0, 10.0, 9999.0, 1e4, 3e6, 999999999.0}) {
    EXPECT_EQ(SubTurbulentNusselt(rayleigh), NaturalConvectionNusselt(rayleigh));
  }
  EXPECT_NEAR(TurbulentNusselt(kTurbulentRayleigh) / SubTurbulentNusselt(kTurbulentRayleigh), 130.0 / 104.92, 1e-4);
  EXPECT_GT(SubTurbulentNusselt(2e9), 0.0);  // extended: the laminar form above 1e9
  EXPECT_NEAR(SubTurbulentNusselt(2e9), 0.59 * std::pow(2e9, 0.25), 1e-12 * SubTurbulentNusselt(2e9));
}

// InnerExchangeOf's exponent n is d ln H / d ln |T_w - T| (the reduced wall's inner surface is
// solved from it, models/wall_conduction.hpp ReducedInnerTemperature_K): on each branch of the
// correlation (turbulent 1/3; laminar 1/4 and 1/5 below Ra = 1e4, the sub-turbulent side held
// above 1e9; the turbulent side held below it) and on the conduction floor (0), against the
// central difference of ln H in ln |T_w - T| over +-1e-4 (its truncation ~1e-8, its rounding
// ~1e-12: within 1e-7; a wrong branch's exponent misses by >= 0.05). H itself is
// InnerConductance_W_per_K's to the bit.
TEST(WallHeat, InnerExchangeExponentIsTheLogSlopeOfTheConductance) {
  struct Case {
    double length_m, difference_K;
    NusseltSide side;
    double exponent;
  };
  // Ra (HandFilm): L = 1.5 m, 50 K: 1.2e14; L = 1 cm, 10 K: 7.2e6; L = 1 mm, 10 K: 7.2e3 (Nu =
  // 1.36 Ra^(1/5) = 8.0, above the floor's 6.58); L = 1 mm, 1 K: 719 (Nu 5.07, on the floor).
  for (const Case& c : {Case{1.5, 50.0, NusseltSide::kAsIs, 1.0 / 3.0}, Case{1.5, 50.0, NusseltSide::kSubTurbulent, 0.25},
                        Case{0.01, 10.0, NusseltSide::kAsIs, 0.25}, Case{0.01, 10.0, NusseltSide::kTurbulent, 1.0 / 3.0},
                        Case{0.001, 10.0, NusseltSide::kAsIs, 0.2}, Case{0.001, 1.0, NusseltSide::kAsIs, 0.0}}) {
    const TankInnerWall wall{0.2, c.length_m, 0.8};
    const double gas_K = 250.0, wall_K = gas_K + c.difference_K, step = 1e-4;
    const InnerExchange exchange = InnerExchangeOf(wall, HandFilm(), c.side, wall_K, gas_K);
    EXPECT_EQ(exchange.conductance_W_per_K, InnerConductance_W_per_K(wall, HandFilm(), c.side, wall_K, gas_K));
    EXPECT_EQ(exchange.exponent, c.exponent) << c.length_m << " " << c.difference_K;
    const double up = InnerConductance_W_per_K(wall, HandFilm(), c.side, gas_K + c.difference_K * std::exp(step), gas_K);
    const double down = InnerConductance_W_per_K(wall, HandFilm(), c.side, gas_K + c.difference_K * std::exp(-step), gas_K);
    EXPECT_NEAR(std::log(up / down) / (2.0 * step), exchange.exponent, 1e-7) << c.length_m << " " << c.difference_K;
  }
}

TEST(WallHeat, RealGasFilmMatchesTheEquationOfState) {
  const Fluid& n2 = Nitrogen();
  const double p = 100e5;
  const double T = 250.0;
  const FilmProperties film = RealGasFilm(n2, p, T);
  EXPECT_NEAR(PressureFromDensityTemperature(n2, film.density_kg_per_m3, T) / p, 1.0, 1e-12);
  // beta = -(1/rho)(drho/dT)_p by a central difference of rho(p, T) with dT = 1e-3 K: truncation
  // ~ (dT)^2 rho'''/6 ~ 1e-8 relative, rounding ~ 1e-16/1e-3 ~ 1e-13: checked to 1e-6.
  const double dT = 1e-3;
  const double drho_dT = (DensityFromPressureTemperature(n2, p, T + dT) - DensityFromPressureTemperature(n2, p, T - dT)) / (2 * dT);
  EXPECT_NEAR(film.expansion_coefficient_per_K / (-drho_dT / film.density_kg_per_m3), 1.0, 1e-6);
  const TransportProperties transport = TransportFromDensityTemperature(n2, film.density_kg_per_m3, T);
  EXPECT_EQ(film.viscosity_Pa_s, transport.viscosity_Pa_s);
  EXPECT_EQ(film.thermal_conductivity_W_per_mK, transport.thermal_conductivity_W_per_mK);
  // Real nitrogen at 100 bar, 250 K expands more than a perfect gas (beta T > 1): 1 < beta T < 1.5.
  EXPECT_GT(film.expansion_coefficient_per_K * T, 1.0);
  EXPECT_LT(film.expansion_coefficient_per_K * T, 1.5);
}

TEST(WallHeat, RealFilmTendsToThePerfectOneAtLowPressure) {
  // At 1 kPa nitrogen's Z - 1 is ~ 1e-5, so rho and beta agree with the perfect gas to 1e-4.
  const Fluid& n2 = Nitrogen();
  const FilmProperties real = RealGasFilm(n2, 1e3, 300.0);
  const FilmProperties perfect = PerfectGasFilm(n2, 1e3, 300.0, real.cp_J_per_kgK);
  EXPECT_NEAR(real.density_kg_per_m3 / perfect.density_kg_per_m3, 1.0, 1e-4);
  EXPECT_NEAR(real.expansion_coefficient_per_K / perfect.expansion_coefficient_per_K, 1.0, 1e-4);
  EXPECT_EQ(perfect.expansion_coefficient_per_K, 1.0 / 300.0);
}

// The conducting wall's Geankoplis (issue 23): its jump at Ra = 1e9 blended over 1e9 x [1/1.1, 1.1],
// the correlation itself outside, continuous at both ends of the blend and monotone across it.
TEST(WallHeat, BlendedGeankoplisIsContinuousAndTheCorrelationOutside) {
  for (const double ra : {1e3, 1e6, 1e9 / 1.1001, 1e9 * 1.1001, 1e12}) {
    EXPECT_EQ(BlendedGeankoplisNusselt(ra), NaturalConvectionNusselt(ra)) << ra;
  }
  const double low = 1e9 / kTurbulentBlendHalfWidth, high = 1e9 * kTurbulentBlendHalfWidth;
  EXPECT_NEAR(BlendedGeankoplisNusselt(low * (1 + 1e-12)), SubTurbulentNusselt(low), 1e-9);
  EXPECT_NEAR(BlendedGeankoplisNusselt(high * (1 - 1e-12)), TurbulentNusselt(high), 1e-9);
  double previous = 0.0;
  for (int i = 0; i <= 100; ++i) {
    const double ra = low * std::pow(high / low, i / 100.0);
    const double nu = BlendedGeankoplisNusselt(ra);
    EXPECT_GT(nu, previous) << ra;
    previous = nu;
  }
  // Halfway (in ln Ra, at 1e9) the mean of the two sides: (104.9 + 130)/2.
  EXPECT_NEAR(BlendedGeankoplisNusselt(1e9), 0.5 * (SubTurbulentNusselt(1e9) + TurbulentNusselt(1e9)), 1e-9);
}

TEST(WallHeat, NoTransportDataIsNamed) {
  // Every reference fluid has transport correlations now (issue 23); a fluid without them (the
  // tests' perfect gas as a Helmholtz fluid) is refused with NoSolutionError.
  EXPECT_THROW(RealGasFilm(test_fluids::IdealGasFluid(296.8, 1.4), 1e6, 300.0), NoSolutionError);
  EXPECT_NO_THROW(RealGasFilm(Helium(), 1e6, 300.0));
  EXPECT_NO_THROW(RealGasFilm(Argon(), 1e6, 300.0));
}

TEST(WallHeat, LumpedWallRates) {
  LumpedWall wall;
  wall.heat_capacity_J_per_K = 310.0 * 500.0;          // m_w c_w
  wall.wall_to_structure_W_per_K = 5.0 * 1.8;          // h_out A_out
  wall.structure_temperature_K = 288.0;
  // Q_gas = 100 * 1.4 * (285 - 200) = 11900 W; Q_amb = 5 * 1.8 * (288 - 285) = 27 W;
  // dT_w/dt = (27 - 11900) / (310 * 500) = -0.0766 K/s.
  const double q_gas = WallToGasHeat_W(100.0, 1.4, 285.0, 200.0);
  EXPECT_DOUBLE_EQ(q_gas, 11900.0);
  const double q_structure = StructureToWallHeat_W(wall, 285.0);
  EXPECT_DOUBLE_EQ(q_structure, 27.0);
  EXPECT_NEAR(WallTemperatureRate_K_per_s(wall, q_structure, q_gas), (27.0 - 11900.0) / 155000.0, 1e-16);
}

// RelaxGasAndWall, the closed-form rest of gas and wall (constant H), against exact solutions and
// a fine Runge-Kutta integration. Numbers of the default tank's order: C_g ~ 3.7 kJ/K, C_w ~ 7 kJ/K,
// H ~ 7 W/K, G = 0.5 W/K, the gas 0.1 K below the wall, 0.05 K below T_s = 300 K.
constexpr double kGasC = 3700.0, kWallC = 7200.0, kH = 7.0, kG = 0.5, kTs = 300.0;

// G = 0: gas and wall alone keep C_g T + C_w T_w, and their difference decays exactly as
// exp(-H (1/C_g + 1/C_w) t). Tolerances: the temperatures near 300 K carry an ulp of 5.7e-14 K,
// so their difference (0.1 K decayed to 2.9e-3 K) is known to ~4e-11 relative: 1e-10; the energy
// to a few ulps of C_g 300 K over C_g 0.1 K: 1e-11.
TEST(WallHeat, RestWithoutStructureKeepsTheEnergyAndDecaysExactly) {
  const double gas = 299.85, wall = 299.95, t = 1234.5;
  const WallRelaxation r = RelaxGasAndWall(kGasC, kWallC, kH, 0.0, kTs, gas, wall, t);
  const double energy = kGasC * gas + kWallC * wall;
  EXPECT_NEAR((kGasC * r.gas_temperature_K + kWallC * r.wall_temperature_K - energy) / (kGasC * 0.1), 0.0, 1e-11);
  const double decay = std::exp(-kH * (1.0 / kGasC + 1.0 / kWallC) * t);
  EXPECT_NEAR((r.wall_temperature_K - r.gas_temperature_K) / ((wall - gas) * decay), 1.0, 1e-10);
  EXPECT_NEAR(r.heat_to_gas_J / (kGasC * (r.gas_temperature_K - gas)), 1.0, 1e-10);
  EXPECT_NEAR(r.heat_from_structure_J / (kGasC * 0.1), 0.0, 1e-11);
}

// H = 0: the gas is left alone; the wall relaxes to T_s as exp(-G t/C_w) (no eigenvector of the
// general case is degenerate there: one eigenvalue is 0).
TEST(WallHeat, RestWithoutInnerExchangeRelaxesOnlyTheWall) {
  const double gas = 299.85, wall = 299.95, t = 5000.0;
  const WallRelaxation r = RelaxGasAndWall(kGasC, kWallC, 0.0, kG, kTs, gas, wall, t);
  EXPECT_NEAR(r.gas_temperature_K, gas, 1e-13);  // rounding of the general formula
  EXPECT_NEAR((r.wall_temperature_K - kTs) / ((wall - kTs) * std::exp(-kG * t / kWallC)), 1.0, 1e-12);
  EXPECT_EQ(r.heat_to_gas_J, 0.0);
  // No exchange at all: nothing moves.
  const WallRelaxation still = RelaxGasAndWall(kGasC, kWallC, 0.0, 0.0, kTs, gas, wall, t);
  EXPECT_EQ(still.gas_temperature_K, gas);
  EXPECT_EQ(still.wall_temperature_K, wall);
}

// The general case against classical RK4 with 2e5 steps over 20000 s on the deviations from T_s
// (h = 0.1 s against time constants >= 340 s: its truncation error ~(h/tau)^4/120 per step is
// nil), to 3e-13 K (5 ulps of 300 K, the closed form's rounding of T = T_s + x); and the semigroup
// property e^(A(t1+t2)) = e^(A t2) e^(A t1) (rounding). The structure's heat is the integral of
// G (T_s - T_w), integrated alongside, to 1e-10 of C_g 0.1 K.
TEST(WallHeat, RestAgainstRungeKuttaAndComposition) {
  const double gas = 299.85, wall = 299.95, t = 20000.0;
  const auto rates = [](double tg, double tw, double& dg, double& dw, double& dq) {
    dg = kH * (tw - tg) / kGasC;
    dw = (-kG * tw - kH * (tw - tg)) / kWallC;
    dq = -kG * tw;
  };
  double tg = gas - kTs, tw = wall - kTs, q = 0.0;  // deviations from T_s
  const int steps = 200000;
  const double h = t / steps;
  for (int i = 0; i < steps; ++i) {
    double g1, w1, q1, g2, w2, q2, g3, w3, q3, g4, w4, q4;
    rates(tg, tw, g1, w1, q1);
    rates(tg + 0.5 * h * g1, tw + 0.5 * h * w1, g2, w2, q2);
    rates(tg + 0.5 * h * g2, tw + 0.5 * h * w2, g3, w3, q3);
    rates(tg + h * g3, tw + h * w3, g4, w4, q4);
    tg += h / 6.0 * (g1 + 2 * g2 + 2 * g3 + g4);
    tw += h / 6.0 * (w1 + 2 * w2 + 2 * w3 + w4);
    q += h / 6.0 * (q1 + 2 * q2 + 2 * q3 + q4);
  }
  const WallRelaxation r = RelaxGasAndWall(kGasC, kWallC, kH, kG, kTs, gas, wall, t);
  EXPECT_NEAR(r.gas_temperature_K - kTs, tg, 3e-13);
  EXPECT_NEAR(r.wall_temperature_K - kTs, tw, 3e-13);
  EXPECT_NEAR(r.heat_from_structure_J, q, 1e-10 * kGasC * 0.1);
  const WallRelaxation first = RelaxGasAndWall(kGasC, kWallC, kH, kG, kTs, gas, wall, 7000.0);
  const WallRelaxation second =
      RelaxGasAndWall(kGasC, kWallC, kH, kG, kTs, first.gas_temperature_K, first.wall_temperature_K, t - 7000.0);
  EXPECT_NEAR(second.gas_temperature_K - kTs, r.gas_temperature_K - kTs, 3e-13);
  EXPECT_NEAR(first.heat_to_gas_J + second.heat_to_gas_J, r.heat_to_gas_J, 1e-9);
}

// A nearly empty tank (C_g = 1e-9 of C_w: grams of gas) is stiff for an integrator, not for the
// closed form: after 1 s the gas is at the wall's temperature (its time constant is 5e-7 s), the
// wall hardly moved, no NaN.
TEST(WallHeat, RestOfANearlyEmptyTankIsStableAndTheGasRidesWithTheWall) {
  const WallRelaxation r = RelaxGasAndWall(kWallC * 1e-9, kWallC, kH, kG, kTs, 250.0, 299.95, 1.0);
  ASSERT_TRUE(std::isfinite(r.gas_temperature_K));
  EXPECT_NEAR(r.gas_temperature_K, r.wall_temperature_K, 1e-9);
  EXPECT_NEAR(r.wall_temperature_K, 299.95, 1e-4);
}

}  // namespace
}  // namespace coldgas
