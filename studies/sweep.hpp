#pragma once
/// Design sweeps (`coldgas sweep`): the chapter-4 sizing over a grid of one or two numeric
/// scenario keys. Every point is the scenario with the varied keys set through the schema
/// (scenario/scenario_schema.hpp), checked as the loader checks them, and sized, in parallel
/// (studies/parallel_map.hpp); the result does not depend on the thread count. The points carry
/// the typed sizing; the job (app/sweep_run.hpp), the sweep file (io/sweep_file.hpp) and the
/// summaries (io/sweep_summary.hpp) read it.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

struct ScenarioKey;

/// One varied key: `count` values spaced linearly from `low` to `high`, both included exactly.
struct SweepAxis {
  std::string key;   // the full scenario key, "design.thrust_N"
  std::string name;  // its last part, the dataset name: "thrust_N"
  double low = 0.0;  // in the key's file unit (as --set takes it)
  double high = 0.0;
  int count = 1;
  double Value(int i) const;  // the i-th value, i in [0, count): std::lerp, no overflow
};

/// The most points a sweep may have: each holds its sizing (about 1.5 KB), so 2e6 points are
/// about 3 GB. A larger grid is refused as bad input with its size.
inline constexpr std::size_t kMaxSweepPoints = 2'000'000;

/// Reads "KEY=LO:HI:N" (N >= 1 points, LO <= HI, a numeric key of the schema, both ends in its
/// range). Throws ScenarioError naming the key and value.
SweepAxis ParseSweepAxis(const std::string& spec);

/// One grid point. Where `solved`, `design` is its sizing; otherwise `error` says why: a value
/// the key does not take, a rule joining keys, or no solution of the model.
struct SweepPoint {
  std::vector<double> values;  // one per axis, in the key's file unit
  bool solved = false;
  bool feasible = false;  // solved and every design criterion passes
  bool refused = false;   // the scenario refused the values (bad input), rather than the model
  std::string error;
  SizingResult design;
};

struct Sweep {
  Scenario scenario;               // the scenario as given, with the user's --set overrides
  std::vector<SweepAxis> axes;     // one or two
  std::vector<SweepPoint> points;  // row-major: the last axis varies fastest
  int threads = 1;                 // how many it ran on (in each process, split over MPI)
  int processes = 1;               // how many processes it was split over (coldgas sweep under mpirun)
  double wall_time_s = 0.0;
};

struct SweepOptions {
  int threads = 0;  // 0: all cores
  /// Called on the calling thread while the points run (studies::ParallelOptions::progress).
  std::function<void(std::size_t done, std::size_t total)> progress = {};
};

/// `scenario` with the point's values of `axes` set, as `--set KEY=value` would set them; throws
/// ScenarioError when a value or the rules joining keys refuse it.
Scenario ScenarioAt(const Scenario& scenario, const std::vector<SweepAxis>& axes, const std::vector<double>& values);

/// Sizes every grid point of `scenario`. Throws ScenarioError for bad axes (or when every point
/// is refused as input); a point alone that fails is recorded, not thrown.
Sweep SweepDesigns(const Scenario& scenario, const std::vector<SweepAxis>& axes, const SweepOptions& options);

// SweepDesigns in its three steps, for a sweep split over processes (app/sweep_run.hpp
// SweepScenario, which the command line hands the split over its MPI processes):
/// The grid's point count, after checking the axes and options (throws ScenarioError).
std::size_t SweepPointCount(const std::vector<SweepAxis>& axes, const SweepOptions& options);
/// Points [first, first + count) of the grid, sized in parallel; each is what SweepDesigns gives
/// for it, whatever block it is sized in.
std::vector<SweepPoint> SweepBlock(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::size_t first,
                                   std::size_t count, const SweepOptions& options);
/// The sweep of every point, in grid order; ScenarioError when every point was refused.
Sweep AssembleSweep(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::vector<SweepPoint> points);

/// The cheapest feasible point (the first of equals), or nullptr.
const SweepPoint* CheapestFeasible(const Sweep& sweep);

}  // namespace coldgas
