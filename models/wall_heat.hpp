#pragma once
/// Heat exchange between a vessel's gas, its wall and the surroundings, as pure functions: the
/// inner natural convection (a Nusselt correlation with the gas properties at the film
/// temperature) and a lumped wall (one temperature, mass and specific heat) with a constant outer
/// coefficient to an ambient temperature.
///
/// The inner correlation (NaturalConvectionNusselt): Nu = C Ra^n with Ra = Gr Pr,
/// Gr = g beta |T_w - T_g| L^3 / nu^2 (g = 9.80665 m/s2), Pr = c_p mu / k, h = Nu k / L, in the three ranges of
/// C. J. Geankoplis, "Transport Processes and Unit Operations", 3rd ed., Prentice-Hall (1993),
/// eq. 4.7-4 and Table 4.7-1, vertical planes and cylinders:
///   Ra < 1e4        C = 1.36, n = 1/5
///   1e4 <= Ra < 1e9 C = 0.59, n = 1/4   (laminar)
///   Ra >= 1e9       C = 0.13, n = 1/3   (turbulent; h then does not depend on L)
/// This is the form, and the film temperature (T_w + T_g)/2 at the vessel pressure, that HydDown
/// uses for vessel blowdown (andr1976/HydDown, src/hyddown/transport.py, Nu() and h_inside(),
/// citing the same Geankoplis equation; HydDown writes the exponent 1/3 as 0.333). L is the
/// vessel's height for a vertical cylinder and its inner diameter for a sphere or a horizontal
/// cylinder (VesselGeometry::convection_length_m); those shapes take the vertical-plate constants
/// too, as HydDown does (in the turbulent range, where a gas vessel at tens of bar sits, the
/// correlations for horizontal cylinders and spheres have the same 0.13 Ra^(1/3) form).

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "models/fluids/fluid.hpp"
#include "models/reference_table.hpp"

namespace coldgas {

/// The gas properties the correlation needs, at the film state.
struct FilmProperties {
  double density_kg_per_m3 = 0.0;
  double cp_J_per_kgK = 0.0;
  double viscosity_Pa_s = 0.0;
  double thermal_conductivity_W_per_mK = 0.0;
  double expansion_coefficient_per_K = 0.0;  // beta = -(1/rho) (drho/dT)_p
};

/// The film of a real gas at (p, T_film): rho from the reference equation (gas root), beta =
/// (dp/dT)_rho / (rho (dp/drho)_T), mu and k from the fluid's transport correlation (nitrogen
/// only; NoSolutionError for a fluid without one, or a state outside the equation's range).
/// density_guess_kg_per_m3: a nearby density to start rho's Newton steps from (0: the ideal gas's).
FilmProperties RealGasFilm(const Fluid& fluid, double pressure_Pa, double film_temperature_K,
                           double density_guess_kg_per_m3 = 0.0);
/// The same film with rho, c_p and beta from a tabulated equation (gas.reference_evaluation =
/// "tabulated", models/reference_table.hpp): rho by Newton on the table's p(rho) at T_film from
/// the guess; the direct one's (RealGasFilm above) where the table does not reach, or without one.
FilmProperties RealGasFilm(const Fluid& fluid, double pressure_Pa, double film_temperature_K,
                           double density_guess_kg_per_m3, const ReferenceTable* table);

/// The film of a perfect gas: rho = p/(R T), beta = 1/T, the given c_p, and mu and k from the
/// fluid's transport correlation at that density (models/fluids/: nitrogen, helium, argon).
FilmProperties PerfectGasFilm(const Fluid& fluid, double pressure_Pa, double film_temperature_K,
                              double cp_J_per_kgK);

/// Geankoplis Table 4.7-1 (above): Nu of a Rayleigh number >= 0.
double NaturalConvectionNusselt(double rayleigh);

/// Where Geankoplis's turbulent range starts, with a jump of h by +24 % (0.59 Ra^(1/4) = 104.9
/// below, 0.13 Ra^(1/3) = 130 above).
constexpr double kTurbulentRayleigh = 1e9;
/// NaturalConvectionNusselt on either side of kTurbulentRayleigh, each extended past it (an
/// integrator holds one over its steps and switches where Ra crosses 1e9: sim/mission.cpp):
/// 0.13 Ra^(1/3); and 1.36 Ra^(1/5) below 1e4, 0.59 Ra^(1/4) from there.
double TurbulentNusselt(double rayleigh);
double SubTurbulentNusselt(double rayleigh);

struct NaturalConvection {
  double grashof = 0.0;
  double prandtl = 0.0;
  double rayleigh = 0.0;
  double nusselt = 0.0;
  double coefficient_W_per_m2K = 0.0;  // h = Nu k / L
};

/// Ra = Gr Pr of the gas at T_gas against a wall at T_wall (InnerNaturalConvection's).
double InnerRayleigh(const FilmProperties& film, double wall_temperature_K, double gas_temperature_K,
                     double length_m);

/// The inner coefficient for a wall at T_wall and gas at T_gas, the film's properties given, over
/// the characteristic length L.
NaturalConvection InnerNaturalConvection(const FilmProperties& film, double wall_temperature_K,
                                         double gas_temperature_K, double length_m);

/// Geankoplis's Nusselt number with its jump at Ra = 1e9 spread over Ra = 1e9 x [1/1.1, 1.1]: the
/// two sides (SubTurbulentNusselt, TurbulentNusselt) blended linearly in ln Ra there, the
/// correlation itself outside. A conducting wall's inner node, of small heat capacity, slides
/// along a jump (below it the surface warms and Ra rises past 1e9, above it the surface cools
/// back), which an integrator follows only in tiny steps (the KIT tank: 5.8e6 BDF steps); the
/// blend makes the right-hand side continuous there. The blowdown's conducting wall uses it; the
/// lumped wall keeps the jump (issue 9's model, to the bit).
constexpr double kTurbulentBlendHalfWidth = 1.1;  // the blend spans 1e9 / 1.1 .. 1e9 x 1.1
double BlendedGeankoplisNusselt(double rayleigh);
NaturalConvection InnerNaturalConvectionBlended(const FilmProperties& film, double wall_temperature_K,
                                                double gas_temperature_K, double length_m);

/// The surface a Churchill-Chu correlation is for.
enum class ConvectionGeometry { kVertical, kHorizontalCylinder, kSphere };

/// Churchill and Chu's correlations, continuous over every Rayleigh number (Geankoplis's jumps by
/// +24 % at Ra = 1e9, which a wall surface of small heat capacity, a conducting wall's inner node,
/// chatters across: models/wall_conduction.hpp), with L as InnerNaturalConvection's:
///   vertical plate (and cylinder), all Ra:  Nu = {0.825 + 0.387 Ra^(1/6)/[1 + (0.492/Pr)^(9/16)]^(8/27)}^2
///     S. W. Churchill, H. H. S. Chu, Int. J. Heat Mass Transfer 18 (1975) 1323-1329;
///   horizontal cylinder, Ra_D <= 1e12:      Nu = {0.60 + 0.387 Ra^(1/6)/[1 + (0.559/Pr)^(9/16)]^(8/27)}^2
///     S. W. Churchill, H. H. S. Chu, Int. J. Heat Mass Transfer 18 (1975) 1049-1053;
///   sphere, Ra_D <= 1e11:                   Nu = 2 + 0.589 Ra^(1/4)/[1 + (0.469/Pr)^(9/16)]^(4/9)
///     S. W. Churchill, "Free convection around immersed bodies", Heat Exchanger Design Handbook
///     (1983), sec. 2.5.7;
/// as F. P. Incropera, D. P. DeWitt, "Fundamentals of Heat and Mass Transfer", 6th ed. (2007),
/// eq. 9.26, 9.34 and 9.35 give them. (External-flow correlations on the inside of a vessel, as
/// Geankoplis's are.)
double ChurchillChuNusselt(double rayleigh, double prandtl, ConvectionGeometry geometry);
NaturalConvection InnerNaturalConvectionChurchillChu(const FilmProperties& film, double wall_temperature_K,
                                                     double gas_temperature_K, double length_m,
                                                     ConvectionGeometry geometry);

/// The lumped wall: one temperature T_w for the whole shell, its heat capacity C_w, and a constant
/// conductance G from its outer surface to what holds the outside at T_s. The mission's tank
/// (sim/blocks/wall.hpp WallBlock is one): the satellite's structure, G = tank.wall_to_structure_W_per_K,
/// T_s = T_i; the blowdown's vessel (models/blowdown.hpp WallOf): the ambient, G = h_out A_out,
/// T_s = T_amb. Between the gas and the wall: Q_wall = h A_in (T_w - T_g) (WallToGasHeat_W).
///   C_w dT_w/dt = G (T_s - T_w) - Q_wall
struct LumpedWall {
  double heat_capacity_J_per_K = 0.0;      // C_w = m_w c_w
  double wall_to_structure_W_per_K = 0.0;  // G
  double structure_temperature_K = 0.0;    // T_s
};

/// Heat from the wall into the gas: Q = h A_in (T_w - T_g), W.
double WallToGasHeat_W(double inner_coefficient_W_per_m2K, double inner_area_m2, double wall_temperature_K,
                       double gas_temperature_K);
/// Heat from the structure (the ambient) into the wall through its outer surface at T_out (the
/// lumped wall's T_w; a conducting wall's outer node): G (T_s - T_out), W.
inline double StructureToWallHeat_W(const LumpedWall& wall, double outer_temperature_K) {
  return wall.wall_to_structure_W_per_K * (wall.structure_temperature_K - outer_temperature_K);
}
/// dT_w/dt = (Q_structure - Q_wall) / C_w, the two heats given (StructureToWallHeat_W, WallToGasHeat_W).
inline double WallTemperatureRate_K_per_s(const LumpedWall& wall, double structure_to_wall_W, double wall_to_gas_W) {
  return (structure_to_wall_W - wall_to_gas_W) / wall.heat_capacity_J_per_K;
}

/// A closed tank at rest (no flow, constant volume): the gas (heat capacity C_g = m c_v) and its
/// wall (C_w) exchange heat through a constant conductance H = h A_in, the wall with a structure
/// held at T_s through G:
///   C_g dT/dt   = H (T_w - T)
///   C_w dT_w/dt = G (T_s - T_w) - H (T_w - T)
/// a linear system x' = A x in x = (T - T_s, T_w - T_s) whose solution after t is x(t) = e^(A t) x(0).
/// A is similar to a symmetric matrix (scale the rows by sqrt(C)), so its eigenvalues are real and
/// <= 0: lambda = mu +- delta, mu = tr(A)/2, delta = sqrt(mu^2 - det A); by Cayley-Hamilton
///   e^(A t) = e^(mu t) [cosh(delta t) I + sinh(delta t)/delta (A - mu I)]
/// (Moler and Van Loan, "Nineteen dubious ways to compute the exponential of a matrix, twenty-five
/// years later", SIAM Review 45 (2003), sec. 3, the 2 x 2 case). The heats over t follow from the
/// capacities exactly: the gas took C_g (T(t) - T(0)) from the wall, the structure gave
/// C_w (T_w(t) - T_w(0)) + C_g (T(t) - T(0)) (each the integral of its flow, the system's own first law).
struct WallRelaxation {
  double gas_temperature_K = 0.0;
  double wall_temperature_K = 0.0;
  double heat_to_gas_J = 0.0;          // integral of H (T_w - T) dt
  double heat_from_structure_J = 0.0;  // integral of G (T_s - T_w) dt
};
WallRelaxation RelaxGasAndWall(double gas_heat_capacity_J_per_K, double wall_heat_capacity_J_per_K,
                               double gas_to_wall_W_per_K, double wall_to_structure_W_per_K,
                               double structure_temperature_K, double gas_temperature_K, double wall_temperature_K,
                               double time_s);

// ---------------------------------------------------------------------------------------------
// The tank's wall in the mission replay (tank.heat_transfer = "wall"; sim/blocks/wall.hpp).

/// The conduction limit of the gas in the sphere: with the wall at a fixed temperature the mean
/// temperature of a gas sphere of radius R at rest decays at last as exp(-pi^2 alpha t / R^2) (the
/// first mode of transient conduction in a sphere, Carslaw and Jaeger, "Conduction of Heat in
/// Solids", 2nd ed. 1959, sec. 9.3), i.e. as a wall coefficient h = pi^2 k V / (R^2 A) = pi^2 k /(3 R):
/// Nu_D = h D / k = 2 pi^2 / 3. Below it the Geankoplis correlation (Ra -> 0, Nu ~ Ra^(1/5) -> 0)
/// would say the gas stops exchanging heat with its wall as T_w - T -> 0, which no gas does; the
/// replay takes h = max(correlation, this). It is also the whole exchange in orbit, without buoyancy.
inline constexpr double kConductionNusselt = 2.0 * std::numbers::pi * std::numbers::pi / 3.0;

/// Which side of the correlation's jump at Ra = 1e9 (+24 % in h) is evaluated: the one Ra is on
/// (NaturalConvectionNusselt), or one side held and extended past 1e9 (TurbulentNusselt,
/// SubTurbulentNusselt), as the replay holds it over a phase and switches it at a state event.
enum class NusseltSide { kAsIs, kSubTurbulent, kTurbulent };

/// The gas sphere's inner wall as the mission replay sees it.
struct TankInnerWall {
  double area_m2 = 0.0;         // A_in = pi D_r^2
  double length_m = 0.0;        // L = D_r
  double coefficient_scale = 1.0;  // s_h = tank.inner_coefficient_scale
};

/// H = s_h h A_in [W/K] for the wall at T_w and the gas at T, the film given: the correlation's h
/// at |T_w - T| on `side`, never below the conduction floor kConductionNusselt.
double InnerConductance_W_per_K(const TankInnerWall& wall, const FilmProperties& film, NusseltSide side,
                                double wall_temperature_K, double gas_temperature_K);
/// InnerConductance_W_per_K with its exponent n = d ln H / d ln |T_w - T| at the same state: with
/// the film held Ra is proportional to |T_w - T|, so h goes as Ra^n on the correlation's branch
/// (1/3 on the turbulent side, 1/4 from Ra = 1e4, 1/5 below), n = 0 on the conduction floor.
struct InnerExchange {
  double conductance_W_per_K = 0.0;  // H
  double exponent = 0.0;             // n
};
InnerExchange InnerExchangeOf(const TankInnerWall& wall, const FilmProperties& film, NusseltSide side,
                              double wall_temperature_K, double gas_temperature_K);

/// A rest (valves shut) of gas and wall in closed form: RelaxGasAndWall over pieces within each of
/// which the conductance H, which follows |T_w - T| through the correlation, is held at the mean
/// of its values at the piece's two ends; a piece is accepted when those differ by at most
/// kWallRestConductanceChange (then the rest's error is ~its square of each piece's exchange), or
/// when shorter than kWallRestShortestPiece of the rest. `conductance(T_w, T)` is H at a state.
inline constexpr double kWallRestConductanceChange = 0.3;
inline constexpr double kWallRestShortestPiece = 1e-9;
/// The rule of those pieces, one for the lumped and the conducting wall's rests: the first
/// trial kWallRestConductanceChange of the gas's time constant C_g / H; a trial over which H
/// changes by more (relative to the larger) is shortened and tried again, unless already shorter
/// than kWallRestShortestPiece of the rest; an accepted piece's successor grown by what its change
/// allows, at most 4x.
class HeldConductancePieces {
 public:
  HeldConductancePieces(double t_begin_s, double t_end_s) : t_s_(t_begin_s), t_begin_s_(t_begin_s), t_end_s_(t_end_s) {}
  bool done() const { return !(t_s_ < t_end_s_); }
  double start_s() const { return t_s_; }  // the next piece's start
  /// The next trial's length with H = h0 at its start.
  double Trial(double h0_W_per_K, double gas_heat_capacity_J_per_K) {
    if (piece_s_ == 0.0) {
      piece_s_ = h0_W_per_K > 0.0 ? kWallRestConductanceChange * gas_heat_capacity_J_per_K / h0_W_per_K
                                  : t_end_s_ - t_s_;
    }
    piece_s_ = std::min(piece_s_, t_end_s_ - t_s_);
    return piece_s_;
  }
  /// Whether the trial, over which H went from h0 to h1, is accepted (if not, it is shortened).
  bool Accept(double h0_W_per_K, double h1_W_per_K) {
    change_ = h0_W_per_K == h1_W_per_K ? 0.0 : std::abs(h1_W_per_K - h0_W_per_K) / std::max(h0_W_per_K, h1_W_per_K);
    if (change_ > kWallRestConductanceChange && piece_s_ > kWallRestShortestPiece * (t_end_s_ - t_begin_s_)) {
      piece_s_ *= std::max(0.1, 0.8 * kWallRestConductanceChange / change_);  // H ~ linear in a short piece
      return false;
    }
    return true;
  }
  /// Past the accepted piece, the next one grown.
  void Advance() {
    t_s_ = piece_s_ >= t_end_s_ - t_s_ ? t_end_s_ : t_s_ + piece_s_;
    piece_s_ *= change_ > 0.0 ? std::min(4.0, 0.8 * kWallRestConductanceChange / change_) : 4.0;
  }

 private:
  double t_s_;
  double t_begin_s_;
  double t_end_s_;
  double piece_s_ = 0.0;
  double change_ = 0.0;
};
struct WallRelaxationPiece {
  double start_s = 0.0;  // the piece's start, in the caller's time
  double gas_K = 0.0;    // at the piece's start
  double wall_K = 0.0;
  double conductance_W_per_K = 0.0;  // held over the piece
};
/// Gas (C_g) and wall (C_w, to the structure at T_s through G) from (T, T_w) over [t_begin, t_end]:
/// the end state and the heats summed over the pieces, the pieces into `pieces` (cleared first).
/// Throws NumericalError where the conductance is not a finite number >= 0.
WallRelaxation RelaxGasAndWallPiecewise(double gas_heat_capacity_J_per_K, double wall_heat_capacity_J_per_K,
                                        double wall_to_structure_W_per_K, double structure_temperature_K,
                                        double gas_temperature_K, double wall_temperature_K, double t_begin_s,
                                        double t_end_s,
                                        const std::function<double(double wall_K, double gas_K)>& conductance_W_per_K,
                                        std::vector<WallRelaxationPiece>& pieces);
/// The gas and wall temperatures at time t inside a piecewise relaxation (its pieces as above).
WallRelaxation RelaxationAt(const std::vector<WallRelaxationPiece>& pieces, double gas_heat_capacity_J_per_K,
                            double wall_heat_capacity_J_per_K, double wall_to_structure_W_per_K,
                            double structure_temperature_K, double t_s);

}  // namespace coldgas
