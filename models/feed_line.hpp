#pragma once
/// The feed line: adiabatic constant-area flow with friction (Fanno; report sec. 2.3, app. C).
/// Station SR is the pipe inlet (tank outlet), E the pipe outlet = nozzle inlet. The flow enters
/// isentropically from the tank (M = 0 there) and accelerates along the pipe. Valid while the line
/// stays subsonic; the report's lines run at M < 0.1 and are nearly incompressible.

#include "models/parameters.hpp"

namespace coldgas {

/// Fanno friction parameter between two stations, left side of eq. 4.7 (C.9):
///   1/M_1^2 - 1/M_2^2 + c ln( M_1^2 [2+(k-1)M_2^2] / (M_2^2 [2+(k-1)M_1^2]) )
/// with c = (k+1)/2, or 0.5 where the 1985 program's fit is switched on (digest sec. 8 item 1).
double FannoFrictionParameter(double inlet_mach, double outlet_mach, double k, double log_coefficient);

/// Static-over-static and stagnation ratios along a Fanno line, inlet (1) over outlet (2).
double FannoPressureRatio(double inlet_mach, double outlet_mach, double k);     // p_1/p_2, eq. C.12 (4.15)
double FannoTemperatureRatio(double inlet_mach, double outlet_mach, double k);  // T_1/T_2, eq. C.14 (4.25)
double FannoDensityRatio(double inlet_mach, double outlet_mach, double k);      // rho_1/rho_2, eq. C.16 (4.44)
double FannoVelocityRatio(double inlet_mach, double outlet_mach, double k);     // v_1/v_2, eq. C.18
/// p_01/p_02 = (M_2/M_1) [(2+(k-1)M_1^2)/(2+(k-1)M_2^2)]^n, eq. C.20/C.21 (4.9); n = (k+1)/(2(k-1))
/// (textbook) or k/(k-1) as printed (and as the 1985 program ran).
double FannoStagnationPressureRatio(double inlet_mach, double outlet_mach, double k, bool printed_exponent);

/// The feed line solved for its inlet Mach number, given the outlet (nozzle-inlet) Mach number.
struct FeedLineFlow {
  double inlet_mach;                  // M_sr
  double outlet_mach;                 // M_e
  double stagnation_pressure_ratio;   // p_0sr / p_0e (> 1), eq. 4.9
};

/// Solves eq. 4.7 for M_sr < M_e. For a subsonic outlet a root always exists (a longer line only
/// means a slower inlet); throws NoSolutionError("eq. 4.7") when M_e is not subsonic.
FeedLineFlow SolveFeedLine(const FeedLineParams& line, double outlet_mach, double k,
                           const ModelOptions& model);

}  // namespace coldgas
