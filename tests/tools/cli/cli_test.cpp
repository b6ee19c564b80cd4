// The coldgas binary (tools/main.cpp) as a user runs it: exit statuses and messages for bad input,
// and the help. Bad input stops at the scenario loader, so these tests do not depend on the sizing.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace {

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

  /// Runs `coldgas ARGUMENTS` (a shell word list) and collects its exit status and output.
  RunResult Coldgas(const std::string& arguments) const {
    const std::filesystem::path out = folder_ / "stdout.txt";
    const std::filesystem::path err = folder_ / "stderr.txt";
    // fmt, not "..." + std::string: GCC 12 warns wrongly on that (-Wrestrict, GCC bug 105329).
    const std::string command =
        fmt::format("'{}' {} >'{}' 2>'{}'", COLDGAS_BINARY, arguments, out.string(), err.string());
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

}  // namespace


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
