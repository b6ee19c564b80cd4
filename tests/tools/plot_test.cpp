// The plotting scripts end to end, as a user runs them: the real coldgas binary writes a result
// or sweep file from scenarios/default.toml, the system python3 plots it, and the PNG comes out
// at the size the script promises (read from its IHDR chunk). Files without what a plot needs
// fail with a clear message and a non-zero exit status. What a figure shows (its labels, legend
// entries and texts, each axes' place and range) the scripts print with --describe, one line
// each, so that a test reads what the plot says.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace plot_test {

namespace fs = std::filesystem;

/// Whether `text` contains `part`, saying what it does contain when not.
::testing::AssertionResult HasText(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << '"' << text << "\" does not contain \"" << part << '"';
}

const std::string kSource = COLDGAS_SOURCE_DIR;
const std::string kColdgas = COLDGAS_BINARY;
const std::string kPython = "/usr/bin/python3";  // the system python, with h5py and matplotlib
const std::string kScenario = kSource + "/scenarios/default.toml";

struct Outcome {
  int status = -1;     // the exit status
  std::string errors;  // what it wrote on stderr
  std::string output;  // what it wrote on stdout
};

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// The lines of `text` that contain `part`.
std::vector<std::string> LinesWith(const std::string& text, const std::string& part) {
  std::vector<std::string> lines;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) {
    if (line.find(part) != std::string::npos) lines.push_back(line);
  }
  return lines;
}

/// The number printed right after `label` in the first line of `text` that has it; NaN if none.
double NumberAfter(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + label.size(), nullptr);
}

/// "axes N [x0 y0 x1 y1]", where a --describe line's axes is drawn.
std::string AxesOf(const std::string& line) { return line.substr(0, line.find(']') + 1); }

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // in figure fractions
};
Box BoxOf(const std::string& line) {
  Box box;
  const std::size_t at = line.find('[');
  if (at != std::string::npos) {
    std::sscanf(line.c_str() + at, "[%lf %lf %lf %lf]", &box.x0, &box.y0, &box.x1, &box.y1);
  }
  return box;
}

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("coldgas_plot_test_{}_{}", getpid(),
                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string File(const std::string& name) const { return (dir_ / name).string(); }

  /// Runs a shell command with its stdout and stderr kept.
  Outcome Shell(const std::string& command) const {
    const std::string errors = File("stderr.txt"), output = File("stdout.txt");
    const int raw =
        std::system(fmt::format("{} >'{}' 2>'{}'", command, output, errors).c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadText(errors), ReadText(output)};
  }

  Outcome Simulate(const std::string& output_level, const std::string& result) const {
    return Shell(
        fmt::format("'{}' simulate '{}' --set simulation.corrections=20 "
                    "--set simulation.output={} -o '{}'",
                    kColdgas, kScenario, output_level, result));
  }

  Outcome Script(const std::string& script, const std::string& arguments) const {
    return Shell(fmt::format("'{}' '{}/tools/{}' {}", kPython, kSource, script, arguments));
  }

  fs::path dir_;
};

struct PngSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

/// Width and height from the PNG signature and IHDR chunk; zero when it is not a PNG.
PngSize ReadPngSize(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  unsigned char header[24] = {};
  file.read(reinterpret_cast<char*>(header), sizeof header);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!file || !std::equal(signature, signature + 8, header) ||
      std::string(reinterpret_cast<char*>(header + 12), 4) != "IHDR") {
    return {};
  }
  const auto big_endian = [&](int at) {
    return std::uint32_t{header[at]} << 24 | std::uint32_t{header[at + 1]} << 16 |
           std::uint32_t{header[at + 2]} << 8 | std::uint32_t{header[at + 3]};
  };
  return {big_endian(16), big_endian(20)};
}

void ExpectPng(const std::string& path, std::uint32_t width, std::uint32_t height) {
  ASSERT_TRUE(fs::exists(path)) << path;
  EXPECT_GT(fs::file_size(path), 10000u) << "a plot, not an empty canvas";
  const PngSize size = ReadPngSize(path);
  EXPECT_EQ(size.width, width) << path;
  EXPECT_EQ(size.height, height) << path;
}

TEST_F(PlotTest, PressureDecayOfAFullResultFileGivesBothPanels) {
  const std::string result = File("full.h5");
  const Outcome simulate = Simulate("full", result);
  ASSERT_EQ(simulate.status, 0) << simulate.errors;
  const Outcome plot =
      Script("plot_pressure_decay.py", fmt::format("'{}' -o '{}'", result, File("full.png")));
  ASSERT_EQ(plot.status, 0) << plot.errors;
  ExpectPng(File("full.png"), 1600, 900);

  const Outcome chosen =
      Script("plot_pressure_decay.py",
             fmt::format("'{}' --correction 3 --log -o '{}'", result, File("c3.png")));
  ASSERT_EQ(chosen.status, 0) << chosen.errors;
  ExpectPng(File("c3.png"), 1600, 900);

  const Outcome beyond =
      Script("plot_pressure_decay.py",
             fmt::format("'{}' --correction 21 -o '{}'", result, File("c21.png")));
  EXPECT_EQ(beyond.status, 2);
  EXPECT_TRUE(HasText(beyond.errors, "--correction 21"));
}

TEST_F(PlotTest, PressureDecayWithoutTimeSeriesSaysHowToGetOne) {
  const std::string result = File("corrections.h5");
  const Outcome simulate = Simulate("corrections", result);
  ASSERT_EQ(simulate.status, 0) << simulate.errors;

  const Outcome plot =
      Script("plot_pressure_decay.py", fmt::format("'{}' -o '{}'", result, File("p.png")));
  EXPECT_NE(plot.status, 0);
  EXPECT_TRUE(HasText(plot.errors, "no /timeseries in"));
  EXPECT_TRUE(HasText(plot.errors, "--set simulation.output=full"));
  EXPECT_FALSE(fs::exists(File("p.png")));

  const Outcome decay_only = Script(
      "plot_pressure_decay.py", fmt::format("'{}' --no-timeseries -o '{}'", result, File("p.png")));
  ASSERT_EQ(decay_only.status, 0) << decay_only.errors;
  ExpectPng(File("p.png"), 1100, 700);
}

// Issue 14, section 5: a decay against days, the failed correction marked as failed, pressure
// and temperature on axes of their own. A design sized for 10 corrections replayed for 20: the
// regulator drops out in correction 11 (the sizing puts p at p_f at the end of correction 10),
// the correction interval is 730 d / 10 = 73 d.
TEST_F(PlotTest, PressureDecayInDaysMarksTheFailedCorrection) {
  const std::string result = File("failing.h5");
  const Outcome simulate =
      Shell(fmt::format("'{}' simulate '{}' --set mission.corrections=10 "
                        "--set simulation.corrections=20 --set simulation.output=full -o '{}'",
                        kColdgas, kScenario, result));
  ASSERT_EQ(simulate.status, 0) << simulate.errors;
  const Outcome failed = Script(
      "plot_pressure_decay.py",
      fmt::format("'{}' --days --correction 11 --describe -o '{}'", result, File("c11.png")));
  ASSERT_EQ(failed.status, 0) << failed.errors;
  ExpectPng(File("c11.png"), 1600, 900);
  const std::string& shown = failed.output;
  EXPECT_TRUE(HasText(shown, "x label: days from the start of life"));
  const std::vector<std::string> ranges = LinesWith(shown, "x range: ");
  ASSERT_FALSE(ranges.empty()) << shown;
  // The last correction starts on day 19 x 73 = 1387; matplotlib pads the axis by 5 % of the span.
  EXPECT_NEAR(NumberAfter(ranges.front(), " to "), 1387.0 * 1.05, 1.0) << ranges.front();
  EXPECT_TRUE(HasText(shown, "correction 11, day 730"));
  EXPECT_TRUE(HasText(shown, "title: correction 11 of 20 in time"));
  EXPECT_TRUE(HasText(shown, "FAILED: the regulator did not hold"));
  const std::vector<std::string> pressure = LinesWith(shown, "y label: tank pressure [bar]");
  const std::vector<std::string> temperature = LinesWith(shown, "y label: tank temperature [K]");
  ASSERT_EQ(pressure.size(), 1u) << shown;
  ASSERT_EQ(temperature.size(), 1u) << shown;
  EXPECT_NE(AxesOf(pressure[0]), AxesOf(temperature[0]));
  EXPECT_LT(BoxOf(temperature[0]).y1, BoxOf(pressure[0]).y0) << "one above the other, apart";

  const Outcome held = Script("plot_pressure_decay.py", fmt::format("'{}' --correction 5 "
                                                                    "--describe -o '{}'",
                                                                    result, File("c5.png")));
  ASSERT_EQ(held.status, 0) << held.errors;
  EXPECT_TRUE(HasText(held.output, "title: correction 5 of 20 in time"));
  EXPECT_EQ(held.output.find("FAILED"), std::string::npos) << held.output;
  EXPECT_TRUE(HasText(held.output, "x label: correction number"));
}

// The replay-minus-closed-form panel: in per cent for the report's physics, in bar (with the
// supported-correction count) when the replay's mass flow is the stagnation one on purpose.
TEST_F(PlotTest, PressureDecayDifferenceInBarWhenThePhysicsDiffers) {
  const std::string report = File("report.h5"), stagnation = File("stagnation.h5");
  ASSERT_EQ(Simulate("corrections", report).status, 0);
  const Outcome simulate = Shell(fmt::format(
      "'{}' simulate '{}' --set simulation.corrections=20 --set simulation.mass_flow=stagnation "
      "-o '{}'", kColdgas, kScenario, stagnation));
  ASSERT_EQ(simulate.status, 0) << simulate.errors;
  const std::string options = "--no-timeseries --describe -o";
  const Outcome percent = Script("plot_pressure_decay.py",
                                 fmt::format("'{}' {} '{}'", report, options, File("r.png")));
  ASSERT_EQ(percent.status, 0) << percent.errors;
  EXPECT_TRUE(HasText(percent.output, "[% of closed form]"));
  EXPECT_TRUE(HasText(percent.output,
                      "corrections supported: 20 of the 20 replayed; the design's $N_c$ = 1000"));

  const Outcome bar = Script("plot_pressure_decay.py",
                             fmt::format("'{}' {} '{}'", stagnation, options, File("s.png")));
  ASSERT_EQ(bar.status, 0) << bar.errors;
  ExpectPng(File("s.png"), 1100, 700);
  EXPECT_TRUE(HasText(bar.output, "replay − closed form\n[bar]"));
  EXPECT_TRUE(HasText(bar.output,
                      "corrections supported: 20 of the 20 replayed (mass_flow = \"stagnation\")"));
  EXPECT_EQ(bar.output.find("[% of closed form]"), std::string::npos) << bar.output;

  const Outcome asked = Script("plot_pressure_decay.py",
                               fmt::format("'{}' --difference percent {} '{}'", stagnation,
                                           options, File("s.png")));
  ASSERT_EQ(asked.status, 0) << asked.errors;
  EXPECT_TRUE(HasText(asked.output, "[% of closed form]"));
}

TEST_F(PlotTest, PressureDecayRejectsMissingAndNonHdf5Files) {
  const Outcome missing = Script("plot_pressure_decay.py", fmt::format("'{}'", File("none.h5")));
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(HasText(missing.errors, "no such file"));

  std::ofstream(File("text.h5")) << "not HDF5\n";
  const Outcome text = Script("plot_pressure_decay.py", fmt::format("'{}'", File("text.h5")));
  EXPECT_EQ(text.status, 2);
  EXPECT_TRUE(HasText(text.errors, "not an HDF5 file"));
}

TEST_F(PlotTest, SweepPlotOfTwoAndOneVariedKeys) {
  const std::string plane = File("plane.h5");
  const Outcome sweep_plane =
      Shell(fmt::format("'{}' sweep '{}' --vary design.thrust_N=0.5:1.5:6 "
                        "--vary design.stagnation_pressure_Pa=2e5:5e5:5 --no-progress -o '{}'",
                        kColdgas, kScenario, plane));
  ASSERT_EQ(sweep_plane.status, 0) << sweep_plane.errors;
  const Outcome plot_plane =
      Script("plot_sweep.py", fmt::format("'{}' -o '{}'", plane, File("plane.png")));
  ASSERT_EQ(plot_plane.status, 0) << plot_plane.errors;
  ExpectPng(File("plane.png"), 1100, 800);

  const std::string line = File("line.h5");
  const Outcome sweep_line =
      Shell(fmt::format("'{}' sweep '{}' --vary design.thrust_N=0.5:1.5:5 --no-progress -o '{}'",
                        kColdgas, kScenario, line));
  ASSERT_EQ(sweep_line.status, 0) << sweep_line.errors;
  const Outcome plot_line =
      Script("plot_sweep.py", fmt::format("'{}' -o '{}'", line, File("line.png")));
  ASSERT_EQ(plot_line.status, 0) << plot_line.errors;
  ExpectPng(File("line.png"), 1100, 800);

  const Outcome result_file = Script("plot_sweep.py", fmt::format("'{}'", File("none.h5")));
  EXPECT_EQ(result_file.status, 2);
}

// Issue 14, section 5: pressures in bar, the throat's two limits each labelled, the cost axis in
// plain words, and every criterion either drawn or listed as failing or passing everywhere. The
// limits are moved so that one criterion fails at every point (D_r/e_p <= 10 asks for p_i above
// 1485 bar) and one passes at every point (a 10 m tank), and the grid spans D_g from 0.76 mm
// (0.4 N at 5 bar) to 2.3 mm (1.5 N at 2 bar), across both throat limits (0.8 and 2.0 mm).
TEST_F(PlotTest, SweepPlotSaysWhatEveryCriterionDoes) {
  const std::string plane = File("plane.h5");
  const Outcome sweep = Shell(fmt::format(
      "'{}' sweep '{}' --vary design.thrust_N=0.4:1.5:6 "
      "--vary design.stagnation_pressure_Pa=2e5:5e5:5 --set limits.max_diameter_to_thickness=10 "
      "--set limits.max_tank_diameter_m=10 --no-progress -o '{}'",
      kColdgas, kScenario, plane));
  ASSERT_EQ(sweep.status, 0) << sweep.errors;
  const Outcome plot =
      Script("plot_sweep.py", fmt::format("'{}' --describe -o '{}'", plane, File("plane.png")));
  ASSERT_EQ(plot.status, 0) << plot.errors;
  ExpectPng(File("plane.png"), 1100, 800);
  const std::string& shown = plot.output;
  EXPECT_TRUE(HasText(shown, "y label: design.stagnation_pressure_Pa [bar]"));
  EXPECT_TRUE(HasText(shown, "y range: 2 to 5"));  // 2e5 to 5e5 Pa, in bar, no offset
  EXPECT_EQ(shown.find("[Pa]"), std::string::npos) << shown;
  EXPECT_TRUE(HasText(shown, "legend: D_g min 0.8 mm limit"));
  EXPECT_TRUE(HasText(shown, "legend: D_g max 2 mm limit"));
  EXPECT_TRUE(HasText(shown, "y label: total cost $C_T$ (eq. 4.49), in cost units"));
  EXPECT_EQ(shown.find("ORTN"), std::string::npos) << shown;
  EXPECT_TRUE(HasText(shown, "legend: max_initial_pressure limit"));
  EXPECT_TRUE(HasText(shown, "legend: min_firing_time limit"));
  EXPECT_TRUE(HasText(shown, "max_diameter_to_thickness: fails everywhere, passes at 0 of 30"));
  EXPECT_TRUE(HasText(shown, "max_tank_diameter: passes everywhere, passes at 30 of 30"));
  EXPECT_TRUE(HasText(shown, "throat_diameter: boundary drawn "
                             "(min: boundary drawn, max: boundary drawn)"));

  // One varied key: the throat's bounds as two margins, the pressure in bar on the x axis.
  const std::string line = File("line.h5");
  const Outcome sweep_line = Shell(fmt::format(
      "'{}' sweep '{}' --vary design.stagnation_pressure_Pa=2e5:5e5:4 --no-progress -o '{}'",
      kColdgas, kScenario, line));
  ASSERT_EQ(sweep_line.status, 0) << sweep_line.errors;
  const Outcome plot_line =
      Script("plot_sweep.py", fmt::format("'{}' --describe -o '{}'", line, File("line.png")));
  ASSERT_EQ(plot_line.status, 0) << plot_line.errors;
  EXPECT_TRUE(HasText(plot_line.output, "x label: design.stagnation_pressure_Pa [bar]"));
  EXPECT_TRUE(HasText(plot_line.output, "legend: D_g min 0.8 mm"));
  EXPECT_TRUE(HasText(plot_line.output, "legend: D_g max 2 mm"));
  EXPECT_TRUE(HasText(plot_line.output, "max_tank_diameter: "));
}

// Issue 26: after `sweep --objective total_mass_kg` the plot marks the feasible point of least mass,
// the one the sweep's own summary names (best_feasible), not the cheapest, and says so. Before the
// fix it marked and labelled the cheapest whatever the objective. Without --objective: "cheapest".
TEST_F(PlotTest, SweepPlotMarksTheBestPointOfTheSweepsObjective) {
  const std::string plane = File("mass.h5");
  const Outcome sweep = Shell(fmt::format(
      "'{}' sweep '{}' --vary design.thrust_N=0.5:1.5:6 --vary design.stagnation_pressure_Pa=2e5:5e5:7 "
      "--objective total_mass_kg --no-progress --json -q -o '{}'",
      kColdgas, kScenario, plane));
  ASSERT_EQ(sweep.status, 0) << sweep.errors;
  const nlohmann::json summary = nlohmann::json::parse(sweep.output);
  ASSERT_FALSE(summary["best_feasible"].is_null());
  ASSERT_NE(summary["best_feasible"]["index"], summary["cheapest_feasible"]["index"]);  // the test tells them apart
  const Outcome plot = Script("plot_sweep.py", fmt::format("'{}' --describe -o '{}'", plane, File("mass.png")));
  ASSERT_EQ(plot.status, 0) << plot.errors;
  EXPECT_TRUE(HasText(plot.output, "legend: feasible, least total_mass_kg")) << plot.output;
  EXPECT_FALSE(HasText(plot.output, "legend: cheapest feasible")) << plot.output;
  EXPECT_TRUE(HasText(plot.output, fmt::format("total_mass_kg = {:.5g}",
                                               summary["best_feasible"]["total_mass_kg"].get<double>())))
      << plot.output;
  const std::string cost = File("cost.h5");
  ASSERT_EQ(Shell(fmt::format("'{}' sweep '{}' --vary design.thrust_N=0.5:1.5:6 --vary "
                              "design.stagnation_pressure_Pa=2e5:5e5:7 --no-progress -q -o '{}'",
                              kColdgas, kScenario, cost)).status, 0);
  const Outcome by_cost = Script("plot_sweep.py", fmt::format("'{}' --describe -o '{}'", cost, File("cost.png")));
  EXPECT_TRUE(HasText(by_cost.output, "legend: cheapest feasible")) << by_cost.output;
}

// Issue 14, section 5: the tank-state diagram (the report's fig. 2.5) on T-s and p-v axes. The
// jets of a perfect gas's tank are an isentropic expansion of the gas left (eq. 2.17): their
// entropy change, from the replay's p and T, is zero to 1e-6 J/(kg K) (the integrator's relative
// tolerance 1e-12 on p and T, times c_p = 1039 J/(kg K), over some hundred steps, is at most
// 1e-7; the re-warming of one correction is 0.29 J/(kg K), so the two are told apart by five
// orders). The re-warming is isochoric: its entropy change equals c_v ln(T_1'/T_4) to 1e-9
// relative (the replay keeps the gas mass and the tank volume at rest; the replay's p and T are
// double precision, printed to 12 digits).
TEST_F(PlotTest, TankStateDiagramOfAFullResultFile) {
  const std::string result = File("full.h5");
  const Outcome simulate = Simulate("full", result);
  ASSERT_EQ(simulate.status, 0) << simulate.errors;
  const Outcome plot = Script("plot_tank_state.py",
                              fmt::format("'{}' --describe -o '{}'", result, File("ts.png")));
  ASSERT_EQ(plot.status, 0) << plot.errors;
  ExpectPng(File("ts.png"), 1400, 700);
  const std::string& shown = plot.output;
  EXPECT_TRUE(HasText(shown, "x label: specific entropy $s - s_i$ [J/(kg K)]"));
  EXPECT_TRUE(HasText(shown, "y label: tank temperature $T$ [K]"));
  EXPECT_TRUE(HasText(shown, "x label: specific volume $v = R T / p$ [m$^3$/kg]"));
  EXPECT_TRUE(HasText(shown, "y label: tank pressure $p$ [bar]"));
  EXPECT_TRUE(HasText(shown, "legend: first correction: jets"));
  EXPECT_TRUE(HasText(shown, "legend: last correction: jets"));
  EXPECT_TRUE(HasText(shown, "legend: coast (frozen: valves closed)"));
  EXPECT_TRUE(HasText(shown, "legend: re-warming (isochoric)"));
  for (const std::string correction : {"first correction 1", "last correction 20"}) {
    const std::vector<std::string> jets = LinesWith(shown, correction + ": jets delta s = ");
    ASSERT_EQ(jets.size(), 1u) << shown;
    EXPECT_NEAR(NumberAfter(jets[0], "jets delta s = "), 0.0, 1e-6) << jets[0];
    EXPECT_EQ(NumberAfter(jets[0], "coast delta s = "), 0.0) << "a frozen coast: " << jets[0];
  }
  const std::vector<std::string> rewarming = LinesWith(shown, "first correction 1: re-warming");
  ASSERT_EQ(rewarming.size(), 1u) << shown;
  const double replayed = NumberAfter(rewarming[0], "re-warming delta s = ");
  const double isochore = NumberAfter(rewarming[0], "c_v ln(T_1'/T_4) = ");
  EXPECT_GT(replayed, 0.1) << "the re-warming raises the entropy: " << rewarming[0];
  EXPECT_NEAR(replayed, isochore, 1e-9 * isochore) << rewarming[0];
}

TEST_F(PlotTest, TankStateDiagramNeedsTheTimeSeries) {
  const std::string result = File("corrections.h5");
  ASSERT_EQ(Simulate("corrections", result).status, 0);
  const Outcome plot =
      Script("plot_tank_state.py", fmt::format("'{}' -o '{}'", result, File("ts.png")));
  EXPECT_EQ(plot.status, 2);
  EXPECT_TRUE(HasText(plot.errors, "no /timeseries in"));
  EXPECT_TRUE(HasText(plot.errors, "--set simulation.output=full"));
  EXPECT_FALSE(fs::exists(File("ts.png")));
  const Outcome missing = Script("plot_tank_state.py", fmt::format("'{}'", File("none.h5")));
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(HasText(missing.errors, "no such file"));
}

// plot_montecarlo.py on plot_common.py: the promised size, the common messages and statuses.
TEST_F(PlotTest, MonteCarloPlotThroughTheCommonHelpers) {
  const std::string file = File("mc.h5");
  const Outcome runs = Shell(fmt::format(
      "'{}' montecarlo '{}/scenarios/montecarlo.toml' --runs 6 --no-progress "
      "--set simulation.corrections=20 -o '{}'", kColdgas, kSource, file));
  ASSERT_EQ(runs.status, 0) << runs.errors;
  const Outcome plot =
      Script("plot_montecarlo.py", fmt::format("'{}' --describe -o '{}'", file, File("mc.png")));
  ASSERT_EQ(plot.status, 0) << plot.errors;
  ExpectPng(File("mc.png"), 1100, 550);
  EXPECT_TRUE(HasText(plot.output, "legend: N_c = 20"));

  ASSERT_EQ(Simulate("corrections", File("result.h5")).status, 0);
  const Outcome result = Script("plot_montecarlo.py", fmt::format("'{}'", File("result.h5")));
  EXPECT_EQ(result.status, 2);
  EXPECT_TRUE(HasText(result.errors, "is not a coldgas Monte Carlo file"));
  const Outcome nowhere =
      Script("plot_montecarlo.py", fmt::format("'{}' -o '{}/none/mc.png'", file, File("")));
  EXPECT_EQ(nowhere.status, 2);
  EXPECT_TRUE(HasText(nowhere.errors, "does not exist"));
}

TEST_F(PlotTest, BlowdownAgainstTheHaqueMeasurement) {
  const std::string scenario = kSource + "/scenarios/validation/haque1992_I1.toml";
  const Outcome wall = Shell(fmt::format("'{}' blowdown '{}' -o '{}'", kColdgas, scenario, File("wall.h5")));
  ASSERT_EQ(wall.status, 0) << wall.errors;
  const Outcome adiabatic = Shell(fmt::format("'{}' blowdown '{}' --set blowdown.heat_transfer=adiabatic -o '{}'",
                                              kColdgas, scenario, File("adiabatic.h5")));
  ASSERT_EQ(adiabatic.status, 0) << adiabatic.errors;
  const Outcome plot = Script("plot_blowdown.py", fmt::format("'{}' '{}' --measured '{}/tests/data/haque1992_I1.json' -o '{}'",
                                                              File("wall.h5"), File("adiabatic.h5"), kSource, File("i1.png")));
  ASSERT_EQ(plot.status, 0) << plot.errors;
  ExpectPng(File("i1.png"), 1100, 1200);

  // A mission result file is not a blowdown file; an experiment file needs its series.
  const Outcome simulate = Simulate("corrections", File("mission.h5"));
  ASSERT_EQ(simulate.status, 0) << simulate.errors;
  const Outcome mission = Script("plot_blowdown.py", fmt::format("'{}'", File("mission.h5")));
  EXPECT_EQ(mission.status, 2);
  EXPECT_TRUE(HasText(mission.errors, "is not a coldgas blowdown file"));
  std::ofstream(File("empty.json")) << "{\"measured\": {}}";
  const Outcome no_series = Script("plot_blowdown.py", fmt::format("'{}' --measured '{}'", File("wall.h5"), File("empty.json")));
  EXPECT_EQ(no_series.status, 2);
  EXPECT_TRUE(HasText(no_series.errors, "has no pressure_bar"));
}

}  // namespace
