// Fanno flow against the closed forms behind the textbook Fanno tables (k = 1.4; NACA Report 1135,
// Anderson app. C): at M = 0.5, 4fL*/D = 1.06906, p/p* = 2.13809, T/T* = 1.14286, p0/p0* = 1.33984;
// at M = 0.2, 4fL*/D = 14.5333 (0.96/0.056 + (2.4/2.8) ln(0.096/2.016) = 14.53327). The star state is M = 1, so ratios "to *" are taken with M_2 = 1.

#include <cmath>

#include <gtest/gtest.h>

#include "models/errors.hpp"
#include "models/feed_line.hpp"

namespace coldgas {
namespace feed_line_test {

constexpr double k = 1.4;
constexpr double kTextbook = 0.5 * (k + 1.0);  // (k+1)/2, eq. 4.7 as derived in app. C

TEST(FeedLine, FrictionParameterIsKTimesTheTableValue) {
  // eq. 4.7 with Darcy f: k f L/D = k (4 f_Fanning L*/D)
  EXPECT_NEAR(FannoFrictionParameter(0.5, 1.0, k, kTextbook), k * 1.069060, k * 5e-6);
  EXPECT_NEAR(FannoFrictionParameter(0.2, 1.0, k, kTextbook), k * 14.53327, k * 5e-6);
}

TEST(FeedLine, StaticAndStagnationRatiosToTheStarState) {
  EXPECT_NEAR(FannoPressureRatio(0.5, 1.0, k), 2.0 * std::sqrt(2.4 / 2.1), 1e-14);  // 2.13809
  EXPECT_NEAR(FannoTemperatureRatio(0.5, 1.0, k), 2.4 / 2.1, 1e-14);               // 1.14286
  EXPECT_NEAR(FannoDensityRatio(0.5, 1.0, k), 2.0 * std::sqrt(2.1 / 2.4), 1e-14);  // 1.87083
  EXPECT_NEAR(FannoVelocityRatio(0.5, 1.0, k), 0.5 * std::sqrt(2.4 / 2.1), 1e-14);
  // Textbook exponent (k+1)/(2(k-1)) = 3: p0/p0* = 2 (2.1/2.4)^3 = 1.33984375 (= A/A*, as it must)
  EXPECT_NEAR(FannoStagnationPressureRatio(0.5, 1.0, k, false), 1.33984375, 1e-14);
  // The printed exponent k/(k-1) = 3.5 of eq. 4.9 (the 1985 program's)
  EXPECT_NEAR(FannoStagnationPressureRatio(0.5, 1.0, k, true), 2.0 * std::pow(2.1 / 2.4, 3.5), 1e-14);
}

TEST(FeedLine, SolvesTheInletMachOfATableLength) {
  // A line exactly as long as the table's L* difference between M = 0.2 and M = 0.5 takes a
  // nozzle-inlet Mach number of 0.5 back to 0.2 at the tank outlet.
  const double fanning_length = FannoFrictionParameter(0.2, 1.0, k, kTextbook) - FannoFrictionParameter(0.5, 1.0, k, kTextbook);
  FeedLineParams line{0.004, 0.0, 0.025};
  line.length_m = fanning_length * line.diameter_m / (k * line.friction_factor);
  const FeedLineFlow flow = SolveFeedLine(line, 0.5, k, ModelOptionsFor(EquationSet::kReportText));
  EXPECT_NEAR(flow.inlet_mach, 0.2, 0.2 * 1e-11);
  EXPECT_NEAR(flow.stagnation_pressure_ratio,
              FannoStagnationPressureRatio(0.2, 1.0, k, false) / FannoStagnationPressureRatio(0.5, 1.0, k, false), 1e-11);
}

TEST(FeedLine, TheProgramFitMovesTheReportLineLittle) {
  // Digest sec. 8 item 1: the 0.5 log coefficient moves p_f by "at most 3e-4" relative on the
  // report's pipe (4 mm x 2 m, f = 0.025) at its nozzle-inlet Mach numbers (0.036-0.088); the
  // digest gives one digit, so the bound is 3.5e-4 (case 3, M_e = 0.0878, moves it 3.01e-4).
  const FeedLineParams line{0.004, 2.0, 0.025};
  for (double outlet : {0.0362, 0.07, 0.0878}) {
    const FeedLineFlow text = SolveFeedLine(line, outlet, k, ModelOptionsFor(EquationSet::kReportText));
    ModelOptions fit = ModelOptionsFor(EquationSet::kReportText);
    fit.fanno_log_coefficient_half = true;
    const FeedLineFlow program = SolveFeedLine(line, outlet, k, fit);
    EXPECT_LT(program.inlet_mach, outlet);
    EXPECT_NEAR(program.stagnation_pressure_ratio / text.stagnation_pressure_ratio, 1.0, 3.5e-4) << outlet;
  }
}

TEST(FeedLine, ANozzleInletAtSonicSpeedIsRefused) {
  EXPECT_THROW(SolveFeedLine(FeedLineParams{}, 1.0, k, ModelOptions{}), NoSolutionError);
}

}  // namespace
}  // namespace coldgas
