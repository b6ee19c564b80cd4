// The coldgas binary (tools/main.cpp) as a user runs it: exit statuses and messages for bad input,
// and the help. Bad input stops at the scenario loader, so these tests do not depend on the sizing.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <nlohmann/json.hpp>

namespace cli_test {

struct RunResult {
  int status = -1;      // the exit status
  std::string output;   // standard output
  std::string errors;   // standard error
};

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream file(path);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

/// A folder of this test process's own, removed at the end of the test.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = std::filesystem::temp_directory_path() /
              fmt::format("coldgas_cli_test_{}_{}", ::getpid(), test->name());
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  /// Runs `coldgas ARGUMENTS` (a shell word list), after `launcher` if given (mpirun ...), and
  /// collects its exit status and output.
  RunResult Coldgas(const std::string& arguments, const std::string& launcher = "") const {
    const std::filesystem::path out = folder_ / "stdout.txt";
    const std::filesystem::path err = folder_ / "stderr.txt";
    // fmt, not "..." + std::string: GCC 12 warns wrongly on that (-Wrestrict, GCC bug 105329).
    const std::string command =
        fmt::format("{} '{}' {} >'{}' 2>'{}'", launcher, COLDGAS_BINARY, arguments, out.string(), err.string());
    const int raw = std::system(command.c_str());
    RunResult run;
    run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    run.output = ReadAll(out);
    run.errors = ReadAll(err);
    return run;
  }

  /// Writes `text` to a scenario file in the test's folder and returns its path.
  std::string WriteScenario(const std::string& name, const std::string& text) const {
    const std::filesystem::path path = folder_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  const std::string default_scenario_ = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml";
  std::filesystem::path folder_;
};

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_F(CliTest, BadScenarioFileExitsTwoNamingFileLineAndKey) {
  std::string text = ReadAll(default_scenario_);
  const std::string from = "heat_capacity_ratio = 1.4";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "heat_capacity_ratio = 0.9");
  const std::string path = WriteScenario("bad.toml", text);

  const RunResult run = Coldgas("size '" + path + "'");
  EXPECT_EQ(run.status, 2) << run.errors;
  EXPECT_TRUE(Contains(run.errors, "coldgas: error: " + path + ":")) << run.errors;
  EXPECT_TRUE(Contains(run.errors, "key 'gas.heat_capacity_ratio' = 0.9: expected a number in [1.01, 1.7]")) << run.errors;
  EXPECT_EQ(run.output, "");
}

TEST_F(CliTest, UnknownKeyInTheFileExitsTwoWithDidYouMean) {
  std::string text = ReadAll(default_scenario_);
  const std::string from = "length_m = 2.0";
  text.replace(text.find(from), from.size(), "lenght_m = 2.0");
  const std::string path = WriteScenario("typo.toml", text);

  const RunResult run = Coldgas("simulate '" + path + "' --json");
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(Contains(run.errors, "unknown key 'feed_line.lenght_m': did you mean 'feed_line.length_m'?"))
      << run.errors;
}

TEST_F(CliTest, UnknownSetKeyExitsTwo) {
  const RunResult run = Coldgas("size '" + default_scenario_ + "' --set design.trust_N=1.2");
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(Contains(run.errors, "--set design.trust_N=1.2: unknown key 'design.trust_N': did you mean "
                                   "'design.thrust_N'?"))
      << run.errors;
}

TEST_F(CliTest, BadSetValueExitsTwo) {
  const RunResult run = Coldgas("size '" + default_scenario_ + "' --json --set thrusters.count=3");
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(Contains(run.errors, "key 'thrusters.count' = 3")) << run.errors;
}

TEST_F(CliTest, MissingFileExitsTwoNamingIt) {
  const std::string path = (folder_ / "no_such_scenario.toml").string();
  const RunResult run = Coldgas("size '" + path + "'");
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(Contains(run.errors, path)) << run.errors;
}

// An -o that cannot be a file is bad input, found before any work: exit 2, nothing written.
TEST_F(CliTest, UnwritableOutputPathExitsTwoNamingIt) {
  const std::string scenario = fmt::format("'{}/scenarios/default.toml'", COLDGAS_SOURCE_DIR);
  const RunResult missing = Coldgas("simulate " + scenario + " -o /nonexistent_coldgas_dir/run.h5");
  EXPECT_EQ(missing.status, 2) << missing.errors;
  EXPECT_NE(missing.errors.find("/nonexistent_coldgas_dir"), std::string::npos) << missing.errors;
  const RunResult directory = Coldgas(fmt::format("sweep {} --vary design.thrust_N=0.5:1:2 -o '{}'", scenario, folder_.string()));
  EXPECT_EQ(directory.status, 2) << directory.errors;
  EXPECT_NE(directory.errors.find("is a directory"), std::string::npos) << directory.errors;
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  EXPECT_EQ(Coldgas("").status, 2);
  EXPECT_EQ(Coldgas("frobnicate").status, 2);
  EXPECT_EQ(Coldgas("size").status, 2);
  EXPECT_EQ(Coldgas("sweep '" + default_scenario_ + "'").status, 2);  // no --vary
  const RunResult run = Coldgas("size '" + default_scenario_ + "' --no-such-option");
  EXPECT_EQ(run.status, 2);
  EXPECT_TRUE(Contains(run.errors, "coldgas: error:")) << run.errors;
}

TEST_F(CliTest, HelpExitsZeroWithExamples) {
  const RunResult run = Coldgas("--help");
  EXPECT_EQ(run.status, 0);
  EXPECT_TRUE(Contains(run.output, "Examples:")) << run.output;
  EXPECT_TRUE(Contains(run.output, "coldgas size scenarios/default.toml --json"));
  EXPECT_TRUE(Contains(run.output, "coldgas simulate scenarios/default.toml -o run.h5"));
  EXPECT_TRUE(Contains(run.output, "coldgas sweep scenarios/default.toml --vary design.thrust_N=0.4:2.0:33"));
  for (const std::string command : {"size", "select", "simulate", "sweep"}) {
    const RunResult help = Coldgas(command + " --help");
    EXPECT_EQ(help.status, 0) << command;
    EXPECT_TRUE(Contains(help.output, "Examples:\n  coldgas " + command)) << help.output;
  }
}

TEST_F(CliTest, VersionExitsZero) {
  const RunResult run = Coldgas("--version");
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.output, std::string("coldgas ") + COLDGAS_VERSION + "\n");
}

// Issue 8, item 8: a correction interval shorter than one correction (the default's t_f is about
// 0.9 s) was exit 3 after the sizing; it is bad input, exit 2, named, and no file is started.
TEST_F(CliTest, CorrectionIntervalShorterThanOneCorrectionIsBadInput) {
  const std::string result = (folder_ / "run.h5").string();
  const RunResult run =
      Coldgas("simulate '" + default_scenario_ + "' -o '" + result + "' --set simulation.correction_interval_s=0.5");
  EXPECT_EQ(run.status, 2) << run.errors;
  EXPECT_TRUE(Contains(run.errors, "key 'simulation.correction_interval_s' = 0.5: expected at least one correction"))
      << run.errors;
  EXPECT_TRUE(Contains(run.errors, "(eq. 2.12)")) << run.errors;
  EXPECT_FALSE(std::filesystem::exists(result));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder_), std::filesystem::directory_iterator{}), 2)
      << "only stdout.txt and stderr.txt: no temporary left";
}

// Issue 11: `mpirun -n K coldgas sweep` splits the grid's points over the processes in blocks;
// rank 0 gathers them (CBOR, cli/sweep_wire.hpp) and writes the file one process writes:
// the CSV byte for byte (its numbers are the shortest texts that read back bit for bit) and the
// HDF5 file's every numeric /points/ dataset bit for bit, with the same JSON summary but for the
// counts of processes and threads and the wall time. 2 x 33 points: blocks of 33 each, the rank
// boundary between the grid's two rows; at 20 N the low pressures have no solution (a throat wider
// than the feed line), so solved points, unsolved points and their messages all cross.
TEST_F(CliTest, SweepOnOneAndTwoMpiProcessesWritesTheSameFile) {
#ifndef COLDGAS_HAVE_MPI
  GTEST_SKIP() << "built without MPI (COLDGAS_MPI off or libopenmpi-dev missing)";
#else
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun is not on PATH";
  // As root (CI) OpenMPI wants --allow-run-as-root, and on 2 cores shared with other jobs
  // --oversubscribe; OpenMPI's own allocations are never freed at exit, so leak detection is off
  // for this command (ASan and UBSan still check it), as in the montecarlo test.
  const std::string mpirun =
      "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -n 2";
  const std::string grid = fmt::format(
      "sweep '{}' --vary design.thrust_N=0.8:20:2 --vary design.stagnation_pressure_Pa=1e5:8e5:33 "
      "--threads 1 --no-progress --json",
      default_scenario_);
  for (const char* extension : {"csv", "h5"}) {
    const std::string one = (folder_ / fmt::format("one.{}", extension)).string();
    const std::string two = (folder_ / fmt::format("two.{}", extension)).string();
    const RunResult single = Coldgas(grid + " -o '" + one + "'");
    ASSERT_EQ(single.status, 0) << single.errors;
    const RunResult split = Coldgas(grid + " -o '" + two + "'", mpirun);
    ASSERT_EQ(split.status, 0) << split.errors;
    nlohmann::json a = nlohmann::json::parse(single.output), b = nlohmann::json::parse(split.output);
    EXPECT_EQ(a.at("processes"), 1);
    EXPECT_EQ(b.at("processes"), 2);
    EXPECT_GT(a.at("solved").get<int>(), 0);
    EXPECT_LT(a.at("solved").get<int>(), 66) << "the grid should hold points without a solution too";
    for (nlohmann::json* summary : {&a, &b}) {
      for (const char* varying : {"processes", "threads", "wall_time_s", "output"}) summary->erase(varying);
    }
    EXPECT_EQ(a, b);
    if (std::string(extension) == "csv") {
      EXPECT_EQ(ReadAll(one), ReadAll(two));
      continue;
    }
    const auto datasets = [](const std::string& path) {
      std::vector<std::pair<std::string, std::vector<unsigned char>>> all;
      const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      EXPECT_GE(file, 0) << path;
      const hid_t group = H5Gopen2(file, "/points", H5P_DEFAULT);
      H5G_info_t info{};
      H5Gget_info(group, &info);
      for (hsize_t i = 0; i < info.nlinks; ++i) {
        char name[256] = {};
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
        const hid_t dataset = H5Dopen2(group, name, H5P_DEFAULT);
        const hid_t type = H5Dget_type(dataset);
        std::vector<unsigned char> bytes;
        if (H5Tis_variable_str(type) <= 0) {  // the text column is compared in the CSV
          bytes.resize(static_cast<std::size_t>(H5Dget_storage_size(dataset)));
          H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
        }
        all.emplace_back(name, std::move(bytes));
        H5Tclose(type);
        H5Dclose(dataset);
      }
      H5Gclose(group);
      H5Fclose(file);
      return all;
    };
    const auto from_one = datasets(one);
    EXPECT_GT(from_one.size(), 40u);
    EXPECT_EQ(from_one, datasets(two));
  }
#endif
}

// A correction not supported says why in every output (sim::MissionResult::first_unsupported,
// io/simulate_json.cpp): the text's "first not supported" line, --json's first_unsupported and the
// result file's simulation_summary (the same JSON, io/result_file.cpp Commit). A closed loop whose
// braking overshoots at once (a disturbance of 1/10 of the couples' torque along the turn,
// tests/sim/mission_closed_loop_test.cpp for its closed form). The default design, all supported:
// no such key or line (the outputs as they were). Before: none of them said why (seen failing
// against the baseline binary: no key, no line).
TEST_F(CliTest, ACorrectionNotSupportedSaysWhyInEveryOutput) {
  const std::string overrides =
      "--set simulation.control=\"closed_loop\" --set simulation.corrections=2 --set simulation.disturbance_torque_Nm=0.08";
  const RunResult text = Coldgas(fmt::format("simulate '{}' {}", default_scenario_, overrides));
  ASSERT_EQ(text.status, 0) << text.errors;
  EXPECT_TRUE(Contains(text.output, "  first not supported            correction 1 stopped its turn at 1.15926515 deg"))
      << text.output;
  const std::string file = (folder_ / "run.h5").string();
  const RunResult json_run = Coldgas(fmt::format("simulate '{}' {} --json -o '{}'", default_scenario_, overrides, file));
  ASSERT_EQ(json_run.status, 0) << json_run.errors;
  const nlohmann::json json = nlohmann::json::parse(json_run.output);
  ASSERT_TRUE(json.contains("first_unsupported")) << json_run.output;
  const nlohmann::json& first = json["first_unsupported"];
  EXPECT_EQ(first["correction"], 1);
  EXPECT_GT(first["angle_error_deg"].get<double>(), 0.15);
  EXPECT_TRUE(Contains(first["reason"].get<std::string>(), "is 0.1 of the couples'")) << first["reason"];
  EXPECT_TRUE(Contains(text.output, first["reason"].get<std::string>()));
  std::string stored;
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  const hid_t attribute = H5Aopen(h5, "simulation_summary", H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  stored.resize(H5Tget_size(type));
  H5Aread(attribute, type, stored.data());
  stored.erase(stored.find_last_not_of('\0') + 1);
  H5Tclose(type);
  H5Aclose(attribute);
  H5Fclose(h5);
  EXPECT_EQ(nlohmann::json::parse(stored)["first_unsupported"], first);

  const RunResult fine = Coldgas(fmt::format("simulate '{}' --set simulation.corrections=2 --json", default_scenario_));
  ASSERT_EQ(fine.status, 0) << fine.errors;
  EXPECT_FALSE(nlohmann::json::parse(fine.output).contains("first_unsupported"));
}

}  // namespace cli_test
