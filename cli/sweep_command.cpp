// coldgas sweep: the chapter-4 sizing over a grid of one or two scenario keys (app/sweep_run.hpp),
// its summary (text or JSON, io/sweep_summary.hpp) and its file (io/sweep_file.hpp).

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <iostream>
#include <iterator>
#include <limits>
#include <vector>
#include <string>

#include "app/arguments.hpp"
#include "app/optimize_study.hpp"
#include "app/sweep_run.hpp"
#include "cli/commands.hpp"
#include "cli/processes.hpp"
#include "cli/sweep_wire.hpp"
#include "io/json_text.hpp"
#include "io/sweep_file.hpp"
#include "io/sweep_summary.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace {

using Clock = std::chrono::steady_clock;

void DrawProgress(std::size_t done, std::size_t total, double elapsed_s) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(kWidth * done / total);
  std::cerr << fmt::format("\rsweep [{}{}] {}/{} points, {:.1f} s", std::string(filled, '#'),
                           std::string(kWidth - filled, '.'), done, total, elapsed_s)
            << std::flush;
}

/// A progress bar on stderr, drawn once the sweep has taken a second, and closed at the end.
std::function<void(std::size_t, std::size_t)> SweepProgressBar() {
  const auto start = Clock::now();
  return [start, drawn = false](std::size_t done, std::size_t total) mutable {
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (elapsed_s > 1.0 || (drawn && done == total)) {
      DrawProgress(done, total, elapsed_s);
      drawn = true;
    }
    if (drawn && done == total) std::cerr << '\n';
  };
}

/// Every point of `study` over several processes (SweepSplit::size_all): each sizes its
/// contiguous block of the grid; rank 0 gathers the points (sweep_wire.hpp, bit for bit). As in
/// montecarlo, a process that throws must not leave the others waiting in the gather: the failing
/// one rethrows, the others return false (exit status 2, silently).
bool SizeOverProcesses(const SweepStudy& study, const Processes& processes, std::vector<SweepPoint>& points) {
  const std::size_t first = BlockStart(study.points, processes.rank, processes.size);
  const std::size_t count = BlockStart(study.points, processes.rank + 1, processes.size) - first;
  std::exception_ptr failure;
  try {
    points = SizeSweepPoints(study, first, count);
  } catch (...) {
    failure = std::current_exception();
  }
  const bool any_failed = AnyProcessFailed(failure != nullptr, processes);
  if (failure) std::rethrow_exception(failure);
  if (any_failed) return false;
  const auto buffers = GatherBytes(SweepPointsToBytes(points), processes);
  points.clear();
  for (const auto& buffer : buffers) {  // rank 0's: every block, in rank order
    std::vector<SweepPoint> block = SweepPointsFromBytes(buffer);
    points.insert(points.end(), std::make_move_iterator(block.begin()), std::make_move_iterator(block.end()));
  }
  return true;
}

}  // namespace

int RunSweep(const SweepArgs& args) {
  const MpiSession mpi;
  const Processes& processes = mpi.processes();
  if (args.vary.empty() || args.vary.size() > 2) {
    throw ScenarioError("coldgas sweep: give one or two --vary KEY=LO:HI:N");
  }
  const std::string& output = args.output_path;
  const bool hdf5 = output.ends_with(".h5") || output.ends_with(".hdf5");
  if (!output.empty() && !hdf5 && !output.ends_with(".csv")) {
    throw ScenarioError(
        fmt::format("-o {}: the sweep file must end in .h5, .hdf5 or .csv", output));
  }
  CheckIntegerArgument(kThreadsArgument, ArgumentSource::kCommandLine, args.threads);  // as Python's sweep()
  const OptimizeObjective objective = ParseObjective(args.objective);
  // The pipeline Python's sweep() calls (app/sweep_run.hpp); here its progress bar on rank 0 and
  // the split of the grid over the processes, each a contiguous block of it.
  SweepRequest request{{args.scenario.path, std::nullopt, args.scenario.overrides}, args.vary, args.threads};
  if (args.progress && processes.rank == 0 && isatty(STDERR_FILENO)) request.progress = SweepProgressBar();
  SweepSplit split;
  split.processes = processes.size;
  split.assembles = processes.rank == 0;
  split.own_points = [&processes](std::size_t total) {
    return BlockStart(total, processes.rank + 1, processes.size) - BlockStart(total, processes.rank, processes.size);
  };
  if (processes.size > 1) {
    split.size_all = [&processes](const SweepStudy& study, std::vector<SweepPoint>& points) {
      return SizeOverProcesses(study, processes, points);
    };
  }
  SweepOutcome outcome = SweepScenario(request, split);
  if (outcome.abandoned) return 2;
  if (!outcome.sweep) return 0;  // a rank above 0: its points are in rank 0's sweep
  const Sweep& sweep = *outcome.sweep;
  try {
    if (hdf5) WriteSweepHdf5(sweep, output, ObjectiveName(objective));
    if (!hdf5 && !output.empty()) WriteSweepCsv(sweep, output);
  } catch (const std::exception& error) {  // FileWriteError
    std::cerr << fmt::format("coldgas: error: {}\n", error.what());  // names the file and the reason
    return 1;
  }
  if (args.scenario.json) {
    std::cout << JsonText(SweepSummaryJson(sweep, output, objective), 2) << '\n';
  } else {
    std::cout << SweepSummaryText(sweep, output, objective);
  }
  return 0;
}

}  // namespace coldgas
