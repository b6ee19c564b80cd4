// `coldgas size` of a [[maneuver]] timeline end to end (issue 21): one slew entry of N_c at the
// mission's angle prints the same JSON as the mission without it, bit for bit (the default and
// the ten report cases), the budget table and `budget` are there, and every command that cannot
// fly a timeline yet refuses it (exit 2, "not yet").
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace coldgas {
namespace timeline_cli_test {

namespace fs = std::filesystem;
const std::string kSource = COLDGAS_SOURCE_DIR;
const std::string kBinary = COLDGAS_BINARY;

struct CommandResult {
  int status;
  std::string out;
  std::string err;
};

class TimelineCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = fs::temp_directory_path() / fmt::format("coldgas_timeline_test_{}_{}", ::getpid(), test->name());
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  /// month.toml in the test's folder: the shipped example cut to 30 days (its slews 8 and 28).
  void WriteMonthOfTheExample() const {
    std::string text = Read(kSource + "/scenarios/examples/timeline.toml");
    for (const auto& [from, to] : std::array<std::pair<std::string, std::string>, 3>{
             {{"duration_days = 1095.0", "duration_days = 30.0"}, {"count = 312", "count = 8"}, {"count = 1094", "count = 28"}}}) {
      ASSERT_NE(text.find(from), std::string::npos) << from;
      text.replace(text.find(from), from.size(), to);
    }
    std::ofstream(folder_ / "month.toml") << text;
  }
  /// coldgas with `arguments`, in the test's folder.
  CommandResult Run(const std::string& arguments) const { return Shell(fmt::format("{} {}", kBinary, arguments)); }
  /// `command` (one command, its standard error captured), in the test's folder.
  CommandResult Shell(const std::string& command) const {
    const std::string err = (folder_ / "stderr.txt").string();
    FILE* pipe = popen(fmt::format("cd {} && {} 2>{}", folder_.string(), command, err).c_str(), "r");
    std::string out;
    std::array<char, 4096> buffer{};
    while (pipe != nullptr && fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
    const int status = pipe != nullptr ? pclose(pipe) : -1;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, Read(err)};
  }

  static std::string Read(const fs::path& path) {
    std::ifstream file(path);
    std::ostringstream text;
    text << file.rdbuf();
    return text.str();
  }

  /// `path` with its [mission] corrections and correction_angle_deg lines replaced by one
  /// [[maneuver]] slew of those values, as written (so the same decimal, the same double).
  std::string OneSlewCopy(const std::string& path) const {
    std::istringstream in(Read(path));
    std::string text, count, angle;
    for (std::string line; std::getline(in, line);) {
      const auto value = [&](const std::string& key) {
        std::string v = line.substr(key.size());
        v = v.substr(0, v.find('#'));
        while (!v.empty() && v.back() == ' ') v.pop_back();
        return v;
      };
      if (line.starts_with("corrections = ")) {
        count = value("corrections = ");
      } else if (line.starts_with("correction_angle_deg = ")) {
        angle = value("correction_angle_deg = ");
      } else {
        text += line + "\n";
      }
    }
    EXPECT_FALSE(count.empty() || angle.empty()) << path;
    text += fmt::format("\n[[maneuver]]\nkind = \"slew\"\ncount = {}\nangle_deg = {}\n", count, angle);
    const fs::path copy = folder_ / fs::path(path).filename();
    std::ofstream(copy) << text;
    return copy.string();
  }

  fs::path folder_;
};

TEST_F(TimelineCli, OneSlewSizesAsTheReportsMissionBitForBit) {
  std::vector<std::string> paths = {kSource + "/scenarios/default.toml"};
  for (int c = 1; c <= 10; ++c) paths.push_back(fmt::format("{}/scenarios/inpe3638/case{:02d}.toml", kSource, c));
  for (const std::string& path : paths) {
    const CommandResult report = Run(fmt::format("size --json {}", path));
    const CommandResult timeline = Run(fmt::format("size --json {}", OneSlewCopy(path)));
    ASSERT_EQ(report.status, 0) << path << report.err;
    ASSERT_EQ(timeline.status, 0) << path << timeline.err;
    nlohmann::json a = nlohmann::json::parse(report.out), b = nlohmann::json::parse(timeline.out);
    ASSERT_TRUE(b.contains("budget")) << path;
    ASSERT_EQ(b.at("budget").size(), 1u);
    const nlohmann::json& line = b.at("budget")[0];
    EXPECT_EQ(line.at("kind"), "slew");
    EXPECT_EQ(line.at("entry"), 0);
    EXPECT_EQ(line.at("count").get<double>() * a.at("gas_per_correction_kg").get<double>(), line.at("gas_kg").get<double>());
    b.erase("budget");
    b.erase("budget_gas_kg");
    a.erase("scenario");
    b.erase("scenario");
    EXPECT_EQ(a, b) << path << "\n" << a.dump() << "\n" << b.dump();  // every number, bitwise (JSON doubles round-trip)
  }
}

TEST_F(TimelineCli, TheExamplePrintsItsBudget) {
  const std::string example = kSource + "/scenarios/examples/timeline.toml";
  const CommandResult text = Run("size " + example);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("PROPELLANT BUDGET OF THE TIMELINE"), std::string::npos) << text.out;
  for (const char* kind : {"detumble", "slew", "hold", "residual", "margin", "total"}) {
    EXPECT_NE(text.out.find(kind), std::string::npos) << kind;
  }
  const CommandResult json = Run("size --json " + example);
  ASSERT_EQ(json.status, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.at("budget").size(), 4u);
  double sum = 0.0;
  for (const auto& line : j.at("budget")) {
    for (const char* key : {"kind", "entry", "count", "gas_kg", "share_of_load"}) EXPECT_TRUE(line.contains(key)) << key;
    sum += line.at("gas_kg").get<double>();
  }
  EXPECT_EQ(j.at("budget")[3].at("kind"), "hold");
  EXPECT_TRUE(j.at("budget")[3].contains("two_sided_gas_kg"));
  // m_i = (1 + margin) sum / (1 - x_m), margin 0.1 in the example (1e-12: the text round-trips doubles).
  const double m_i = j.at("initial_gas_mass_kg").get<double>(), x_m = j.at("residual_fraction").get<double>();
  EXPECT_NEAR(sum, m_i * (1.0 - x_m) / 1.1, 1e-12 * sum);
}

// `coldgas simulate` flies a timeline of slews (scenarios/examples/timeline_slews.toml): its
// --json `budget` has one line per entry with the replay's gas against the closed form (the
// sizing's gas per entry, as `size --json` gives it), the result file one /corrections/ row per
// slew and no /hold/ or /detumble/.
TEST_F(TimelineCli, SimulateFliesATimelineOfSlews) {
  const std::string example = kSource + "/scenarios/examples/timeline_slews.toml";
  const CommandResult size = Run("size --json " + example);
  ASSERT_EQ(size.status, 0) << size.err;
  const nlohmann::json sized = nlohmann::json::parse(size.out);
  const CommandResult run = Run("simulate -q --json " + example + " -o slews.h5");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_TRUE(j.contains("budget"));
  ASSERT_EQ(j.at("budget").size(), 2u);
  int slews = 0;
  for (std::size_t e = 0; e < 2; ++e) {
    const nlohmann::json& line = j.at("budget")[e];
    for (const char* key : {"kind", "entry", "count", "closed_form_gas_kg", "replay_gas_kg", "pulses",
                            "worst_pointing_error_deg", "time_outside_deadband_s"}) {
      EXPECT_TRUE(line.contains(key)) << key;
    }
    EXPECT_EQ(line.at("kind"), "slew");
    EXPECT_EQ(line.at("entry"), static_cast<int>(e));
    EXPECT_EQ(line.at("count"), sized.at("budget")[e].at("count"));
    EXPECT_EQ(line.at("pulses").get<int>(), 2 * line.at("count").get<int>());
    EXPECT_EQ(line.at("closed_form_gas_kg").get<double>(), sized.at("budget")[e].at("gas_kg").get<double>());
    // simulation.mass_flow = "design": the jets flow the sized mdot, so the replay's gas is N m_s
    // (eq. 4.50) to the rounding of the rows' tank masses (tests/sim/timeline_replay_test.cpp).
    EXPECT_NEAR(line.at("replay_gas_kg").get<double>() / line.at("closed_form_gas_kg").get<double>(), 1.0, 1e-12);
    EXPECT_LT(line.at("worst_pointing_error_deg").get<double>(), 1e-9);
    slews += line.at("count").get<int>();
  }
  EXPECT_EQ(j.at("corrections_simulated").get<int>(), slews);
  EXPECT_EQ(j.at("corrections_supported").get<int>(), slews);
  EXPECT_TRUE(fs::exists(folder_ / "slews.h5"));
  // The text report prints the same table.
  const CommandResult text = Run("simulate -q " + example);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("TIMELINE: each [[maneuver]] entry's replay against its closed form"), std::string::npos);
}

// A hold whose pulse crosses the deadband is bad input found after the sizing: exit 2 naming the
// entry, its line and the field, and no sizing printed.
TEST_F(TimelineCli, AHoldThePulseCrossesIsBadInput) {
  std::string text = Read(kSource + "/scenarios/examples/timeline.toml");
  const std::string from = "pulse_s = 0.01";
  text.replace(text.find(from), from.size(), "pulse_s = 20.0");
  std::ofstream(folder_ / "bad.toml") << text;
  const CommandResult result = Run("size bad.toml");
  EXPECT_EQ(result.status, 2) << result.err;
  EXPECT_EQ(result.out, "");
  EXPECT_NE(result.err.find("bad.toml:"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("[[maneuver]] entry 3 (hold): key 'maneuver.deadband_deg' = 1 deg"), std::string::npos)
      << result.err;
}

// The shipped example's kinds flown (a 30-day cut of it: the detumble, both slew entries, the
// hold between them): each entry's replay supports its closed form. The slews' gas equals eq.
// 4.50's to rounding (mass_flow "design": the sized flow exactly; 1e-9 covers the sum of 36 rows'
// start - end differences); the detumble's to 1 % (its jets end on the threshold's event: the
// 1 % is the jet's c against the design's F_e / mdot, tests/sim/mission_detumble_test.cpp); the
// hold's within 6 % of its closed form (the one-sided term plus the two-sided excess,
// models/budget.hpp HoldExcessGas: within 3.8 % of the one-axis replay over the regimes of
// tests/sim/hold_budget_test.cpp; measured -2.6 % here, three axes with the slews' pauses), and at
// least half the one-sided term (a floor that fails only if the hold stops firing).
TEST_F(TimelineCli, SimulateFliesEveryKindOfTheExample) {
  ASSERT_NO_FATAL_FAILURE(WriteMonthOfTheExample());
  const CommandResult sized = Run("size month.toml --json");
  ASSERT_EQ(sized.status, 0) << sized.err;
  const nlohmann::json budget = nlohmann::json::parse(sized.out).at("budget");
  const CommandResult result = Run("simulate month.toml --json -o month.h5");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_TRUE(fs::exists(folder_ / "month.h5"));
  const nlohmann::json flown = nlohmann::json::parse(result.out).at("budget");
  ASSERT_EQ(flown.size(), 4u);
  for (std::size_t e = 0; e < flown.size(); ++e) {
    const nlohmann::json& line = flown[e];
    EXPECT_EQ(line.at("entry").get<int>(), static_cast<int>(e));
    const double closed_kg = line.at("closed_form_gas_kg").get<double>();
    const double replay_kg = line.at("replay_gas_kg").get<double>();
    EXPECT_EQ(closed_kg, budget[e].at("gas_kg").get<double>()) << e;
    const std::string kind = line.at("kind").get<std::string>();
    if (kind == "slew") {
      EXPECT_NEAR(replay_kg, closed_kg, 1e-9 * closed_kg) << e;
    } else if (kind == "detumble") {
      EXPECT_NEAR(replay_kg, closed_kg, 1e-2 * closed_kg) << e;
      EXPECT_GT(line.at("pulses").get<long>(), 0) << e;
    } else {
      ASSERT_EQ(kind, "hold");
      EXPECT_NEAR(replay_kg / closed_kg, 1.0, 0.06) << e;
      EXPECT_GE(replay_kg, 0.5 * budget[e].at("one_sided_gas_kg").get<double>()) << e;
      EXPECT_GT(line.at("pulses").get<long>(), 1000) << e;
      EXPECT_LE(line.at("worst_pointing_error_deg").get<double>(), 1.0 + 0.05) << e;  // deadband + one pulse's travel
      // After each piece's acquisition: at most the worst, and inside the same bound.
      const double acquired_deg = line.at("worst_pointing_error_after_acquisition_deg").get<double>();
      EXPECT_LE(acquired_deg, line.at("worst_pointing_error_deg").get<double>()) << e;
      EXPECT_GT(acquired_deg, 0.9) << e;  // it reaches the edge
    }
    if (kind != "hold") {
      EXPECT_FALSE(line.contains("worst_pointing_error_after_acquisition_deg")) << e;
    }
  }
  // The timeline's end: the tank has lost what the entries' jets took (no leak: the replay's
  // ledger is the tank's mass, to the rounding of ~20 000 differences of 0.13 kg, 1e-13 of m_0),
  // the closed form is m_0 less every line (all flown), and the replay keeps more than x_m m_i.
  const nlohmann::json simulated = nlohmann::json::parse(result.out);
  const nlohmann::json& end = simulated.at("timeline_end");
  const double loaded_kg = simulated.at("initial").at("gas_mass_kg").get<double>();
  double closed_kg = 0.0, replay_kg = 0.0;
  for (const nlohmann::json& line : flown) {
    closed_kg += line.at("closed_form_gas_kg").get<double>();
    replay_kg += line.at("replay_gas_kg").get<double>();
  }
  EXPECT_EQ(end.at("time_s").get<double>(), 30 * 86400.0);
  EXPECT_NEAR(end.at("closed_form_gas_mass_kg").get<double>(), loaded_kg - closed_kg, 1e-13 * loaded_kg);
  EXPECT_NEAR(end.at("gas_mass_kg").get<double>(), loaded_kg - replay_kg, 1e-13 * loaded_kg);
  EXPECT_GT(end.at("gas_mass_kg").get<double>(), end.at("residual_at_final_pressure_kg").get<double>());
}

// A load too small for the timeline: the ledger ends it in the activity that runs out (here the
// hold, the last kind to spend: the 30-day cut at 0.8 of its sized load runs out on day 26.4), names
// the entry and the day, and counts the slews flown before as supported; exit 0 (a design that
// fails is a result).
TEST_F(TimelineCli, ALoadTooSmallEndsTheTimelineInTheKindThatRunsOut) {
  ASSERT_NO_FATAL_FAILURE(WriteMonthOfTheExample());
  const CommandResult result = Run("simulate month.toml --set as_built.initial_gas_mass_scale=0.8");
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("[[maneuver]] entry 3 (hold) not finished at day"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("its jets no longer regulated"), std::string::npos) << result.out;
  EXPECT_EQ(result.out.find("schedule completed"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find(", where it stopped): the tank's gas"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("The design does not fly the timeline: [[maneuver]] entry 3 (hold)"), std::string::npos)
      << result.out;
  EXPECT_EQ(result.out.find("END OF LIFE"), std::string::npos) << result.out;
}

// What tools/plot_timeline.py draws, from the file (the 30-day cut, day 10 traced): every slew row
// carries its entry and its entry's m_s (eq. 4.50, the size JSON's gas_per_slew_kg, exactly); the
// detumble row its budget line (exactly); the hold rows' closed forms sum to the hold's line less
// its pauses (the slews' 36 corrections of at most 2 t_1 + t_d = 17.3 s each pause it: at most
// 623 s of the 29 days' window, 2.5e-4 of it; the test allows 1e-3); and the traced day's pulses
// are what the phase-plane law commands (models/hold_coast.hpp): at each command, each commanded
// axis is in the law's firing region of its sign (theta beyond the deadband and moving out, or
// the rate beyond the limit; 1e-6 of the line's value for the root's last bits), and every row
// is inside day 10. The file is read with h5py (python3's HDF5 reader, not coldgas's). The plot's
// own totals (--describe) are the file's sums, and it exits 2 on a result without a timeline.
TEST_F(TimelineCli, RecordsWhatThePlotOfTheTimelineDraws) {
  ASSERT_NO_FATAL_FAILURE(WriteMonthOfTheExample());
  const CommandResult sized = Run("size month.toml --json");
  ASSERT_EQ(sized.status, 0) << sized.err;
  const nlohmann::json budget = nlohmann::json::parse(sized.out).at("budget");
  const CommandResult result = Run("simulate month.toml --json -o month.h5 --set simulation.hold_trace_day=10");
  ASSERT_EQ(result.status, 0) << result.err;
  const std::string reader = R"(import h5py, json, numpy as np
f = h5py.File('month.h5', 'r')
c, h, d, t = f['corrections'], f['hold'], f['detumble'], f['hold_trace']
out = {'entry': c['entry'][:].tolist(), 'slew_closed': c['closed_form_gas_kg'][:].tolist(),
       'hold_closed': float(h['closed_form_gas_kg'][:].sum()), 'detumble_closed': float(d['closed_form_gas_kg'][0]),
       'trace_time': t['time_s'][:].tolist(), 'event': t['event'][:].tolist(),
       'deadband': float(t['deadband_deg'][0]), 'rate_limit': float(t['rate_limit_deg_per_s'][0])}
for a in 'xyz':
    out['command_' + a] = t['command_' + a][:].tolist()
    out['angle_' + a] = t['angle_' + a + '_deg'][:].tolist()
    out['rate_' + a] = t['rate_' + a + '_deg_per_s'][:].tolist()
print(json.dumps(out))
)";
  std::ofstream(folder_ / "read.py") << reader;
  const CommandResult read = Shell("/usr/bin/python3 read.py");
  ASSERT_EQ(read.status, 0) << read.err;
  const nlohmann::json file = nlohmann::json::parse(read.out);
  const std::vector<int> entries = file.at("entry");
  const std::vector<double> slew_closed = file.at("slew_closed");
  ASSERT_EQ(entries.size(), 36u);
  for (std::size_t row = 0; row < entries.size(); ++row) {
    ASSERT_TRUE(entries[row] == 1 || entries[row] == 2) << row;
    EXPECT_EQ(slew_closed[row], budget[static_cast<std::size_t>(entries[row])].at("gas_per_slew_kg").get<double>()) << row;
  }
  EXPECT_EQ(std::count(entries.begin(), entries.end(), 1), 8);
  EXPECT_EQ(file.at("detumble_closed").get<double>(), budget[0].at("gas_kg").get<double>());
  const double hold_line_kg = budget[3].at("gas_kg").get<double>();
  EXPECT_LE(file.at("hold_closed").get<double>(), hold_line_kg * (1.0 + 1e-12));
  EXPECT_NEAR(file.at("hold_closed").get<double>(), hold_line_kg, 1e-3 * hold_line_kg);

  const std::vector<double> time = file.at("trace_time");
  const std::vector<int> event = file.at("event");
  const double deadband = file.at("deadband"), rate_limit = file.at("rate_limit");
  ASSERT_GT(time.size(), 100u);
  int commands = 0;
  for (std::size_t row = 0; row < time.size(); ++row) {
    EXPECT_GE(time[row], 10 * 86400.0) << row;
    EXPECT_LE(time[row], 11 * 86400.0) << row;
    if (event[row] != 1) continue;
    int commanded_axes = 0;
    for (const char* a : {"x", "y", "z"}) {
      const int command = file.at(std::string("command_") + a)[row];
      if (command == 0) continue;
      ++commanded_axes;
      const double theta = file.at(std::string("angle_") + a)[row], omega = file.at(std::string("rate_") + a)[row];
      // command -1: (theta >= theta_d and omega > 0) or omega > omega_l; +1 the mirror image.
      const double s = -command;  // the side the error is on
      const bool edge = s * theta >= deadband * (1.0 - 1e-6) && s * omega > -1e-6 * rate_limit;
      const bool rate = s * omega >= rate_limit * (1.0 - 1e-6);
      EXPECT_TRUE(edge || rate) << "row " << row << " axis " << a << ": theta " << theta << " omega " << omega
                                << " command " << command;
    }
    EXPECT_GE(commanded_axes, 1) << row;
    ++commands;
    ASSERT_LT(row + 1, time.size());
    EXPECT_EQ(event[row + 1], 2) << row;  // its valve shut next
  }
  EXPECT_GT(commands, 10);

  const CommandResult plot = Shell(fmt::format("/usr/bin/python3 {}/tools/plot_timeline.py month.h5 -o month.png --describe",
                                                 kSource));
  ASSERT_EQ(plot.status, 0) << plot.err;
  const nlohmann::json flown = nlohmann::json::parse(result.out).at("budget");
  for (const char* kind : {"slew", "hold", "detumble"}) {
    double replay_kg = 0.0;
    for (const nlohmann::json& line : flown) {
      if (line.at("kind") == kind) replay_kg += line.at("replay_gas_kg").get<double>();
    }
    const std::string prefix = fmt::format("{}: replay ", kind);
    const std::size_t at = plot.out.find(prefix);
    ASSERT_NE(at, std::string::npos) << plot.out;
    EXPECT_NEAR(std::stod(plot.out.substr(at + prefix.size())), replay_kg, 1e-5 * replay_kg) << kind;  // printed to 6 digits
  }
  EXPECT_NE(plot.out.find("day 10 of the hold"), std::string::npos) << plot.out;
  EXPECT_NE(plot.out.find("x label: theta_z [deg]"), std::string::npos) << plot.out;
  EXPECT_TRUE(fs::exists(folder_ / "month.png"));
  ASSERT_EQ(Run(fmt::format("simulate {}/scenarios/default.toml -q -o default.h5", kSource)).status, 0);
  EXPECT_EQ(Shell(fmt::format("/usr/bin/python3 {}/tools/plot_timeline.py default.h5", kSource)).status, 2);
}

// simulation.hold_trace_day: a day of the mission that a hold covers, else exit 2 naming the key.
TEST_F(TimelineCli, AHoldTraceDayOutsideTheHoldsIsRefused) {
  ASSERT_NO_FATAL_FAILURE(WriteMonthOfTheExample());
  for (const auto& [arguments, expected] : std::array<std::pair<std::string, std::string>, 3>{{
           {"simulate month.toml --set simulation.hold_trace_day=30", "below mission.duration_days = 30"},
           {"simulate month.toml --set simulation.hold_trace_day=0", "a day that a [[maneuver]] hold's window"},
           {fmt::format("simulate {}/scenarios/default.toml --set simulation.hold_trace_day=1", kSource),
            "there is none"},
       }}) {
    const CommandResult refused = Run(arguments);
    EXPECT_EQ(refused.status, 2) << arguments;
    EXPECT_NE(refused.err.find("key 'simulation.hold_trace_day' = "), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find(expected), std::string::npos) << refused.err;
  }
}

// thrusters.layout = "explicit" end to end: the 12-nozzle cube (count = 12; two couples each way
// about each body axis at R_a = 0.5 m, tests/models/thruster_selection_test.cpp) flies a
// detumble and a 2-day hold in three axes, a slew after them. `size` and `simulate` agree: the
// replay's closed form is size's budget line (the same numbers: the budget takes each axis's
// set, models/budget.hpp PulseAbout), the detumble's replay within 1 % of it (the issue's), the
// hold's within 2 % of its budget and of its one-sided term (a constant 2e-5 N m per axis,
// one-sided on every axis, above the ratchet's band: the budget is the one-sided term; the issue's
// hold tolerance). A layout without a torque about -x: exit 2.
TEST_F(TimelineCli, ExplicitNozzlesFlyTheHoldAndTheDetumbleWithinTheirBudget) {
  std::string nozzles;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (const double sign : {1.0, -1.0}) {
      for (const double side : {1.0, -1.0}) {
        std::array<double, 3> r{}, d{};
        r[static_cast<std::size_t>(j)] = side * 0.5;
        r[static_cast<std::size_t>(k)] = side * 0.3;
        d[static_cast<std::size_t>(k)] = side * sign;
        const bool first = (i == 2 && sign > 0.0) || i == 0;
        nozzles += fmt::format("\n[[thrusters.nozzle]]\nposition_m = [{}, {}, {}]\ndirection = [{}, {}, {}]\njet = \"{}\"\n",
                               r[0], r[1], r[2], d[0], d[1], d[2], first ? "first" : "second");
      }
    }
  }
  std::string text = Read(kSource + "/scenarios/default.toml");
  for (const auto& [from, to] : std::array<std::pair<std::string, std::string>, 5>{
           {{"count = 4 ", "count = 12"},
            {"[thrusters]\n", "[thrusters]\nlayout = \"explicit\"\n"},
            {"\ncorrections = 1000", "\n"},
            {"\ncorrection_angle_deg = 1.0", "\n"},
            {"\n[simulation]", "\n[simulation]\nattitude = \"three_axis\"\n#"}}}) {
    ASSERT_NE(text.find(from), std::string::npos) << from;
    text.replace(text.find(from), from.size(), to);
  }
  const std::string timeline =
      "\n[[maneuver]]\nkind = \"detumble\"\ninitial_rate_deg_per_s = [1.0, -0.8, 0.5]\nrate_threshold_deg_per_s = 0.05\n"
      "\n[[maneuver]]\nkind = \"hold\"\nstart_day = 0.01\nend_day = 2.0\ndeadband_deg = 0.5\nrate_limit_deg_per_s = 0.05\n"
      "pulse_s = 0.002\ndisturbance_torque_Nm = [2.0e-5, -2.0e-5, 2.0e-5]\n"
      "\n[[maneuver]]\nkind = \"slew\"\nangle_deg = 1.0\ncount = 1\nstart_day = 2.5\n";
  std::ofstream(folder_ / "cube.toml") << text << timeline << nozzles;
  const CommandResult sized = Run("size cube.toml --json");
  ASSERT_EQ(sized.status, 0) << sized.err;
  const nlohmann::json budget = nlohmann::json::parse(sized.out).at("budget");
  const CommandResult result = Run("simulate cube.toml --json -o cube.h5");
  ASSERT_EQ(result.status, 0) << result.err;
  const nlohmann::json flown = nlohmann::json::parse(result.out).at("budget");
  ASSERT_EQ(flown.size(), 3u);
  for (std::size_t e = 0; e < 2; ++e) {
    const nlohmann::json& line = flown[e];
    const double closed_kg = line.at("closed_form_gas_kg").get<double>();
    const double replay_kg = line.at("replay_gas_kg").get<double>();
    EXPECT_EQ(closed_kg, budget[e].at("gas_kg").get<double>()) << e;
    std::printf("explicit cube, entry %zu (%s): replay %.9g kg, closed form %.9g kg, %ld pulses\n", e,
                line.at("kind").get<std::string>().c_str(), replay_kg, closed_kg, line.at("pulses").get<long>());
    if (e == 0) {
      EXPECT_NEAR(replay_kg, closed_kg, 1e-2 * closed_kg);
      continue;
    }
    const double one_sided_kg = budget[e].at("one_sided_gas_kg").get<double>();
    std::printf("  one-sided term %.9g kg (ratio %.6f)\n", one_sided_kg, replay_kg / one_sided_kg);
    EXPECT_NEAR(replay_kg, closed_kg, 0.02 * closed_kg);  // the budget is a check now (models/budget.hpp), not a bound
    EXPECT_NEAR(replay_kg, one_sided_kg, 0.02 * one_sided_kg);
  }
  // The -x couple turned to +x: no nozzle torques about -x.
  std::string bad = text + timeline + nozzles;
  for (int n = 0; n < 2; ++n) {  // nozzles 3 and 4 of the cube (the -x couple): their directions reversed
    const std::string from = n == 0 ? "direction = [0, 0, -1]\njet = \"first\"" : "direction = [0, 0, 1]\njet = \"first\"";
    std::size_t at = bad.find("[[thrusters.nozzle]]");
    for (int skip = 0; skip < 2 + n; ++skip) at = bad.find("[[thrusters.nozzle]]", at + 1);
    at = bad.find(from, at);
    ASSERT_NE(at, std::string::npos) << n;
    bad.replace(at, from.size(), n == 0 ? "direction = [0, 0, 1]\njet = \"first\"" : "direction = [0, 0, -1]\njet = \"first\"");
  }
  std::ofstream(folder_ / "bad.toml") << bad;
  for (const std::string command : {"size", "simulate"}) {
    const CommandResult refused = Run(command + " bad.toml");
    EXPECT_EQ(refused.status, 2) << command << ": " << refused.err;
    EXPECT_EQ(refused.out, "") << command;
    EXPECT_NE(refused.err.find("bad.toml:"), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find("[[maneuver]] entry 0 (detumble) with key 'thrusters.nozzle' (line"), std::string::npos)
        << refused.err;
    EXPECT_NE(refused.err.find("none negative, so the thruster selection fires nothing for a torque about -x"),
              std::string::npos)
        << refused.err;
  }
}

// `coldgas assess` of a timeline (tests/data/timeline_one_axis.toml: a detumble at t = 0, four
// slews, a hold; four days in one axis): every row of the table is there, each the whole timeline
// flown once under its departure, against what each row must give:
//  - "report": each kind's gas is simulate's replay of the same scenario, bit for bit;
//  - "isenthalpic regulator": the report's row bit for bit (a perfect gas throttles isothermally);
//  - "reference gas", "wall heat exchange": each kind's gas the report's to 1e-9 (simulation.mass_flow
//    = "design": each jet flows the design's m_dot whatever the tank's thermodynamics, and the
//    attitude, so the pulses, follows the design's thrust; 1e-9 covers the sums' rounding);
//  - every row flown: the gas at the timeline's end is the load less each kind's gas (the jets are
//    the only way out; 1e-12 of m_i, the rounding of ~10^4 pulses' sums), and the timeline completes
//    (the sized load with its 10 % margin; the stagnation flow spends less here);
//  - "valve ramps" (3 ms / 5 ms; not applicable to any timeline until issue 22's detumble ramps, its
//    numbers null): completed as every row; each slew's gas the report row's times t_e / t_1 (each
//    jet commanded t_1 flows t_e = t_1 + (t_c - t_o)/2, models/valve.hpp; 1e-9 as the rows above
//    with the design's m_dot), the detumble's the report row's within 1e-6 (the same momentum
//    removed at the same c, sim/profiles/detumble.hpp: the integrator's error), the hold's a limit
//    cycle of other pulses (t_e(pulse_s)); the text says the ramp times and what they do.
// The wall's rows once failed here (exit 4): the detumble at t = 0 ran with the wall's film unset.
TEST_F(TimelineCli, AssessFliesTheTimelineInEveryRow) {
  const std::string path = kSource + "/tests/data/timeline_one_axis.toml";
  const CommandResult json_run = Run("assess " + path + " --json");
  ASSERT_EQ(json_run.status, 0) << json_run.err;
  const nlohmann::json assess = nlohmann::json::parse(json_run.out);
  const CommandResult sim_run = Run("simulate " + path + " --json");
  ASSERT_EQ(sim_run.status, 0) << sim_run.err;
  const nlohmann::json simulated = nlohmann::json::parse(sim_run.out);
  std::map<std::string, double> replay;
  for (const auto& line : simulated["budget"]) replay[line["kind"]] += line["replay_gas_kg"].get<double>();
  EXPECT_EQ(assess["timeline"], true);
  const double loaded = assess["sized_initial_gas_mass_kg"].get<double>();
  std::map<std::string, nlohmann::json> rows;
  for (const auto& row : assess["rows"]) rows[row["physics"]] = row;
  ASSERT_EQ(rows.size(), 8u);
  const char* kinds[] = {"slew_gas_kg", "hold_gas_kg", "detumble_gas_kg"};
  for (const auto& [physics, row] : rows) {
    EXPECT_EQ(row["applies"], true) << physics;
    EXPECT_EQ(row["timeline_completed"], true) << physics;
    EXPECT_EQ(row["failed_entry"], -1) << physics;
    EXPECT_EQ(row["corrections_supported"], 4) << physics;
    EXPECT_TRUE(row["required_initial_gas_mass_kg"].is_null()) << physics;
    double spent = 0.0;
    for (const char* kind : kinds) spent += row[kind].get<double>();
    EXPECT_NEAR(row["end_gas_kg"].get<double>(), loaded - spent, 1e-12 * loaded) << physics;
    EXPECT_GT(row["end_gas_kg"].get<double>(), assess["residual_gas_mass_kg"].get<double>()) << physics;
  }
  const nlohmann::json& report = rows["report"];
  EXPECT_EQ(report["slew_gas_kg"].get<double>(), replay["slew"]);
  EXPECT_EQ(report["hold_gas_kg"].get<double>(), replay["hold"]);
  EXPECT_EQ(report["detumble_gas_kg"].get<double>(), replay["detumble"]);
  EXPECT_EQ(report["gas_left_kg"].get<double>(), simulated["end_of_life"]["simulated"]["gas_mass_kg"].get<double>());
  nlohmann::json isenthalpic = rows["isenthalpic regulator"], same = report;
  for (auto* row : {&isenthalpic, &same}) row->erase("physics"), row->erase("keys");
  EXPECT_EQ(isenthalpic, same);
  for (const char* physics : {"reference gas", "wall heat exchange"}) {
    for (const char* kind : kinds) {
      EXPECT_NEAR(rows[physics][kind].get<double>(), report[kind].get<double>(), 1e-9 * report[kind].get<double>())
          << physics << " " << kind;
    }
  }
  const nlohmann::json& ramps = rows["valve ramps"];
  EXPECT_TRUE(ramps["not_applicable"].is_null());
  const CommandResult sized = Run("size " + path + " --json");
  ASSERT_EQ(sized.status, 0) << sized.err;
  const double t_1 = nlohmann::json::parse(sized.out)["firing_time_s"].get<double>();
  const double t_e = t_1 + (0.005 - 0.003) / 2.0;  // t_cmd - t_o/2 + t_c/2 (t_1 >= t_o)
  EXPECT_NEAR(ramps["slew_gas_kg"].get<double>(), report["slew_gas_kg"].get<double>() * t_e / t_1,
              1e-9 * report["slew_gas_kg"].get<double>());
  EXPECT_NEAR(ramps["detumble_gas_kg"].get<double>(), report["detumble_gas_kg"].get<double>(),
              1e-6 * report["detumble_gas_kg"].get<double>());
  EXPECT_GT(ramps["hold_gas_kg"].get<double>(), 0.0);
  std::printf("assess, valve ramps on a timeline: slews %.9g kg (report %.9g, t_e/t_1 %.9f), detumble %.12g kg "
              "(report %.12g), hold %.9g kg (report %.9g)\n",
              ramps["slew_gas_kg"].get<double>(), report["slew_gas_kg"].get<double>(), t_e / t_1,
              ramps["detumble_gas_kg"].get<double>(), report["detumble_gas_kg"].get<double>(),
              ramps["hold_gas_kg"].get<double>(), report["hold_gas_kg"].get<double>());
  // The text: every row flown, the valve ramps' too, and what the ramps are and do.
  const CommandResult text = Run("assess " + path);
  ASSERT_EQ(text.status, 0) << text.err;
  for (const auto& [physics, row] : rows) EXPECT_NE(text.out.find("  " + physics + " "), std::string::npos) << physics;
  EXPECT_EQ(text.out.find("not applicable"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(fmt::format("  {:<32} {:>9} {:>22}", "valve ramps", "4/4", "completed")), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("Valve ramps: the valves open in 3 ms and close in 5 ms"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("4/4              completed"), std::string::npos) << text.out;
}

// The valve ramps' row of `coldgas assess` where a timeline cannot fly them in open loop (issue
// 22): tests/data/timeline_one_axis.toml over half a day, whose cost-optimal slews coast t_d ~1 ms,
// shorter than the 5 ms closing ramp (the jets would overlap; the loader refuses the timeline given
// with those ramps): the row is not applicable and says why, naming the entry, t_d and a_c t_c,
// its numbers null (AssessFliesTheTimelineInEveryRow: flown where they fit).
TEST_F(TimelineCli, AssessSaysWhyATimelineCannotFlyTheValveRamps) {
  const std::string path = kSource + "/tests/data/timeline_one_axis.toml --set mission.duration_days=0.5";
  const auto rows_of = [&](const std::string& extra) {
    const CommandResult run = Run("assess " + path + extra + " --json");
    EXPECT_EQ(run.status, 0) << run.err;
    const nlohmann::json assess = nlohmann::json::parse(run.out);
    std::map<std::string, nlohmann::json> rows;
    for (const auto& row : assess["rows"]) rows[row["physics"]] = row;
    return rows;
  };
  std::map<std::string, nlohmann::json> rows = rows_of("");
  const nlohmann::json& refused = rows["valve ramps"];
  EXPECT_EQ(refused["applies"], false);
  EXPECT_NE(refused["not_applicable"].get<std::string>().find(
                "entry 1's slews coast t_d = 0.0009683 s, shorter than the closing ramp a_c t_c = 0.005 s: in open "
                "loop its jets would overlap"),
            std::string::npos)
      << refused["not_applicable"];
  EXPECT_TRUE(refused["end_gas_kg"].is_null());
  EXPECT_EQ(rows["report"]["applies"], true);
  const CommandResult text = Run("assess " + path);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("  valve ramps                      not applicable: entry 1's slews coast t_d"),
            std::string::npos)
      << text.out;
}

// The replay of a sized timeline supports it, and 5 % less load fails in the kind that runs out
// (issue 21). The 30-day cut of the example sized with a 2 % margin: the slews' closed form is
// the replay's to 1e-9 and the detumble's to 1 %, the hold's within 3.8 % over the regimes of
// tests/sim/hold_budget_test.cpp (6 % taken here: three axes, the slews' pauses), and the hold is
// a third of the budget here, so 2 % covers the closed forms' error (0.33 x 6 % + the detumble's
// 2 % share x 1 %); and 0.95 x 1.02 < 1 - that error (0.98), so the load 5 % less cannot carry
// it even if the replay spends 2 % less than the budget (measured: the replay 0.9916 of the
// budget, the hold -2.6 %). Flown: every
// slew supported, the gas left at the end above the sized residual x_m m_i; at 0.95 of the load
// the ledger ends the timeline in the hold (the kind still spending when the tank reaches its
// residual: the last slew is on day 28.5), naming it. With the hold budgeted as before (the
// two-sided cycle's upper bound added: 0.044 kg against the replay's 0.034 kg) the load 5 % less
// still flies the whole month, and this test fails.
TEST_F(TimelineCli, ASizedTimelineIsSupportedAndFivePerCentLessFailsInTheKindThatRunsOut) {
  ASSERT_NO_FATAL_FAILURE(WriteMonthOfTheExample());
  const std::string margin = " --set mission.gas_margin_fraction=0.02";
  const CommandResult sized = Run("size month.toml --json" + margin);
  ASSERT_EQ(sized.status, 0) << sized.err;
  const nlohmann::json design = nlohmann::json::parse(sized.out);
  const CommandResult flown = Run("simulate month.toml --json" + margin);
  ASSERT_EQ(flown.status, 0) << flown.err;
  const nlohmann::json replay = nlohmann::json::parse(flown.out);
  EXPECT_EQ(replay.at("termination").get<int>(), 0) << replay.at("termination_message");
  EXPECT_EQ(replay.at("corrections_supported").get<int>(), 36);
  const double left_kg = replay.at("end_of_life").at("simulated").at("gas_mass_kg").get<double>();
  EXPECT_GE(left_kg, design.at("residual_gas_mass_kg").get<double>());
  const CommandResult less = Run("simulate month.toml" + margin + " --set as_built.initial_gas_mass_scale=0.95");
  ASSERT_EQ(less.status, 0) << less.err;
  EXPECT_NE(less.out.find("[[maneuver]] entry 3 (hold) not finished at day"), std::string::npos) << less.out;
  EXPECT_NE(less.out.find("its jets no longer regulated"), std::string::npos) << less.out;
  EXPECT_EQ(less.out.find("schedule completed"), std::string::npos) << less.out;
}

TEST_F(TimelineCli, EveryOtherCommandRefusesATimelineNotYet) {
  const std::string example = kSource + "/scenarios/examples/timeline.toml";
  const std::string other = "not yet:";
  struct Case {
    std::string arguments;
    std::string message;
  };
  const Case cases[] = {
      {"report " + example + " -o report.html", other},
      {"export gmat " + example, other},
      {"export basilisk " + example, other},
      {"sweep " + example + " --vary design.thrust_N=0.04:0.06:2 -o sweep.h5", other},
      {"optimize " + example + " --free design.thrust_N=0.02:0.1", other},
      {"select " + example + " " + kSource + "/scenarios/default.toml", other},
  };
  for (const Case& c : cases) {
    const CommandResult result = Run(c.arguments);
    EXPECT_EQ(result.status, 2) << c.arguments << "\n" << result.err;
    EXPECT_NE(result.err.find(c.message), std::string::npos) << c.arguments << "\n" << result.err;
    EXPECT_NE(result.err.find("key 'maneuver"), std::string::npos) << c.arguments << "\n" << result.err;
    for (const char* file : {"out.h5", "mc.h5", "report.html", "sweep.h5"}) {
      EXPECT_FALSE(fs::exists(folder_ / file)) << c.arguments << " left " << file;
    }
  }
}

}  // namespace
}  // namespace coldgas
