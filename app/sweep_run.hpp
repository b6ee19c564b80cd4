#pragma once
/// `coldgas sweep` as a pipeline the command line and the Python module share (issue 25): read
/// the axes (KEY=LO:HI:N, one or two), load the scenario, refuse a timeline, size every grid
/// point (studies/sweep.hpp) and assemble the sweep. It prints nothing and writes no file.
///
/// The points are sized in this process, unless the caller hands in a split over processes
/// (SweepSplit: the command line under mpirun, cli/sweep_command.cpp, which alone knows MPI);
/// each point is what it is in whatever block it is sized. The sweep's summary, text and JSON:
/// io/sweep_summary.hpp; its file: io/sweep_file.hpp. The sweep and its points are
/// studies/sweep.hpp's types, which the front ends take from here as data (Sweep, SweepPoint,
/// SweepAxis).

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "studies/sweep.hpp"
#include "app/simulate_run.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

struct SweepRequest {
  ScenarioSource source;
  std::vector<std::string> vary;  // KEY=LO:HI:N, one or two
  int threads = 0;                // 0: all cores (the front ends check kThreadsArgument)
  /// Called on the calling thread while the points are sized, with the points done of all (a
  /// progress bar; Python's ^C check, whose throw stops the sweep). Empty: none.
  std::function<void(std::size_t done, std::size_t total)> progress = {};
  /// How a refusal of the scenario names the job (RequireNoTimeline): "coldgas sweep", Python's "sweep".
  std::string command = "coldgas sweep";
};

/// What every point is sized from, as a split over processes is handed it.
struct SweepStudy {
  const Scenario& scenario;
  const std::vector<SweepAxis>& axes;
  SweepOptions options;  // threads, the request's progress
  std::size_t points = 0;
};

/// Points [first, first + count) of the grid of `study`, sized in parallel, in grid order (studies::SweepBlock).
std::vector<SweepPoint> SizeSweepPoints(const SweepStudy& study, std::size_t first, std::size_t count);

/// How the points are sized. The default: every point in this process.
struct SweepSplit {
  int processes = 1;      // the processes the grid is split over (Sweep::processes)
  bool assembles = true;  // this process receives every point and assembles the sweep (rank 0)
  /// The points of `total` this process sizes itself (its threads are ThreadsFor them). Empty: all.
  std::function<std::size_t(std::size_t total)> own_points = {};
  /// Sizes every point of `study`, filling `points` with all of them in grid order on the process
  /// that assembles; false when the sweep was abandoned (another process failed and this one did
  /// not: it ends silently). Empty: the default.
  std::function<bool(const SweepStudy& study, std::vector<SweepPoint>& points)> size_all = {};
};

struct SweepOutcome {
  std::optional<Sweep> sweep;  // on the process that assembles; empty on the others and when abandoned
  bool abandoned = false;      // SweepSplit::size_all said so
};

/// "coldgas sweep: give one or two --vary KEY=LO:HI:N" unless `vary` has one or two; then each
/// axis read (ParseSweepAxis). Throws ScenarioError.
std::vector<SweepAxis> SweepAxesOf(const std::vector<std::string>& vary);

/// Throws what the axes, the loader and the grid's checks throw (ScenarioError), and what the
/// callbacks throw; a point alone that fails is recorded in the sweep, not thrown.
SweepOutcome SweepScenario(const SweepRequest& request, const SweepSplit& split = {});

}  // namespace coldgas
