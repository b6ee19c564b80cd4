#include "models/real_gas.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "models/helium_transport.hpp"

namespace coldgas {
namespace {

// The upper end of the density bracket: the densest states in range, at T_min and p_max, are
// 4.6 rho_r (nitrogen), 8.4 rho_r (helium) and 3.8 rho_r (argon).
constexpr double kMaximumReducedDensity = 20.0;

// The limits of the validity range, widened by 1e-9 relative so that a state computed at a limit
// (an inversion's T, or p recomputed from rho and T) is not refused for its rounding.
constexpr double kLimitSlack = 1e-9;
double LowestTemperature(const Fluid& fluid) { return fluid.minimum_temperature_K * (1.0 - kLimitSlack); }
double HighestTemperature(const Fluid& fluid) { return fluid.maximum_temperature_K * (1.0 + kLimitSlack); }
double HighestPressure(const Fluid& fluid) { return fluid.maximum_pressure_Pa * (1.0 + kLimitSlack); }

std::string PressureText(double pressure_Pa) {
  return fmt::format("{:.6g} Pa ({:.6g} bar)", pressure_Pa, pressure_Pa * 1e-5);
}

std::string StateAtPressure(const Fluid& fluid, double pressure_Pa, double temperature_K) {
  return fmt::format("{} at {:.6g} K and {}", fluid.name, temperature_K, PressureText(pressure_Pa));
}

std::string StateAtDensity(const Fluid& fluid, double density_kg_per_m3, double temperature_K) {
  return fmt::format("{} at {:.6g} K and {:.6g} kg/m3", fluid.name, temperature_K, density_kg_per_m3);
}

[[noreturn]] void Throw(const Fluid& fluid, const ValidityViolation& violation) {
  throw NoSolutionError(std::string(fluid.equation), violation.message);
}

enum class NewtonStatus { kConverged, kRootBelowRange, kRootAboveRange, kRootAtExcludedEdge, kNoConvergence };
struct NewtonOutcome {
  double x;
  NewtonStatus status;
};

// The root of an increasing f on [lo, hi]; eval(x) returns {f(x), f'(x)}. Newton steps that
// would leave the current bracket become bisections, except that the first step past an end of
// the range probes that end: f > 0 at lo (f < 0 at hi) means the root lies outside the range.
// Converged when a Newton step is below step_tolerance relative (the error after it is of order
// its square), or the bracket is 1e-14 narrow. eval may return f = -inf for an x it knows to be
// below the root (an excluded region; the step is a bisection): a bracket that closes on the edge
// of such a region holds no root (kRootAtExcludedEdge).
template <class Eval>
NewtonOutcome NewtonInRange(Eval&& eval, double x, double lo, double hi, double step_tolerance) {
  const double range_lo = lo, range_hi = hi;
  bool probed_lo = false, probed_hi = false;
  bool lo_excluded = false;  // lo was set by an f = -inf
  for (int iteration = 0; iteration < 200; ++iteration) {
    const auto [f, slope] = eval(x);  // f = -inf: "x is too low", a bisection follows
    if (std::isnan(f) || f == std::numeric_limits<double>::infinity()) return {x, NewtonStatus::kNoConvergence};
    if (f == 0.0) return {x, NewtonStatus::kConverged};
    if (f > 0.0) {
      if (x == range_lo) return {x, NewtonStatus::kRootBelowRange};
      hi = x;
    } else {
      if (x == range_hi) return {x, NewtonStatus::kRootAboveRange};
      lo = x;
      lo_excluded = std::isinf(f);
    }
    double next = x - f / slope;
    bool newton = true;
    if (!(slope > 0.0) || !(next > lo && next < hi)) {
      newton = false;
      if (next <= lo && lo == range_lo && !probed_lo) {
        next = range_lo;
        probed_lo = true;
      } else if (next >= hi && hi == range_hi && !probed_hi) {
        next = range_hi;
        probed_hi = true;
      } else {
        next = 0.5 * (lo + hi);
      }
    }
    if (newton && std::fabs(next - x) <= step_tolerance * std::fabs(x)) return {next, NewtonStatus::kConverged};
    if (hi - lo <= 1e-14 * std::fabs(x)) {
      return {next, lo_excluded ? NewtonStatus::kRootAtExcludedEdge : NewtonStatus::kConverged};
    }
    x = next;
  }
  return {x, NewtonStatus::kNoConvergence};
}

double ReducedTemperature(const Fluid& fluid, double temperature_K) {
  return fluid.reducing_temperature_K / temperature_K;
}

double ReducedDensity(const Fluid& fluid, double density_kg_per_m3) {
  return density_kg_per_m3 / (fluid.molar_mass_kg_per_mol * fluid.reducing_density_mol_per_m3);
}

double MassDensity(const Fluid& fluid, double reduced_density) {
  return reduced_density * fluid.reducing_density_mol_per_m3 * fluid.molar_mass_kg_per_mol;
}

// Saturation in reduced densities, or nothing when the Newton iteration does not converge.
struct ReducedSaturation {
  double liquid_delta;
  double vapour_delta;
  double pressure_Pa;
};

// Akasaka's Newton iteration from the reduced densities (liquid, vapour).
std::optional<ReducedSaturation> SolveSaturationFrom(const Fluid& fluid, double temperature_K, double liquid,
                                                     double vapour) {
  const double tau = ReducedTemperature(fluid, temperature_K);
  const double rho_r = fluid.reducing_density_mol_per_m3;
  // Akasaka (2008): J = delta (1 + delta alphar_d), K = delta alphar_d + alphar + ln(delta) are
  // equal on both sides; dJ/ddelta = B, dK/ddelta = B/delta.
  for (int iteration = 0; iteration < 100; ++iteration) {
    const AlphaDerivatives l = ResidualAlpha(fluid.residual, tau, liquid);
    const AlphaDerivatives v = ResidualAlpha(fluid.residual, tau, vapour);
    const double j_l = liquid * (1.0 + l.d), j_v = vapour * (1.0 + v.d);
    const double k_l = l.d + l.a + std::log(liquid), k_v = v.d + v.a + std::log(vapour);
    const double jd_l = 1.0 + 2.0 * l.d + l.dd, jd_v = 1.0 + 2.0 * v.d + v.dd;
    const double kd_l = jd_l / liquid, kd_v = jd_v / vapour;
    const double dj = j_v - j_l, dk = k_v - k_l;
    const double det = jd_v * kd_l - jd_l * kd_v;
    if (!(std::fabs(det) > 0.0)) return std::nullopt;
    const double step_liquid = (dk * jd_v - dj * kd_v) / det;
    const double step_vapour = (dk * jd_l - dj * kd_l) / det;
    liquid += step_liquid;
    vapour += step_vapour;
    if (!(vapour > 0.0) || !(liquid > vapour) || !std::isfinite(liquid)) return std::nullopt;
    // Converged when both steps are below 1e-10 relative: the next error is of order their square,
    // under the rounding floor (the liquid's 1 + delta alphar_d is a difference of order-one terms
    // and carries about 1e-14, which is 1e-11 of the vapour density at the triple point). Next to
    // the critical point the determinant vanishes and the steps stall at the rounding of J and K
    // (taken as 1e-14 of each) divided by it (helium at 1e-5 T_c: 3e-9 of delta): there the steps
    // need only be below that floor, if it is under 1e-6.
    const double rounding_j = 1e-14 * std::max(std::fabs(j_l), std::fabs(j_v));
    const double rounding_k = 1e-14 * std::max(std::fabs(k_l), std::fabs(k_v));
    const double floor_liquid = (rounding_k * std::fabs(jd_v) + rounding_j * std::fabs(kd_v)) / std::fabs(det);
    const double floor_vapour = (rounding_k * std::fabs(jd_l) + rounding_j * std::fabs(kd_l)) / std::fabs(det);
    const bool at_floor = floor_liquid <= 1e-6 * liquid && floor_vapour <= 1e-6 * vapour;
    if (std::fabs(step_liquid) <= std::max(1e-10 * liquid, at_floor ? floor_liquid : 0.0) &&
        std::fabs(step_vapour) <= std::max(1e-10 * vapour, at_floor ? floor_vapour : 0.0)) {
      if (liquid - vapour < 1e-6 * liquid) return std::nullopt;  // the trivial solution
      const AlphaDerivatives v_final = ResidualAlpha(fluid.residual, tau, vapour);
      return ReducedSaturation{liquid, vapour,
                               rho_r * fluid.gas_constant_J_per_molK * temperature_K * vapour * (1.0 + v_final.d)};
    }
  }
  return std::nullopt;
}

// Within 1e-3 T_c of the critical point the ancillaries decide nothing: their densities are off
// from the equation's dome by more than its width there (helium's by up to 6 %, and its vapour
// pressure ancillary ends at 227600 Pa where the equation's p_c is 228326 Pa), and Akasaka's
// iteration from them fails within about 1e-5 T_c. There the equation alone decides, through
// the loop of its isotherm (IsothermLoop).
constexpr double kNearCriticalBand = 1e-3;
bool NearCritical(const Fluid& fluid, double temperature_K) {
  return std::fabs(temperature_K / fluid.critical_temperature_K - 1.0) < kNearCriticalBand;
}

// The van der Waals loop of an isotherm near the critical point: p(delta) at fixed T rises to the
// vapour spinodal (a maximum), falls to the liquid spinodal (a minimum) and rises again; between
// them B = (dp/ddelta)_T/(rho_r R T) = 1 + 2 delta alphar_d + delta^2 alphar_dd is negative, and
// the loop's middle is where B is least (the inflection of p). No loop: p rises with delta
// everywhere, the equation has no dome at this T (helium's equation has one up to about
// 2e-9 above its published T_c, and none from 1e-5 below it on).
struct IsothermLoop {
  double vapour_spinodal;  // reduced densities
  double middle;
  double liquid_spinodal;
};
std::optional<IsothermLoop> FindLoop(const Fluid& fluid, double temperature_K) {
  const double tau = ReducedTemperature(fluid, temperature_K);
  auto b = [&](double delta) {
    const AlphaDerivatives r = ResidualAlpha(fluid.residual, tau, delta);
    return 1.0 + 2.0 * r.d + r.dd;
  };
  // B's minimum within 1e-3 T_c lies within 3 % of the critical density (helium's at 0.959 of
  // its published rho_c, the reducing density); [0.8, 1.25] rho_c holds it with B > 0 at both
  // ends. Golden-section search to 1e-12 of delta.
  const double delta_c = fluid.critical_density_mol_per_m3 / fluid.reducing_density_mol_per_m3;
  const double low = 0.8 * delta_c, high = 1.25 * delta_c;
  const double inverse_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = low, d = high;
  double x1 = d - inverse_phi * (d - a), x2 = a + inverse_phi * (d - a);
  double b1 = b(x1), b2 = b(x2);
  while (d - a > 1e-12 * delta_c) {
    if (b1 < b2) {
      d = x2, x2 = x1, b2 = b1;
      x1 = d - inverse_phi * (d - a), b1 = b(x1);
    } else {
      a = x1, x1 = x2, b1 = b2;
      x2 = a + inverse_phi * (d - a), b2 = b(x2);
    }
  }
  const double middle = b1 < b2 ? x1 : x2;
  if (!(std::min(b1, b2) < 0.0) || !(b(low) > 0.0) || !(b(high) > 0.0)) return std::nullopt;
  // Each spinodal by bisection of B's sign change, to 1e-14 of delta.
  auto zero_of_b = [&](double positive, double negative) {
    while (std::fabs(positive - negative) > 1e-14 * delta_c) {
      const double half = 0.5 * (positive + negative);
      (b(half) > 0.0 ? positive : negative) = half;
    }
    return positive;
  };
  return IsothermLoop{zero_of_b(low, middle), middle, zero_of_b(high, middle)};
}

// The dome's reduced densities a loop gives: a loop that is the cubic p - p_m ~ -(x^3 - 3 s^2 x)
// about its middle (x = delta - delta_m, spinodals at x = +-s) has Maxwell's equal areas at
// x = +-sqrt(3) s, the classical limit of every analytic equation of state.
struct EqualAreas {
  double liquid_delta;
  double vapour_delta;
};
EqualAreas EqualAreasOf(const IsothermLoop& loop) {
  const double root3 = std::sqrt(3.0);
  return {loop.middle + root3 * (loop.liquid_spinodal - loop.middle),
          loop.middle - root3 * (loop.middle - loop.vapour_spinodal)};
}

std::optional<ReducedSaturation> SolveSaturation(const Fluid& fluid, double temperature_K) {
  const double rho_r = fluid.reducing_density_mol_per_m3;
  const std::optional<ReducedSaturation> from_ancillaries =
      SolveSaturationFrom(fluid, temperature_K, EvaluateAncillary(fluid.saturated_liquid_density, temperature_K) / rho_r,
                          EvaluateAncillary(fluid.saturated_vapour_density, temperature_K) / rho_r);
  if (from_ancillaries || !NearCritical(fluid, temperature_K)) return from_ancillaries;
  // Near the critical point, from the loop's equal areas.
  const std::optional<IsothermLoop> loop = FindLoop(fluid, temperature_K);
  if (!loop) return std::nullopt;
  const EqualAreas start = EqualAreasOf(*loop);
  return SolveSaturationFrom(fluid, temperature_K, start.liquid_delta, start.vapour_delta);
}

// The dome at T < T_c as the checks need it: from the phase equilibrium; near the critical point,
// where that does not converge (within about 1e-8 T_c, its rounding floor above 1e-6 of the
// densities), the loop's equal areas, with p at the loop's middle (the cubic's); nothing where the
// equation has no loop at T (no dome). Far from it, where the iteration fails, the ancillaries.
struct Dome {
  double liquid_delta;
  double vapour_delta;
  double pressure_Pa;
  const char* source;  // "" (the phase equilibrium), or what else gave it
};
std::optional<Dome> DomeAt(const Fluid& fluid, double temperature_K) {
  if (const std::optional<ReducedSaturation> saturation = SolveSaturation(fluid, temperature_K)) {
    return Dome{saturation->liquid_delta, saturation->vapour_delta, saturation->pressure_Pa, ""};
  }
  const double rho_r = fluid.reducing_density_mol_per_m3;
  if (!NearCritical(fluid, temperature_K)) {
    return Dome{EvaluateAncillary(fluid.saturated_liquid_density, temperature_K) / rho_r,
                EvaluateAncillary(fluid.saturated_vapour_density, temperature_K) / rho_r,
                EvaluateAncillary(fluid.saturation_pressure, temperature_K), " (ancillary curves)"};
  }
  const std::optional<IsothermLoop> loop = FindLoop(fluid, temperature_K);
  if (!loop) return std::nullopt;
  const EqualAreas dome = EqualAreasOf(*loop);
  return Dome{dome.liquid_delta, dome.vapour_delta,
              PressureFromDensityTemperature(fluid, MassDensity(fluid, loop->middle), temperature_K),
              " (the isotherm's loop, next to the critical point)"};
}

// The checks common to (p, T) and (rho, T). `state()` formats the state, only for a violation.
std::optional<ValidityViolation> CheckTemperature(const Fluid& fluid, double temperature_K, const auto& state) {
  if (temperature_K < LowestTemperature(fluid)) {
    return ValidityViolation{Validity::kBelowMinimumTemperature,
                             fmt::format("{}: below the {} ({} K), where the equation of state begins", state(),
                                         fluid.minimum_temperature_name, fluid.minimum_temperature_K)};
  }
  if (temperature_K > HighestTemperature(fluid)) {
    return ValidityViolation{Validity::kAboveMaximumTemperature,
                             fmt::format("{}: above the validity limit of the equation of state ({} K)", state(),
                                         fluid.maximum_temperature_K)};
  }
  return std::nullopt;
}

std::optional<ValidityViolation> CheckPressureLimit(const Fluid& fluid, double pressure_Pa, const auto& state) {
  if (pressure_Pa > HighestPressure(fluid)) {
    return ValidityViolation{Validity::kAboveMaximumPressure,
                             fmt::format("{}: above the validity limit of the equation of state ({})", state(),
                                         PressureText(fluid.maximum_pressure_Pa))};
  }
  return std::nullopt;
}

// The saturation pressure at T < T_c for deciding whether p is a gas: the ancillary when p is
// more than 1 % away from it, the dome otherwise (DomeAt); always the dome near the critical
// point. Nothing: the equation has no dome at T.
struct SaturationPressure { double pressure_Pa; const char* source; };
std::optional<SaturationPressure> SaturationPressureNear(const Fluid& fluid, double pressure_Pa, double temperature_K) {
  const double ancillary = EvaluateAncillary(fluid.saturation_pressure, temperature_K);
  if (!NearCritical(fluid, temperature_K) && std::fabs(pressure_Pa - ancillary) > 0.01 * ancillary) {
    return SaturationPressure{ancillary, " (vapour-pressure ancillary)"};
  }
  const std::optional<Dome> dome = DomeAt(fluid, temperature_K);
  if (!dome) return std::nullopt;
  return SaturationPressure{dome->pressure_Pa, dome->source};
}

std::optional<ValidityViolation> CheckCondensation(const Fluid& fluid, double pressure_Pa, double temperature_K,
                                                   const auto& state) {
  if (temperature_K >= fluid.critical_temperature_K) return std::nullopt;
  const std::optional<SaturationPressure> saturation = SaturationPressureNear(fluid, pressure_Pa, temperature_K);
  if (!saturation || pressure_Pa < saturation->pressure_Pa) return std::nullopt;
  return ValidityViolation{Validity::kCondensed,
                           fmt::format("{}: at or above the saturation pressure {}{} at {:.6g} K, so no gas state "
                                       "exists (it condenses; two-phase or liquid)",
                                       state(), PressureText(saturation->pressure_Pa), saturation->source,
                                       temperature_K)};
}

// Below T_c: is rho (reduced) inside the dome? Ancillaries 2 % away, the dome (DomeAt) closer,
// and always near the critical point.
std::optional<ValidityViolation> CheckDome(const Fluid& fluid, double delta, double temperature_K,
                                           const auto& state) {
  if (temperature_K >= fluid.critical_temperature_K) return std::nullopt;
  const double rho_r = fluid.reducing_density_mol_per_m3;
  double vapour = EvaluateAncillary(fluid.saturated_vapour_density, temperature_K) / rho_r;
  double liquid = EvaluateAncillary(fluid.saturated_liquid_density, temperature_K) / rho_r;
  const bool near_critical = NearCritical(fluid, temperature_K);
  if (!near_critical && (delta < 0.98 * vapour || delta > 1.02 * liquid)) return std::nullopt;
  if (near_critical || !(delta > 1.02 * vapour && delta < 0.98 * liquid)) {
    const std::optional<Dome> dome = DomeAt(fluid, temperature_K);
    if (!dome) return std::nullopt;
    vapour = dome->vapour_delta;
    liquid = dome->liquid_delta;
    if (delta <= vapour || delta >= liquid) return std::nullopt;
  }
  return ValidityViolation{Validity::kTwoPhase,
                           fmt::format("{}: inside the two-phase dome (saturated vapour {:.6g} kg/m3, liquid "
                                       "{:.6g} kg/m3 at {:.6g} K)",
                                       state(), MassDensity(fluid, vapour), MassDensity(fluid, liquid), temperature_K)};
}

// After an inversion: the range, the pressure limit and, below T_c, the dome. `state()` names
// what the inversion was asked for; the message adds the (rho, T) it found.
void ThrowUnlessValid(const Fluid& fluid, double density_kg_per_m3, double temperature_K, double pressure_Pa,
                      const auto& state) {
  if (temperature_K >= fluid.critical_temperature_K && temperature_K <= HighestTemperature(fluid) &&
      pressure_Pa <= HighestPressure(fluid)) {
    return;  // the usual case, without formatting the state
  }
  if (auto violation = CheckDensityTemperature(fluid, density_kg_per_m3, temperature_K)) {
    throw NoSolutionError(std::string(fluid.equation), state() + ": no valid state; " + violation->message);
  }
}

// Deep inside the dome at this reduced density: more than 2 % inside both ancillary densities
// (their stated errors are below 0.25 %). There the equations are far from physical (nitrogen's
// u(T) at rho_c has roots near 100 K), so the temperature inversions treat such a T as too low:
// at fixed rho the single-phase states lie above the dome. They do the same where c_v <= 0, which
// the equations give only outside the fluid region (helium beyond its melting line, e.g. at
// 340 kg/m3 below 3.9 K). Not within 1e-3 T_c of the critical point, where the ancillaries are
// not to be trusted (NearCritical) and the equation is well behaved inside its narrow dome.
bool DeepInsideDome(const Fluid& fluid, double delta, double temperature_K) {
  if (temperature_K >= fluid.critical_temperature_K || NearCritical(fluid, temperature_K)) return false;
  const double rho_r = fluid.reducing_density_mol_per_m3;
  return delta > 1.02 * EvaluateAncillary(fluid.saturated_vapour_density, temperature_K) / rho_r &&
         delta < 0.98 * EvaluateAncillary(fluid.saturated_liquid_density, temperature_K) / rho_r;
}

enum class Property { kInternalEnergy, kEntropy };

// T from (rho, u) or (rho, s), both increasing in T at fixed rho where c_v > 0 (see DeepInsideDome).
double TemperatureFromDensityAnd(const Fluid& fluid, double density_kg_per_m3, double target, double guess_K,
                                 Property property) {
  const bool energy = property == Property::kInternalEnergy;
  auto state = [&] {  // only formatted for an error
    return fmt::format("{} at {:.6g} kg/m3 and {} = {:.9g} {}", fluid.name, density_kg_per_m3, energy ? "u" : "s",
                       target, energy ? "J/kg" : "J/(kg K)");
  };
  if (!(density_kg_per_m3 > 0.0) || !std::isfinite(target)) {
    throw NoSolutionError(std::string(fluid.equation), state() + ": the density must be positive");
  }
  const double r = fluid.SpecificGasConstant_J_per_kgK();
  const double delta = ReducedDensity(fluid, density_kg_per_m3);
  double last_z = 1.0;
  auto eval = [&](double temperature_K) {
    if (DeepInsideDome(fluid, delta, temperature_K)) return std::pair{-std::numeric_limits<double>::infinity(), 0.0};
    const double tau = ReducedTemperature(fluid, temperature_K);
    // u needs no alpha0 itself (its logarithms), s does.
    const AlphaDerivatives ideal = energy ? IdealAlphaDerivatives(fluid.ideal, tau) : IdealAlpha(fluid.ideal, tau, delta);
    const AlphaDerivatives residual = ResidualAlpha(fluid.residual, tau, delta);
    const double cv = -r * (ideal.tt + residual.tt);
    if (!(cv > 0.0)) return std::pair{-std::numeric_limits<double>::infinity(), 0.0};
    last_z = 1.0 + residual.d;
    if (energy) return std::pair{r * temperature_K * (ideal.t + residual.t) - target, cv};
    return std::pair{r * (ideal.t + residual.t - ideal.a - residual.a) - target, cv / temperature_K};
  };
  const double lo = LowestTemperature(fluid), hi = HighestTemperature(fluid);
  const double start = std::clamp(guess_K > 0.0 ? guess_K : 2.0 * fluid.critical_temperature_K, lo, hi);
  // A relative step of 1e-9 leaves an error of order 1e-18 (T^2 |du2/dT2| / c_v is of order one).
  const NewtonOutcome outcome = NewtonInRange(eval, start, lo, hi, 1e-9);
  switch (outcome.status) {
    case NewtonStatus::kConverged: break;
    case NewtonStatus::kRootBelowRange:
      throw NoSolutionError(std::string(fluid.equation),
                            fmt::format("{}: the temperature would be below the {} ({} K)", state(),
                                        fluid.minimum_temperature_name, fluid.minimum_temperature_K));
    case NewtonStatus::kRootAboveRange:
      throw NoSolutionError(std::string(fluid.equation),
                            fmt::format("{}: the temperature would be above the validity limit ({} K)", state(),
                                        fluid.maximum_temperature_K));
    case NewtonStatus::kRootAtExcludedEdge:
      if (auto violation = CheckDensityTemperature(fluid, density_kg_per_m3, outcome.x)) {  // the dome's edge
        throw NoSolutionError(std::string(fluid.equation), state() + ": no valid state; " + violation->message);
      }
      throw NoSolutionError(std::string(fluid.equation),
                            fmt::format("{}: no fluid state; below {:.6g} K the equation has c_v <= 0 at this "
                                        "density (outside the fluid region it describes) and above it {} is higher",
                                        state(), outcome.x, energy ? "u" : "s"));
    case NewtonStatus::kNoConvergence:
      throw NumericalError(
          fmt::format("{}: {}: no convergence of T, last {:.17g} K", fluid.equation, state(), outcome.x));
  }
  const double temperature_K = outcome.x;
  ThrowUnlessValid(fluid, density_kg_per_m3, temperature_K, density_kg_per_m3 * r * temperature_K * last_z, state);
  return temperature_K;
}

}  // namespace

FluidState StateFromReducedDerivatives(const Fluid& fluid, double density_kg_per_m3, double temperature_K,
                                       const ReducedDerivatives& reduced) {
  const double r = fluid.SpecificGasConstant_J_per_kgK();
  const double rt = r * temperature_K;
  const double tt = reduced.tt;                                    // tau^2 alpha_tt
  const double a = 1.0 + reduced.d - reduced.dt;                   // (dp/dT)_rho / (rho R)
  const double b = 1.0 + 2.0 * reduced.d + reduced.dd;             // (dp/drho)_T / (R T)
  FluidState s;
  s.density_kg_per_m3 = density_kg_per_m3;
  s.temperature_K = temperature_K;
  s.compressibility = 1.0 + reduced.d;
  s.pressure_Pa = density_kg_per_m3 * rt * s.compressibility;
  s.internal_energy_J_per_kg = rt * reduced.t;
  s.enthalpy_J_per_kg = s.internal_energy_J_per_kg + rt * s.compressibility;
  s.entropy_J_per_kgK = std::numeric_limits<double>::quiet_NaN();
  s.cv_J_per_kgK = -r * tt;
  s.cp_J_per_kgK = s.cv_J_per_kgK + r * a * a / b;
  s.speed_of_sound_m_per_s = std::sqrt(rt * (b - a * a / tt));
  s.joule_thomson_K_per_Pa = -(reduced.d + reduced.dd + reduced.dt) / (a * a - tt * b) / (r * density_kg_per_m3);
  s.dp_drho_at_constant_T_m2_per_s2 = rt * b;
  s.dp_dT_at_constant_rho_Pa_per_K = density_kg_per_m3 * r * a;
  s.du_drho_at_constant_T_J_m3_per_kg2 = rt * reduced.dt / density_kg_per_m3;
  return s;
}

ReducedDerivatives ReducedDerivativesAt(const Fluid& fluid, double tau, double delta) {
  const AlphaDerivatives ideal = IdealAlphaDerivatives(fluid.ideal, tau);
  const AlphaDerivatives residual = ResidualAlpha(fluid.residual, tau, delta);
  return {residual.d, residual.dd, residual.dt, ideal.t + residual.t, ideal.tt + residual.tt};
}

namespace {
template <bool kEntropy>
FluidState EvaluateState(const Fluid& fluid, double density_kg_per_m3, double temperature_K) {
  const double tau = ReducedTemperature(fluid, temperature_K);
  const double delta = ReducedDensity(fluid, density_kg_per_m3);
  const AlphaDerivatives ideal = kEntropy ? IdealAlpha(fluid.ideal, tau, delta) : IdealAlphaDerivatives(fluid.ideal, tau);
  const AlphaDerivatives residual = ResidualAlpha(fluid.residual, tau, delta);
  FluidState s = StateFromReducedDerivatives(
      fluid, density_kg_per_m3, temperature_K,
      {residual.d, residual.dd, residual.dt, ideal.t + residual.t, ideal.tt + residual.tt});
  if constexpr (kEntropy) s.entropy_J_per_kgK = fluid.SpecificGasConstant_J_per_kgK() * (ideal.t + residual.t - ideal.a - residual.a);
  return s;
}
}  // namespace

FluidState StateFromDensityTemperature(const Fluid& fluid, double density_kg_per_m3, double temperature_K) {
  return EvaluateState<true>(fluid, density_kg_per_m3, temperature_K);
}

FluidState StateWithoutEntropy(const Fluid& fluid, double density_kg_per_m3, double temperature_K) {
  return EvaluateState<false>(fluid, density_kg_per_m3, temperature_K);
}

double PressureFromDensityTemperature(const Fluid& fluid, double density_kg_per_m3, double temperature_K) {
  const double d = ResidualDeltaDerivative(fluid.residual, ReducedTemperature(fluid, temperature_K),
                                           ReducedDensity(fluid, density_kg_per_m3));
  const double rt = fluid.SpecificGasConstant_J_per_kgK() * temperature_K;
  return density_kg_per_m3 * rt * (1.0 + d);  // StateFromDensityTemperature's p, to the bit
}

double DensityFromPressureTemperature(const Fluid& fluid, double pressure_Pa, double temperature_K, DensityRoot root,
                                      double density_guess_kg_per_m3) {
  if (auto violation = CheckPressureTemperature(fluid, pressure_Pa, temperature_K)) {
    // A liquid root is what a kCondensed (p, T) has; every other violation stands.
    if (!(root == DensityRoot::kLiquid && violation->kind == Validity::kCondensed)) Throw(fluid, *violation);
  }
  const double tau = ReducedTemperature(fluid, temperature_K);
  const double target =
      pressure_Pa / (fluid.reducing_density_mol_per_m3 * fluid.gas_constant_J_per_molK * temperature_K);
  auto eval = [&](double delta) {  // delta (1 + delta alphar_d) - p/(rho_r R T), slope B
    const AlphaDerivatives residual = ResidualAlpha(fluid.residual, tau, delta);
    return std::pair{delta * (1.0 + residual.d) - target, 1.0 + 2.0 * residual.d + residual.dd};
  };
  double lo = 0.0, hi = kMaximumReducedDensity;
  double guess = target;  // the ideal gas
  if (NearCritical(fluid, temperature_K)) {
    // Next to the critical point, from the isotherm's loop, without the phase equilibrium: p rises
    // with delta up to the vapour spinodal, so the gas (the smallest root) is below it when p is;
    // a p above the loop's maximum has its one root beyond the liquid spinodal. A liquid root
    // (a p at or above the saturation pressure, which the check above let through) is beyond
    // the liquid spinodal. No loop: p rises with delta everywhere, one root.
    if (const std::optional<IsothermLoop> loop = FindLoop(fluid, temperature_K)) {
      if (root == DensityRoot::kGas && eval(loop->vapour_spinodal).first >= 0.0) {
        hi = loop->vapour_spinodal;
      } else {
        lo = loop->liquid_spinodal;
      }
    }
    if (root == DensityRoot::kLiquid && temperature_K < fluid.critical_temperature_K) {
      const std::optional<Dome> dome = DomeAt(fluid, temperature_K);
      if (dome && pressure_Pa < dome->pressure_Pa) {
        throw NoSolutionError(std::string(fluid.equation),
                              fmt::format("{}: below the saturation pressure {}{}, so no liquid state exists",
                                          StateAtPressure(fluid, pressure_Pa, temperature_K),
                                          PressureText(dome->pressure_Pa), dome->source));
      }
    }
    if (!(guess > lo && guess < hi)) guess = lo > 0.0 ? std::min(1.001 * lo, 0.5 * (lo + hi)) : 0.999 * hi;
  } else if (temperature_K < fluid.critical_temperature_K) {
    const double ancillary_Pa = EvaluateAncillary(fluid.saturation_pressure, temperature_K);
    const double rho_r = fluid.reducing_density_mol_per_m3;
    std::optional<ReducedSaturation> saturation;
    if (root == DensityRoot::kGas) {
      // Below 0.98 of the vapour pressure the ancillary vapour density (0.25 % at worst) bounds
      // the vapour branch, if p there exceeds the target; otherwise the phase equilibrium does.
      hi = EvaluateAncillary(fluid.saturated_vapour_density, temperature_K) / rho_r;
      if (!(pressure_Pa < 0.98 * ancillary_Pa && eval(hi).first > 0.0)) {
        saturation = SolveSaturation(fluid, temperature_K);
        if (!saturation) {
          throw NumericalError(fmt::format("{}: {}: no phase equilibrium to bound the vapour branch", fluid.equation,
                                           StateAtPressure(fluid, pressure_Pa, temperature_K)));
        }
        hi = saturation->vapour_delta;
      }
      guess = std::min(guess, 0.999 * hi);
    } else {
      saturation = SolveSaturation(fluid, temperature_K);
      if (!saturation || pressure_Pa < saturation->pressure_Pa) {
        throw NoSolutionError(std::string(fluid.equation),
                              fmt::format("{}: below the saturation pressure {}, so no liquid state exists",
                                          StateAtPressure(fluid, pressure_Pa, temperature_K),
                                          PressureText(saturation ? saturation->pressure_Pa : ancillary_Pa)));
      }
      lo = saturation->liquid_delta;
      guess = 1.001 * lo;
    }
  } else if (guess >= hi) {
    guess = 0.5 * hi;
  }
  if (density_guess_kg_per_m3 > 0.0) {
    const double given = ReducedDensity(fluid, density_guess_kg_per_m3);
    if (given > lo && given < hi) guess = given;
  }
  // 1e-12: near the critical point p(rho) is flat and Newton's constant large.
  const NewtonOutcome outcome = NewtonInRange(eval, guess, lo, hi, 1e-12);
  if (outcome.status != NewtonStatus::kConverged) {
    throw NumericalError(fmt::format("{}: {}: no density found (last {:.17g} kg/m3)", fluid.equation,
                                     StateAtPressure(fluid, pressure_Pa, temperature_K),
                                     MassDensity(fluid, outcome.x)));
  }
  return MassDensity(fluid, outcome.x);
}

double TemperatureFromDensityEnergy(const Fluid& fluid, double density_kg_per_m3, double internal_energy_J_per_kg,
                                    double guess_K) {
  return TemperatureFromDensityAnd(fluid, density_kg_per_m3, internal_energy_J_per_kg, guess_K,
                                   Property::kInternalEnergy);
}

double TemperatureFromDensityEntropy(const Fluid& fluid, double density_kg_per_m3, double entropy_J_per_kgK,
                                     double guess_K) {
  return TemperatureFromDensityAnd(fluid, density_kg_per_m3, entropy_J_per_kgK, guess_K, Property::kEntropy);
}

SaturationState SaturationFromTemperature(const Fluid& fluid, double temperature_K) {
  if (!(temperature_K >= LowestTemperature(fluid) && temperature_K < fluid.critical_temperature_K)) {
    throw NoSolutionError(std::string(fluid.equation),
                          fmt::format("{} at {:.6g} K: phase equilibrium exists only from the {} ({} K) to the "
                                      "critical temperature ({:.6g} K)",
                                      fluid.name, temperature_K, fluid.minimum_temperature_name,
                                      fluid.minimum_temperature_K, fluid.critical_temperature_K));
  }
  const std::optional<ReducedSaturation> saturation = SolveSaturation(fluid, temperature_K);
  if (!saturation) {
    throw NumericalError(fmt::format("{}: {} at {:.17g} K: the phase-equilibrium iteration did not converge",
                                     fluid.equation, fluid.name, temperature_K));
  }
  return SaturationState{temperature_K, saturation->pressure_Pa, MassDensity(fluid, saturation->liquid_delta),
                         MassDensity(fluid, saturation->vapour_delta)};
}

std::optional<ValidityViolation> CheckPressureTemperature(const Fluid& fluid, double pressure_Pa,
                                                          double temperature_K) {
  if (!(pressure_Pa > 0.0) || !(temperature_K > 0.0)) {
    return ValidityViolation{Validity::kNotPositive, fmt::format("{}: p and T must be positive",
                                                                 StateAtPressure(fluid, pressure_Pa, temperature_K))};
  }
  if (temperature_K >= fluid.critical_temperature_K && temperature_K <= HighestTemperature(fluid) &&
      pressure_Pa <= HighestPressure(fluid)) {
    return std::nullopt;  // supercritical and in range, without formatting the state
  }
  auto state = [&] { return StateAtPressure(fluid, pressure_Pa, temperature_K); };
  if (auto violation = CheckTemperature(fluid, temperature_K, state)) return violation;
  if (auto violation = CheckPressureLimit(fluid, pressure_Pa, state)) return violation;
  return CheckCondensation(fluid, pressure_Pa, temperature_K, state);
}

std::optional<ValidityViolation> CheckDensityTemperature(const Fluid& fluid, double density_kg_per_m3,
                                                         double temperature_K) {
  auto state = [&] { return StateAtDensity(fluid, density_kg_per_m3, temperature_K); };
  if (!(density_kg_per_m3 > 0.0) || !(temperature_K > 0.0)) {
    return ValidityViolation{Validity::kNotPositive, state() + ": rho and T must be positive"};
  }
  if (auto violation = CheckTemperature(fluid, temperature_K, state)) return violation;
  const double pressure_Pa = PressureFromDensityTemperature(fluid, density_kg_per_m3, temperature_K);
  auto state_with_pressure = [&] { return fmt::format("{} ({})", state(), PressureText(pressure_Pa)); };
  if (auto violation = CheckPressureLimit(fluid, pressure_Pa, state_with_pressure)) return violation;
  return CheckDome(fluid, ReducedDensity(fluid, density_kg_per_m3), temperature_K, state);
}

TransportProperties TransportFromDensityTemperature(const Fluid& fluid, double density_kg_per_m3,
                                                    double temperature_K) {
  if (fluid.helium_transport != nullptr) {  // helium's own forms (models/helium_transport.hpp)
    const HeliumTransportTerms terms = HeliumTransportFromDensityTemperature(fluid, density_kg_per_m3, temperature_K);
    return TransportProperties{terms.viscosity_Pa_s, terms.thermal_conductivity_W_per_mK};
  }
  if (fluid.transport == nullptr) {
    throw NoSolutionError(std::string(fluid.equation), fmt::format("no transport correlation for {}", fluid.name));
  }
  const LemmonJacobsenTransport& tr = *fluid.transport;
  const double molar_density = density_kg_per_m3 / fluid.molar_mass_kg_per_mol;
  const double tau = tr.reducing_temperature_K / temperature_K;
  const double delta = molar_density / tr.reducing_density_mol_per_m3;
  auto residual_sum = [&](std::span<const TransportTerm> terms) {  // sum n tau^t delta^d exp(-gamma delta^l)
    double sum = 0.0;
    for (const TransportTerm& term : terms) {
      const double e = term.gamma == 0.0 ? 1.0 : std::exp(-term.gamma * std::pow(delta, term.l));
      sum += term.n * std::pow(tau, term.t) * std::pow(delta, term.d) * e;
    }
    return sum;
  };
  // Dilute gas, eq. 2-3: eta0 = C sqrt(1000 M T)/(sigma_nm^2 Omega(T*)), ln Omega = sum b_i (ln T*)^i
  const double log_t_star = std::log(temperature_K / tr.epsilon_over_k_K);
  double log_omega = 0.0, power = 1.0;
  for (const double b : tr.collision_b) {
    log_omega += b * power;
    power *= log_t_star;
  }
  const double sigma_nm = tr.collision_diameter_m * 1e9;
  const double eta0 = tr.dilute_viscosity_C * std::sqrt(1000.0 * fluid.molar_mass_kg_per_mol * temperature_K) /
                      (sigma_nm * sigma_nm * std::exp(log_omega));
  const double eta = eta0 + residual_sum(tr.viscosity_residual);  // eq. 1 and 4

  // Conductivity, eq. 5-6: lambda0 = A0 eta0/(1 uPa s) + sum A_i tau^t_i; lambdar as etar
  double lambda = tr.dilute_conductivity_A0_W_per_mK * eta0 / 1e-6 + residual_sum(tr.conductivity_residual);
  for (const IdealPowerTerm& term : tr.dilute_conductivity_tau_terms) lambda += term.n * std::pow(tau, term.t);

  // Critical enhancement, eq. 7-10: chi = p_c rho/rho_c^2 (drho/dp)_T, molar densities
  if (molar_density > 0.0) {
    const double rho_c = tr.critical_density_mol_per_m3;
    auto chi = [&](double t_K) {
      const AlphaDerivatives r = ResidualAlpha(fluid.residual, ReducedTemperature(fluid, t_K),
                                               molar_density / fluid.reducing_density_mol_per_m3);
      const double dp_drho = fluid.gas_constant_J_per_molK * t_K * (1.0 + 2.0 * r.d + r.dd);
      return tr.critical_pressure_Pa * molar_density / (rho_c * rho_c) / dp_drho;
    };
    const double t_ref = tr.reference_temperature_K;
    const double delta_chi = chi(temperature_K) - chi(t_ref) * t_ref / temperature_K;
    if (delta_chi > 0.0) {
      const double xi = tr.xi0_m * std::pow(delta_chi / tr.big_gamma, tr.nu / tr.gamma);
      const FluidState s = StateFromDensityTemperature(fluid, density_kg_per_m3, temperature_K);
      const double qx = tr.qd_per_m * xi;
      const double cp = s.cp_J_per_kgK, cv = s.cv_J_per_kgK;
      const double omega = 2.0 / std::numbers::pi * ((cp - cv) / cp * std::atan(qx) + cv / cp * qx);
      const double ratio = qx * rho_c / molar_density;
      const double omega0 = 2.0 / std::numbers::pi * (1.0 - std::exp(-1.0 / (1.0 / qx + ratio * ratio / 3.0)));
      lambda += density_kg_per_m3 * cp * tr.r0 * tr.boltzmann_J_per_K * temperature_K /
                (6.0 * std::numbers::pi * eta * xi) * (omega - omega0);
    }
  }
  return TransportProperties{eta, lambda};
}

}  // namespace coldgas
