// coldgas blowdown end to end, as a user runs it: the real binary on the Haque I1 scenario and on
// the default scenario's sized sphere; the JSON, the HDF5 file (datasets, units, attributes), the
// calibration (the same C_d as the library's, twice the same), and bad input (exit 2).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "models/sizing.hpp"
#include "sim/blowdown.hpp"
#include "io/blowdown_file.hpp"
#include "scenario/blowdown_scenario.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace blowdown_command_test {

namespace fs = std::filesystem;

const std::string kSource = COLDGAS_SOURCE_DIR;
const std::string kColdgas = COLDGAS_BINARY;
const std::string kHaque = kSource + "/scenarios/validation/haque1992_I1.toml";
const std::string kMeasured = kSource + "/tests/data/haque1992_I1_pressure.csv";

struct Outcome {
  int status = -1;
  std::string out;
  std::string errors;
};

class BlowdownCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           fmt::format("coldgas_blowdown_test_{}_{}", getpid(), ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }

  Outcome Run(const std::string& arguments) const {
    const int raw = std::system(fmt::format("'{}' blowdown {} >'{}' 2>'{}'", kColdgas, arguments, File("out.txt"),
                                            File("err.txt")).c_str());
    const auto read = [](const std::string& path) {
      std::ifstream in(path);
      std::ostringstream text;
      text << in.rdbuf();
      return text.str();
    };
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read(File("out.txt")), read(File("err.txt"))};
  }
  fs::path dir_;
};

std::vector<double> ReadDataset(const std::string& path, const std::string& name, std::string& unit) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << path;
  const hid_t dataset = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(dataset, 0) << name;
  const hid_t space = H5Dget_space(dataset);
  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  const hid_t attribute = H5Aopen(dataset, "unit", H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  std::string text(H5Tget_size(type), '\0');
  H5Aread(attribute, type, text.data());
  unit = text.c_str();
  H5Tclose(type);
  H5Aclose(attribute);
  H5Sclose(space);
  H5Dclose(dataset);
  H5Fclose(file);
  return values;
}

TEST_F(BlowdownCommand, WritesTheTimeSeriesWithUnits) {
  const Outcome run = Run(fmt::format("'{}' -o '{}' --json", kHaque, File("i1.h5")));
  ASSERT_EQ(run.status, 0) << run.errors;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["termination"], "end_time");
  EXPECT_EQ(json["discharge_coefficient"], 0.8);
  EXPECT_EQ(json["calibration"], nullptr);
  EXPECT_EQ(json["samples"], 1001);  // 0, 0.1, ..., 100 s
  const std::pair<const char*, const char*> columns[] = {
      {"time_s", "s"},           {"pressure_Pa", "Pa"}, {"gas_temperature_K", "K"}, {"wall_temperature_K", "K"},
      {"gas_mass_kg", "kg"},     {"mass_flow_kg_per_s", "kg/s"}};
  for (const auto& [name, expected_unit] : columns) {
    std::string unit;
    const std::vector<double> values = ReadDataset(File("i1.h5"), std::string("/timeseries/") + name, unit);
    EXPECT_EQ(values.size(), 1001u) << name;
    EXPECT_EQ(unit, expected_unit) << name;
  }
  std::string unit;
  const std::vector<double> pressure = ReadDataset(File("i1.h5"), "/timeseries/pressure_Pa", unit);
  EXPECT_NEAR(pressure.front() / 150e5, 1.0, 1e-12);  // p(rho(p_0, T_0), T_0): the inversion's 1e-12
  EXPECT_EQ(pressure.back(), json["final"]["pressure_Pa"].get<double>());
  // Only the file itself is left in the directory (the temporary was renamed).
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 3);  // i1.h5, out.txt, err.txt
}

TEST_F(BlowdownCommand, CalibratesAsTheLibraryDoesAndPrintsIt) {
  const Outcome first = Run(fmt::format("'{}' --calibrate '{}' --json", kHaque, kMeasured));
  ASSERT_EQ(first.status, 0) << first.errors;
  const nlohmann::json json = nlohmann::json::parse(first.out);
  const double cd = json["calibration"]["discharge_coefficient"].get<double>();
  EXPECT_EQ(json["discharge_coefficient"].get<double>(), cd);
  EXPECT_EQ(json["calibration"]["points"], 21);
  const PressureSeries measured = ReadPressureSeries(kMeasured);
  const sim::Calibration library = sim::CalibrateDischargeCoefficient(
      ResolveBlowdown(LoadBlowdownScenario(kHaque)), measured.time_s, measured.pressure_Pa);
  EXPECT_EQ(cd, library.discharge_coefficient);  // the same runs: bit for bit
  EXPECT_EQ(json["calibration"]["rms_relative_error"].get<double>(), library.rms_relative_error);
  // The readable report says the same.
  const Outcome text = Run(fmt::format("'{}' --calibrate '{}'", kHaque, kMeasured));
  ASSERT_EQ(text.status, 0) << text.errors;
  EXPECT_NE(text.out.find(fmt::format("C_d = {:.7f}", cd)), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("RMS pressure error"), std::string::npos) << text.out;
}

TEST_F(BlowdownCommand, TheSizedTankOfAMissionScenario) {
  const Outcome run = Run(fmt::format("'{}/scenarios/default.toml' --set blowdown.orifice_diameter_m=0.001 "
                                      "--set blowdown.end_time_s=2000 --json", kSource));
  ASSERT_EQ(run.status, 0) << run.errors;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["vessel"], "sized-sphere");
  EXPECT_EQ(json["termination"], "back_pressure");
  EXPECT_LT(json["final"]["pressure_Pa"].get<double>(), 1.02e5);
}

// Issue 23: the conducting wall of two layers (the KIT tank): the JSON names the wall, the file
// holds the inner and outer surfaces and the interface, each in K, the interface between them.
TEST_F(BlowdownCommand, TheConductingWallsSurfacesAndInterface) {
  const std::string kit = kSource + "/scenarios/validation/kit_helium_typeIV.toml";
  const Outcome run = Run(fmt::format("'{}' -o '{}' --json --set blowdown.end_time_s=60", kit, File("kit.h5")));
  ASSERT_EQ(run.status, 0) << run.errors;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["wall_model"], "conduction");
  EXPECT_EQ(json["wall_layers"], 2);
  EXPECT_EQ(json["wall_cells_per_layer"], 20);
  EXPECT_EQ(json["integrator"], "cvode-bdf");
  EXPECT_EQ(json["inner_convection"], "churchill-chu");
  EXPECT_GT(json["jacobian_rhs_evaluations"].get<long>(), 0);
  ASSERT_EQ(json["final"]["wall_interface_temperature_K"].size(), 1u);
  std::string unit;
  const std::vector<double> inner = ReadDataset(File("kit.h5"), "/timeseries/wall_inner_temperature_K", unit);
  EXPECT_EQ(unit, "K");
  const std::vector<double> outer = ReadDataset(File("kit.h5"), "/timeseries/wall_outer_temperature_K", unit);
  const std::vector<double> interface = ReadDataset(File("kit.h5"), "/timeseries/wall_interface_1_temperature_K", unit);
  EXPECT_EQ(unit, "K");
  ASSERT_EQ(inner.size(), 601u);
  EXPECT_EQ(inner.back(), json["final"]["wall_inner_temperature_K"].get<double>());
  EXPECT_EQ(interface.back(), json["final"]["wall_interface_temperature_K"][0].get<double>());
  EXPECT_LT(inner.back(), interface.back());  // cooled from the inside
  EXPECT_LT(interface.back(), outer.back());
  // The readable report names the layers.
  const Outcome text = Run(fmt::format("'{}' --set blowdown.end_time_s=20", kit));
  EXPECT_NE(text.out.find("wall: conduction (liner 7 mm, overwrap 17 mm; 20 cells a layer), Churchill-Chu"),
            std::string::npos) << text.out;
}

TEST_F(BlowdownCommand, TheSizedCopvTakesItsLinerAndOverwrapAsLayers) {
  const Outcome run = Run(fmt::format("'{}/scenarios/examples/copv_default.toml' --set blowdown.orifice_diameter_m=0.001 "
                                      "--set blowdown.end_time_s=100 --set blowdown.wall_model=conduction --json", kSource));
  ASSERT_EQ(run.status, 0) << run.errors;
  const nlohmann::json json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["wall_layers"], 2);
  const SizingResult design = SizeDesign(LoadScenario(kSource + "/scenarios/examples/copv_default.toml"));
  EXPECT_NEAR(json["wall_mass_kg"].get<double>() / design.tank_mass_kg, 1.0, 1e-12);  // the same shells
}

TEST_F(BlowdownCommand, BadWallLayersAreExitTwo) {
  const std::string cylinder = "[blowdown]\nvessel = \"cylinder\"\nlength_m = 1\ninner_diameter_m = 0.3\n"
                               "initial_pressure_Pa = 1e7\ninitial_temperature_K = 290\norifice_diameter_m = 0.001\n";
  std::ofstream(File("no_k.toml")) << cylinder << "[[blowdown.wall_layer]]\nthickness_m = 0.01\n"
                                   << "density_kg_per_m3 = 7800\nspecific_heat_J_per_kgK = 500\n";
  const Outcome no_k = Run(fmt::format("'{}'", File("no_k.toml")));
  EXPECT_EQ(no_k.status, 2);
  EXPECT_NE(no_k.errors.find(File("no_k.toml") + ":8: [[blowdown.wall_layer]] without "
                                                 "'blowdown.wall_layer.conductivity_W_per_mK': expected a number in (0, 10000]"),
            std::string::npos) << no_k.errors;
  std::ofstream(File("both.toml")) << cylinder << "wall_thickness_m = 0.01\n[[blowdown.wall_layer]]\nthickness_m = 0.01\n"
                                   << "density_kg_per_m3 = 7800\nspecific_heat_J_per_kgK = 500\nconductivity_W_per_mK = 45\n";
  const Outcome both = Run(fmt::format("'{}'", File("both.toml")));
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.errors.find("key 'blowdown.wall_thickness_m' is not allowed with [[blowdown.wall_layer]]"),
            std::string::npos) << both.errors;
  std::ofstream(File("thin.toml")) << cylinder << "[[blowdown.wall_layer]]\nthickness_m = -0.01\n"
                                   << "density_kg_per_m3 = 7800\nspecific_heat_J_per_kgK = 500\nconductivity_W_per_mK = 45\n";
  const Outcome thin = Run(fmt::format("'{}'", File("thin.toml")));
  EXPECT_EQ(thin.status, 2);
  EXPECT_NE(thin.errors.find(":9: key 'blowdown.wall_layer.thickness_m' = -0.01: expected a number in (0, 10]"),
            std::string::npos) << thin.errors;
  // The conducting wall of the wall_* keys needs their conductivity.
  std::ofstream(File("lumped_keys.toml")) << cylinder << "wall_thickness_m = 0.01\nwall_model = \"conduction\"\n";
  const Outcome keys = Run(fmt::format("'{}'", File("lumped_keys.toml")));
  EXPECT_EQ(keys.status, 2);
  EXPECT_NE(keys.errors.find("missing key 'blowdown.wall_conductivity_W_per_mK'"), std::string::npos) << keys.errors;
}

// The mission replay's conducting wall (issue 23 sec. 2) flies (simulate exit 0, the surfaces in
// --json's absence as in the records); its [[tank.wall_layer]] entries are bad input (exit 2)
// naming the file, the entry's line, the field and the value, and are refused with the lumped wall.
TEST_F(BlowdownCommand, TheMissionReplaysConductingWallFliesAndItsLayersAreChecked) {
  const auto status = [&](const std::string& command) {
    const int raw = std::system(fmt::format("'{}' {} >'{}' 2>'{}'", kColdgas, command, File("o.txt"), File("e.txt")).c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  const auto errors = [&] {
    std::ifstream in(File("e.txt"));
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string scenario = kSource + "/scenarios/default.toml";
  EXPECT_EQ(status(fmt::format("simulate '{}' -q --set tank.heat_transfer=wall --set tank.wall_model=conduction "
                               "--set simulation.corrections=2",
                               scenario)),
            0)
      << errors();
  EXPECT_EQ(status(fmt::format("size '{}' --set tank.wall_model=conduction", scenario)), 0);
  std::ifstream in(scenario);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  // A layer of negative thickness: its line is the field's, the file's last lines.
  std::ofstream(File("thin_layer.toml")) << text << "\n[[tank.wall_layer]]\nthickness_m = -0.001\n"
                                         << "density_kg_per_m3 = 7800\nspecific_heat_J_per_kgK = 500\nconductivity_W_per_mK = 45\n";
  EXPECT_EQ(status(fmt::format("simulate '{}' -q --set tank.heat_transfer=wall --set tank.wall_model=conduction",
                               File("thin_layer.toml"))),
            2);
  EXPECT_NE(errors().find(fmt::format("thin_layer.toml:{}: key 'tank.wall_layer.thickness_m' = -0.001: expected a number "
                                      "in (0, 10]",
                                      lines + 3)),
            std::string::npos)
      << errors();
  std::ofstream(File("no_k.toml")) << text << "\n[[tank.wall_layer]]\nthickness_m = 0.001\n"
                                   << "density_kg_per_m3 = 7800\nspecific_heat_J_per_kgK = 500\n";
  EXPECT_EQ(status(fmt::format("simulate '{}' -q --set tank.heat_transfer=wall --set tank.wall_model=conduction",
                               File("no_k.toml"))),
            2);
  EXPECT_NE(errors().find("without 'tank.wall_layer.conductivity_W_per_mK'"), std::string::npos) << errors();
  // The layers with the lumped wall: refused, naming the key and its line.
  std::ofstream(File("lumped_layer.toml")) << text << "\n[[tank.wall_layer]]\nthickness_m = 0.001\n"
                                           << "density_kg_per_m3 = 7800\nspecific_heat_J_per_kgK = 500\n"
                                           << "conductivity_W_per_mK = 45\n";
  EXPECT_EQ(status(fmt::format("simulate '{}' -q --set tank.heat_transfer=wall", File("lumped_layer.toml"))), 2);
  EXPECT_NE(errors().find(fmt::format("lumped_layer.toml:{}: key 'tank.wall_layer' is only allowed with "
                                      "'tank.wall_model' = \"conduction\"",
                                      lines + 2)),
            std::string::npos)
      << errors();
}

TEST_F(BlowdownCommand, BadInputIsExitTwoWithTheFileAndLine) {
  // A cylinder given in [blowdown] makes the mission sections unknown.
  const Outcome mission = Run(fmt::format("'{}' --set blowdown.vessel=cylinder", kSource + "/scenarios/default.toml"));
  EXPECT_EQ(mission.status, 2);
  EXPECT_NE(mission.errors.find("unknown section [gas]"), std::string::npos) << mission.errors;
  std::ofstream(File("no_orifice.toml")) << "[blowdown]\nvessel = \"sphere\"\ninner_diameter_m = 0.3\n"
                                            "initial_pressure_Pa = 1e7\ninitial_temperature_K = 290\n"
                                            "heat_transfer = \"adiabatic\"\n";
  const Outcome missing = Run(fmt::format("'{}'", File("no_orifice.toml")));
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.errors.find(File("no_orifice.toml") + ":1: missing key 'blowdown.orifice_diameter_m'"), std::string::npos)
      << missing.errors;

  std::ofstream(File("bad.csv")) << "time_s,pressure_Pa\n0,150e5\n0,140e5\n";
  const Outcome bad = Run(fmt::format("'{}' --calibrate '{}'", kHaque, File("bad.csv")));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.errors.find(File("bad.csv") + ":3: 0,140e5: expected times strictly increasing"), std::string::npos)
      << bad.errors;
  std::ofstream(File("header.csv")) << "t,p\n0,1\n";
  EXPECT_EQ(Run(fmt::format("'{}' --calibrate '{}'", kHaque, File("header.csv"))).status, 2);
  EXPECT_EQ(Run(fmt::format("'{}' --calibrate '{}'", kHaque, File("none.csv"))).status, 2);
  EXPECT_EQ(Run(fmt::format("'{}' -o '{}'", kHaque, dir_.string())).status, 2);  // -o a directory
}

// Issue 20 item 15: the measured CSV as real files come. A UTF-8 byte-order mark before the header
// is accepted (a spreadsheet's "CSV UTF-8" writes one; it was refused with a quoted header that
// looked identical); a NUL byte in a row is shown as \0 and the rest of the row still follows it
// (the message was cut there, C strings end at NUL); a row longer than 200 characters is cut in the
// message, which gives its length (a 50 MB row was echoed whole); "1e-320" is a finite number,
// a time (subnormal, not "not finite").
TEST_F(BlowdownCommand, ReadsTheMeasuredCsvAsRealFilesHaveIt) {
  const std::string rows = "0,15000000\n1,14000000\n";
  std::ofstream(File("bom.csv")) << "\xEF\xBB\xBFtime_s,pressure_Pa\n" << rows;
  const PressureSeries with_bom = ReadPressureSeries(File("bom.csv"));
  EXPECT_EQ(with_bom.time_s, (std::vector<double>{0.0, 1.0}));

  std::ofstream(File("nul.csv")) << "time_s,pressure_Pa\n" << rows << std::string("2,13\0" "00000 after the NUL\n", 26);
  try {
    ReadPressureSeries(File("nul.csv"));
    ADD_FAILURE() << "a NUL byte accepted";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();  // up to the first NUL, if one were left in it
    EXPECT_NE(message.find(File("nul.csv") + ":4: 2,13\\000000 after the NUL"), std::string::npos) << message;
  }
  const Outcome nul = Run(fmt::format("'{}' --calibrate '{}'", kHaque, File("nul.csv")));
  EXPECT_EQ(nul.status, 2);
  EXPECT_NE(nul.errors.find("after the NUL: expected two finite numbers"), std::string::npos) << nul.errors;

  std::ofstream(File("long.csv")) << "time_s,pressure_Pa\n" << rows << "3," << std::string(1 << 20, '7') << "x\n";
  try {
    ReadPressureSeries(File("long.csv"));
    ADD_FAILURE() << "a bad long row accepted";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    EXPECT_LT(message.size(), 600U) << message.substr(0, 600);
    EXPECT_NE(message.find("(1048579 characters)"), std::string::npos) << message;
    EXPECT_NE(message.find(File("long.csv") + ":4: 3,777"), std::string::npos) << message;
  }

  std::ofstream(File("subnormal.csv")) << "time_s,pressure_Pa\n0,15000000\n1e-320,14900000\n1,14000000\n";
  const PressureSeries subnormal = ReadPressureSeries(File("subnormal.csv"));
  ASSERT_EQ(subnormal.time_s.size(), 3U);
  EXPECT_EQ(subnormal.time_s[1], 1e-320);
}

}  // namespace
}  // namespace coldgas
