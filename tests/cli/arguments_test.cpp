// The integer arguments' one table (app/arguments.hpp), which the commands and the Python
// functions both check (issue 20 item 20), and ParallelMap's stop when its progress callback throws
// (Python's ^C between Monte Carlo runs, item 17).

#include "app/arguments.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "studies/parallel_map.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace arguments_test {

std::string Refusal(const IntegerArgument& argument, ArgumentSource source, const std::string& text) {
  try {
    CheckIntegerArgument(argument, source, text);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "accepted";
}

TEST(IntegerArguments, TheRangeIsInclusiveAndTheTextStrict) {
  EXPECT_EQ(CheckIntegerArgument(kThreadsArgument, ArgumentSource::kCommandLine, "0"), 0u);
  EXPECT_EQ(CheckIntegerArgument(kThreadsArgument, ArgumentSource::kCommandLine, "4096"), 4096u);
  EXPECT_EQ(CheckIntegerArgument(kSeedArgument, ArgumentSource::kPython, "18446744073709551615"), UINT64_MAX);
  for (const char* text : {"-5", "4097", "", "1e2", "+3", " 3", "3 ", "0x10", "2.0", "99999999999999999999"}) {
    EXPECT_EQ(Refusal(kThreadsArgument, ArgumentSource::kCommandLine, text),
              std::string("--threads ") + text + ": expected an integer in [0, 4096]")
        << text;
  }
  EXPECT_EQ(Refusal(kSeedArgument, ArgumentSource::kPython, "18446744073709551616"),
            "seed=18446744073709551616: expected an integer in [0, 18446744073709551615]");
  EXPECT_EQ(Refusal(kRunsArgument, ArgumentSource::kPython, "0"), "runs=0: expected an integer in [1, 100000000]");
  EXPECT_EQ(Refusal(kRunsArgument, ArgumentSource::kCommandLine, "100000001"),
            "--runs 100000001: expected an integer in [1, 100000000]");
  EXPECT_EQ(Refusal(kReportRunsArgument, ArgumentSource::kCommandLine, "0"), "accepted");
}

TEST(PositiveNumbers, NaNZeroNegativeAndInfiniteAreRefused) {
  EXPECT_NO_THROW(CheckPositiveNumber("jet_flow", "tank_pressure_Pa=", 1e-300));
  for (const double value : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    EXPECT_THROW(CheckPositiveNumber("jet_flow", "tank_pressure_Pa=", value), ScenarioError) << value;
  }
  try {
    CheckPositiveNumber("properties", "--pressure-Pa ", -100000.0);
  } catch (const ScenarioError& error) {
    EXPECT_STREQ(error.what(), "properties: --pressure-Pa -100000: expected a number > 0");
  }
}

TEST(ParallelMapProgress, AThrowingProgressStopsTheWorkersAndIsRethrown) {
  // 2000 items of 1 ms on two threads take a second; the progress callback throws at its first
  // call (after 5 ms): the workers finish the items they hold and take no more.
  std::atomic<int> started{0};
  studies::ParallelOptions options;
  options.threads = 2;
  options.progress_interval = std::chrono::milliseconds(5);
  options.progress = [](std::size_t, std::size_t) { throw std::runtime_error("interrupted"); };
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_THROW(studies::ParallelMap(2000, options,
                                    [&started](std::size_t i) {
                                      ++started;
                                      std::this_thread::sleep_for(std::chrono::milliseconds(1));
                                      return i;
                                    }),
               std::runtime_error);
  EXPECT_LT(started.load(), 2000);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::milliseconds(900));
}

TEST(ParallelMapProgress, TheCallerIsWokenWhenTheItemsAreDone) {
  // With a progress interval of 10 s, a map of 4 instant items returns at once (it waited out
  // the interval before), with the results in order and a last call at the total.
  studies::ParallelOptions options;
  options.threads = 2;
  options.progress_interval = std::chrono::seconds(10);
  std::size_t last_done = 0;
  options.progress = [&last_done](std::size_t done, std::size_t) { last_done = done; };
  const auto begin = std::chrono::steady_clock::now();
  const auto results = studies::ParallelMap(4, options, [](std::size_t i) { return 10 * i; });
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(5));
  EXPECT_EQ(results, (std::vector<std::size_t>{0, 10, 20, 30}));
  EXPECT_EQ(last_done, 4u);
}

}  // namespace
}  // namespace coldgas
