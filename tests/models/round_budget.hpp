#pragma once
// The budget tests' design of round numbers (tests only): F_e = 1 N, mdot = 1e-3 kg/s (c = 1000
// m/s), R_a = 0.5 m, N_b = 4, a diagonal inertia of 10, 20, 30 kg m^2; a momentum of 1 N m s costs
// 1 / (R_a c) = 2e-3 kg.

#include "models/budget.hpp"

namespace coldgas::test_budget {

inline BudgetInputs RoundBudgetInputs() {
  BudgetInputs in;
  in.inertia_kgm2 = {10.0, 0.0, 0.0, 0.0, 20.0, 0.0, 0.0, 0.0, 30.0};
  in.arm_m = 0.5;
  in.nozzles = 4;
  in.thrust_N = 1.0;
  in.mass_flow_kg_per_s = 1e-3;
  return in;
}

}  // namespace coldgas::test_budget
