// Numbers on the command line (issue 20 item 13), as a user types them to the coldgas binary:
// every integer option (--seed, --runs, --threads, --grid, --starts) takes decimal digits only,
// within its range; anything else (out of range, empty, a sign on an unsigned value, a fraction,
// an exponent, spaces, hexadecimal) is bad input (exit 2) whose message echoes the text as given,
// in quotes, and prints the range as integers. The numbers of --free and --vary are echoed as
// given too, and a subnormal one (1e-320) is a finite number, refused only for its key's range.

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

namespace command_line_numbers_test {

struct RunResult {
  int status = -1;
  std::string output;
  std::string errors;
};

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream file(path);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

/// `coldgas ARGUMENTS` (a shell word list): exit status, standard output and error.
RunResult Coldgas(const std::string& arguments) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / fmt::format("coldgas_numbers_test_{}", ::getpid());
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
const std::string kMonteCarlo = std::string(COLDGAS_SOURCE_DIR) + "/scenarios/montecarlo.toml";

struct Refusal {
  std::string arguments;
  std::vector<std::string> said;  // each must be in the message
};

TEST(CommandLineNumbers, IntegerOptionsAreParsedStrictly) {
  const std::string mc = "montecarlo '" + kMonteCarlo + "' --no-progress ";
  // A report refused writes nothing; one accepted would not land in the current directory.
  const std::string report = fmt::format("report '{}' -o '{}' ", kDefault,
                                         (std::filesystem::temp_directory_path() /
                                          fmt::format("coldgas_numbers_test_{}_report.html", ::getpid()))
                                             .string());
  const std::string seed_range = "[0, 18446744073709551615]";
  const std::string runs_range = "[1, 100000000]";
  const std::vector<Refusal> refusals = {
      {mc + "--runs 2 --seed 18446744073709551616", {"--seed \"18446744073709551616\"", seed_range}},
      {mc + "--runs 2 --seed -1", {"--seed \"-1\"", seed_range}},
      {mc + "--runs 2 --seed 1e3", {"--seed \"1e3\"", seed_range}},
      {mc + "--runs 99999999999999999999", {"--runs \"99999999999999999999\"", runs_range}},
      {mc + "--runs ''", {"--runs \"\"", runs_range}},
      {mc + "--runs 0", {"--runs \"0\"", runs_range}},
      {mc + "--runs 1.5", {"--runs \"1.5\"", runs_range}},
      {mc + "--runs +5", {"--runs \"+5\"", runs_range}},
      {mc + "--runs 0x10", {"--runs \"0x10\"", runs_range}},
      {mc + "--runs ' 5'", {"--runs \" 5\"", runs_range}},
      {mc + "--runs 2 --threads 1e2", {"--threads \"1e2\"", "[0, 4096]"}},
      {mc + "--runs 2 --threads -1", {"--threads \"-1\"", "[0, 4096]"}},
      {report + "--runs ''", {"--runs \"\"", "[0, 100000000]"}},
      {report + "--seed 18446744073709551616", {"--seed \"18446744073709551616\"", seed_range}},
      {report + "--threads 4097", {"--threads \"4097\"", "[0, 4096]"}},
      {"sweep '" + kDefault + "' --vary design.thrust_N=0.4:2:3 --threads 99999999999", {"--threads \"99999999999\"", "[0, 4096]"}},
      {"optimize '" + kDefault + "' --grid 1001", {"--grid \"1001\"", "[0, 1000]"}},
      {"optimize '" + kDefault + "' --grid ''", {"--grid \"\"", "[0, 1000]"}},
      {"optimize '" + kDefault + "' --starts 0", {"--starts \"0\"", "[1, 100]"}},
      {"optimize '" + kDefault + "' --starts 101", {"--starts \"101\"", "[1, 100]"}},
      {"optimize '" + kDefault + "' --threads 2.0", {"--threads \"2.0\"", "[0, 4096]"}},
  };
  for (const Refusal& refusal : refusals) {
    const RunResult run = Coldgas(refusal.arguments);
    EXPECT_EQ(run.status, 2) << refusal.arguments << "\n" << run.errors;
    for (const std::string& part : refusal.said) {
      EXPECT_NE(run.errors.find(part), std::string::npos) << refusal.arguments << ": no '" << part << "' in\n"
                                                          << run.errors;
    }
    // The range as integers, never as floating-point text.
    EXPECT_EQ(run.errors.find(".000000"), std::string::npos) << run.errors;
  }
}

TEST(CommandLineNumbers, TheLargestSeedIsTakenAsGiven) {
  const RunResult run = Coldgas("montecarlo '" + kMonteCarlo + "' --runs 1 --seed 18446744073709551615 --json --no-progress -q");
  ASSERT_EQ(run.status, 0) << run.errors;
  EXPECT_EQ(nlohmann::json::parse(run.output)["seed"].get<std::uint64_t>(), 18446744073709551615ULL);
}

TEST(CommandLineNumbers, FreeAndVaryBoundsAreEchoedAsGivenAndSubnormalsAreFinite) {
  for (const std::string& arguments :
       {"optimize '" + kDefault + "' --free design.thrust_N=1e-320:2",
        "sweep '" + kDefault + "' --vary design.thrust_N=1e-320:2:3"}) {
    const RunResult run = Coldgas(arguments);
    EXPECT_EQ(run.status, 2) << arguments << "\n" << run.errors;
    EXPECT_NE(run.errors.find("design.thrust_N=1e-320:2"), std::string::npos) << run.errors;
    EXPECT_NE(run.errors.find("outside the range"), std::string::npos) << run.errors;  // a number, not "not a number"
    EXPECT_EQ(run.errors.find("9.99989e-321"), std::string::npos) << run.errors;
  }
  const RunResult reversed = Coldgas("optimize '" + kDefault + "' --free design.thrust_N=2.50:0.4");
  EXPECT_EQ(reversed.status, 2);
  EXPECT_NE(reversed.errors.find("LO 2.50"), std::string::npos) << reversed.errors;
}

}  // namespace
