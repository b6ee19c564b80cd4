#pragma once
/// Design sweeps (`coldgas sweep`): the chapter-4 sizing over a grid of one or two scenario keys,
/// every point loaded, validated and sized as `coldgas size --set KEY=value` would, in parallel,
/// then written as the sweep file of docs/results-format.md (HDF5 or CSV).
/// The engine lives here so tests can compare a sweep with single sizing runs; RunSweep
/// (tools/commands.hpp) is the command around it.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tools/io/scenario.hpp"

namespace coldgas {

/// One varied key: `count` values spaced linearly from `low` to `high`, both included.
struct SweepAxis {
  std::string key;   // the full scenario key, "design.thrust_N"
  std::string name;  // its last part, the dataset name: "thrust_N"
  double low = 0.0;
  double high = 0.0;
  int count = 1;
  double Value(int i) const;  // the i-th value, i in [0, count)
};

/// Reads "KEY=LO:HI:N" (N >= 1 points, LO <= HI). Throws ScenarioError naming the key and value.
SweepAxis ParseSweepAxis(const std::string& spec);

/// One grid point. Where `solved`, `sizing` is the `coldgas size --json` object (SizingJson);
/// otherwise `error` says why: the loader rejected the value, or the model has no solution.
struct SweepPoint {
  std::vector<double> values;  // one per axis
  bool solved = false;
  bool feasible = false;  // solved and every design criterion passes
  std::string error;
  nlohmann::json sizing;
};

struct Sweep {
  Scenario scenario;               // the scenario as given, with the user's --set overrides
  std::vector<SweepAxis> axes;     // one or two
  std::vector<SweepPoint> points;  // row-major: the last axis varies fastest
  int threads = 1;                 // how many it ran on
  double wall_time_s = 0.0;
};

struct SweepOptions {
  int threads = 0;        // 0: std::thread::hardware_concurrency()
  bool progress = false;  // a progress bar on stderr when it is a terminal and the sweep is slow
};

/// Sizes every grid point of the scenario at `path` (with `overrides` applied before the varied
/// keys). The points are independent and stored by index, so the result does not depend on the
/// thread count. Throws ScenarioError for a bad scenario, bad axes, or when the loader rejects
/// every point (an unknown key, say); a point alone that fails is recorded, not thrown.
Sweep SweepDesigns(const std::string& path, const std::vector<std::string>& overrides,
                   const std::vector<SweepAxis>& axes, const SweepOptions& options);

/// One column of the sweep file: a varied key, a sized quantity, a flag, or the error text.
struct SweepColumn {
  std::string name;
  std::string unit;                // "1" for pure numbers and flags, "" for text
  std::string key;                 // the full scenario key, for a varied key only
  bool is_flag = false;            // 1/0, stored as integers
  bool is_text = false;            // `error`
  std::vector<double> numbers;     // one per point; NaN where not solved
  std::vector<std::string> texts;  // one per point, for is_text
};

/// The columns of the sweep file in their order: the varied keys, `solved`, `feasible`, every
/// numeric field of the size JSON's top level and `design` block, `pass_<criterion>` and
/// `margin_<criterion>` per criterion, `error`.
std::vector<SweepColumn> SweepColumns(const Sweep& sweep);

/// The sweep file as results-format.md's "Sweep file". Written under a temporary name and
/// renamed, so it is complete or absent.
void WriteSweepHdf5(const Sweep& sweep, const std::string& path);
void WriteSweepCsv(const Sweep& sweep, const std::string& path);

/// The JSON summary `coldgas sweep --json` prints: counts and the cheapest feasible point.
nlohmann::json SweepSummaryJson(const Sweep& sweep, const std::string& output_path);

}  // namespace coldgas
