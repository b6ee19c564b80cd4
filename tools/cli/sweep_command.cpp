// coldgas sweep: the chapter-4 sizing over a grid of one or two scenario keys (tools/sweep.hpp).

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "tools/cli/commands.hpp"
#include "tools/io/result_file.hpp"
#include "tools/io/scenario.hpp"
#include "tools/io/sizing_report.hpp"
#include "tools/io/sweep_file.hpp"
#include "tools/cli/sweep.hpp"

namespace coldgas {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ParseNumber(const std::string& text, const std::string& spec, const char* what) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw ScenarioError(fmt::format("--vary {}: {} \"{}\" is not a number", spec, what, text));
  }
  return value;
}

/// The shortest text that reads back as the same double; integral values without an exponent,
/// so an integer key ("mission.corrections=1000") reads them as integers.
std::string FormatValue(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return fmt::format("{:.0f}", value);
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string ReadFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ScenarioError(fmt::format("{}: cannot read the scenario file", path));
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// ---------------------------------------------------------------------------------------------
// The grid

/// Why a point failed, so a sweep the loader rejects everywhere can be reported as bad input.
enum class PointFailure { kNone, kRejectedByLoader, kNoSolution };

PointFailure SizePoint(const std::string& text, const std::string& path,
                       std::vector<std::string> overrides, const std::vector<SweepAxis>& axes,
                       SweepPoint& point) {
  for (std::size_t a = 0; a < axes.size(); ++a) {
    overrides.push_back(axes[a].key + "=" + FormatValue(point.values[a]));
  }
  Scenario scenario;
  try {
    scenario = ParseScenario(text, path, overrides);
  } catch (const ScenarioError& error) {
    point.error = error.what();
    return PointFailure::kRejectedByLoader;
  }
  try {
    const SizingResult design = SizeDesign(scenario);  // with its criteria evaluated
    point.sizing = SizingJson(scenario, design);
    point.feasible = design.passes_all();
    point.solved = true;
    return PointFailure::kNone;
  } catch (const NoSolutionError& error) {
    point.error = error.what();
  } catch (const NumericalError& error) {
    point.error = error.what();
  }
  return PointFailure::kNoSolution;
}

/// The grid points, row-major: the last axis varies fastest.
std::vector<SweepPoint> Grid(const std::vector<SweepAxis>& axes) {
  const int inner = axes.size() == 2 ? axes[1].count : 1;
  std::vector<SweepPoint> points(static_cast<std::size_t>(axes[0].count) * inner);
  for (std::size_t i = 0; i < points.size(); ++i) {
    points[i].values.push_back(axes[0].Value(static_cast<int>(i) / inner));
    if (axes.size() == 2) points[i].values.push_back(axes[1].Value(static_cast<int>(i) % inner));
  }
  return points;
}

void DrawProgress(std::size_t done, std::size_t total, double elapsed_s) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(kWidth * done / total);
  std::cerr << fmt::format("\rsweep [{}{}] {}/{} points, {:.1f} s", std::string(filled, '#'),
                           std::string(kWidth - filled, '.'), done, total, elapsed_s)
            << std::flush;
}

/// A progress bar on stderr while the workers run, once the sweep has taken a second.
void ShowProgress(const std::atomic<std::size_t>& done, const std::atomic<bool>& stop,
                  std::size_t total, Clock::time_point start) {
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  bool drawn = false;
  while (done < total && !stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (elapsed_s() > 1.0) {
      DrawProgress(done, total, elapsed_s());
      drawn = true;
    }
  }
  if (drawn) {
    DrawProgress(done, total, elapsed_s());
    std::cerr << '\n';
  }
}

/// A number of the size JSON (top level, then the design block), or NaN.
double NumberAt(const nlohmann::json& sizing, const std::string& name) {
  for (const auto* block : {&sizing, sizing.contains("design") ? &sizing["design"] : nullptr}) {
    if (block != nullptr && block->contains(name) && (*block)[name].is_number()) {
      return (*block)[name].get<double>();
    }
  }
  return kNaN;
}

// ---------------------------------------------------------------------------------------------
// Summaries

/// The solved, feasible point of least total cost (the first of equals), or nullptr.
const SweepPoint* CheapestFeasible(const Sweep& sweep) {
  const SweepPoint* cheapest = nullptr;
  for (const auto& point : sweep.points) {
    if (point.feasible && (cheapest == nullptr || NumberAt(point.sizing, "total_cost") <
                                                      NumberAt(cheapest->sizing, "total_cost"))) {
      cheapest = &point;
    }
  }
  return cheapest;
}

std::size_t CountIf(const Sweep& sweep, bool SweepPoint::*flag) {
  return static_cast<std::size_t>(std::count_if(sweep.points.begin(), sweep.points.end(),
                                                [&](const SweepPoint& p) { return p.*flag; }));
}

std::string SweepSummaryText(const Sweep& sweep, const std::string& output_path) {
  std::string text = fmt::format("sweep of {}\n", sweep.scenario.path);
  for (const auto& axis : sweep.axes) {
    text += fmt::format("  {:<34} {:g} to {:g} [{}], {} values\n", axis.key, axis.low, axis.high,
                        UnitFromName(axis.name), axis.count);
  }
  const std::size_t solved = CountIf(sweep, &SweepPoint::solved);
  text += fmt::format("  {} points: {} solved, {} feasible, {} without a solution\n",
                      sweep.points.size(), solved, CountIf(sweep, &SweepPoint::feasible),
                      sweep.points.size() - solved);
  if (const SweepPoint* best = CheapestFeasible(sweep)) {
    text += "cheapest feasible design:\n";
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      text += fmt::format("  {:<34} {:.6g} {}\n", sweep.axes[a].key, best->values[a],
                          UnitFromName(sweep.axes[a].name));
    }
    for (const char* name : {"total_cost", "firing_time_s", "initial_pressure_Pa",
                             "tank_diameter_m", "throat_diameter_m", "total_mass_kg"}) {
      text += fmt::format("  {:<34} {:.6g} {}\n", name, NumberAt(best->sizing, name),
                          UnitFromName(name));
    }
  } else {
    text += "no feasible design in the grid\n";
  }
  if (!output_path.empty()) text += fmt::format("written to {}\n", output_path);
  text +=
      fmt::format("{} points in {:.2f} s on {} thread{} ({:.0f} points/s)\n", sweep.points.size(),
                  sweep.wall_time_s, sweep.threads, sweep.threads == 1 ? "" : "s",
                  sweep.points.size() / std::max(sweep.wall_time_s, 1e-9));
  return text;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

double SweepAxis::Value(int i) const {
  if (count == 1) return low;
  if (i == count - 1) return high;
  return low + (high - low) * i / (count - 1);
}

SweepAxis ParseSweepAxis(const std::string& spec) {
  const std::size_t equals = spec.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ScenarioError(
        fmt::format("--vary {}: expected KEY=LO:HI:N, e.g. design.thrust_N=0.4:2.0:33", spec));
  }
  SweepAxis axis;
  axis.key = spec.substr(0, equals);
  axis.name = axis.key.substr(axis.key.rfind('.') + 1);
  std::vector<std::string> parts;
  std::istringstream range(spec.substr(equals + 1));
  for (std::string part; std::getline(range, part, ':');) parts.push_back(part);
  if (parts.size() != 3) {
    throw ScenarioError(fmt::format("--vary {}: the range of {} must be LO:HI:N", spec, axis.key));
  }
  axis.low = ParseNumber(parts[0], spec, "LO");
  axis.high = ParseNumber(parts[1], spec, "HI");
  const auto [end, error] =
      std::from_chars(parts[2].data(), parts[2].data() + parts[2].size(), axis.count);
  if (error != std::errc() || end != parts[2].data() + parts[2].size() || axis.count < 1) {
    throw ScenarioError(
        fmt::format("--vary {}: N \"{}\" of {} must be an integer >= 1", spec, parts[2], axis.key));
  }
  if (axis.low > axis.high) {
    throw ScenarioError(fmt::format("--vary {}: LO {:g} of {} is above HI {:g}", spec, axis.low,
                                    axis.key, axis.high));
  }
  if (axis.count == 1 && axis.low != axis.high) {
    throw ScenarioError(fmt::format("--vary {}: one point (N = 1) of {} cannot span {:g} to {:g}; "
                                    "give LO = HI, or N >= 2", spec, axis.key, axis.low, axis.high));
  }
  return axis;
}

Sweep SweepDesigns(const std::string& path, const std::vector<std::string>& overrides,
                   const std::vector<SweepAxis>& axes, const SweepOptions& options) {
  if (axes.empty() || axes.size() > 2) {
    throw ScenarioError("coldgas sweep: give one or two --vary KEY=LO:HI:N");
  }
  if (axes.size() == 2 && axes[0].name == axes[1].name) {
    throw ScenarioError(
        fmt::format("--vary {} and --vary {}: the two keys would share the "
                    "dataset name {}",
                    axes[0].key, axes[1].key, axes[0].name));
  }
  if (options.threads < 0) {
    throw ScenarioError(fmt::format("--threads {}: must be >= 0 (0: all cores)", options.threads));
  }
  const auto start = Clock::now();
  const std::string text = ReadFile(path);
  Sweep sweep;
  sweep.scenario = ParseScenario(text, path, overrides);  // a bad scenario fails the whole sweep
  sweep.axes = axes;

  sweep.points = Grid(axes);

  // A pool of workers takes the points in turn; each result goes to its own index.
  const std::size_t total = sweep.points.size();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  sweep.threads =
      static_cast<int>(std::min<std::size_t>(options.threads > 0 ? options.threads : cores, total));
  std::vector<PointFailure> failures(total, PointFailure::kNone);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr internal_error;  // a broken invariant: stops the sweep, rethrown below
  std::mutex internal_error_mutex;
  const auto work = [&] {
    for (std::size_t i = next++; i < total && !stop; i = next++) {
      try {
        failures[i] = SizePoint(text, path, overrides, axes, sweep.points[i]);
      } catch (...) {
        const std::lock_guard lock(internal_error_mutex);
        if (!internal_error) internal_error = std::current_exception();
        stop = true;
      }
      ++done;
    }
  };
  std::vector<std::thread> workers;
  for (int t = 0; t < sweep.threads; ++t) workers.emplace_back(work);

  if (options.progress && isatty(STDERR_FILENO)) ShowProgress(done, stop, total, start);
  for (auto& worker : workers) worker.join();
  if (internal_error) std::rethrow_exception(internal_error);

  // Every value rejected by the loader (an unknown or non-numeric key, say): bad input.
  if (std::all_of(failures.begin(), failures.end(),
                  [](PointFailure f) { return f == PointFailure::kRejectedByLoader; })) {
    std::string keys;
    for (const auto& axis : axes) keys += (keys.empty() ? "" : " and ") + axis.key;
    throw ScenarioError(fmt::format("--vary {}: every value was rejected, e.g.: {}", keys,
                                    sweep.points.front().error));
  }
  sweep.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return sweep;
}

nlohmann::json SweepSummaryJson(const Sweep& sweep, const std::string& output_path) {
  nlohmann::json summary;
  summary["scenario"] = sweep.scenario.path;
  summary["varied"] = nlohmann::json::array();
  for (const auto& axis : sweep.axes) {
    summary["varied"].push_back(
        {{"key", axis.key}, {"low", axis.low}, {"high", axis.high}, {"count", axis.count}});
  }
  summary["points"] = sweep.points.size();
  summary["solved"] = CountIf(sweep, &SweepPoint::solved);
  summary["feasible"] = CountIf(sweep, &SweepPoint::feasible);
  summary["cheapest_feasible"] = nullptr;
  if (const SweepPoint* best = CheapestFeasible(sweep)) {
    nlohmann::json values;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) values[sweep.axes[a].key] = best->values[a];
    summary["cheapest_feasible"] = {{"index", best - sweep.points.data()},
                                    {"values", values},
                                    {"total_cost", NumberAt(best->sizing, "total_cost")},
                                    {"sizing", best->sizing}};
  }
  summary["threads"] = sweep.threads;
  summary["wall_time_s"] = sweep.wall_time_s;
  summary["output"] = output_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(output_path);
  return summary;
}

int RunSweep(const SweepArgs& args) {
  if (args.vary.empty() || args.vary.size() > 2) {
    throw ScenarioError("coldgas sweep: give one or two --vary KEY=LO:HI:N");
  }
  const std::string& output = args.output_path;
  const bool hdf5 = output.ends_with(".h5") || output.ends_with(".hdf5");
  if (!output.empty() && !hdf5 && !output.ends_with(".csv")) {
    throw ScenarioError(
        fmt::format("-o {}: the sweep file must end in .h5, .hdf5 or .csv", output));
  }
  std::vector<SweepAxis> axes;
  for (const auto& spec : args.vary) axes.push_back(ParseSweepAxis(spec));

  const Sweep sweep = SweepDesigns(args.scenario.path, args.scenario.overrides, axes,
                                   SweepOptions{args.threads, args.progress});
  try {
    if (hdf5) WriteSweepHdf5(sweep, output);
    if (!hdf5 && !output.empty()) WriteSweepCsv(sweep, output);
  } catch (const std::exception& error) {  // FileWriteError
    std::cerr << fmt::format("coldgas sweep: cannot write {}: {}\n", output, error.what());
    return 1;
  }
  if (args.scenario.json) {
    std::cout << SweepSummaryJson(sweep, output).dump(2) << '\n';
  } else {
    std::cout << SweepSummaryText(sweep, output);
  }
  return 0;
}

}  // namespace coldgas
