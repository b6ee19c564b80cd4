// coldgas simulate with the real-gas keys, as a user runs it: the initial tank in the report and
// the JSON, exit status 2 for a gas without a reference equation, 4 for a state outside validity.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

struct RunResult {
  int status = -1;
  std::string output;
  std::string errors;
};

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream file(path);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

RunResult Coldgas(const std::string& arguments) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / fmt::format("coldgas_real_gas_cli_{}", ::getpid());
  std::filesystem::create_directories(folder);
  const std::string command = fmt::format("'{}' {} >'{}' 2>'{}'", COLDGAS_BINARY, arguments,
                                          (folder / "out").string(), (folder / "err").string());
  const int raw = std::system(command.c_str());
  RunResult run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.output = ReadAll(folder / "out");
  run.errors = ReadAll(folder / "err");
  std::filesystem::remove_all(folder);
  return run;
}

const std::string kDefault = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml";

TEST(RealGasCli, InitialTankIsPrintedAndInTheJson) {
  const RunResult text = Coldgas("simulate '" + kDefault + "' -q --set gas.model=reference --set simulation.corrections=2");
  ASSERT_EQ(text.status, 0) << text.errors;
  EXPECT_NE(text.output.find("tank at t = 0: p = 160.4607 bar, m = 2.02072 kg, T = 273.00 K (gas model \"reference\" "
                             "nitrogen, fill \"mass\", regulator \"isothermal\")"),
            std::string::npos)
      << text.output;
  const RunResult json = Coldgas("simulate '" + kDefault +
                                 "' --json -q --set gas.model=reference --set tank.fill=pressure --set simulation.corrections=2");
  ASSERT_EQ(json.status, 0) << json.errors;
  const nlohmann::json summary = nlohmann::json::parse(json.output);
  EXPECT_EQ(summary["gas_model"], "reference");
  EXPECT_EQ(summary["tank_fill"], "pressure");
  EXPECT_EQ(summary["regulator"], "isothermal");
  // Filled to the sized p_i = 159.2843 bar (1e-10 relative: tests/sim/real_gas_mission_test.cpp).
  EXPECT_NEAR(summary["initial"]["pressure_Pa"].get<double>() / 159.2843e5, 1.0, 1e-6);
  EXPECT_NEAR(summary["initial"]["gas_mass_kg"].get<double>(), 2.00721, 1e-5);
}

TEST(RealGasCli, ExitStatusesNameTheProblem) {
  const RunResult unknown = Coldgas("simulate '" + kDefault + "' -q --set gas.model=reference --set gas.name=xenon");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.errors.find("'gas.name' = \"xenon\", expected \"nitrogen\", \"helium\" or \"argon\""), std::string::npos)
      << unknown.errors;
  const RunResult cold = Coldgas("simulate '" + kDefault + "' -q --set gas.model=reference --set satellite.temperature_K=50");
  EXPECT_EQ(cold.status, 4);
  EXPECT_NE(cold.errors.find("numerical failure: the tank at t = 0"), std::string::npos) << cold.errors;
  EXPECT_NE(cold.errors.find("below the triple point (63.151 K)"), std::string::npos) << cold.errors;
}

}  // namespace
