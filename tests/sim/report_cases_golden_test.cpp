// The ten report cases (scenarios/inpe3638/case01-10.toml) replayed: every /corrections/ column of
// every row (sim/records.hpp CorrectionFields, the values the files store), hashed bit for bit
// (FNV-1a over the doubles' bytes), against the digests of the replay before it was restructured
// into blocks (issue 25; computed by the same code on commit c03f4a0, the one-file replay of
// sim/mission.cpp): the composed plant, simulator and profile reproduce it to the last bit. A change
// that moves the report cases on purpose changes these digests: say so, and print the new ones
// (the test prints every case's).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim {
namespace report_cases_golden_test {

/// FNV-1a (64 bit) over every column of every row, in order.
class DigestRecorder final : public MissionRecorder {
 public:
  void OnCorrection(const CorrectionRecord& row) override {
    for (const auto& field : CorrectionFields()) {
      const double value = field.value(row);
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &value, sizeof(double));
      for (unsigned char b : bytes) digest = (digest ^ b) * 1099511628211ULL;
    }
    ++rows;
  }
  std::uint64_t digest = 14695981039346656037ULL;
  int rows = 0;
};

constexpr std::uint64_t kBefore[10] = {0xf2b8a8e712cb5cb0ULL, 0x59cd77511fb86ddaULL, 0x135932165b4a8252ULL,
                                       0xa6578a7c9b986745ULL, 0xe92f64923aef50c1ULL, 0x5f06d2713f5e01f1ULL,
                                       0x1cfd988ed9513005ULL, 0xacc7eca024759427ULL, 0xd8e2e8670fed14b9ULL,
                                       0xd2386b2a0caa4488ULL};

/// Every report case with the overrides, each against its digest of kBefore.
void CheckEveryCase(const std::vector<std::string>& overrides) {
  for (int n = 1; n <= 10; ++n) {
    const std::string path = fmt::format("{}/scenarios/inpe3638/case{:02d}.toml", COLDGAS_SOURCE_DIR, n);
    const Scenario scenario = LoadScenario(path, overrides);
    const SizingResult design = SizeDesign(scenario);
    DigestRecorder recorder;
    ReplayMission(scenario, scenario.simulation, design, recorder);
    std::printf("case %02d: %d rows, digest 0x%016llxULL\n", n, recorder.rows,
                static_cast<unsigned long long>(recorder.digest));
    EXPECT_EQ(recorder.digest, kBefore[n - 1]) << path;
  }
}

TEST(ReportCasesGolden, TheReplayOfEveryReportCaseIsTheOneFileReplaysToTheBit) { CheckEveryCase({}); }

// Issue 22: valves that open and close in no time, no minimum on-time and no leak, given
// explicitly, are the report's instantaneous valves and leak-free tank, to the bit.
TEST(ReportCasesGolden, InstantaneousValvesAndNoLeakGivenAreTheReportsToTheBit) {
  CheckEveryCase({"thrusters.valve_opening_time_s=0", "thrusters.valve_closing_time_s=0", "thrusters.min_on_time_s=0",
                  "tank.leak_rate_scc_per_s=0"});
}

}  // namespace
}  // namespace coldgas::sim
