// coldgas simulate with the real-gas keys, as a user runs it: the initial tank in the report and
// the JSON, exit status 2 for a gas without a reference equation, 3 for a start outside validity
// (every command alike: issue 20 item 11).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace real_gas_cli_test {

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
  EXPECT_EQ(cold.status, 3);
  EXPECT_NE(cold.errors.find("no solution: Span et al. (2000) nitrogen EOS: at t = 0, the tank gas"), std::string::npos)
      << cold.errors;
  EXPECT_NE(cold.errors.find("below the triple point (63.151 K)"), std::string::npos) << cold.errors;
}

// Issue 20 item 11: a start outside the equation of state's validity is one verdict for every
// command that replays (exit 3, no solution, as assess and properties say of it): the tank at 10 K
// (below nitrogen's triple point), the tank filled to p_i at 10 K, and the gas throttled at constant
// enthalpy from 1000 K to p_0b (no valid single-phase state there). These were exit 4 (simulate,
// report, export) and exit 0 with every run refused (montecarlo) before.
TEST(RealGasCli, AStartOutsideValidityIsNoSolutionForEveryCommand) {
  const std::string folder = std::filesystem::temp_directory_path() / fmt::format("coldgas_start_{}", ::getpid());
  std::filesystem::create_directories(folder);
  const std::string montecarlo = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/montecarlo.toml";
  const std::vector<std::string> commands = {
      "simulate '" + kDefault + "' -q -o '" + folder + "/run.h5'",
      "montecarlo '" + montecarlo + "' --runs 4 -q -o '" + folder + "/mc.h5'",
      "report '" + kDefault + "' --no-studies -o '" + folder + "/report.html'",
      "export basilisk '" + kDefault + "' -o '" + folder + "/thrusters.py'",
      "export gmat '" + kDefault + "' -o '" + folder + "/thrusters.script'",
      "assess '" + kDefault + "'",
  };
  const std::vector<std::string> starts = {
      "--set satellite.temperature_K=10",
      "--set satellite.temperature_K=10 --set tank.fill=pressure",
      "--set satellite.temperature_K=1000 --set feed_line.regulator=isenthalpic --set simulation.mass_flow=stagnation",
  };
  for (const std::string& command : commands) {
    for (const std::string& start : starts) {
      // The GMAT export fits the thrust and Isp against the tank pressure from the nozzle's closed
      // forms (app/exports.cpp); it never throttles the gas, so the third start is no
      // state it evaluates.
      if (command.starts_with("export gmat") && start.find("isenthalpic") != std::string::npos) continue;
      const RunResult run = Coldgas(command + " --set gas.model=reference " + start);
      EXPECT_EQ(run.status, 3) << command << " " << start << "\n" << run.errors;
      EXPECT_NE(run.errors.find("no solution: Span et al. (2000) nitrogen EOS"), std::string::npos)
          << command << " " << start << "\n" << run.errors;
      EXPECT_TRUE(std::filesystem::is_empty(folder)) << command << ": a file was left behind";
    }
  }
  std::filesystem::remove_all(folder);
}

}  // namespace
