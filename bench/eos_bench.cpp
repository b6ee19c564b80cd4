// Speed of the reference equations of state (models/real_gas.hpp), per call: p(rho, T), the full
// state, the (rho, u) -> T inversion with the previous step's T as guess (the replay's case) and
// without a guess, and rho(p, T). States: nitrogen and helium in the tank (200 bar, 293 K) and
// nitrogen at 150 bar, 288 K after a 1 % energy change. Each loop walks over a small table of
// densities so that no result is constant.

#include <array>
#include <string>

#include <benchmark/benchmark.h>

#include "models/real_gas.hpp"

namespace coldgas {
namespace {

const Fluid& FluidFor(int index) { return index == 0 ? Nitrogen() : Helium(); }

// 16 densities from 0.9 to 1.1 of the tank's at 200 bar, 293 K.
std::array<double, 16> TankDensities(const Fluid& fluid) {
  const double rho = DensityFromPressureTemperature(fluid, 200e5, 293.0);
  std::array<double, 16> densities{};
  for (int i = 0; i < 16; ++i) densities[i] = rho * (0.9 + 0.2 * i / 15.0);
  return densities;
}

void BM_PressureFromDensityTemperature(benchmark::State& state) {
  const Fluid& fluid = FluidFor(static_cast<int>(state.range(0)));
  const auto densities = TankDensities(fluid);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(PressureFromDensityTemperature(fluid, densities[i++ & 15], 293.0));
  state.SetLabel(std::string(fluid.name));
}
BENCHMARK(BM_PressureFromDensityTemperature)->Arg(0)->Arg(1);

void BM_StateFromDensityTemperature(benchmark::State& state) {
  const Fluid& fluid = FluidFor(static_cast<int>(state.range(0)));
  const auto densities = TankDensities(fluid);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(StateFromDensityTemperature(fluid, densities[i++ & 15], 293.0));
  state.SetLabel(std::string(fluid.name));
}
BENCHMARK(BM_StateFromDensityTemperature)->Arg(0)->Arg(1);

// (rho, u) -> T; range(1) = 1: with the previous T (2 K off) as guess, 0: no guess.
void BM_TemperatureFromDensityEnergy(benchmark::State& state) {
  const Fluid& fluid = FluidFor(static_cast<int>(state.range(0)));
  const bool warm = state.range(1) == 1;
  const auto densities = TankDensities(fluid);
  std::array<double, 16> energies{};
  for (int i = 0; i < 16; ++i) {
    energies[i] = StateFromDensityTemperature(fluid, densities[i], 288.0 + 0.5 * i).internal_energy_J_per_kg;
  }
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ & 15;
    const double guess = warm ? 290.0 + 0.5 * k : 0.0;
    benchmark::DoNotOptimize(TemperatureFromDensityEnergy(fluid, densities[k], energies[k], guess));
  }
  state.SetLabel(std::string(fluid.name) + (warm ? ", guess 2 K off" : ", no guess"));
}
BENCHMARK(BM_TemperatureFromDensityEnergy)->Args({0, 1})->Args({0, 0})->Args({1, 1})->Args({1, 0});

void BM_DensityFromPressureTemperature(benchmark::State& state) {
  const Fluid& fluid = FluidFor(static_cast<int>(state.range(0)));
  std::array<double, 16> pressures{};
  for (int i = 0; i < 16; ++i) pressures[i] = (150.0 + 5.0 * i) * 1e5;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(DensityFromPressureTemperature(fluid, pressures[i++ & 15], 293.0));
  state.SetLabel(std::string(fluid.name));
}
BENCHMARK(BM_DensityFromPressureTemperature)->Arg(0)->Arg(1);

// Below T_c the checks consult the ancillaries: nitrogen gas at 110 K, 10 bar (p_sigma = 1.47 MPa).
void BM_TemperatureFromDensityEnergyBelowCritical(benchmark::State& state) {
  const Fluid& n2 = Nitrogen();
  const double rho = DensityFromPressureTemperature(n2, 10e5, 110.0);
  const double u = StateFromDensityTemperature(n2, rho, 110.0).internal_energy_J_per_kg;
  for (auto _ : state) benchmark::DoNotOptimize(TemperatureFromDensityEnergy(n2, rho, u, 111.0));
}
BENCHMARK(BM_TemperatureFromDensityEnergyBelowCritical);

}  // namespace
}  // namespace coldgas

BENCHMARK_MAIN();
