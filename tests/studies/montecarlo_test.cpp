// Monte Carlo of the as-built system (studies/montecarlo.hpp, models/as_built.hpp): the counter
// generator's determinism and distributions, thread independence, one run against the replay of
// its values set by --set, a key the replay does not use, the physics of a high regulator set
// point, and every bad [[dispersion]] refused naming its key.
//
// Speed (the sanitizer build runs these too): the properties that do not need the whole mission
// schedule only simulation.corrections = 20 of the 1000 corrections, a few runs each; draws alone
// (no replay) are used for the N = 2000 distribution checks. Only the regulator test replays the
// full mission, because "fewer corrections supported" is an end-of-life property (2 runs).

#include "sim/recorders.hpp"
#include "studies/montecarlo.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "models/as_built.hpp"
#include "models/sizing.hpp"
#include "sim/recorder.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::studies {
namespace montecarlo_test {

const std::string kMonteCarlo = COLDGAS_SOURCE_DIR "/scenarios/montecarlo.toml";

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// The scenario of montecarlo.toml without its dispersions, plus `extra` TOML (new dispersions).
std::string BaseText(const std::string& extra) {
  std::string text = ReadText(kMonteCarlo);
  text = text.substr(0, text.find("\n[[dispersion]]\n"));
  return text + extra;
}

Scenario Parse(const std::string& extra, const std::vector<std::string>& overrides = {}) {
  return ParseScenario(BaseText(extra), "mc.toml", overrides);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameRun(const RunOutcome& a, const RunOutcome& b) {
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) EXPECT_TRUE(SameBits(a.values[i], b.values[i]));
  EXPECT_EQ(a.corrections_supported, b.corrections_supported);
  EXPECT_TRUE(SameBits(a.residual_gas_kg, b.residual_gas_kg));
  EXPECT_TRUE(SameBits(a.end_pressure_Pa, b.end_pressure_Pa));
  EXPECT_TRUE(SameBits(a.max_correction_error_deg, b.max_correction_error_deg));
  EXPECT_EQ(a.dropout_correction, b.dropout_correction);
  EXPECT_EQ(a.termination, b.termination);
}

TEST(CounterGenerator, DependsOnTheCounterAlone) {
  EXPECT_TRUE(SameBits(CounterUniform(7, 3, 1, 0), CounterUniform(7, 3, 1, 0)));
  EXPECT_NE(CounterUniform(7, 3, 1, 0), CounterUniform(7, 4, 1, 0));
  EXPECT_NE(CounterUniform(7, 3, 1, 0), CounterUniform(8, 3, 1, 0));
  EXPECT_NE(CounterUniform(7, 3, 1, 0), CounterUniform(7, 3, 2, 0));
  EXPECT_NE(CounterUniform(7, 3, 1, 0), CounterUniform(7, 3, 1, 1));
  for (std::uint64_t i = 0; i < 10000; ++i) {
    const double u = CounterUniform(0, i, 0, 0);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Dispersions, NormalMeanAndStdInsideTheirConfidenceBounds) {
  // N = 2000 draws of a normal with mean 1 (the scenario's value) and sigma 0.01. The bounds are
  // the 99.9 % two-sided ones (z = 3.29): the mean within z sigma/sqrt(N); the sample standard
  // deviation within sigma (1 +- z/sqrt(2(N-1))), its large-N normal approximation. A generator
  // off by a few per cent in scale or by 0.1 sigma in location fails them. The seed is fixed
  // (seed 1, the command's default), so the test is deterministic; over seeds 0-99 the z-scores
  // of this mean have variance 1.04 and those of this std 1.06 (checked off line), as they should.
  const Scenario s = Parse("[[dispersion]]\nkey = \"as_built.regulated_pressure_scale\"\n"
                           "distribution = \"normal\"\nsigma = 0.01\n");
  constexpr int n = 2000;
  constexpr double z = 3.29, sigma = 0.01;
  std::vector<double> x;
  for (int run = 0; run < n; ++run) x.push_back(DrawRun(s, 1, static_cast<std::uint64_t>(run)).values[0]);
  const OutputSummary summary = Summarize("x", x);
  EXPECT_NEAR(summary.mean, 1.0, z * sigma / std::sqrt(n));
  EXPECT_NEAR(summary.std, sigma, z * sigma / std::sqrt(2.0 * (n - 1)));
}

TEST(Dispersions, UniformStaysInItsInterval) {
  const Scenario s = Parse("[[dispersion]]\nkey = \"simulation.disturbance_torque_Nm\"\n"
                           "distribution = \"uniform\"\nlow = -2e-4\nhigh = 1e-4\n");
  double lowest = 1.0, highest = -1.0;
  for (int run = 0; run < 2000; ++run) {
    const double v = DrawRun(s, 3, static_cast<std::uint64_t>(run)).values[0];
    ASSERT_GE(v, -2e-4);
    ASSERT_LE(v, 1e-4);
    lowest = std::min(lowest, v);
    highest = std::max(highest, v);
  }
  // 2000 draws cover the interval: each end within 1 % of its width (probability of failing ~ 2e-9).
  EXPECT_LT(lowest, -2e-4 + 0.01 * 3e-4);
  EXPECT_GT(highest, 1e-4 - 0.01 * 3e-4);
}

TEST(Dispersions, LognormalLogMeanAndStdInsideTheirConfidenceBounds) {
  // Issue 22: a leak's scale drawn log-normally, x = median exp(sigma_ln z). ln x of N = 2000
  // draws is normal with mean ln(median) and sigma_ln: the same 99.9 % bounds as the normal's
  // test above. Every draw positive. A generator that drew median (1 + sigma_ln z) instead (a
  // normal) has a sample log-mean off by sigma_ln^2/2 = 0.125 and fails.
  const Scenario s = Parse("[[dispersion]]\nkey = \"as_built.leak_rate_scale\"\n"
                           "distribution = \"lognormal\"\nmedian = 1.5\nsigma_ln = 0.5\n");
  constexpr int n = 2000;
  constexpr double z = 3.29, sigma_ln = 0.5;
  std::vector<double> log_x;
  for (int run = 0; run < n; ++run) {
    const double x = DrawRun(s, 1, static_cast<std::uint64_t>(run)).values[0];
    ASSERT_GT(x, 0.0);
    log_x.push_back(std::log(x));
  }
  const OutputSummary summary = Summarize("ln x", log_x);
  EXPECT_NEAR(summary.mean, std::log(1.5), z * sigma_ln / std::sqrt(n));
  EXPECT_NEAR(summary.std, sigma_ln, z * sigma_ln / std::sqrt(2.0 * (n - 1)));
  // A median <= 0 or a negative sigma_ln is bad input naming the field.
  const std::pair<const char*, const char*> bad_cases[] = {{"median = 0.0\nsigma_ln = 0.5\n", "median"},
                                                          {"median = 1.0\nsigma_ln = -0.1\n", "sigma_ln"}};
  for (const auto& [bad, field] : bad_cases) {
    try {
      Parse(std::string("[[dispersion]]\nkey = \"as_built.leak_rate_scale\"\ndistribution = \"lognormal\"\n") + bad);
      ADD_FAILURE() << bad;
    } catch (const ScenarioError& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  }
}

TEST(Dispersions, OutOfRangeNormalDrawsAreDrawnAgain) {
  // sigma 0.5 about 1 with the range [0.5, 2]: about 16 % of first draws fall below 0.5.
  const Scenario s = Parse("[[dispersion]]\nkey = \"as_built.regulated_pressure_scale\"\n"
                           "distribution = \"normal\"\nsigma = 0.5\n");
  int redraws = 0;
  for (int run = 0; run < 500; ++run) {
    const RunInputs inputs = DrawRun(s, 1, static_cast<std::uint64_t>(run));
    ASSERT_GE(inputs.values[0], 0.5);
    ASSERT_LE(inputs.values[0], 2.0);
    redraws += inputs.redraws;
  }
  EXPECT_GT(redraws, 0);
}

// Issue 20 item 14: a dispersion whose draws are each in the key's range but break a rule joining
// keys names that rule: thrusters.count uniform 3..3 is an integer in [2, 64] at every draw, and
// odd (the count is even: half of the thrusters fire each way); it was reported as "1000 draws of
// run 0 all outside an integer in [2, 64]". A uniform 2..6 draws only even counts (redrawing the
// odd ones).
TEST(Dispersions, ADrawThatBreaksTheEvenRuleNamesIt) {
  const Scenario odd = Parse("[[dispersion]]\nkey = \"thrusters.count\"\ndistribution = \"uniform\"\nlow = 3\nhigh = 3\n");
  try {
    DrawRun(odd, 1, 0);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("mc.toml:"), std::string::npos) << message;
    EXPECT_NE(message.find("thrusters.count"), std::string::npos) << message;
    EXPECT_NE(message.find("even"), std::string::npos) << message;
    EXPECT_EQ(message.find("all outside"), std::string::npos) << message;
  }
  const Scenario wide = Parse("[[dispersion]]\nkey = \"thrusters.count\"\ndistribution = \"uniform\"\nlow = 2\nhigh = 6\n");
  for (int run = 0; run < 200; ++run) {
    const double count = DrawRun(wide, 1, static_cast<std::uint64_t>(run)).values[0];
    ASSERT_TRUE(count == 2 || count == 4 || count == 6) << count;
  }
}

TEST(MonteCarlo, ThreadCountDoesNotChangeTheRuns) {
  const Scenario s = Parse(ReadText(kMonteCarlo).substr(ReadText(kMonteCarlo).find("\n[[dispersion]]\n")),
                           {"simulation.corrections=20"});
  const SizingResult design = SizeDesign(s);
  MonteCarloOptions one{.seed = 11, .threads = 1};
  MonteCarloOptions two{.seed = 11, .threads = 2};
  const auto a = RunRange(s, design, one, 0, 8);
  const auto b = RunRange(s, design, two, 0, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ExpectSameRun(a[i], b[i]);
  // A block of the runs (as an MPI rank runs it) gives the same runs as the whole.
  const auto tail = RunRange(s, design, two, 5, 3);
  for (std::size_t i = 0; i < tail.size(); ++i) ExpectSameRun(tail[i], a[5 + i]);
}

TEST(MonteCarlo, OneRunEqualsTheReplayOfItsValuesSetBySet) {
  const std::string dispersions = ReadText(kMonteCarlo).substr(ReadText(kMonteCarlo).find("\n[[dispersion]]\n"));
  const Scenario s = Parse(dispersions, {"simulation.corrections=20"});
  const SizingResult design = SizeDesign(s);
  const RunOutcome run = RunOne(s, design, 5, 3);
  std::vector<std::string> overrides = {"simulation.corrections=20"};
  for (std::size_t i = 0; i < s.dispersions.size(); ++i) {
    overrides.push_back(fmt::format("{}={}", s.dispersions[i].key, run.values[i]));  // shortest round trip
  }
  const Scenario set = Parse("", overrides);  // what `coldgas simulate --set ...` reads
  sim::NullRecorder recorder;
  const sim::MissionResult replay = ReplayAsBuilt(set, SizeDesign(set), recorder);
  EXPECT_EQ(run.corrections_supported, replay.corrections_supported);
  EXPECT_TRUE(SameBits(run.residual_gas_kg, replay.end_of_life.gas_mass_kg));
  EXPECT_TRUE(SameBits(run.end_pressure_Pa, replay.end_of_life.pressure_Pa));
  EXPECT_TRUE(SameBits(run.max_correction_error_deg, replay.max_correction_error_deg));
}

TEST(MonteCarlo, AKeyTheReplayDoesNotUseLeavesEveryOutputConstant) {
  // costs.gas_per_kg enters the sizing only, and the sizing is the nominal one.
  const Scenario s = Parse("[[dispersion]]\nkey = \"costs.gas_per_kg\"\ndistribution = \"normal\"\nsigma = 0.3\n",
                           {"simulation.corrections=20"});
  const auto runs = RunRange(s, SizeDesign(s), {.seed = 2, .threads = 2}, 0, 4);
  EXPECT_NE(runs[0].values[0], runs[1].values[0]);
  for (const RunOutcome& run : runs) {
    EXPECT_EQ(run.corrections_supported, runs[0].corrections_supported);
    EXPECT_TRUE(SameBits(run.residual_gas_kg, runs[0].residual_gas_kg));
    EXPECT_TRUE(SameBits(run.end_pressure_Pa, runs[0].end_pressure_Pa));
    EXPECT_TRUE(SameBits(run.max_correction_error_deg, runs[0].max_correction_error_deg));
  }
}

TEST(MonteCarlo, AHighRegulatorSetPointSupportsFewerCorrections) {
  // p_0b 5 % high: each open-loop jet (t_1 as designed) makes 5 % more thrust and takes 5 % more
  // gas, and p_f = 1.05 p_f: the regulator drops out before N_c. The nominal design supports N_c.
  const Scenario nominal = Parse("");
  const SizingResult design = SizeDesign(nominal);
  sim::NullRecorder recorder;
  const int nominal_supported = ReplayAsBuilt(nominal, design, recorder).corrections_supported;
  const Scenario high = Parse("", {"as_built.regulated_pressure_scale=1.05"});
  const int high_supported = ReplayAsBuilt(high, design, recorder).corrections_supported;
  EXPECT_EQ(nominal_supported, 1000);
  EXPECT_LT(high_supported, nominal_supported);
  // The gas budget says by about how much: m_i - m_f over 1.05 m_s (x_m = 2 %: ~ 933).
  EXPECT_NEAR(high_supported, 1000.0 / 1.05 * (1.0 - 0.02 * 1.05) / (1.0 - 0.02), 30.0);
}

TEST(AsBuilt, DefaultsAreTheDesignAndEquation42ScalesInVacuum) {
  const Scenario s = Parse("");
  const SizingResult design = SizeDesign(s);
  AsBuiltParams as_built;
  const SizingResult same = AsBuiltDesign(design, s, as_built);
  EXPECT_TRUE(SameBits(same.thrust_N, design.thrust_N));
  EXPECT_TRUE(SameBits(same.mass_flow_kg_per_s, design.mass_flow_kg_per_s));
  EXPECT_TRUE(SameBits(same.initial_gas_mass_kg, design.initial_gas_mass_kg));
  as_built.regulated_pressure_scale = 1.1;
  const SizingResult built = AsBuiltDesign(design, s, as_built);
  // p_a = 0: eq. 4.2 and 4.45 are linear in p_0 (1e-12: a few roundings of the same formulas).
  EXPECT_NEAR(built.thrust_N / design.thrust_N, 1.1, 1e-12);
  EXPECT_NEAR(built.mass_flow_kg_per_s / design.mass_flow_kg_per_s, 1.1, 1e-12);
  EXPECT_NEAR(built.final_pressure_Pa / design.final_pressure_Pa, 1.1, 1e-12);
  EXPECT_NEAR(built.exit_mach, design.exit_mach, 1e-12 * design.exit_mach);  // the same throat
  // A wider throat (D_s as built): a lower area ratio, a lower exit Mach, more mass flow (A_g).
  as_built = {};
  as_built.throat_diameter_scale = 1.1;
  const SizingResult wide = AsBuiltDesign(design, s, as_built);
  EXPECT_LT(wide.exit_mach, design.exit_mach);
  EXPECT_NEAR(wide.mass_flow_kg_per_s / design.mass_flow_kg_per_s, 1.21, 1e-12);
  as_built = {};
  as_built.firing_time_error_s = -1.0;  // t_1 = 0.448 s: no jet left
  EXPECT_ANY_THROW(AsBuiltDesign(design, s, as_built));
}

TEST(Summary, WilsonIntervalAndQuantiles) {
  // 0 of 10: [0, z^2/(n + z^2)] = [0, 0.27753]; 10 of 10 the mirror image.
  const Proportion none = WilsonInterval(0, 10);
  EXPECT_EQ(none.estimate, 0.0);
  EXPECT_NEAR(none.low, 0.0, 1e-15);
  EXPECT_NEAR(none.high, 3.841458820694124 / 13.841458820694124, 1e-12);
  const Proportion all = WilsonInterval(10, 10);
  EXPECT_NEAR(all.low, 10.0 / 13.841458820694124, 1e-12);
  const OutputSummary q = Summarize("x", {4.0, 1.0, 3.0, 2.0, NAN});
  EXPECT_EQ(q.count, 4u);
  EXPECT_DOUBLE_EQ(q.p50, 2.5);
  EXPECT_DOUBLE_EQ(q.p05, 1.15);  // type 7: 1 + 0.15 x (2 - 1)
  EXPECT_DOUBLE_EQ(q.mean, 2.5);
}

// Every bad [[dispersion]]: a ScenarioError (exit 2) that names what is wrong.
struct BadDispersion {
  const char* toml;
  const char* named;
};

class BadDispersions : public ::testing::TestWithParam<BadDispersion> {};

TEST_P(BadDispersions, AreRefusedNamingIt) {
  try {
    Parse(GetParam().toml);
    FAIL() << "accepted: " << GetParam().toml;
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find(GetParam().named), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("mc.toml:"), std::string::npos) << error.what();  // file:line
  }
}

INSTANTIATE_TEST_SUITE_P(
    Each, BadDispersions,
    ::testing::Values(
        BadDispersion{"[[dispersion]]\nkey = \"as_built.pressure_scale\"\ndistribution = \"normal\"\nsigma = 0.1\n",
                      "as_built.pressure_scale"},
        BadDispersion{"[[dispersion]]\nkey = \"gas.name\"\ndistribution = \"normal\"\nsigma = 0.1\n", "gas.name"},
        BadDispersion{"[[dispersion]]\nkey = \"simulation.mass_flow\"\ndistribution = \"normal\"\nsigma = 1\n",
                      "simulation.mass_flow"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"normal\"\n"
                      "sigma = -0.1\n",
                      "dispersion.sigma"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"uniform\"\n"
                      "low = 1.1\nhigh = 0.9\n",
                      "dispersion.low"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"uniform\"\n"
                      "low = 0.9\nhigh = 1.7\n",
                      "dispersion.high"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"normal\"\n"
                      "sigma = 0.01\n[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\n"
                      "distribution = \"normal\"\nsigma = 0.02\n",
                      "as_built.throat_diameter_scale"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"gamma\"\n"
                      "sigma = 0.01\n",
                      "dispersion.distribution"},
        // "lognormal" is a distribution since issue 22: it takes median and sigma_ln, not sigma.
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"lognormal\"\n"
                      "sigma = 0.01\n",
                      "dispersion.sigma"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"lognormal\"\n"
                      "median = 1.0\n",
                      "dispersion.sigma_ln"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"normal\"\n",
                      "dispersion.sigma"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"normal\"\n"
                      "sigma = 0.01\nlow = 0.9\n",
                      "dispersion.low"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"normal\"\n"
                      "sigma = 0.01\nmean = 1.0\n",
                      "dispersion.mean"},
        BadDispersion{"[[dispersion]]\ndistribution = \"normal\"\nsigma = 0.01\n", "'key'"},
        BadDispersion{"[[dispersion]]\nkey = \"as_built.throat_diameter_scale\"\ndistribution = \"normal\"\n"
                      "sigma = \"big\"\n",
                      "dispersion.sigma"}));

}  // namespace
}  // namespace coldgas::studies
