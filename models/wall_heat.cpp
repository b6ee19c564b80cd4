#include "models/wall_heat.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/real_gas.hpp"

namespace coldgas {
namespace {
constexpr double kGravity_m_per_s2 = 9.80665;  // standard gravity
// Geankoplis Table 4.7-1: where the laminar range starts.
constexpr double kLaminarRayleigh = 1e4;

/// The film of the real gas at (density, T_film) from its state there.
FilmProperties FilmOfState(const Fluid& fluid, double density_kg_per_m3, double film_temperature_K,
                           const FluidState& state) {
  const TransportProperties transport = TransportFromDensityTemperature(fluid, density_kg_per_m3, film_temperature_K);
  FilmProperties film;
  film.density_kg_per_m3 = density_kg_per_m3;
  film.cp_J_per_kgK = state.cp_J_per_kgK;
  film.viscosity_Pa_s = transport.viscosity_Pa_s;
  film.thermal_conductivity_W_per_mK = transport.thermal_conductivity_W_per_mK;
  // beta = -(1/rho)(drho/dT)_p = (dp/dT)_rho / (rho (dp/drho)_T)
  film.expansion_coefficient_per_K =
      state.dp_dT_at_constant_rho_Pa_per_K / (density_kg_per_m3 * state.dp_drho_at_constant_T_m2_per_s2);
  return film;
}
}  // namespace

FilmProperties RealGasFilm(const Fluid& fluid, double pressure_Pa, double film_temperature_K,
                           double density_guess_kg_per_m3) {
  const double density =
      DensityFromPressureTemperature(fluid, pressure_Pa, film_temperature_K, DensityRoot::kGas, density_guess_kg_per_m3);
  return FilmOfState(fluid, density, film_temperature_K, StateFromDensityTemperature(fluid, density, film_temperature_K));
}

FilmProperties RealGasFilm(const Fluid& fluid, double pressure_Pa, double film_temperature_K,
                           double density_guess_kg_per_m3, const ReferenceTable* table) {
  if (table != nullptr && density_guess_kg_per_m3 > 0.0) {
    // Newton on p(rho) at T_film (slope (dp/drho)_T > 0 in the gas), to 1e-12 relative as the
    // direct density's.
    double density = density_guess_kg_per_m3;
    for (int step = 0; step < 50; ++step) {
      ReducedDerivatives reduced;
      if (!InterpolateReduced(*table, fluid, density, film_temperature_K, reduced)) break;
      const FluidState state = StateFromReducedDerivatives(fluid, density, film_temperature_K, reduced);
      if (!(state.dp_drho_at_constant_T_m2_per_s2 > 0.0)) break;
      const double d_density = -(state.pressure_Pa - pressure_Pa) / state.dp_drho_at_constant_T_m2_per_s2;
      if (!(density + d_density > 0.0)) break;
      if (std::fabs(d_density) <= 1e-12 * density) {
        // The state at the converged density (the step is below its rounding's effect on the properties).
        return FilmOfState(fluid, density, film_temperature_K, state);
      }
      density += d_density;
    }
  }
  return RealGasFilm(fluid, pressure_Pa, film_temperature_K, density_guess_kg_per_m3);
}

FilmProperties PerfectGasFilm(const Fluid& fluid, double pressure_Pa, double film_temperature_K,
                              double cp_J_per_kgK) {
  const double density = pressure_Pa / (fluid.SpecificGasConstant_J_per_kgK() * film_temperature_K);
  const TransportProperties transport = TransportFromDensityTemperature(fluid, density, film_temperature_K);
  FilmProperties film;
  film.density_kg_per_m3 = density;
  film.cp_J_per_kgK = cp_J_per_kgK;
  film.viscosity_Pa_s = transport.viscosity_Pa_s;
  film.thermal_conductivity_W_per_mK = transport.thermal_conductivity_W_per_mK;
  film.expansion_coefficient_per_K = 1.0 / film_temperature_K;
  return film;
}

double NaturalConvectionNusselt(double rayleigh) {
  // Geankoplis (1993) eq. 4.7-4, Table 4.7-1, vertical planes and cylinders.
  return rayleigh >= kTurbulentRayleigh ? TurbulentNusselt(rayleigh) : SubTurbulentNusselt(rayleigh);
}

double TurbulentNusselt(double rayleigh) { return 0.13 * std::cbrt(rayleigh); }

double SubTurbulentNusselt(double rayleigh) {
  if (rayleigh >= kLaminarRayleigh) return 0.59 * std::sqrt(std::sqrt(rayleigh));
  return 1.36 * std::pow(rayleigh, 0.2);
}

namespace {
/// Gr, Pr and Ra of InnerNaturalConvection, without Nu.
NaturalConvection InnerDimensionless(const FilmProperties& film, double wall_temperature_K, double gas_temperature_K,
                                     double length_m) {
  NaturalConvection result;
  const double kinematic_viscosity_m2_per_s = film.viscosity_Pa_s / film.density_kg_per_m3;
  result.grashof = kGravity_m_per_s2 * film.expansion_coefficient_per_K *
                   std::abs(wall_temperature_K - gas_temperature_K) * length_m * length_m * length_m /
                   (kinematic_viscosity_m2_per_s * kinematic_viscosity_m2_per_s);
  result.prandtl = film.cp_J_per_kgK * film.viscosity_Pa_s / film.thermal_conductivity_W_per_mK;
  result.rayleigh = result.grashof * result.prandtl;
  return result;
}
}  // namespace

double InnerRayleigh(const FilmProperties& film, double wall_temperature_K, double gas_temperature_K,
                     double length_m) {
  return InnerDimensionless(film, wall_temperature_K, gas_temperature_K, length_m).rayleigh;
}

NaturalConvection InnerNaturalConvection(const FilmProperties& film, double wall_temperature_K,
                                         double gas_temperature_K, double length_m) {
  NaturalConvection result = InnerDimensionless(film, wall_temperature_K, gas_temperature_K, length_m);
  result.nusselt = NaturalConvectionNusselt(result.rayleigh);
  result.coefficient_W_per_m2K = result.nusselt * film.thermal_conductivity_W_per_mK / length_m;
  return result;
}

double BlendedGeankoplisNusselt(double rayleigh) {
  const double half_width = std::log(kTurbulentBlendHalfWidth);
  const double x = std::log(rayleigh / kTurbulentRayleigh);
  if (!(std::abs(x) < half_width)) return NaturalConvectionNusselt(rayleigh);
  const double w = 0.5 * (x + half_width) / half_width;  // 0 at the blend's low end, 1 at its high end
  return (1.0 - w) * SubTurbulentNusselt(rayleigh) + w * TurbulentNusselt(rayleigh);
}

NaturalConvection InnerNaturalConvectionBlended(const FilmProperties& film, double wall_temperature_K,
                                                double gas_temperature_K, double length_m) {
  NaturalConvection result = InnerDimensionless(film, wall_temperature_K, gas_temperature_K, length_m);
  result.nusselt = BlendedGeankoplisNusselt(result.rayleigh);
  result.coefficient_W_per_m2K = result.nusselt * film.thermal_conductivity_W_per_mK / length_m;
  return result;
}

double ChurchillChuNusselt(double rayleigh, double prandtl, ConvectionGeometry geometry) {
  switch (geometry) {
    case ConvectionGeometry::kVertical: {  // Incropera eq. 9.26
      const double b = 0.387 * std::pow(rayleigh, 1.0 / 6.0) /
                       std::pow(1.0 + std::pow(0.492 / prandtl, 9.0 / 16.0), 8.0 / 27.0);
      return (0.825 + b) * (0.825 + b);
    }
    case ConvectionGeometry::kHorizontalCylinder: {  // eq. 9.34
      const double b = 0.387 * std::pow(rayleigh, 1.0 / 6.0) /
                       std::pow(1.0 + std::pow(0.559 / prandtl, 9.0 / 16.0), 8.0 / 27.0);
      return (0.60 + b) * (0.60 + b);
    }
    case ConvectionGeometry::kSphere:  // eq. 9.35
      return 2.0 + 0.589 * std::sqrt(std::sqrt(rayleigh)) / std::pow(1.0 + std::pow(0.469 / prandtl, 9.0 / 16.0), 4.0 / 9.0);
  }
  return 0.0;
}

NaturalConvection InnerNaturalConvectionChurchillChu(const FilmProperties& film, double wall_temperature_K,
                                                     double gas_temperature_K, double length_m,
                                                     ConvectionGeometry geometry) {
  NaturalConvection result = InnerDimensionless(film, wall_temperature_K, gas_temperature_K, length_m);
  result.nusselt = ChurchillChuNusselt(result.rayleigh, result.prandtl, geometry);
  result.coefficient_W_per_m2K = result.nusselt * film.thermal_conductivity_W_per_mK / length_m;
  return result;
}

double WallToGasHeat_W(double inner_coefficient_W_per_m2K, double inner_area_m2, double wall_temperature_K,
                       double gas_temperature_K) {
  return inner_coefficient_W_per_m2K * inner_area_m2 * (wall_temperature_K - gas_temperature_K);
}

WallRelaxation RelaxGasAndWall(double gas_heat_capacity_J_per_K, double wall_heat_capacity_J_per_K,
                               double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                               double structure_temperature_K, double gas_temperature_K, double wall_temperature_K,
                               double time_s) {
  // A = [[-a, a], [b, -(b + c)]], a = H/C_g, b = H/C_w, c = G/C_w.
  const double a = gas_to_wall_W_per_K / gas_heat_capacity_J_per_K;
  const double b = gas_to_wall_W_per_K / wall_heat_capacity_J_per_K;
  const double c = wall_to_structure_W_per_K / wall_heat_capacity_J_per_K;
  const double gas0_K = gas_temperature_K - structure_temperature_K;
  const double wall0_K = wall_temperature_K - structure_temperature_K;
  const double mu = -0.5 * (a + b + c);
  // delta^2 = mu^2 - det = ((a - b - c)/2)^2 + a b, a sum of squares (no cancellation).
  const double half_difference = 0.5 * (a - b - c);
  const double delta = std::sqrt(half_difference * half_difference + a * b);
  // The eigenvalues: lambda_2 = mu - delta directly, lambda_1 = det/lambda_2 (mu + delta cancels
  // when det << mu^2); det = a c.
  const double lambda2 = mu - delta;
  const double lambda1 = lambda2 < 0.0 ? a * c / lambda2 : 0.0;
  const double e1 = std::exp(lambda1 * time_s), e2 = std::exp(lambda2 * time_s);
  const double cosh_term = 0.5 * (e1 + e2);  // e^(mu t) cosh(delta t)
  // e^(mu t) sinh(delta t)/delta, by its series where the difference would cancel.
  const double x = delta * time_s;
  const double sinh_term = x > 1e-2 ? (e1 - e2) / (2.0 * delta)
                                    : std::exp(mu * time_s) * time_s * (1.0 + x * x / 6.0 + x * x * x * x / 120.0);
  // e^(A t) x0 = cosh_term x0 + sinh_term (A - mu I) x0.
  // (A - mu I) = [[-(a - b - c)/2, a], [b, (a - b - c)/2]].
  const double gas_K = cosh_term * gas0_K + sinh_term * (-half_difference * gas0_K + a * wall0_K);
  const double wall_K = cosh_term * wall0_K + sinh_term * (b * gas0_K + half_difference * wall0_K);
  WallRelaxation result;
  result.gas_temperature_K = structure_temperature_K + gas_K;
  result.wall_temperature_K = structure_temperature_K + wall_K;
  result.heat_to_gas_J = gas_heat_capacity_J_per_K * (gas_K - gas0_K);
  result.heat_from_structure_J = wall_heat_capacity_J_per_K * (wall_K - wall0_K) + result.heat_to_gas_J;
  return result;
}

namespace {
/// H of InnerConductance_W_per_K, with its exponent where asked (InnerExchangeOf): one body for both.
template <bool kExponent>
InnerExchange Exchange(const TankInnerWall& wall, const FilmProperties& film, NusseltSide side,
                       double wall_temperature_K, double gas_temperature_K) {
  // Never below the gas sphere's conduction limit (kConductionNusselt): h = max(correlation, 2 pi^2/3 k/D),
  // the correlation on the side of Ra = 1e9 held, if one is.
  const double rayleigh = InnerRayleigh(film, wall_temperature_K, gas_temperature_K, wall.length_m);
  const bool turbulent = side == NusseltSide::kTurbulent || (side == NusseltSide::kAsIs && rayleigh >= kTurbulentRayleigh);
  const double correlation = turbulent ? TurbulentNusselt(rayleigh) : SubTurbulentNusselt(rayleigh);
  const double nusselt = std::max(correlation, kConductionNusselt);
  const double coefficient_W_per_m2K = nusselt * film.thermal_conductivity_W_per_mK / wall.length_m;
  InnerExchange exchange;
  exchange.conductance_W_per_K = wall.coefficient_scale * coefficient_W_per_m2K * wall.area_m2;  // Q = H (T_w - T)
  if constexpr (kExponent) {
    exchange.exponent = correlation < kConductionNusselt ? 0.0
                        : turbulent                      ? 1.0 / 3.0
                        : rayleigh >= kLaminarRayleigh   ? 0.25
                                                         : 0.2;
  }
  return exchange;
}
}  // namespace

double InnerConductance_W_per_K(const TankInnerWall& wall, const FilmProperties& film, NusseltSide side,
                                double wall_temperature_K, double gas_temperature_K) {
  return Exchange<false>(wall, film, side, wall_temperature_K, gas_temperature_K).conductance_W_per_K;
}

InnerExchange InnerExchangeOf(const TankInnerWall& wall, const FilmProperties& film, NusseltSide side,
                              double wall_temperature_K, double gas_temperature_K) {
  return Exchange<true>(wall, film, side, wall_temperature_K, gas_temperature_K);
}

WallRelaxation RelaxGasAndWallPiecewise(double gas_heat_capacity_J_per_K, double wall_heat_capacity_J_per_K,
                                        double wall_to_structure_W_per_K, double structure_temperature_K,
                                        double gas_temperature_K, double wall_temperature_K, double t_begin_s,
                                        double t_end_s,
                                        const std::function<double(double wall_K, double gas_K)>& conductance_W_per_K,
                                        std::vector<WallRelaxationPiece>& pieces) {
  WallRelaxation end;
  end.gas_temperature_K = gas_temperature_K;
  end.wall_temperature_K = wall_temperature_K;
  pieces.clear();
  const auto relax = [&](double conductance, double time_s) {
    return RelaxGasAndWall(gas_heat_capacity_J_per_K, wall_heat_capacity_J_per_K, conductance,
                           wall_to_structure_W_per_K, structure_temperature_K, end.gas_temperature_K,
                           end.wall_temperature_K, time_s);
  };
  HeldConductancePieces schedule(t_begin_s, t_end_s);
  while (!schedule.done()) {
    const double h0 = conductance_W_per_K(end.wall_temperature_K, end.gas_temperature_K);
    if (!(h0 >= 0.0) || !std::isfinite(h0)) {
      throw NumericalError(fmt::format("no wall-gas conductance (h A = {} W/K) at T = {} K, T_w = {} K", h0,
                                       end.gas_temperature_K, end.wall_temperature_K));
    }
    const double piece_s = schedule.Trial(h0, gas_heat_capacity_J_per_K);
    const WallRelaxation trial = relax(h0, piece_s);
    const double h1 = conductance_W_per_K(trial.wall_temperature_K, trial.gas_temperature_K);
    if (!schedule.Accept(h0, h1)) continue;
    const double conductance = 0.5 * (h0 + h1);
    const WallRelaxation piece = relax(conductance, piece_s);
    pieces.push_back({schedule.start_s(), end.gas_temperature_K, end.wall_temperature_K, conductance});
    end.gas_temperature_K = piece.gas_temperature_K;
    end.wall_temperature_K = piece.wall_temperature_K;
    end.heat_to_gas_J += piece.heat_to_gas_J;
    end.heat_from_structure_J += piece.heat_from_structure_J;
    schedule.Advance();
  }
  return end;
}

WallRelaxation RelaxationAt(const std::vector<WallRelaxationPiece>& pieces, double gas_heat_capacity_J_per_K,
                            double wall_heat_capacity_J_per_K, double wall_to_structure_W_per_K,
                            double structure_temperature_K, double t_s) {
  auto piece = std::upper_bound(pieces.begin(), pieces.end(), t_s,
                                [](double t, const WallRelaxationPiece& p) { return t < p.start_s; });
  if (piece != pieces.begin()) --piece;
  return RelaxGasAndWall(gas_heat_capacity_J_per_K, wall_heat_capacity_J_per_K, piece->conductance_W_per_K,
                         wall_to_structure_W_per_K, structure_temperature_K, piece->gas_K, piece->wall_K,
                         std::max(0.0, t_s - piece->start_s));
}

}  // namespace coldgas
