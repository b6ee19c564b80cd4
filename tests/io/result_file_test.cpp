// The HDF5 result file read back with the HDF5 C API: the layout of results-format.md (names,
// equal lengths, a unit on every dataset), values equal to what the replay streamed, and a
// failed write that leaves no file.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "models/errors.hpp"
#include "models/budget.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "io/result_file.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {
namespace result_file_test {

namespace fs = std::filesystem;

std::string ScenarioPath(const std::string& name) { return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/" + name; }

/// A fresh, empty directory per test.
fs::path FreshDirectory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("coldgas_result_file_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
  return names;
}

std::string ReadStringAttribute(hid_t object, const char* name) {
  const hid_t attribute = H5Aopen(object, name, H5P_DEFAULT);
  if (attribute < 0) return "<missing>";
  const hid_t type = H5Aget_type(attribute);
  std::string value(H5Tget_size(type), '\0');
  H5Aread(attribute, type, value.data());
  H5Tclose(type);
  H5Aclose(attribute);
  return value.substr(0, value.find('\0'));
}

hsize_t Length(hid_t file, const std::string& path) {
  const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (dataset < 0) return static_cast<hsize_t>(-1);
  const hid_t space = H5Dget_space(dataset);
  hsize_t length = 0;
  if (H5Sget_simple_extent_ndims(space) == 1) H5Sget_simple_extent_dims(space, &length, nullptr);
  H5Sclose(space);
  H5Dclose(dataset);
  return length;
}

std::vector<double> ReadDoubles(hid_t file, const std::string& path) {
  std::vector<double> values(Length(file, path));
  const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(dataset);
  return values;
}

std::string Unit(hid_t file, const std::string& path) {
  const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (dataset < 0) return "<no dataset " + path + ">";
  const std::string unit = ReadStringAttribute(dataset, "unit");
  H5Dclose(dataset);
  return unit;
}

herr_t CollectDatasets(hid_t, const char* name, const H5O_info_t* info, void* data) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

// A run with every kind of output: output = "full", "until depleted" (a dropout event in
// correction N_c + 1), 1001 corrections and ~27000 samples (two timeseries chunks).
TEST(ResultFile, LayoutLengthsUnitsAndValuesReadBack) {
  const fs::path dir = FreshDirectory("layout");
  const fs::path path = dir / "run.h5";
  const Scenario scenario = LoadScenario(ScenarioPath("default.toml"),
                                         {"simulation.output=full", "simulation.continue_until_depleted=true"});
  const SizingResult design = SizeDesign(scenario);
  ResultFileWriter writer(path.string(), scenario, design, SizingJson(scenario, design));
  sim::TeeRecorder recorded(writer);
  const sim::MissionResult result = sim::ReplayMission(scenario, scenario.simulation, design, recorded);
  writer.Commit({{"corrections_simulated", result.corrections_simulated}});
  ASSERT_EQ(Listing(dir), std::vector<std::string>{"run.h5"});  // renamed, no temporary left

  const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  // Root attributes
  EXPECT_EQ(ReadStringAttribute(file, "coldgas_version"), COLDGAS_VERSION);
  EXPECT_EQ(ReadStringAttribute(file, "scenario_text"), scenario.text);
  EXPECT_EQ(ReadStringAttribute(file, "created_utc").size(), 20u);  // 2026-12-14T19:00:00Z
  {
    const hid_t attribute = H5Aopen(file, "schema_version", H5P_DEFAULT);
    ASSERT_GE(attribute, 0);
    long long version = 0;
    H5Aread(attribute, H5T_NATIVE_LLONG, &version);
    H5Aclose(attribute);
    EXPECT_EQ(version, kResultSchemaVersion);
  }
  // /corrections/: the contract's names, equal lengths, their units, the streamed values.
  const hsize_t rows = recorded.rows.size();
  ASSERT_EQ(rows, static_cast<hsize_t>(scenario.mission.corrections + 1));
  const std::vector<std::pair<std::string, std::string>> corrections = {
      {"index", "1"},           {"start_time_s", "s"},     {"start_pressure_Pa", "Pa"}, {"start_temperature_K", "K"},
      {"start_gas_mass_kg", "kg"}, {"end_pressure_Pa", "Pa"}, {"end_temperature_K", "K"}, {"end_gas_mass_kg", "kg"},
      {"firing_time_s", "s"},   {"coast_time_s", "s"},     {"achieved_angle_deg", "deg"}, {"regulated", "1"}};
  for (const auto& [name, unit] : corrections) {
    EXPECT_EQ(Length(file, "/corrections/" + name), rows) << name;
    EXPECT_EQ(Unit(file, "/corrections/" + name), unit) << name;
  }
  const std::vector<double> end_pressure = ReadDoubles(file, "/corrections/end_pressure_Pa");
  const std::vector<double> regulated = ReadDoubles(file, "/corrections/regulated");
  ASSERT_EQ(end_pressure.size(), rows);
  for (std::size_t i = 0; i < rows; ++i) {
    ASSERT_EQ(end_pressure[i], recorded.rows[i].end.pressure_Pa);  // bit for bit
    ASSERT_EQ(regulated[i], recorded.rows[i].regulated ? 1.0 : 0.0);
  }
  // /closed_form/: same length; at n = N_c it is the sizing's end of life.
  for (const char* name : {"start_pressure_Pa", "end_pressure_Pa", "end_temperature_K", "end_gas_mass_kg"}) {
    EXPECT_EQ(Length(file, std::string("/closed_form/") + name), rows) << name;
  }
  const std::vector<double> closed_end = ReadDoubles(file, "/closed_form/end_pressure_Pa");
  EXPECT_NEAR(closed_end[static_cast<std::size_t>(scenario.mission.corrections - 1)] / design.final_pressure_Pa, 1.0, 1e-12);
  // /timeseries/
  const std::vector<std::pair<std::string, std::string>> series = {
      {"time_s", "s"},        {"tank_pressure_Pa", "Pa"},          {"tank_temperature_K", "K"}, {"tank_gas_mass_kg", "kg"},
      {"attitude_angle_deg", "deg"}, {"attitude_rate_deg_per_s", "deg/s"}, {"thrust_N", "N"},     {"phase", "1"}};
  ASSERT_GT(recorded.samples.size(), 16384u);
  for (const auto& [name, unit] : series) {
    EXPECT_EQ(Length(file, "/timeseries/" + name), recorded.samples.size()) << name;
    EXPECT_EQ(Unit(file, "/timeseries/" + name), unit) << name;
  }
  const std::vector<double> time = ReadDoubles(file, "/timeseries/time_s");
  for (std::size_t i = 1; i < time.size(); ++i) ASSERT_GE(time[i], time[i - 1]) << i;
  // /timeseries/correction: each correction's samples start at rest (angle 0) and the index
  // never goes back; the sample before the first of correction n is the end of rest n-1.
  EXPECT_EQ(Unit(file, "/timeseries/correction"), "1");
  const std::vector<double> correction = ReadDoubles(file, "/timeseries/correction");
  const std::vector<double> angle = ReadDoubles(file, "/timeseries/attitude_angle_deg");
  ASSERT_EQ(correction.size(), time.size());
  EXPECT_EQ(correction.front(), 1.0);
  EXPECT_EQ(correction.back(), static_cast<double>(recorded.rows.size()));
  for (std::size_t i = 1; i < correction.size(); ++i) {
    ASSERT_GE(correction[i], correction[i - 1]) << i;
    if (correction[i] != correction[i - 1]) {
      EXPECT_EQ(angle[i], 0.0) << "first sample of correction " << correction[i];
    }
  }
  // /events/: the one dropout
  ASSERT_EQ(recorded.events.size(), 1u);
  EXPECT_EQ(Length(file, "/events/time_s"), 1u);
  EXPECT_EQ(ReadDoubles(file, "/events/local_time_s")[0], recorded.events[0].local_time_s);
  // /sizing/: scalars with units, nested groups, criteria by name
  {
    const hid_t dataset = H5Dopen2(file, "/sizing/initial_pressure_Pa", H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    double value = 0;
    H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
    H5Dclose(dataset);
    EXPECT_EQ(value, design.initial_pressure_Pa);
  }
  EXPECT_EQ(Unit(file, "/sizing/initial_pressure_Pa"), "Pa");
  EXPECT_EQ(Unit(file, "/sizing/stations/tank/pressure_Pa"), "Pa");
  EXPECT_EQ(Unit(file, "/sizing/stations/exit/velocity_m_per_s"), "m/s");
  EXPECT_EQ(Unit(file, "/sizing/design/throat_diameter_m"), "m");
  EXPECT_EQ(Unit(file, "/sizing/mass_flow_kg_per_s"), "kg/s");
  EXPECT_EQ(Unit(file, "/sizing/criteria/max_initial_pressure/value"), "Pa");
  EXPECT_EQ(Unit(file, "/sizing/criteria/min_firing_time/limit"), "s");
  EXPECT_EQ(Unit(file, "/sizing/criteria/max_initial_pressure/margin"), "1");
  // Every dataset carries a unit.
  std::vector<std::string> datasets;
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, &CollectDatasets, &datasets, H5O_INFO_BASIC);
  EXPECT_GT(datasets.size(), 80u);
  for (const auto& name : datasets) EXPECT_NE(Unit(file, "/" + name), "<missing>") << name;
  H5Fclose(file);
  fs::remove_all(dir);
}

// A timeline's /hold/ (one row per day) and /detumble/ (one row per detumble), written from the
// outcomes a hold and a detumble profile hand the ledger (sim/profiles/activity.hpp), through
// their field tables (sim/records.cpp): made by hand here, the values read back as the table says
// (degrees in the file, radians in the record); without a hold or a detumble neither group exists.
TEST(ResultFile, TheTimelinesHoldAndDetumbleRowsReadBack) {
  const fs::path dir = FreshDirectory("timeline");
  const fs::path path = dir / "run.h5";
  const Scenario scenario = LoadScenario(ScenarioPath("examples/timeline.toml"));
  const SizingResult design = SizeTimeline(scenario, scenario.simulation.inertia_tensor_kgm2).design;
  constexpr double kDegree = 3.14159265358979323846 / 180.0;
  sim::ActivityOutcome hold;
  hold.kind = ManeuverKind::kHold;
  hold.entry = 3;
  for (int day = 0; day < 3; ++day) {
    sim::HoldDayRow row;
    row.entry = 3;
    row.start_s = 86400.0 * (1 + day);
    row.duration_s = day == 2 ? 43200.0 : 86400.0;
    row.pulses = 100 + day;
    row.gas_kg = 1e-4 * (day + 1);
    row.max_abs_angle_rad = {0.9 * kDegree, 0.5 * kDegree, (0.1 + day) * kDegree};
    row.duty = 1e-3 * (day + 1);
    hold.days.push_back(row);
  }
  sim::ActivityOutcome detumble;
  detumble.kind = ManeuverKind::kDetumble;
  detumble.entry = 0;
  detumble.time_to_threshold_s = 321.5;
  detumble.gas_kg = 0.012;
  detumble.pulses = 42;
  detumble.initial_rate_rad_per_s = {2.0 * kDegree, -1.5 * kDegree, 1.0 * kDegree};
  detumble.final_rate_rad_per_s = {0.01 * kDegree, -0.02 * kDegree, 0.03 * kDegree};
  detumble.final_momentum_Nms = 2.5e-3;
  {
    ResultFileWriter writer(path.string(), scenario, design, SizingJson(scenario, design));
    writer.OnActivity(detumble);
    writer.OnActivity(hold);
    writer.Commit({{"corrections_simulated", 0}});
  }
  const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const std::vector<std::pair<std::string, std::string>> hold_columns = {
      {"entry", "1"}, {"start_time_s", "s"}, {"duration_s", "s"}, {"pulses", "1"}, {"gas_kg", "kg"},
      {"max_abs_angle_x_deg", "deg"}, {"max_abs_angle_y_deg", "deg"}, {"max_abs_angle_z_deg", "deg"}, {"duty", "1"}};
  for (const auto& [name, unit] : hold_columns) {
    EXPECT_EQ(Length(file, "/hold/" + name), 3u) << name;
    EXPECT_EQ(Unit(file, "/hold/" + name), unit) << name;
  }
  EXPECT_EQ(ReadDoubles(file, "/hold/entry"), (std::vector<double>{3, 3, 3}));
  EXPECT_EQ(ReadDoubles(file, "/hold/pulses"), (std::vector<double>{100, 101, 102}));
  EXPECT_EQ(ReadDoubles(file, "/hold/duration_s")[2], 43200.0);
  EXPECT_EQ(ReadDoubles(file, "/hold/gas_kg")[1], 2e-4);
  EXPECT_NEAR(ReadDoubles(file, "/hold/max_abs_angle_z_deg")[2], 2.1, 1e-13);  // radians to degrees and back
  EXPECT_EQ(ReadDoubles(file, "/hold/duty")[0], 1e-3);
  const std::vector<std::pair<std::string, std::string>> detumble_columns = {
      {"entry", "1"}, {"start_time_s", "s"}, {"time_to_threshold_s", "s"}, {"gas_kg", "kg"}, {"pulses", "1"},
      {"initial_rate_x_deg_per_s", "deg/s"}, {"initial_rate_y_deg_per_s", "deg/s"}, {"initial_rate_z_deg_per_s", "deg/s"},
      {"final_rate_x_deg_per_s", "deg/s"}, {"final_rate_y_deg_per_s", "deg/s"}, {"final_rate_z_deg_per_s", "deg/s"},
      {"final_momentum_Nms", "N m s"}, {"completed", "1"}};
  for (const auto& [name, unit] : detumble_columns) {
    EXPECT_EQ(Length(file, "/detumble/" + name), 1u) << name;
    EXPECT_EQ(Unit(file, "/detumble/" + name), unit) << name;
  }
  EXPECT_EQ(ReadDoubles(file, "/detumble/time_to_threshold_s")[0], 321.5);
  EXPECT_EQ(ReadDoubles(file, "/detumble/pulses")[0], 42.0);
  EXPECT_NEAR(ReadDoubles(file, "/detumble/initial_rate_y_deg_per_s")[0], -1.5, 1e-14);
  EXPECT_NEAR(ReadDoubles(file, "/detumble/final_rate_z_deg_per_s")[0], 0.03, 1e-15);
  EXPECT_EQ(ReadDoubles(file, "/detumble/final_momentum_Nms")[0], 2.5e-3);
  EXPECT_EQ(ReadDoubles(file, "/detumble/completed")[0], 1.0);
  H5Fclose(file);
  // Slews alone: no /hold/, no /detumble/.
  const fs::path slews = dir / "slews.h5";
  {
    const Scenario only = LoadScenario(ScenarioPath("examples/timeline_slews.toml"));
    const SizingResult sized = SizeTimeline(only, only.simulation.inertia_tensor_kgm2).design;
    ResultFileWriter writer(slews.string(), only, sized, SizingJson(only, sized));
    writer.Commit({{"corrections_simulated", 0}});
  }
  const hid_t other = H5Fopen(slews.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(other, 0);
  EXPECT_EQ(H5Lexists(other, "/hold", H5P_DEFAULT), 0);
  EXPECT_EQ(H5Lexists(other, "/detumble", H5P_DEFAULT), 0);
  H5Fclose(other);
  fs::remove_all(dir);
}

// Issue 22: with valve keys and a leak, /sizing/ has the valve's and the leak's numbers with their
// units ("N s": minimum_impulse_bit_Ns was "1" before its suffix was known) and /corrections/ the
// last column leaked_gas_kg, the rows' leak; without them neither (the files as before).
TEST(ResultFile, ValveAndLeakDatasetsOnlyWhereGivenWithTheirUnits) {
  const fs::path dir = FreshDirectory("valve_leak");
  for (const bool given : {false, true}) {
    const fs::path path = dir / (given ? "given.h5" : "plain.h5");
    std::vector<std::string> overrides = {"simulation.corrections=5"};
    if (given) {
      overrides.insert(overrides.end(), {"thrusters.valve_opening_time_s=0.003", "thrusters.valve_closing_time_s=0.005",
                                         "thrusters.min_on_time_s=0.02", "tank.leak_rate_scc_per_s=1e-3"});
    }
    const Scenario scenario = LoadScenario(ScenarioPath("default.toml"), overrides);
    const SizingResult design = SizeDesign(scenario);
    ResultFileWriter writer(path.string(), scenario, design, SizingJson(scenario, design));
    sim::TeeRecorder recorded(writer);
    const sim::MissionResult result = sim::ReplayMission(scenario, scenario.simulation, design, recorded);
    writer.Commit({{"corrections_simulated", result.corrections_simulated}});
    const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const std::pair<const char*, const char*> datasets[] = {{"/sizing/minimum_impulse_bit_Ns", "N s"},
                                                            {"/sizing/effective_firing_time_s", "s"},
                                                            {"/sizing/leak_mass_flow_kg_per_s", "kg/s"},
                                                            {"/sizing/leaked_gas_kg", "kg"},
                                                            {"/corrections/leaked_gas_kg", "kg"}};
    for (const auto& [name, unit] : datasets) {
      EXPECT_EQ(Unit(file, name), given ? std::string(unit) : "<no dataset " + std::string(name) + ">") << name;
    }
    if (given) {
      const std::vector<double> leaked = ReadDoubles(file, "/corrections/leaked_gas_kg");
      ASSERT_EQ(leaked.size(), recorded.rows.size());
      for (std::size_t i = 0; i < leaked.size(); ++i) EXPECT_EQ(leaked[i], recorded.rows[i].leaked_gas_kg) << i;
    }
    H5Fclose(file);
  }
  fs::remove_all(dir);
}

TEST(ResultFile, UnwritableDirectoryLeavesNoFile) {
  const fs::path dir = FreshDirectory("unwritable");
  const Scenario scenario = LoadScenario(ScenarioPath("default.toml"));
  const SizingResult design = SizeDesign(scenario);
  const fs::path path = dir / "missing" / "run.h5";
  EXPECT_THROW(ResultFileWriter(path.string(), scenario, design, SizingJson(scenario, design)), FileWriteError);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(Listing(dir).empty());
  fs::remove_all(dir);
}

// The replay fails half-way (a NumericalError from an impossible tolerance, after some rows were
// streamed): the temporary is removed, nothing is left.
TEST(ResultFile, FailedReplayLeavesNoFile) {
  const fs::path dir = FreshDirectory("failed_replay");
  Scenario scenario = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=5"});
  const SizingResult design = SizeDesign(scenario);
  scenario.simulation.relative_tolerance = 1e-30;
  scenario.simulation.absolute_tolerance_scale = 1e-40;
  {
    ResultFileWriter writer((dir / "run.h5").string(), scenario, design, SizingJson(scenario, design));
    EXPECT_TRUE(fs::exists(writer.temporary_path()));
    EXPECT_THROW(sim::ReplayMission(scenario, scenario.simulation, design, writer), NumericalError);
  }
  EXPECT_TRUE(Listing(dir).empty());
  fs::remove_all(dir);
}

// Commit itself fails (the target name is taken by a directory): no temporary left behind.
TEST(ResultFile, FailedCommitLeavesNoTemporary) {
  const fs::path dir = FreshDirectory("failed_commit");
  const Scenario scenario = LoadScenario(ScenarioPath("default.toml"), {"simulation.corrections=3"});
  const SizingResult design = SizeDesign(scenario);
  fs::create_directories(dir / "run.h5" / "occupied");
  ResultFileWriter writer((dir / "run.h5").string(), scenario, design, SizingJson(scenario, design));
  sim::ReplayMission(scenario, scenario.simulation, design, writer);
  EXPECT_THROW(writer.Commit({}), FileWriteError);
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"run.h5"});
  EXPECT_TRUE(fs::is_directory(dir / "run.h5"));
  fs::remove_all(dir);
}

// A disk that fills up part-way (RLIMIT_FSIZE, with SIGXFSZ ignored, makes write() fail with
// EFBIG): the write throws FileWriteError, HDF5 is left with no open object, no temporary is
// left, and the process goes on and shuts HDF5 down cleanly. HDF5 1.10 used to keep the
// identifier of a file whose last flush failed and die with SIGSEGV in its clean-up at exit
// (H5F__close_cb): run in a child process so that the clean-up is part of the test. Both ways a file fails: a chunk write during the replay (the
// limit below the time series), and the close (the limit above the data, below the file).
TEST(ResultFile, DiskFullPartWayLeavesNothingAndExitsCleanly) {
  const Scenario scenario = LoadScenario(ScenarioPath("default.toml"), {"simulation.output=full"});
  const SizingResult design = SizeDesign(scenario);
  for (const long limit_bytes : {20L * 1024, 100L * 1024, 400L * 1024}) {  // the file is ~470 KB
    const fs::path dir = FreshDirectory("disk_full_" + std::to_string(limit_bytes));
    std::ofstream(dir / "run.h5") << "old";
    const pid_t child = fork();
    if (child == 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{static_cast<rlim_t>(limit_bytes), static_cast<rlim_t>(limit_bytes)};
      setrlimit(RLIMIT_FSIZE, &limit);
      int code = 10;  // no exception
      try {
        ResultFileWriter writer((dir / "run.h5").string(), scenario, design, SizingJson(scenario, design));
        sim::ReplayMission(scenario, scenario.simulation, design, writer);
        writer.Commit({});
      } catch (const FileWriteError&) {
        code = 0;
      } catch (...) {
        code = 11;
      }
      if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) != 0) code = 12;
      // HDF5's clean-up at exit, where it crashed; then out without the exit handlers, so that a
      // sanitizer build's LeakSanitizer does not report what HDF5 1.10 leaks of a file whose
      // close failed (unreachable inside the library, not ours to free).
      H5close();
      _exit(code);
    }
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status)) << "limit " << limit_bytes << ": signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 0) << "limit " << limit_bytes << " (10 no error, 11 another error, 12 objects open)";
    EXPECT_EQ(Listing(dir), std::vector<std::string>{"run.h5"}) << limit_bytes;
    std::ifstream old(dir / "run.h5");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(old), {}), "old");
    fs::remove_all(dir);
  }
}

// The tank as the replay filled it (gas.model = "reference", tank.fill = "pressure"): the
// summary's `initial` object and the three choices become root attributes (docs/results-format.md),
// bit for bit the replay's numbers.
TEST(ResultFile, InitialTankIsRecordedAsRootAttributes) {
  const fs::path dir = FreshDirectory("initial_tank");
  const fs::path path = dir / "run.h5";
  const Scenario scenario = LoadScenario(ScenarioPath("default.toml"),
                                         {"gas.model=reference", "tank.fill=pressure", "simulation.corrections=3"});
  const SizingResult design = SizeDesign(scenario);
  ResultFileWriter writer(path.string(), scenario, design, SizingJson(scenario, design));
  const sim::MissionResult result = sim::ReplayMission(scenario, scenario.simulation, design, writer);
  writer.Commit({{"gas_model", "reference"},
                 {"regulator", "isothermal"},
                 {"tank_fill", "pressure"},
                 {"initial",
                  {{"pressure_Pa", result.initial.pressure_Pa},
                   {"temperature_K", result.initial.temperature_K},
                   {"gas_mass_kg", result.initial.gas_mass_kg}}}});
  const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const auto real = [&](const char* name) {
    double value = -1.0;
    const hid_t attribute = H5Aopen(file, name, H5P_DEFAULT);
    if (attribute < 0) return value;
    H5Aread(attribute, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(attribute);
    return value;
  };
  EXPECT_EQ(real("initial_pressure_Pa"), result.initial.pressure_Pa);
  EXPECT_EQ(real("initial_temperature_K"), result.initial.temperature_K);
  EXPECT_EQ(real("initial_gas_mass_kg"), result.initial.gas_mass_kg);
  EXPECT_NEAR(result.initial.pressure_Pa / design.initial_pressure_Pa, 1.0, 1e-10);  // filled to p_i
  EXPECT_EQ(ReadStringAttribute(file, "gas_model"), "reference");
  EXPECT_EQ(ReadStringAttribute(file, "tank_fill"), "pressure");
  EXPECT_EQ(ReadStringAttribute(file, "regulator"), "isothermal");
  H5Fclose(file);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace coldgas
