// The jobs the command line splits over MPI processes, without MPI (app/montecarlo_run.hpp,
// app/sweep_run.hpp): a split handed in that flies the runs (sizes the points) in uneven blocks,
// in order, gives the summary, the batches and the points one process gives, bit for bit (a
// run's numbers come from (seed, run) alone, a point's from its values alone, so no tolerance);
// a process that does not summarise gets no summary and makes no file; an abandoned split none.
// The split under mpirun itself: MonteCarloCommand.OneAndTwoMpiProcessesWriteTheSameRuns and the
// sweep's in cli_test.cpp.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/montecarlo_run.hpp"
#include "app/sweep_run.hpp"
#include "cli/sweep_wire.hpp"
#include "io/montecarlo_json.hpp"

namespace montecarlo_run_test {

using namespace coldgas;

const std::string kMonteCarloScenario = COLDGAS_SOURCE_DIR "/scenarios/montecarlo.toml";
const std::string kDefaultScenario = COLDGAS_SOURCE_DIR "/scenarios/default.toml";

/// 7 runs of 20 corrections (the engine's determinism does not need the whole schedule).
MonteCarloRequest SevenRuns() {
  return {{kMonteCarloScenario, std::nullopt, {"simulation.corrections=20"}}, 7, 3, 2};
}

/// Every field of a run, each double by its bits (a refused run's NaN equals itself).
std::vector<std::uint64_t> Fields(const studies::RunOutcome& run) {
  std::vector<std::uint64_t> bits;
  for (double v : run.values) bits.push_back(std::bit_cast<std::uint64_t>(v));
  for (double v : studies::OutcomeValues(run)) bits.push_back(std::bit_cast<std::uint64_t>(v));
  for (double v : studies::TimelineOutcomeValues(run)) bits.push_back(std::bit_cast<std::uint64_t>(v));
  for (double v : {run.max_supported_correction_error_deg}) bits.push_back(std::bit_cast<std::uint64_t>(v));
  for (int v : {run.redraws, run.dropout_correction, static_cast<int>(run.termination), run.failed_entry}) {
    bits.push_back(static_cast<std::uint64_t>(v));
  }
  return bits;
}

/// The JSON summary but for what says how it ran (wall time, processes, threads).
nlohmann::json SummaryOf(const MonteCarloOutcome& outcome) {
  nlohmann::json json = MonteCarloJson(outcome, "");
  for (const char* key : {"wall_time_s", "processes", "threads"}) json.erase(key);
  return json;
}

TEST(MonteCarloRun, RunsFlownInBlocksByASplitAreOneProcesssRuns) {
  std::vector<std::vector<std::uint64_t>> one, split;
  MonteCarloRequest request = SevenRuns();
  request.consumer_for = [&one](const Scenario&) -> RunBatchConsumer {
    return [&one](const std::vector<studies::RunOutcome>& batch) {
      for (const auto& run : batch) one.push_back(Fields(run));
    };
  };
  const MonteCarloOutcome alone = MonteCarloScenario(request);

  request.consumer_for = [&split](const Scenario&) -> RunBatchConsumer {
    return [&split](const std::vector<studies::RunOutcome>& batch) {
      for (const auto& run : batch) split.push_back(Fields(run));
    };
  };
  MonteCarloSplit three;  // as three processes' blocks of 3, 1 and 3 runs, gathered in run order
  three.processes = 3;
  three.own_runs = [](std::size_t) { return std::size_t{3}; };
  three.run_all = [](const MonteCarloStudy& study, const RunBatchConsumer& consume) {
    for (const auto& [first, count] : {std::pair{0, 3}, std::pair{3, 1}, std::pair{4, 3}}) {
      consume(FlyMonteCarloRuns(study, first, count, {}));
    }
    return true;
  };
  const MonteCarloOutcome blocks = MonteCarloScenario(request, three);

  ASSERT_TRUE(alone.summary && blocks.summary);
  EXPECT_FALSE(blocks.abandoned);
  ASSERT_EQ(one.size(), 7u);
  EXPECT_EQ(split, one);
  EXPECT_EQ(SummaryOf(blocks), SummaryOf(alone));
  EXPECT_EQ(blocks.processes, 3);
  EXPECT_EQ(blocks.threads, 2);  // ThreadsFor(its 3 runs, --threads 2)
  EXPECT_EQ(alone.processes, 1);
}

TEST(MonteCarloRun, AProcessThatDoesNotSummariseGetsNoSummaryAndMakesNoConsumer) {
  MonteCarloRequest request = SevenRuns();
  bool consumer_made = false;
  request.consumer_for = [&consumer_made](const Scenario&) -> RunBatchConsumer {
    consumer_made = true;
    return {};
  };
  std::size_t flown = 0;
  MonteCarloSplit rank1;
  rank1.processes = 2;
  rank1.summarizes = false;
  rank1.run_all = [&flown](const MonteCarloStudy& study, const RunBatchConsumer&) {
    flown = FlyMonteCarloRuns(study, 4, 3, {}).size();  // its part, sent to rank 0
    return true;
  };
  const MonteCarloOutcome part = MonteCarloScenario(request, rank1);
  EXPECT_EQ(flown, 3u);
  EXPECT_FALSE(part.summary);
  EXPECT_FALSE(part.abandoned);
  EXPECT_FALSE(consumer_made);

  MonteCarloSplit abandoned;  // another process failed
  abandoned.run_all = [](const MonteCarloStudy&, const RunBatchConsumer&) { return false; };
  const MonteCarloOutcome none = MonteCarloScenario(request, abandoned);
  EXPECT_TRUE(none.abandoned);
  EXPECT_FALSE(none.summary);
  EXPECT_TRUE(consumer_made);  // rank 0 made its file before the runs; it is dropped, never committed
}

TEST(SweepRun, PointsSizedInBlocksByASplitAreOneProcesssPoints) {
  const SweepRequest request{{kDefaultScenario, std::nullopt, {}},
                             {"design.thrust_N=0.4:2.0:5", "design.stagnation_pressure_Pa=2e5:8e5:3"}, 2};
  const SweepOutcome alone = SweepScenario(request);
  SweepSplit two;  // as two processes' blocks of 9 and 6 points, gathered in grid order
  two.processes = 2;
  two.own_points = [](std::size_t) { return std::size_t{9}; };
  two.size_all = [](const SweepStudy& study, std::vector<SweepPoint>& points) {
    points = SizeSweepPoints(study, 0, 9);
    for (SweepPoint& point : SizeSweepPoints(study, 9, study.points - 9)) points.push_back(point);
    return true;
  };
  const SweepOutcome blocks = SweepScenario(request, two);
  ASSERT_TRUE(alone.sweep && blocks.sweep);
  ASSERT_EQ(alone.sweep->points.size(), 15u);
  // Every member of every point (the bytes sent between processes: cli/sweep_wire.hpp).
  EXPECT_EQ(SweepPointsToBytes(blocks.sweep->points), SweepPointsToBytes(alone.sweep->points));
  EXPECT_EQ(blocks.sweep->processes, 2);
  EXPECT_EQ(blocks.sweep->threads, 2);

  SweepSplit rank1 = two;
  rank1.assembles = false;
  const SweepOutcome part = SweepScenario(request, rank1);
  EXPECT_FALSE(part.sweep);
  EXPECT_FALSE(part.abandoned);
  SweepSplit abandoned;
  abandoned.size_all = [](const SweepStudy&, std::vector<SweepPoint>&) { return false; };
  const SweepOutcome none = SweepScenario(request, abandoned);
  EXPECT_TRUE(none.abandoned);
  EXPECT_FALSE(none.sweep);
}

}  // namespace montecarlo_run_test
