#include "models/sizing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "models/cost.hpp"
#include "models/errors.hpp"
#include "models/feed_line.hpp"
#include "models/fluids/fluid.hpp"
#include "models/gas.hpp"
#include "models/leak.hpp"
#include "models/maneuver.hpp"
#include "models/nozzle.hpp"
#include "models/real_gas.hpp"
#include "models/roots.hpp"
#include "models/tank.hpp"
#include "models/valve.hpp"

namespace coldgas {

namespace {

double CircleArea(double diameter_m) { return std::numbers::pi * diameter_m * diameter_m / 4.0; }     // eq. 4.4a, 4.5a
double CircleDiameter(double area_m2) { return std::sqrt(4.0 * area_m2 / std::numbers::pi); }         // eq. 4.4, 4.5
double Mm(double metres) { return metres * 1e3; }

// The supersonic exit Mach numbers searched for the optima and for eq. 4.2: from just above the
// throat to an area ratio of about 10^7, far past any real nozzle (the report's run at 11-13).
constexpr double kMinExitMach = 1.0 + 1e-9;
constexpr double kMaxExitMach = 60.0;
constexpr int kExitMachSamples = 600;

/// The nozzle variables of the first five equations (Table 4.2), once solved.
struct NozzleSolution {
  double thrust_N;
  double stagnation_pressure_Pa;
  double throat_area_m2;
  double exit_area_m2;
  double exit_mach;
};

class NozzleSolver {
 public:
  explicit NozzleSolver(const SystemParams& s)
      : s_(s), k_(s.gas.heat_capacity_ratio), pa_(s.satellite.ambient_pressure_Pa),
        lambda_(DivergenceFactor(s.thrusters.half_angle_rad)) {}

  NozzleSolution Solve(int solve_case) const {
    const DesignVariables& d = s_.design;
    switch (solve_case) {
      case 1: {  // p_0b, D_g: 4.4a -> 4.1 -> 4.3 -> 4.2 -> 4.5
        const double p0 = *d.stagnation_pressure_Pa, ag = CircleArea(*d.throat_diameter_m);
        const double m = OptimalExitMach([&](double) { return Point{ag, p0}; });
        return Complete(Thrust(ag, m, p0), p0, ag, m);
      }
      case 2: {  // F_e, D_g: 4.4a -> (4.1 + 4.2a) -> 4.3 -> 4.5
        const double f = *d.thrust_N, ag = CircleArea(*d.throat_diameter_m);
        const double m = OptimalExitMach([&](double m) { return Point{ag, PressureForThrust(f, ag, m)}; });
        return Complete(f, PressureForThrust(f, ag, m), ag, m);
      }
      case 3: {  // D_g, D_s: 4.4a -> 4.5a -> 4.3b -> 4.1a -> 4.2
        const double ag = CircleArea(*d.throat_diameter_m);
        const double m = ExitMachFromAreas(ag, CircleArea(*d.exit_diameter_m));
        if (pa_ == 0.0) {
          throw NoSolutionError("eq. 4.1a",
              "with the throat and exit diameters given and p_a = 0, eq. 4.1a gives p_0b = 0 (Table 4.2, note *): "
              "in vacuum the optimal exit Mach number does not depend on p_0b, so p_0b cannot follow from it");
        }
        const double p0 = StagnationPressureForOptimalMach(s_.thrusters, s_.satellite, ag, m, k_);
        if (!(p0 > 0.0)) {
          throw NoSolutionError("eq. 4.1a", fmt::format(
              "the exit Mach number {:.6g} of D_g = {:.4g} mm, D_s = {:.4g} mm is not an optimum for any positive p_0b "
              "(eq. 4.1a gives {:.6g} Pa)", m, Mm(*d.throat_diameter_m), Mm(*d.exit_diameter_m), p0));
        }
        return Complete(Thrust(ag, m, p0), p0, ag, m);
      }
      case 4: {  // F_e, p_0b: (4.1 + 4.2b) -> 4.3 -> 4.4 -> 4.5
        const double f = *d.thrust_N, p0 = *d.stagnation_pressure_Pa;
        CheckThroatFitsTheFeedLine(f, p0);
        const double m = OptimalExitMach([&](double m) { return Point{ThroatAreaForThrustAt(f, p0, m), p0}; });
        return Complete(f, p0, ThroatAreaForThrustAt(f, p0, m), m);
      }
      case 5: {  // F_e, D_s: 4.5a -> (4.1 + 4.2a + 4.3a) -> 4.4
        const double f = *d.thrust_N, as = CircleArea(*d.exit_diameter_m);
        const auto ag = [&](double m) { return as / ExitAreaRatio(m, k_); };  // eq. 4.3a
        const double m = OptimalExitMach([&](double m) { return Point{ag(m), PressureForThrust(f, ag(m), m)}; });
        return Complete(f, PressureForThrust(f, ag(m), m), ag(m), m);
      }
      case 6: {  // p_0b, D_s: 4.5a -> (4.1 + 4.3a) -> 4.2 -> 4.4
        const double p0 = *d.stagnation_pressure_Pa, as = CircleArea(*d.exit_diameter_m);
        const auto ag = [&](double m) { return as / ExitAreaRatio(m, k_); };  // eq. 4.3a
        const double m = OptimalExitMach([&](double m) { return Point{ag(m), p0}; });
        return Complete(Thrust(ag(m), m, p0), p0, ag(m), m);
      }
      case 7: {  // F_e, p_0b, D_g: 4.4a -> 4.2 (for M_s, iteratively) -> 4.3 -> 4.5
        const double f = *d.thrust_N, p0 = *d.stagnation_pressure_Pa, ag = CircleArea(*d.throat_diameter_m);
        const double m = ExitMachForThrust(f, [&](double) { return ag; }, p0);
        return Complete(f, p0, ag, m);
      }
      case 8: {  // F_e, p_0b, D_s: 4.5a -> (4.2 + 4.3a) -> 4.4
        const double f = *d.thrust_N, p0 = *d.stagnation_pressure_Pa, as = CircleArea(*d.exit_diameter_m);
        const auto ag = [&](double m) { return as / ExitAreaRatio(m, k_); };
        const double m = ExitMachForThrust(f, ag, p0);
        return Complete(f, p0, ag(m), m);
      }
      case 9: {  // F_e, D_g, D_s: 4.4a -> 4.5a -> 4.3b -> 4.2a
        // Table 4.2 prints "(4.3b + 4.1a)" here, but with three variables given the optimisation is
        // off (sec. 4.2): M_s follows from the areas alone and p_0b from the thrust, eq. 4.2a.
        const double f = *d.thrust_N, ag = CircleArea(*d.throat_diameter_m);
        const double m = ExitMachFromAreas(ag, CircleArea(*d.exit_diameter_m));
        const double p0 = PressureForThrust(f, ag, m);
        if (!(p0 > 0.0)) {
          throw NoSolutionError("eq. 4.2a", fmt::format("no positive p_0b gives F_e = {:.6g} N with this nozzle", f));
        }
        return Complete(f, p0, ag, m);
      }
      case 10: {  // p_0b, D_g, D_s: 4.4a -> 4.5a -> 4.3b -> 4.2
        const double p0 = *d.stagnation_pressure_Pa, ag = CircleArea(*d.throat_diameter_m);
        const double m = ExitMachFromAreas(ag, CircleArea(*d.exit_diameter_m));
        return Complete(Thrust(ag, m, p0), p0, ag, m);
      }
      default:
        throw NoSolutionError("Table 4.2", "give two (exit Mach optimised) or three (not optimised) of "
                                           "thrust_N, stagnation_pressure_Pa, throat_diameter_m, exit_diameter_m");
    }
  }

 private:
  struct Point { double throat_area_m2; double stagnation_pressure_Pa; };

  double Thrust(double ag, double m, double p0) const { return NozzleThrust(ag, m, p0, pa_, lambda_, k_); }

  /// Even an infinitely long nozzle (eq. 4.2 as M_s -> inf, p_a = 0: F = lambda k sqrt(2/(k-1)) J_1 p_0b A_g)
  /// needs this throat for F_e; one as wide as the feed line has no nozzle inlet (eq. 4.6).
  void CheckThroatFitsTheFeedLine(double f, double p0) const {
    const double smallest_throat = f / (lambda_ * k_ * std::sqrt(2.0 / (k_ - 1.0)) * NozzleJ1(k_) * p0);
    const double inlet = CircleArea(s_.feed_line.diameter_m);
    if (smallest_throat >= inlet) {
      throw NoSolutionError("eq. 4.6", fmt::format(
          "F_e = {:.6g} N at p_0b = {:.6g} Pa needs a throat of at least {:.4g} mm, not narrower than the nozzle "
          "inlet, the feed-line diameter ({:.4g} mm)", f, p0, Mm(CircleDiameter(smallest_throat)), Mm(s_.feed_line.diameter_m)));
    }
  }
  double PressureForThrust(double f, double ag, double m) const {
    return StagnationPressureForThrust(f, ag, m, pa_, lambda_, k_);
  }
  double ThroatAreaForThrustAt(double f, double p0, double m) const { return ThroatAreaForThrust(f, p0, m, pa_, lambda_, k_); }

  NozzleSolution Complete(double f, double p0, double ag, double m) const {
    if (!(f > 0.0) || !(p0 > 0.0) || !(ag > 0.0)) {
      throw NoSolutionError("eq. 4.2", fmt::format(
          "the nozzle equations give no positive design: F_e = {:.6g} N, p_0b = {:.6g} Pa, A_g = {:.6g} m2 at M_s = {:.6g}",
          f, p0, ag, m));
    }
    return {f, p0, ag, ag * ExitAreaRatio(m, k_), m};  // eq. 4.3
  }

  double ExitMachFromAreas(double ag, double as) const {
    if (!(as > ag)) {
      throw NoSolutionError("eq. 4.3b", fmt::format("the exit ({:.4g} mm) must be wider than the throat ({:.4g} mm) for supersonic flow",
                                                    Mm(CircleDiameter(as)), Mm(CircleDiameter(ag))));
    }
    return MachFromAreaRatio(as / ag, k_, /*supersonic=*/true, "eq. 4.3b");
  }

  /// The exit Mach number that maximises the angular acceleration (eq. 4.1), where the throat
  /// area and p_0b may themselves depend on M_s through the equations solved with it. Eq. 4.1 is
  /// dalpha/dM_s = 0 at fixed A_g and p_0b; of its roots (one is the minimum of alpha just above
  /// M = 1) the one that is a maximum of alpha at its own A_g and p_0b is taken.
  template <typename PointOf>
  double OptimalExitMach(const PointOf& point_of) const {
    const auto residual = [&](double m) {
      const Point p = point_of(m);
      return OptimalExitMachResidual(s_.thrusters, s_.satellite, p.throat_area_m2, m, p.stagnation_pressure_Pa, k_);
    };
    const auto alpha = [&](const Point& p, double m) {
      return AngularAcceleration(s_.thrusters, s_.satellite, p.throat_area_m2, m, p.stagnation_pressure_Pa, k_);
    };
    const auto is_maximum = [&](double m) {
      const Point p = point_of(m);
      const double step = 1e-4 * m;
      return p.throat_area_m2 > 0.0 && p.stagnation_pressure_Pa > 0.0 && alpha(p, m - step) < alpha(p, m) &&
             alpha(p, m + step) < alpha(p, m);
    };
    std::optional<double> best;
    double lo = kMinExitMach;
    const double ratio = std::pow(kMaxExitMach / kMinExitMach, 1.0 / kExitMachSamples);
    double f_lo = residual(lo);
    for (int i = 1; i <= kExitMachSamples; ++i) {
      const double hi = kMinExitMach * std::pow(ratio, i);
      const double f_hi = residual(hi);
      if (std::isfinite(f_lo) && std::isfinite(f_hi) && (f_lo > 0.0) != (f_hi > 0.0)) {
        const double root = FindRoot(residual, lo, hi, "eq. 4.1");
        if (is_maximum(root) && (!best || alpha(point_of(root), root) > alpha(point_of(*best), *best))) best = root;
      }
      lo = hi;
      f_lo = f_hi;
    }
    if (!best) {
      throw NoSolutionError("eq. 4.1", fmt::format(
          "no exit Mach number between {:.3g} and {:.3g} maximises the angular acceleration for these variables",
          kMinExitMach, kMaxExitMach));
    }
    return *best;
  }

  /// The exit Mach number at which the nozzle gives F_e (eq. 4.2, iteratively: Table 4.2 note **).
  template <typename ThroatAreaOf>
  double ExitMachForThrust(double thrust, const ThroatAreaOf& throat_area_of, double p0) const {
    const auto residual = [&](double m) { return Thrust(throat_area_of(m), m, p0) / thrust - 1.0; };
    const auto bracket = ScanForBracket(residual, kMinExitMach, kMaxExitMach, kExitMachSamples);
    if (!bracket) {
      throw NoSolutionError("eq. 4.2", fmt::format(
          "no supersonic exit Mach number gives F_e = {:.6g} N at p_0b = {:.6g} Pa: between M_s = {:.3g} and {:.3g} "
          "the nozzle gives {:.6g} to {:.6g} N", thrust, p0, kMinExitMach, kMaxExitMach,
          Thrust(throat_area_of(kMinExitMach), kMinExitMach, p0), Thrust(throat_area_of(kMaxExitMach), kMaxExitMach, p0)));
    }
    return FindRoot(residual, bracket->lo, bracket->hi, "eq. 4.2");
  }

  const SystemParams& s_;
  double k_, pa_, lambda_;
};

Criterion Maximum(CriterionId id, double value, double limit) {
  return {id, std::string(SpecOf(id).name), value, limit, value <= limit, (limit - value) / limit, 0.0, 0.0};
}
Criterion Minimum(CriterionId id, double value, double limit) {
  return {id, std::string(SpecOf(id).name), value, limit, value >= limit, (value - limit) / limit, 0.0, 0.0};
}

/// The maximum expected operating pressure: the reference equation's pressure of the loaded gas
/// (m_i in V, so the density p_i / (R T_i) of the ideal fill) at the hottest tank temperature.
double MaxOperatingPressure(const SizingResult& r, const SystemParams& s) {
  const std::optional<Gas> gas = GasFromName(s.gas.name);
  if (!gas) {
    throw NoSolutionError("eq. 4.53 at satellite.max_temperature_K", fmt::format(
        "satellite.max_temperature_K needs a gas with a reference equation of state (nitrogen, helium or argon), "
        "not '{}'", s.gas.name));
  }
  const Fluid& fluid = FluidOf(*gas);
  const double density = r.initial_gas_mass_kg / r.tank_volume_m3;
  const double hottest = *s.satellite.max_temperature_K;
  if (const auto violation = CheckDensityTemperature(fluid, density, hottest)) {
    throw NoSolutionError("eq. 4.53 at satellite.max_temperature_K", fmt::format(
        "the criterion max_operating_pressure: the loaded tank ({:.6g} kg/m3) at satellite.max_temperature_K = {:.6g} K is outside {}'s reference "
        "equation: {}", density, hottest, fluid.name, violation->message));
  }
  return PressureFromDensityTemperature(fluid, density, hottest);
}

}  // namespace

bool SizingResult::passes_all() const {
  return std::all_of(criteria.begin(), criteria.end(), [](const Criterion& c) { return c.pass; });
}

CostInputs DesignCostInputs(const SystemParams& s, const SizingResult& r) {
  return {s.costs, s.tank, s.mission, s.thrusters.count, r.mass_flow_kg_per_s, r.final_pressure_Pa,
          s.satellite.temperature_K, s.gas.gas_constant_J_per_kgK, s.gas.heat_capacity_ratio,
          TimingConstant(s.satellite.inertia_kgm2, s.mission.correction_angle_rad, s.thrusters.count, r.thrust_N,
                         s.satellite.thruster_arm_m)};
}

int SolveCase(const DesignVariables& d) {
  const bool f = d.thrust_N.has_value(), p = d.stagnation_pressure_Pa.has_value();
  const bool g = d.throat_diameter_m.has_value(), s = d.exit_diameter_m.has_value();
  // Table 4.2, in its order
  if (!f && p && g && !s) return 1;
  if (f && !p && g && !s) return 2;
  if (!f && !p && g && s) return 3;
  if (f && p && !g && !s) return 4;
  if (f && !p && !g && s) return 5;
  if (!f && p && !g && s) return 6;
  if (f && p && g && !s) return 7;
  if (f && p && !g && s) return 8;
  if (f && !p && g && s) return 9;
  if (!f && p && g && s) return 10;
  return 0;
}

std::vector<Criterion> EvaluateCriteria(const SizingResult& r, const SystemParams& s) {
  const LimitParams& limits = s.limits;
  const TankParams& tank = s.tank;
  // 0.2 E / sigma_ad with sigma_ad = sigma_e / s (Mukhanov's stability limit, ch. 4)
  const double max_ratio = limits.max_diameter_to_thickness.value_or(
      0.2 * tank.youngs_modulus_Pa * tank.safety_factor / tank.yield_strength_Pa);
  std::vector<Criterion> criteria;
  criteria.push_back(Maximum(CriterionId::kMaxInitialPressure, r.initial_pressure_Pa, limits.max_initial_pressure_Pa));
  criteria.push_back(Minimum(CriterionId::kMinFiringTime, r.firing_time_s, limits.min_firing_time_s));
  criteria.push_back(Maximum(CriterionId::kMaxTankDiameter, r.tank_diameter_m, limits.max_tank_diameter_m));
  if (r.copv) {
    // The report's D_r/e_p limit is a thin isotropic metal shell's stability rule; a COPV's overwrap
    // is sized by its fibres' strength at burst, and the design rule ANSI/AIAA S-081 sets for it is
    // the minimum burst factor: p_b / MEOP >= 1.5 (limits.min_burst_factor), MEOP = p_i.
    criteria.push_back(Minimum(CriterionId::kMinBurstFactor, r.tank_burst_pressure_Pa / r.initial_pressure_Pa,
                               limits.min_burst_factor));
  } else {
    criteria.push_back(
        Maximum(CriterionId::kMaxDiameterToThickness, r.tank_diameter_m / r.tank_wall_thickness_m, max_ratio));
  }
  // The throat range: the margin is that of the nearer bound.
  const Criterion low = Minimum(CriterionId::kThroatDiameter, r.throat_diameter_m, limits.min_throat_diameter_m);
  const Criterion high = Maximum(CriterionId::kThroatDiameter, r.throat_diameter_m, limits.max_throat_diameter_m);
  Criterion throat = low.margin < high.margin ? low : high;
  throat.pass = low.pass && high.pass;
  throat.lower_limit = limits.min_throat_diameter_m;
  throat.upper_limit = limits.max_throat_diameter_m;
  criteria.push_back(throat);
  if (limits.max_correction_time_s) {
    criteria.push_back(Maximum(CriterionId::kMaxCorrectionTime, r.correction_time_s, *limits.max_correction_time_s));
  }
  if (s.satellite.max_temperature_K) {
    criteria.push_back(
        Maximum(CriterionId::kMaxOperatingPressure, MaxOperatingPressure(r, s), limits.max_initial_pressure_Pa));
  }
  return criteria;
}

const Criterion* FindCriterion(const SizingResult& r, CriterionId id) {
  for (const Criterion& c : r.criteria) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

double CopvTotalCost(const SystemParams& s, const SizingResult& r, double timing_constant_s2) {
  const double coast_factor = s.model.time_cost_doubled ? 2.0 : 1.0;  // digest sec. 8 item 3
  const double time_cost = s.mission.corrections * s.mission.cost / s.mission.duration_s *
                           (r.firing_time_s + coast_factor * timing_constant_s2 / r.firing_time_s);
  return s.costs.gas_per_kg * r.initial_gas_mass_kg + s.costs.tank_fixed + s.costs.tank_per_kg * r.tank_liner_mass_kg +
         s.costs.overwrap_per_kg.value_or(s.costs.tank_per_kg) * r.tank_overwrap_mass_kg + time_cost;  // eq. 3.23
}

namespace {

/// Eq. 4.49-4.56 at the firing time of `r`: C_T, the gas a correction uses, the load, the gas
/// left and the tank, with the gas margin (mission.gas_margin_fraction). With a timeline's `load`
/// (SizeForLoad) its gas and time cost in place of N_c m_s and eq. 4.49's.
void SizeGasAndTank(const SystemParams& s, const CostInputs& cost, SizingResult& r, const GasLoad* load = nullptr) {
  const double R = s.gas.gas_constant_J_per_kgK, t_i = s.satellite.temperature_K;
  const double nb = s.thrusters.count;
  // The valve: a jet commanded for t_1 flows as t_e open (models/valve.hpp; t_1 itself with
  // instantaneous valves); its minimum impulse bit, one nozzle's impulse at the shortest command.
  const ValveTiming valve{s.thrusters.valve_opening_time_s, s.thrusters.valve_closing_time_s};
  r.effective_firing_time_s = PulseEffectiveTime(valve, r.firing_time_s);
  r.minimum_impulse_bit_Ns = PulseImpulse(valve, r.thrust_N, s.thrusters.min_on_time_s);
  if (load != nullptr) {
    // A timeline's budget (models/budget.hpp), its commands' effective times t_e with valve ramps
    // (BudgetInputs::valve), and the leak's gas over the mission (TimelineLeakGas; + 0 without).
    const double carried_kg = load->gas_used_kg + load->leaked_gas_kg;
    r.total_cost = TotalCostForLoad(cost, r.residual_fraction, carried_kg, load->time_cost);
    r.initial_gas_mass_kg = carried_kg / (1.0 - r.residual_fraction);  // eq. 4.51 with the budget
    r.leaked_gas_kg = load->leaked_gas_kg;
  } else {
    r.total_cost = TotalCost(cost, r.residual_fraction, r.firing_time_s, s.model);  // eq. 4.49
    r.gas_per_correction_kg = nb * r.mass_flow_kg_per_s * r.effective_firing_time_s;                         // eq. 4.50
    r.initial_gas_mass_kg = InitialGasMass(r.gas_per_correction_kg, r.residual_fraction, s.mission.corrections);  // 4.51
  }
  if (load == nullptr && s.tank.leak_rate_scc_per_s > 0.0) {
    // The leak's budget (models/leak.hpp): the load that still leaves x_m m_i after the last jet.
    r.leak_mass_flow_kg_per_s = LeakMassFlow(s.tank.leak_rate_scc_per_s, PerfectGasStandardDensity(R));
    const LeakBudget budget =
        LoadWithLeak(r.gas_per_correction_kg, r.residual_fraction, s.mission.corrections,
                     s.mission.duration_s / s.mission.corrections,
                     r.correction_time_s + ClosingDuration(valve, r.firing_time_s), r.leak_mass_flow_kg_per_s);
    r.initial_gas_mass_kg = budget.initial_gas_mass_kg;
    r.leaked_gas_kg = budget.leaked_gas_kg;
  }
  r.residual_gas_mass_kg = r.residual_fraction * r.initial_gas_mass_kg;                                    // eq. 4.52
  TankShell shell = SizeTankShell(s.tank, r.initial_gas_mass_kg, r.initial_pressure_Pa, t_i, R,
                                  s.model.tank_mass_first_order);
  // C_T of eq. 4.49 is the report's load's (instantaneous valves, no leak): the valve's and the
  // leak's gas and their tank's extra shell are added at eq. 3.23's C_g1 and C_r2, as the margin's.
  const double report_load_kg =
      InitialGasMass(nb * r.mass_flow_kg_per_s * r.firing_time_s, r.residual_fraction, s.mission.corrections);
  if (load == nullptr && r.initial_gas_mass_kg != report_load_kg) {
    const TankShell report_shell =
        SizeTankShell(s.tank, report_load_kg, r.initial_pressure_Pa, t_i, R, s.model.tank_mass_first_order);
    r.total_cost += s.costs.gas_per_kg * (r.initial_gas_mass_kg - report_load_kg) +
                    s.costs.tank_per_kg * (shell.shell_mass_kg - report_shell.shell_mass_kg);
  }
  if (s.mission.gas_margin_fraction > 0.0) {
    // A propellant margin (beyond the report): (1 + margin) times the load of eq. 4.51, in a tank
    // sized for it at the same p_i (eq. 4.53-4.56); the gas left after N_c corrections grows by the
    // margin's gas, and C_T by the margin's gas and its tank's extra shell (eq. 3.23's C_g1, C_r2).
    const double margin_gas_kg = s.mission.gas_margin_fraction * r.initial_gas_mass_kg;
    const TankShell larger = SizeTankShell(s.tank, r.initial_gas_mass_kg + margin_gas_kg, r.initial_pressure_Pa, t_i,
                                           R, s.model.tank_mass_first_order);
    r.total_cost += s.costs.gas_per_kg * margin_gas_kg + s.costs.tank_per_kg * (larger.shell_mass_kg - shell.shell_mass_kg);
    r.initial_gas_mass_kg += margin_gas_kg;
    r.residual_gas_mass_kg += margin_gas_kg;
    shell = larger;
  }
  r.tank_volume_m3 = shell.volume_m3;
  r.tank_diameter_m = shell.diameter_m;
  r.tank_wall_thickness_m = shell.wall_thickness_m;
  r.tank_mass_kg = shell.shell_mass_kg;
  r.total_mass_kg = shell.total_mass_kg;
  if (s.tank.construction == TankConstruction::kCopv) {
    r.copv = true;
    r.tank_liner_thickness_m = shell.liner_thickness_m;
    r.tank_overwrap_thickness_m = shell.overwrap_thickness_m;
    r.tank_liner_mass_kg = shell.liner_mass_kg;
    r.tank_overwrap_mass_kg = shell.overwrap_mass_kg;
    r.tank_burst_pressure_Pa = shell.burst_pressure_Pa;
    r.total_cost = CopvTotalCost(s, r, cost.timing_constant_s2);  // the gas margin's included: m_i and the shell are its
    if (load != nullptr) {
      // eq. 3.23 with the COPV's masses and the load's time cost
      r.total_cost = s.costs.gas_per_kg * r.initial_gas_mass_kg + s.costs.tank_fixed +
                     s.costs.tank_per_kg * r.tank_liner_mass_kg +
                     s.costs.overwrap_per_kg.value_or(s.costs.tank_per_kg) * r.tank_overwrap_mass_kg + load->time_cost;
    }
  }
}

/// design.firing_time_s = "least_cost": the t_1 of least C_T (as SizeGasAndTank computes it, the
/// equation set's eq. 4.49 with the gas margin) between limits.min_firing_time_s and sqrt(b), the
/// longest t_1 that reaches the angle (no coast, eq. 4.48). C_T = A t_1 + B / t_1 + C there (A, B
/// >= 0), so its one minimum is bracketed; golden-section search finds it to 1e-10 of the bracket.
double LeastCostFiringTime(const SystemParams& s, const CostInputs& cost, const SizingResult& r) {
  const double longest = std::sqrt(cost.timing_constant_s2);
  const double shortest = s.limits.min_firing_time_s;
  if (!(shortest < longest)) {
    throw NoSolutionError("eq. 4.48", fmt::format(
        "design.firing_time_s = \"least_cost\" searches t_1 from limits.min_firing_time_s = {:.6g} s to the {:.6g} s "
        "that reaches the angle with no coast: no such t_1", shortest, longest));
  }
  SizingResult trial = r;
  return MinimiseOnBracket([&](double t_1) {
    trial.firing_time_s = t_1;
    SizeGasAndTank(s, cost, trial);
    return trial.total_cost;
  }, shortest, longest, "design.firing_time_s = \"least_cost\" (eq. 4.49)");
}

/// A COPV with x_m or t_1 "optimal": the report's optima (eq. 4.17, 4.46) are derived for its metal
/// shell's mass, so here C_T itself (CopvTotalCost) is minimised over them, each design sized in
/// full: t_1 by golden section over ln t_1 in [1e-6, 1e6] s for each x_m, x_m over ln x_m in
/// [1e-9, 0.999], to 1e-10 in each logarithm (C_T is smooth and has one minimum in each: the gas
/// and the overwrap grow with t_1 and 1/(1 - x_m), the time with 1/t_1, the shell with p_i(x_m)).
SizingResult SizeCopvAtCostOptimum(const SystemParams& s, bool optimise_fraction, bool optimise_firing_time) {
  SystemParams trial = s;
  if (optimise_firing_time) trial.design.firing_time = FiringTimeChoice::kGivenFiringTime;
  const auto sized_cost = [&](double fraction, double firing_time_s) {
    if (optimise_fraction) trial.design.residual_fraction = fraction;
    if (optimise_firing_time) trial.design.firing_time_s = firing_time_s;
    try {
      return SizeDesign(trial).total_cost;
    } catch (const NoSolutionError&) {
      return std::numeric_limits<double>::infinity();
    }
  };
  constexpr double kLogTolerance = 1e-10;
  const auto best_firing_time = [&](double fraction) {
    if (!optimise_firing_time) return s.design.firing_time_s;
    return std::exp(MinimizeGolden([&](double log_t) { return sized_cost(fraction, std::exp(log_t)); }, std::log(1e-6),
                                   std::log(1e6), kLogTolerance));
  };
  double fraction = s.design.residual_fraction.value_or(0.0);
  if (optimise_fraction) {
    fraction = std::exp(MinimizeGolden([&](double log_x) { return sized_cost(std::exp(log_x), best_firing_time(std::exp(log_x))); },
                                       std::log(1e-9), std::log(0.999), kLogTolerance));
  }
  const double firing_time_s = best_firing_time(fraction);
  if (optimise_fraction) trial.design.residual_fraction = fraction;
  if (optimise_firing_time) trial.design.firing_time_s = firing_time_s;
  SizingResult r = SizeDesign(trial);
  r.residual_fraction_optimised = optimise_fraction;
  r.firing_time_optimised = optimise_firing_time;
  return r;
}
}  // namespace

void SizeForLoad(const SystemParams& s, const GasLoad& load, SizingResult& r) {
  CostInputs cost = DesignCostInputs(s, r);
  SizeGasAndTank(s, cost, r, &load);
  r.tank.diameter_m = r.tank_diameter_m;
}

SizingResult SizeDesign(const SystemParams& s) {
  if (s.tank.construction == TankConstruction::kCopv) {
    const bool optimise_fraction = !s.design.residual_fraction && !s.design.initial_pressure_Pa;
    const bool optimise_firing_time = s.design.firing_time == FiringTimeChoice::kOptimal;
    if (optimise_fraction || optimise_firing_time) return SizeCopvAtCostOptimum(s, optimise_fraction, optimise_firing_time);
  }
  const double k = s.gas.heat_capacity_ratio, R = s.gas.gas_constant_J_per_kgK;
  const double t_i = s.satellite.temperature_K;
  const int nb = s.thrusters.count;
  SizingResult r;
  r.solve_case = SolveCase(s.design);
  if (s.design.thrust_N) r.given.push_back("thrust_N");
  if (s.design.stagnation_pressure_Pa) r.given.push_back("stagnation_pressure_Pa");
  if (s.design.throat_diameter_m) r.given.push_back("throat_diameter_m");
  if (s.design.exit_diameter_m) r.given.push_back("exit_diameter_m");
  r.exit_mach_optimised = r.given.size() == 2;

  // The first five equations, in the order of Table 4.2 (eq. 4.1-4.5)
  const NozzleSolution nozzle = NozzleSolver(s).Solve(r.solve_case);
  r.thrust_N = nozzle.thrust_N;
  r.stagnation_pressure_Pa = nozzle.stagnation_pressure_Pa;
  r.throat_area_m2 = nozzle.throat_area_m2;
  r.exit_area_m2 = nozzle.exit_area_m2;
  r.exit_mach = nozzle.exit_mach;
  r.throat_diameter_m = CircleDiameter(r.throat_area_m2);  // eq. 4.4
  r.exit_diameter_m = CircleDiameter(r.exit_area_m2);      // eq. 4.5
  r.thrust_coefficient_factor = DivergenceFactor(s.thrusters.half_angle_rad);
  r.nozzle_inertia_kgm2 = NozzleInertia(s.thrusters, s.satellite.thruster_arm_m, r.throat_area_m2, r.exit_mach, k);
  r.total_inertia_kgm2 = s.satellite.inertia_kgm2 + nb * r.nozzle_inertia_kgm2;  // eq. 3.14
  // Eq. 3.18 takes each nozzle as its mass m_b0 + rho_b e_b (divergent's area) at the arm R_a:
  // I_b = m_b R_a^2. With thrusters.axes = 3 the couples repeat about each body axis: three sets.
  r.nozzle_mass_kg = r.nozzle_inertia_kgm2 / (s.satellite.thruster_arm_m * s.satellite.thruster_arm_m);
  r.thrusters_mass_kg = s.thrusters.axes * nb * r.nozzle_mass_kg;

  // Nozzle inlet and feed line (eq. 4.6-4.16)
  r.inlet_area_m2 = CircleArea(s.feed_line.diameter_m);  // eq. 4.16
  if (!(r.throat_area_m2 < r.inlet_area_m2)) {
    throw NoSolutionError("eq. 4.6", fmt::format(
        "the throat ({:.4g} mm) is not narrower than the nozzle inlet, the feed-line diameter ({:.4g} mm)",
        Mm(r.throat_diameter_m), Mm(s.feed_line.diameter_m)));
  }
  r.inlet_mach = MachFromAreaRatio(r.inlet_area_m2 / r.throat_area_m2, k, /*supersonic=*/false, "eq. 4.6");
  const FeedLineFlow line = SolveFeedLine(s.feed_line, r.inlet_mach, k, s.model);  // eq. 4.7
  r.pipe_inlet_mach = line.inlet_mach;
  r.divergent_length_m = DivergentLength(r.throat_diameter_m, r.exit_diameter_m, s.thrusters.half_angle_rad);  // eq. 4.8
  r.feed_line_stagnation_ratio = line.stagnation_pressure_ratio;
  const double p0b = r.stagnation_pressure_Pa;
  const double p_f = p0b * line.stagnation_pressure_ratio;  // eq. 4.9-4.11: p_f = p_0r = p_0sr
  r.final_pressure_Pa = p_f;

  // Residual fraction (eq. 4.17 or given), then the end-of-life tank state (eq. 4.18-4.19)
  CostInputs cost = DesignCostInputs(s, r);  // mdot follows from eq. 4.45 below; eq. 4.17 needs none
  if (s.design.initial_pressure_Pa) {
    // p_i given (the tank's MEOP, beyond the report's Table 4.2, which takes x_m given or optimal):
    // x_m is the root of eq. 4.18.
    const std::optional<double> x_m =
        ResidualFractionForInitialPressure(p_f, *s.design.initial_pressure_Pa, s.mission.corrections, k);
    if (!x_m) {
      throw NoSolutionError("eq. 4.18", fmt::format(
          "the given p_i = {:.6g} Pa is not above p_f = {:.6g} Pa, what the regulator needs at end of life: no "
          "residual fraction gives it", *s.design.initial_pressure_Pa, p_f));
    }
    r.residual_fraction = *x_m;
    r.residual_fraction_from_initial_pressure = true;
    r.initial_pressure_Pa = *s.design.initial_pressure_Pa;  // eq. 4.18 at that x_m gives it to 1e-12
  } else {
    r.residual_fraction_optimised = !s.design.residual_fraction.has_value();
    r.residual_fraction = s.design.residual_fraction ? *s.design.residual_fraction : OptimalResidualFraction(cost);
    r.initial_pressure_Pa = InitialPressure(p_f, r.residual_fraction, s.mission.corrections, k);  // eq. 4.18
  }
  const double t_f = FinalTemperature(t_i, r.residual_fraction, s.mission.corrections, k);    // eq. 4.19
  r.final_temperature_K = t_f;

  // Stations at end of life (eq. 4.20-4.44). Stagnation temperature T_f all along (4.20-4.23).
  const double rho_f = p_f / (R * t_f);    // eq. 4.37-4.39
  const double rho_0b = p0b / (R * t_f);   // eq. 4.40
  const auto station = [&](double mach, double diameter, double pressure, double temperature, double density,
                           double p0, double rho0) {
    const double c = SoundSpeed(temperature, k, R);  // eq. 4.28-4.32
    return Station{mach, mach * c, c, diameter, pressure, temperature, density, p0, t_f, rho0};  // v: eq. 4.33-4.36
  };
  const double p_e = p0b * PressureRatio(r.inlet_mach, k);                 // eq. 4.12
  const double t_e = t_f * TemperatureRatio(r.inlet_mach, k);              // eq. 4.24
  const double rho_e = rho_0b * DensityRatio(r.inlet_mach, k);             // eq. 4.41
  r.tank = station(0.0, 0.0, p_f, t_f, rho_f, p_f, rho_f);
  r.tank_outlet = station(r.pipe_inlet_mach, s.feed_line.diameter_m,
                          p_e * FannoPressureRatio(r.pipe_inlet_mach, r.inlet_mach, k),     // eq. 4.15
                          t_e * FannoTemperatureRatio(r.pipe_inlet_mach, r.inlet_mach, k),  // eq. 4.25
                          rho_e * FannoDensityRatio(r.pipe_inlet_mach, r.inlet_mach, k),    // eq. 4.44
                          p_f, rho_f);
  r.nozzle_inlet = station(r.inlet_mach, s.feed_line.diameter_m, p_e, t_e, rho_e, p0b, rho_0b);
  r.throat = station(1.0, r.throat_diameter_m, p0b * PressureRatio(1.0, k), t_f * TemperatureRatio(1.0, k),  // 4.13, 4.26
                     rho_0b * DensityRatio(1.0, k), p0b, rho_0b);                                            // 4.42
  r.exit = station(r.exit_mach, r.exit_diameter_m, p0b * PressureRatio(r.exit_mach, k),  // eq. 4.14
                   t_f * TemperatureRatio(r.exit_mach, k), rho_0b * DensityRatio(r.exit_mach, k), p0b, rho_0b);  // 4.27, 4.43
  r.mass_flow_kg_per_s = r.throat.density_kg_per_m3 * r.throat_area_m2 * r.throat.velocity_m_per_s;  // eq. 4.45

  // Timing (eq. 4.46-4.48 or 4.47a/4.48a), with I_s as the report's own timing uses.
  cost.mass_flow_kg_per_s = r.mass_flow_kg_per_s;
  CorrectionTiming timing{};
  switch (s.design.firing_time) {
    case FiringTimeChoice::kOptimal:
      timing = TimingFromFiringTime(OptimalFiringTime(cost, r.residual_fraction, s.model), cost.timing_constant_s2);
      break;
    case FiringTimeChoice::kLeastCost:
      timing = TimingFromFiringTime(LeastCostFiringTime(s, cost, r), cost.timing_constant_s2);
      break;
    case FiringTimeChoice::kGivenFiringTime:
      timing = TimingFromFiringTime(s.design.firing_time_s, cost.timing_constant_s2);
      break;
    case FiringTimeChoice::kGivenCoastTime:
      timing = TimingFromCoastTime(s.design.coast_time_s, cost.timing_constant_s2);
      break;
  }
  // The N_c corrections must fit in the mission: one correction time t_f (eq. 2.12) per interval.
  if (s.mission.corrections * timing.correction_time_s > s.mission.duration_s) {
    throw NoSolutionError("eq. 2.12", fmt::format(
        "{} corrections of t_f = {:.4g} s each take longer than the mission ({:.4g} s)", s.mission.corrections,
        timing.correction_time_s, s.mission.duration_s));
  }
  r.firing_time_optimised = s.design.firing_time == FiringTimeChoice::kOptimal;
  r.firing_time_least_cost = s.design.firing_time == FiringTimeChoice::kLeastCost;
  r.firing_time_s = timing.firing_time_s;
  r.coast_time_s = timing.coast_time_s;
  r.correction_time_s = timing.correction_time_s;
  SizeGasAndTank(s, cost, r);
  r.tank.diameter_m = r.tank_diameter_m;

  r.criteria = EvaluateCriteria(r, s);
  return r;
}

std::vector<WallLayer> SizedTankWallLayers(const TankParams& t, const SizingResult& design, const WallLayer& shell) {
  if (design.copv) {
    const double composite_density =
        t.fibre_volume_fraction * t.fibre_density_kg_per_m3 + (1.0 - t.fibre_volume_fraction) * t.matrix_density_kg_per_m3;
    return {{"liner", design.tank_liner_thickness_m, t.liner_density_kg_per_m3, t.liner_specific_heat_J_per_kgK,
             t.liner_conductivity_W_per_mK},
            {"overwrap", design.tank_overwrap_thickness_m, composite_density, t.overwrap_specific_heat_J_per_kgK,
             t.overwrap_conductivity_W_per_mK}};
  }
  WallLayer layer = shell;
  layer.thickness_m = design.tank_wall_thickness_m;
  return {layer};
}

}  // namespace coldgas
