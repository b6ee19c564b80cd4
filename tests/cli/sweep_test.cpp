// The design sweep (tools/sweep.hpp): every point is exactly the single sizing run at its values,
// whatever the thread count; a point without a solution is recorded and the sweep goes on; the
// sweep file (results-format.md "Sweep file") reads back as the contract names it.

#include "studies/sweep.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "cli/commands.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"
#include "io/sweep_file.hpp"

namespace coldgas {
namespace sweep_test {

namespace fs = std::filesystem;

/// Whether `text` contains `part`, saying what it does contain when not.
::testing::AssertionResult HasText(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << '"' << text << "\" does not contain \"" << part << '"';
}

const std::string kScenario = COLDGAS_SOURCE_DIR "/scenarios/default.toml";

/// What `coldgas size --json --set KEY=value ...` prints for one point.
nlohmann::json SingleSizing(const std::vector<std::string>& overrides) {
  const Scenario scenario = LoadScenario(kScenario, overrides);
  return SizingJson(scenario, SizeDesign(scenario));
}

/// The sweep of the default scenario with `overrides` (as `coldgas sweep --set` gives them).
Sweep SweepDesigns(const std::string& path, const std::vector<std::string>& overrides,
                   const std::vector<SweepAxis>& axes, const SweepOptions& options) {
  return SweepDesigns(LoadScenario(path, overrides), axes, options);
}

/// The size JSON of point i, as `coldgas size --json` prints it for the point's values.
nlohmann::json PointJson(const Sweep& sweep, std::size_t i) {
  return SizingJson(ScenarioAt(sweep.scenario, sweep.axes, sweep.points[i].values), sweep.points[i].design);
}

/// A fresh directory for one test's files, removed at the end.
class TempDir {
 public:
  TempDir()
      : path_(fs::temp_directory_path() /
              fmt::format("coldgas_sweep_test_{}_{}", getpid(), counter_++)) {
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path_))
      names.push_back(entry.path().filename());
    return names;
  }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

std::string ReadText(const std::string& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

/// Bitwise-equal columns (NaN equals NaN): the same sweep file.
void ExpectSameColumns(const std::vector<SweepColumn>& a, const std::vector<SweepColumn>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    EXPECT_EQ(a[c].name, b[c].name);
    EXPECT_EQ(a[c].unit, b[c].unit);
    EXPECT_EQ(a[c].texts, b[c].texts) << a[c].name;
    ASSERT_EQ(a[c].numbers.size(), b[c].numbers.size());
    for (std::size_t i = 0; i < a[c].numbers.size(); ++i) {
      EXPECT_TRUE(a[c].numbers[i] == b[c].numbers[i] ||
                  (std::isnan(a[c].numbers[i]) && std::isnan(b[c].numbers[i])))
          << a[c].name << " row " << i;
    }
  }
}

// --- Axes --------------------------------------------------------------------------------------

TEST(SweepAxis, ReadsKeyRangeAndCountAndSpacesLinearly) {
  const SweepAxis axis = ParseSweepAxis("design.thrust_N=0.4:2.0:33");
  EXPECT_EQ(axis.key, "design.thrust_N");
  EXPECT_EQ(axis.name, "thrust_N");
  EXPECT_EQ(axis.count, 33);
  EXPECT_EQ(axis.Value(0), 0.4);  // the ends exactly as given
  EXPECT_EQ(axis.Value(32), 2.0);
  EXPECT_NEAR(axis.Value(16), 1.2, 1e-15);  // (0.4 + 2.0)/2, one rounding
  EXPECT_EQ(ParseSweepAxis("design.stagnation_pressure_Pa=3e5:3e5:1").Value(0), 3e5);
}

TEST(SweepAxis, RejectsMalformedSpecsNamingTheKey) {
  for (const char* spec :
       {"design.thrust_N", "design.thrust_N=1:2", "design.thrust_N=1:2:3:4",
        "design.thrust_N=2:1:3", "design.thrust_N=1:2:0", "design.thrust_N=1:2:2.5",
        "design.thrust_N=a:2:3", "design.thrust_N=1:inf:3"}) {
    try {
      ParseSweepAxis(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const ScenarioError& error) {
      EXPECT_TRUE(HasText(error.what(), "design.thrust_N")) << spec;
    }
  }
}

// --- The grid ----------------------------------------------------------------------------------

TEST(Sweep, EveryPointEqualsTheSingleSizingRunForOneAndTwoThreads) {
  const std::vector<SweepAxis> axes = {
      ParseSweepAxis("design.thrust_N=0.6:1.0:3"),
      ParseSweepAxis("design.stagnation_pressure_Pa=2.5e5:3.5e5:2")};
  const Sweep one = SweepDesigns(kScenario, {}, axes, {.threads = 1});
  const Sweep two = SweepDesigns(kScenario, {}, axes, {.threads = 2});
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  ASSERT_EQ(one.points.size(), 6u);
  ASSERT_EQ(two.points.size(), 6u);

  // Row-major, the last axis fastest; every field of the size JSON identical to a single run.
  const double thrusts[] = {0.6, 0.8, 1.0};
  const double pressures[] = {2.5e5, 3.5e5};
  for (std::size_t i = 0; i < one.points.size(); ++i) {
    const double thrust = thrusts[i / 2];
    const double pressure = pressures[i % 2];
    EXPECT_EQ(one.points[i].values, (std::vector<double>{thrust, pressure}));
    ASSERT_TRUE(one.points[i].solved) << one.points[i].error;
    const nlohmann::json single =
        SingleSizing({fmt::format("design.thrust_N={}", thrust),
                      fmt::format("design.stagnation_pressure_Pa={}", pressure)});
    EXPECT_EQ(PointJson(one, i), single) << "point " << i;
    EXPECT_EQ(PointJson(two, i), single) << "point " << i;
    EXPECT_EQ(one.points[i].feasible, two.points[i].feasible);
  }
  ExpectSameColumns(SweepColumns(one), SweepColumns(two));

  TempDir dir;
  WriteSweepCsv(one, dir.File("one.csv"));
  WriteSweepCsv(two, dir.File("two.csv"));
  EXPECT_EQ(ReadText(dir.File("one.csv")), ReadText(dir.File("two.csv")));
}

TEST(Sweep, UserOverridesApplyToEveryPoint) {
  const std::vector<std::string> overrides = {"mission.corrections=500"};
  const Sweep sweep = SweepDesigns(kScenario, overrides,
                                   {ParseSweepAxis("design.thrust_N=0.8:0.8:1")}, {.threads = 1});
  ASSERT_TRUE(sweep.points.at(0).solved) << sweep.points[0].error;
  EXPECT_EQ(PointJson(sweep, 0), SingleSizing({"mission.corrections=500", "design.thrust_N=0.8"}));
}

TEST(Sweep, PointWithoutSolutionIsRecordedWithItsReasonAndTheSweepGoesOn) {
  // 20 N at 3 daN/cm2 needs a throat wider than the 4 mm feed line.
  const Sweep sweep = SweepDesigns(kScenario, {},
                                   {ParseSweepAxis("design.stagnation_pressure_Pa=3e5:4e5:2"),
                                    ParseSweepAxis("design.thrust_N=0.8:20:2")},
                                   {.threads = 2});
  ASSERT_EQ(sweep.points.size(), 4u);
  std::string single_error;
  try {
    SingleSizing({"design.stagnation_pressure_Pa=300000", "design.thrust_N=20"});
  } catch (const NoSolutionError& error) {
    single_error = error.what();
  }
  ASSERT_FALSE(single_error.empty()) << "the single run at 20 N, 3e5 Pa was expected to fail";

  EXPECT_TRUE(sweep.points[0].solved);
  EXPECT_FALSE(sweep.points[1].solved);
  EXPECT_FALSE(sweep.points[1].feasible);
  EXPECT_EQ(sweep.points[1].error, single_error);
  EXPECT_TRUE(sweep.points[2].solved) << "the sweep went on after the failure";
  EXPECT_FALSE(sweep.points[3].solved);

  for (const SweepColumn& column : SweepColumns(sweep)) {
    if (column.name == "total_cost" || column.name == "firing_time_s") {
      EXPECT_TRUE(std::isnan(column.numbers[1])) << column.name;
      EXPECT_FALSE(std::isnan(column.numbers[0])) << column.name;
    }
    if (column.name == "solved") {
      EXPECT_EQ(column.numbers, (std::vector<double>{1, 0, 1, 0}));
    }
    if (column.name == "error") {
      EXPECT_EQ(column.texts[0], "");
    }
  }
}

TEST(Sweep, ValueTheKeyDoesNotTakeIsRecordedWithTheLoadersMessage) {
  // 100, 100.5, 101 corrections: the middle one is not an integer, as --set would say.
  const Sweep sweep =
      SweepDesigns(kScenario, {}, {ParseSweepAxis("mission.corrections=100:101:3")}, {.threads = 1});
  ASSERT_EQ(sweep.points.size(), 3u);
  EXPECT_TRUE(sweep.points[0].solved) << sweep.points[0].error;
  EXPECT_FALSE(sweep.points[1].solved);
  EXPECT_TRUE(HasText(sweep.points[1].error, "key 'mission.corrections' = 100.5: expected an integer in [1, 1e+06]"));
  EXPECT_TRUE(sweep.points[2].solved) << sweep.points[2].error;
}

TEST(SweepAxis, EndsOutsideTheKeysRangeAreBadInputUpFront) {
  try {
    ParseSweepAxis("design.thrust_N=-0.8:0.8:2");
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& error) {
    EXPECT_TRUE(HasText(error.what(), "-0.8 is outside the range of design.thrust_N: expected a number in [1e-06, 10000]"));
  }
  EXPECT_THROW(ParseSweepAxis("simulation.output=1:2:2"), ScenarioError);  // not numeric
}

// Issue 8, item 7: (high - low) overflowed for -1e308:1e308, and a grid too large for memory
// ended in std::bad_alloc. The values are exact at both ends and finite between; the size is
// refused up front, with the count.
TEST(SweepAxis, ExtremeEndsGiveExactFiniteValuesAndHugeGridsAreRefused) {
  const SweepAxis wide{"simulation.disturbance_torque_Nm", "disturbance_torque_Nm", -1.7e308, 1.7e308, 3};
  EXPECT_EQ(wide.Value(0), -1.7e308);
  EXPECT_EQ(wide.Value(1), 0.0);
  EXPECT_EQ(wide.Value(2), 1.7e308);
  const SweepAxis tenths{"design.thrust_N", "thrust_N", 0.1, 0.7, 7};
  EXPECT_EQ(tenths.Value(6), 0.7);  // the end as given, not 0.1 + 6 x 0.1
  try {
    ParseSweepAxis("design.thrust_N=0.4:2:2147483647");
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& error) {
    EXPECT_TRUE(HasText(error.what(), "2147483647 points of design.thrust_N are more than a sweep may have"));
  }
  try {
    SweepDesigns(kScenario, {}, {ParseSweepAxis("design.thrust_N=0.4:2:2000"),
                                 ParseSweepAxis("design.stagnation_pressure_Pa=2e5:8e5:2000")}, {});
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& error) {
    EXPECT_TRUE(HasText(error.what(), "4000000 points are more than a sweep may have"));
  }
}

TEST(Sweep, OnePointCannotSpanARange) {
  EXPECT_THROW(ParseSweepAxis("design.thrust_N=0.4:2.0:1"), ScenarioError);
  EXPECT_EQ(ParseSweepAxis("design.thrust_N=0.8:0.8:1").count, 1);
}

TEST(Sweep, UnknownKeyIsBadInputForTheWholeSweep) {
  EXPECT_THROW(SweepDesigns(kScenario, {}, {ParseSweepAxis("design.thrust=0.5:1:2")}, {}),
               ScenarioError);
  EXPECT_THROW(SweepDesigns(kScenario, {},
                            {ParseSweepAxis("tank.density_kg_per_m3=7000:8000:2"),
                             ParseSweepAxis("thrusters.density_kg_per_m3=7000:8000:2")},
                            {}),
               ScenarioError);  // both would be the dataset density_kg_per_m3
}

// --- The sweep file ----------------------------------------------------------------------------

std::string StringAttribute(hid_t node, const char* name) {
  const hid_t attribute = H5Aopen(node, name, H5P_DEFAULT);
  EXPECT_GE(attribute, 0) << "no attribute " << name;
  if (attribute < 0) return "";
  const hid_t type = H5Aget_type(attribute);
  std::string value;
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    const hid_t memory = H5Tget_native_type(type, H5T_DIR_ASCEND);
    H5Aread(attribute, memory, &text);
    value = text;
    H5free_memory(text);
    H5Tclose(memory);
  } else {
    value.resize(H5Tget_size(type));
    H5Aread(attribute, type, value.data());
    value.erase(value.find_last_not_of('\0') + 1);
  }
  H5Tclose(type);
  H5Aclose(attribute);
  return value;
}

std::vector<double> ReadDoubles(hid_t dataset) {
  const hid_t space = H5Dget_space(dataset);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  return values;
}

TEST(SweepFile, Hdf5HasTheContractsDatasetsAttributesAndUnits) {
  const Sweep sweep = SweepDesigns(kScenario, {},
                                   {ParseSweepAxis("design.thrust_N=0.6:20:3"),
                                    ParseSweepAxis("design.stagnation_pressure_Pa=2.5e5:3.5e5:2")},
                                   {.threads = 2});
  TempDir dir;
  const std::string path = dir.File("sweep.h5");
  WriteSweepHdf5(sweep, path);
  EXPECT_EQ(dir.Names(), std::vector<std::string>{"sweep.h5"}) << "no temporary left behind";

  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(StringAttribute(file, "coldgas_version"), COLDGAS_VERSION);
  EXPECT_EQ(StringAttribute(file, "scenario_text"), sweep.scenario.text);
  EXPECT_EQ(StringAttribute(file, "created_utc").size(), 20u);  // 2026-12-14T19:00:00Z
  for (const char* name : {"schema_version", "varied_keys"}) {
    EXPECT_GT(H5Aexists(file, name), 0) << name;
  }

  // Every dataset of /points: 1-D, one row per point, with a unit.
  const hid_t points = H5Gopen2(file, "points", H5P_DEFAULT);
  ASSERT_GE(points, 0);
  H5G_info_t info{};
  H5Gget_info(points, &info);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256];
    H5Lget_name_by_idx(points, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    names.push_back(name);
    const hid_t dataset = H5Dopen2(points, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(dataset);
    EXPECT_EQ(H5Sget_simple_extent_ndims(space), 1) << name;
    EXPECT_EQ(H5Sget_simple_extent_npoints(space), 6) << name;
    EXPECT_GT(H5Aexists(dataset, "unit"), 0) << name;
    H5Sclose(space);
    H5Dclose(dataset);
  }
  std::vector<std::string> expected = {"thrust_N",
                                       "stagnation_pressure_Pa",
                                       "solved",
                                       "feasible",
                                       "error",
                                       "firing_time_s",
                                       "initial_pressure_Pa",
                                       "tank_diameter_m",
                                       "total_cost",
                                       "throat_diameter_m",
                                       "exit_diameter_m",
                                       "mass_flow_kg_per_s"};
  const nlohmann::json first_point = PointJson(sweep, 0);  // kept: the loop reads into it
  for (const auto& criterion : first_point.at("criteria")) {
    expected.push_back("pass_" + criterion.at("name").get<std::string>());
    expected.push_back("margin_" + criterion.at("name").get<std::string>());
  }
  for (const auto& name : expected) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << "no /points/" << name;
  }

  // The varied keys carry the full key; values read back as sized.
  const hid_t thrust = H5Dopen2(points, "thrust_N", H5P_DEFAULT);
  EXPECT_EQ(StringAttribute(thrust, "key"), "design.thrust_N");
  EXPECT_EQ(StringAttribute(thrust, "unit"), "N");
  const SweepAxis& thrust_axis = sweep.axes[0];
  EXPECT_EQ(ReadDoubles(thrust),
            (std::vector<double>{0.6, 0.6, thrust_axis.Value(1), thrust_axis.Value(1), 20, 20}));
  H5Dclose(thrust);
  const hid_t pressure = H5Dopen2(points, "initial_pressure_Pa", H5P_DEFAULT);
  EXPECT_EQ(StringAttribute(pressure, "unit"), "Pa");
  const std::vector<double> initial_pressure = ReadDoubles(pressure);
  H5Dclose(pressure);
  for (std::size_t i = 0; i < sweep.points.size(); ++i) {
    if (sweep.points[i].solved) {
      EXPECT_EQ(initial_pressure[i],
                sweep.points[i].design.initial_pressure_Pa);
    } else {
      EXPECT_TRUE(std::isnan(initial_pressure[i]));
    }
  }
  H5Gclose(points);
  H5Fclose(file);
}

TEST(SweepFile, FailedWriteLeavesNothingBehind) {
  const Sweep sweep =
      SweepDesigns(kScenario, {}, {ParseSweepAxis("design.thrust_N=0.8:0.8:1")}, {.threads = 1});
  TempDir dir;
  fs::create_directory(dir.File("taken.h5"));  // a directory where the file should go
  EXPECT_THROW(WriteSweepHdf5(sweep, dir.File("taken.h5")), std::exception);
  EXPECT_THROW(WriteSweepCsv(sweep, dir.File("no/such/dir/sweep.csv")), std::exception);
  EXPECT_EQ(dir.Names(), std::vector<std::string>{"taken.h5"});
  EXPECT_TRUE(fs::is_empty(dir.File("taken.h5")));
}

/// Splits one CSV line, keeping commas inside double quotes.
std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      fields.emplace_back();
    else
      fields.back() += c;
  }
  return fields;
}

TEST(SweepFile, CsvHasOneHeaderLineAndTheSameColumns) {
  const Sweep sweep =
      SweepDesigns(kScenario, {}, {ParseSweepAxis("design.thrust_N=0.6:20:4")}, {.threads = 2});
  TempDir dir;
  WriteSweepCsv(sweep, dir.File("sweep.csv"));
  std::istringstream text(ReadText(dir.File("sweep.csv")));
  std::vector<std::string> lines;
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1 + sweep.points.size());

  std::vector<std::string> names;
  for (const SweepColumn& column : SweepColumns(sweep)) names.push_back(column.name);
  EXPECT_EQ(CsvFields(lines[0]), names);
  for (std::size_t row = 1; row < lines.size(); ++row) {
    const std::vector<std::string> fields = CsvFields(lines[row]);
    ASSERT_EQ(fields.size(), names.size()) << lines[row];
    EXPECT_EQ(std::stod(fields[0]), sweep.points[row - 1].values[0]);
    EXPECT_EQ(fields.back(), sweep.points[row - 1].error);
  }
}

TEST(SweepCommand, JsonSummaryNamesTheCheapestFeasiblePoint) {
  TempDir dir;
  SweepArgs args;
  args.scenario.path = kScenario;
  args.scenario.json = true;
  args.vary = {"design.thrust_N=0.7:0.9:3"};
  args.output_path = dir.File("sweep.h5");
  args.threads = 1;
  args.progress = false;
  testing::internal::CaptureStdout();
  const int status = RunSweep(args);
  const nlohmann::json summary = nlohmann::json::parse(testing::internal::GetCapturedStdout());
  EXPECT_EQ(status, 0);
  EXPECT_EQ(summary.at("points"), 3);
  EXPECT_EQ(summary.at("output"), args.output_path);
  EXPECT_TRUE(fs::exists(args.output_path));
  if (summary.at("feasible").get<int>() > 0) {
    const nlohmann::json& best = summary.at("cheapest_feasible");
    const double thrust = best.at("values").at("design.thrust_N");
    EXPECT_EQ(best.at("total_cost"),
              SingleSizing({fmt::format("design.thrust_N={}", thrust)}).at("total_cost"));
  }
}

// Issue 14: the microsatellite a new user sized, over the user's own grid: no point is feasible,
// and the summary names D_r/e_p as failing everywhere with what drives it (with titanium its
// limit asks for p_i above the 200 bar MEOP); with the limit set from the tank's own analysis,
// the grid has feasible points, and --objective total_mass_kg picks the lightest of them.
TEST(SweepCommand, SummaryExplainsACriterionThatFailsEverywhereAndRanksByObjective) {
  SweepArgs args;
  args.scenario.path = COLDGAS_SOURCE_DIR "/scenarios/examples/microsat60.toml";
  args.scenario.json = true;
  args.vary = {"design.thrust_N=0.05:0.5:19", "design.stagnation_pressure_Pa=1e5:6e5:11"};
  args.threads = 1;
  args.progress = false;
  testing::internal::CaptureStdout();
  ASSERT_EQ(RunSweep(args), 0);
  const nlohmann::json none = nlohmann::json::parse(testing::internal::GetCapturedStdout());
  EXPECT_EQ(none.at("feasible"), 0);
  EXPECT_TRUE(none.at("best_feasible").is_null());
  bool named = false;
  for (const auto& c : none.at("criteria")) {
    if (c.at("name") != "max_diameter_to_thickness") {
      EXPECT_FALSE(c.contains("driver")) << c.at("name");
      continue;
    }
    named = true;
    EXPECT_TRUE(c.at("fails_everywhere").get<bool>());
    EXPECT_TRUE(HasText(c.at("driver"), "no design meets both"));
  }
  EXPECT_TRUE(named);

  args.scenario.overrides = {"limits.max_diameter_to_thickness=150"};
  args.objective = "total_mass_kg";
  testing::internal::CaptureStdout();
  ASSERT_EQ(RunSweep(args), 0);
  const nlohmann::json some = nlohmann::json::parse(testing::internal::GetCapturedStdout());
  ASSERT_GT(some.at("feasible").get<int>(), 1);
  EXPECT_EQ(some.at("objective"), "total_mass_kg");
  const Sweep sweep = SweepDesigns(args.scenario.path, args.scenario.overrides,
                                   {ParseSweepAxis(args.vary[0]), ParseSweepAxis(args.vary[1])}, {.threads = 1});
  double least = std::numeric_limits<double>::infinity();
  for (const SweepPoint& p : sweep.points) {
    if (p.feasible) least = std::min(least, p.design.total_mass_kg);
  }
  EXPECT_EQ(some.at("best_feasible").at("total_mass_kg").get<double>(), least);
  // cheapest_feasible stays the cheapest, whatever the objective (a name other tools read).
  EXPECT_LE(some.at("cheapest_feasible").at("total_cost").get<double>(),
            some.at("best_feasible").at("total_cost").get<double>());
}

}  // namespace
}  // namespace coldgas
