#pragma once
/// The arguments the commands and their Python functions share, checked by the same table and
/// functions (issue 20 item 20): an integer argument's range (--threads, --runs, --seed, --grid,
/// --starts) and a tank state's positivity. A message names the argument as the caller wrote it:
/// "--threads -5: expected an integer in [0, 4096]" on the command line, "threads=-5: ..." in
/// Python. Bad input throws ScenarioError (exit status 2).

#include <cstdint>
#include <string_view>

namespace coldgas {

/// An integer argument: its command-line option, its Python keyword and its range.
struct IntegerArgument {
  std::string_view option;   // "--threads"
  std::string_view keyword;  // "threads"
  std::uint64_t min;
  std::uint64_t max;
};

inline constexpr IntegerArgument kThreadsArgument{"--threads", "threads", 0, 4096};  // 0: all cores
/// montecarlo --runs: 28 bytes a run stay in memory (the summary's quantiles), 2.8 GB at the most.
inline constexpr IntegerArgument kRunsArgument{"--runs", "runs", 1, 100'000'000};
inline constexpr IntegerArgument kReportRunsArgument{"--runs", "runs", 0, 100'000'000};  // 0: none
inline constexpr IntegerArgument kSeedArgument{"--seed", "seed", 0, UINT64_MAX};
inline constexpr IntegerArgument kGridArgument{"--grid", "grid", 0, 1000};  // 0: by dimension; 1 refused
inline constexpr IntegerArgument kStartsArgument{"--starts", "starts", 1, 100};

/// Who gave the argument, for the message.
enum class ArgumentSource { kCommandLine, kPython };

/// How the argument reads in a message: "--threads -5" or "threads=-5" (`shown` as given).
std::string ArgumentText(const IntegerArgument& argument, ArgumentSource source, std::string_view shown);

/// The value of `text`, a decimal integer (an optional '-', digits, nothing else), if it is one in
/// the argument's range; else throws ScenarioError "<argument> <text>: expected an integer in
/// [min, max]". `shown` is what the message echoes (`text` when empty).
std::uint64_t CheckIntegerArgument(const IntegerArgument& argument, ArgumentSource source, std::string_view text,
                                   std::string_view shown = {});
/// The same for a value already read as an integer.
void CheckIntegerArgument(const IntegerArgument& argument, ArgumentSource source, long long value);

/// Throws ScenarioError "<command>: <argument><value>: expected a number > 0" unless `value` is a
/// finite number above 0: a pressure or a temperature (coldgas properties, Python's jet_flow).
/// `argument` is "--pressure-Pa " on the command line, "tank_pressure_Pa=" in Python.
void CheckPositiveNumber(std::string_view command, std::string_view argument, double value);

}  // namespace coldgas
