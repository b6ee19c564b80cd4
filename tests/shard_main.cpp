// The test suites' main: GoogleTest's own (gtest_main.cc), and how CI splits a suite over
// processes (tools/test_all.sh, tests/CMakeLists.txt COLDGAS_TEST_SHARDS).
//
// COLDGAS_TEST_SHARD=i/n runs shard i of n: whole test suites, each suite in the order GoogleTest
// registered them given to the shard with the fewest tests so far. A suite's tests stay in one
// process, so what they share is made once: report_command_test.cpp's DefaultReport (a `coldgas
// report` of the default scenario) and assess_test.cpp's DefaultAssessment. GoogleTest's own
// sharding (GTEST_TOTAL_SHARDS) puts test k in shard k mod n, a suite's tests in as many
// processes, each making them again. COLDGAS_TEST_EXCLUDE holds filter patterns (GoogleTest's,
// ':'-separated) that no shard runs. Without COLDGAS_TEST_SHARD: GoogleTest's main, its
// --gtest_filter and environment as ever.

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

/// The filter of shard `index` of `count`: its suites' tests, less the excluded patterns; "-*" (no
/// test) for a shard that gets no suite.
std::string ShardFilter(int index, int count, const std::string& excluded) {
  const testing::UnitTest& unit = *testing::UnitTest::GetInstance();
  std::vector<int> tests(static_cast<std::size_t>(count), 0);
  std::string suites;
  for (int s = 0; s < unit.total_test_suite_count(); ++s) {
    const testing::TestSuite& suite = *unit.GetTestSuite(s);
    const auto fewest = std::min_element(tests.begin(), tests.end()) - tests.begin();
    tests[static_cast<std::size_t>(fewest)] += suite.total_test_count();
    if (fewest == index) suites += (suites.empty() ? "" : ":") + std::string(suite.name()) + ".*";
  }
  if (suites.empty()) return "-*";
  return excluded.empty() ? suites : suites + "-" + excluded;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (const char* shard = std::getenv("COLDGAS_TEST_SHARD")) {
    int index = -1, count = 0;
    if (std::sscanf(shard, "%d/%d", &index, &count) != 2 || count < 1 || index < 0 || index >= count) {
      std::fprintf(stderr, "COLDGAS_TEST_SHARD=%s: expected I/N with 0 <= I < N\n", shard);
      return 2;
    }
    const char* excluded = std::getenv("COLDGAS_TEST_EXCLUDE");
    GTEST_FLAG_SET(filter, ShardFilter(index, count, excluded != nullptr ? excluded : ""));
  }
  return RUN_ALL_TESTS();
}
