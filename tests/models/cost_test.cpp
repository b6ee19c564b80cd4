// The cost optima: the x_m of eq. 4.17 zeroes dC_T/dx_m of eq. 4.49 and the t_1 of eq. 4.46
// minimises it, both checked by finite differences of TotalCost (independent of the optimum
// formulas). And the digest's finding on the 1985 program: its t_1 does not minimise its own C_T.

#include <cmath>

#include <gtest/gtest.h>

#include "models/cost.hpp"
#include "models/sizing.hpp"

namespace coldgas {
namespace cost_test {

// The report's selected design (Table 5.1 case 8: F_e = 0.8 N, p_0b = 3 daN/cm2); the SystemParams
// defaults are the chapter-5 inputs.
SystemParams Case8(EquationSet equations) {
  SystemParams s;
  s.model = ModelOptionsFor(equations);
  s.design.thrust_N = 0.8;
  s.design.stagnation_pressure_Pa = 3e5;
  return s;
}


TEST(Cost, OptimalFiringTimeMinimisesTheTextCost) {
  const SystemParams s = Case8(EquationSet::kReportText);
  const SizingResult r = SizeDesign(s);
  const CostInputs in = DesignCostInputs(s, r);
  const double t1 = OptimalFiringTime(in, r.residual_fraction, s.model);
  const double c0 = TotalCost(in, r.residual_fraction, t1, s.model);
  const double h = 1e-4 * t1;
  const double slope = (TotalCost(in, r.residual_fraction, t1 + h, s.model) -
                        TotalCost(in, r.residual_fraction, t1 - h, s.model)) / (2.0 * h);
  // central difference: truncation ~ h^2 C''' ~ 1e-6 of C/t1; a wrong optimum gives O(C/t1)
  EXPECT_LT(std::fabs(slope), 1e-6 * c0 / t1);
  EXPECT_GT(TotalCost(in, r.residual_fraction, 1.01 * t1, s.model), c0);
  EXPECT_GT(TotalCost(in, r.residual_fraction, 0.99 * t1, s.model), c0);
}

TEST(Cost, OptimalResidualFractionZeroesTheCostDerivative) {
  for (EquationSet eq : {EquationSet::kReportText, EquationSet::kReportProgram}) {
    const SystemParams s = Case8(eq);
    const SizingResult r = SizeDesign(s);
    const CostInputs in = DesignCostInputs(s, r);
    const double x = OptimalResidualFraction(in);
    EXPECT_DOUBLE_EQ(x, r.residual_fraction);
    const double h = 1e-5 * x;
    const double slope = (TotalCost(in, x + h, r.firing_time_s, s.model) - TotalCost(in, x - h, r.firing_time_s, s.model)) / (2.0 * h);
    // dC/dx is of order C_T / x_m away from the optimum (~2e4 here); at it, below 1e-4 of that
    EXPECT_LT(std::fabs(slope), 1e-4 * r.total_cost / x);
    EXPECT_GT(TotalCost(in, 1.05 * x, r.firing_time_s, s.model), r.total_cost);
    EXPECT_GT(TotalCost(in, 0.95 * x, r.firing_time_s, s.model), r.total_cost);
  }
}

TEST(Cost, TheProgramsFiringTimeDoesNotMinimiseItsOwnCost) {
  // Digest sec. 8 item 3: "case 8 costs 406.89 at 0.448 s, 405.94 at 0.482 s" (printed to 0.01).
  const SystemParams s = Case8(EquationSet::kReportProgram);
  const SizingResult r = SizeDesign(s);
  const CostInputs in = DesignCostInputs(s, r);
  EXPECT_NEAR(r.firing_time_s, 0.448, 0.0005);
  EXPECT_NEAR(r.total_cost, 406.89, 0.005 + 0.01);
  EXPECT_NEAR(TotalCost(in, r.residual_fraction, 0.482, s.model), 405.94, 0.005 + 0.01);
}

}  // namespace
}  // namespace coldgas
