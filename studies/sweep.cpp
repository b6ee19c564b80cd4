// Design sweeps over typed scenarios (studies/sweep.hpp).
#include "studies/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "models/errors.hpp"
#include "studies/parallel_map.hpp"
#include "scenario/scenario_rules.hpp"
#include "scenario/scenario_schema.hpp"
#include "scenario/suggestions.hpp"

namespace coldgas {

namespace {

using Clock = std::chrono::steady_clock;

double ParseBound(const std::string& text, const std::string& spec, const char* what) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw ScenarioError(fmt::format("sweep axis {}: {} \"{}\" is not a number", spec, what, text));
  }
  return value;
}

/// The numeric key of the schema that `dotted` names, or a ScenarioError saying why not.
const ScenarioKey& NumericKey(const std::string& dotted, const std::string& spec) {
  const ScenarioKey* key = FindScenarioKey(dotted);
  if (key == nullptr) {
    std::vector<std::string> known;
    for (const ScenarioKey& k : ScenarioKeys()) {
      if (k.numeric()) known.emplace_back(k.key);
    }
    throw ScenarioError(fmt::format("sweep axis {}: unknown key '{}'{}", spec, dotted, DidYouMean(dotted, known, false)));
  }
  if (!key->numeric()) {
    throw ScenarioError(fmt::format("sweep axis {}: key '{}' is not numeric (it takes {}): only numeric keys can be varied",
                                    spec, dotted, key->Expectation()));
  }
  return *key;
}

/// The values of grid point `i` (row-major: the last axis varies fastest).
std::vector<double> PointValues(const std::vector<SweepAxis>& axes, std::size_t i) {
  const std::size_t inner = axes.size() == 2 ? static_cast<std::size_t>(axes[1].count) : 1;
  std::vector<double> values{axes[0].Value(static_cast<int>(i / inner))};
  if (axes.size() == 2) values.push_back(axes[1].Value(static_cast<int>(i % inner)));
  return values;
}

void SizePoint(const Scenario& base, const std::vector<SweepAxis>& axes, SweepPoint& point) {
  Scenario scenario;
  try {
    scenario = ScenarioAt(base, axes, point.values);
  } catch (const ScenarioError& error) {
    point.error = error.what();
    point.refused = true;
    return;
  }
  try {
    point.design = SizeDesign(scenario);  // with its criteria evaluated
    point.feasible = point.design.passes_all();
    point.solved = true;
  } catch (const NoSolutionError& error) {
    point.error = error.what();
  } catch (const NumericalError& error) {
    point.error = error.what();
  }
}

}  // namespace

double SweepAxis::Value(int i) const {
  if (count == 1) return low;
  return std::lerp(low, high, static_cast<double>(i) / (count - 1));  // exact at both ends
}

SweepAxis ParseSweepAxis(const std::string& spec) {
  const std::size_t equals = spec.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ScenarioError(fmt::format("sweep axis {}: expected KEY=LO:HI:N, e.g. design.thrust_N=0.4:2.0:33", spec));
  }
  SweepAxis axis;
  axis.key = spec.substr(0, equals);
  axis.name = axis.key.substr(axis.key.rfind('.') + 1);
  std::vector<std::string> parts;
  std::istringstream range(spec.substr(equals + 1));
  for (std::string part; std::getline(range, part, ':');) parts.push_back(part);
  if (parts.size() != 3) {
    throw ScenarioError(fmt::format("sweep axis {}: the range of {} must be LO:HI:N", spec, axis.key));
  }
  const ScenarioKey& key = NumericKey(axis.key, spec);
  axis.low = ParseBound(parts[0], spec, "LO");
  axis.high = ParseBound(parts[1], spec, "HI");
  const auto [end, error] = std::from_chars(parts[2].data(), parts[2].data() + parts[2].size(), axis.count);
  if (error != std::errc() || end != parts[2].data() + parts[2].size() || axis.count < 1) {
    throw ScenarioError(fmt::format("sweep axis {}: N \"{}\" of {} must be an integer from 1 to {}", spec, parts[2],
                                    axis.key, kMaxSweepPoints));
  }
  if (static_cast<std::size_t>(axis.count) > kMaxSweepPoints) {
    throw ScenarioError(fmt::format("sweep axis {}: {} points of {} are more than a sweep may have ({})", spec,
                                    axis.count, axis.key, kMaxSweepPoints));
  }
  if (axis.low > axis.high) {
    throw ScenarioError(fmt::format("sweep axis {}: LO {} of {} is above HI {}", spec, parts[0], axis.key, parts[1]));
  }
  if (axis.count == 1 && axis.low != axis.high) {
    throw ScenarioError(fmt::format("sweep axis {}: one point (N = 1) of {} cannot span {} to {}; "
                                    "give LO = HI, or N >= 2",
                                    spec, axis.key, parts[0], parts[1]));
  }
  for (int end = 0; end < 2; ++end) {  // LO and HI, each named as given
    if (!key.bounds.Contains(end == 0 ? axis.low : axis.high)) {
      throw ScenarioError(fmt::format("sweep axis {}: {} is outside the range of {}: expected {}", spec, parts[end],
                                      axis.key, key.Expectation()));
    }
  }
  return axis;
}

Scenario ScenarioAt(const Scenario& scenario, const std::vector<SweepAxis>& axes, const std::vector<double>& values) {
  std::vector<KeyValue> set;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (const auto refused = CheckKeyValue(*FindScenarioKey(axes[a].key), values[a])) {
      throw ScenarioError(fmt::format("{}: swept {}: {}", scenario.path, axes[a].key, *refused));
    }
    set.push_back({axes[a].key, values[a]});
  }
  Scenario point = WithValues(scenario, set);
  if (const auto broken = BrokenScenarioRule(point)) {
    throw ScenarioError(fmt::format("{}: the swept values: {}", scenario.path, broken->Text()));
  }
  return point;
}

std::size_t SweepPointCount(const std::vector<SweepAxis>& axes, const SweepOptions& options) {
  if (axes.empty() || axes.size() > 2) throw ScenarioError(fmt::format("a sweep varies one or two keys, not {}", axes.size()));
  if (axes.size() == 2 && axes[0].name == axes[1].name) {
    throw ScenarioError(fmt::format("swept {} and {}: the two keys would share the dataset name {}",
                                    axes[0].key, axes[1].key, axes[0].name));
  }
  if (options.threads < 0) {
    throw ScenarioError(fmt::format("threads {}: must be >= 0 (0: all cores)", options.threads));
  }
  const std::size_t total = static_cast<std::size_t>(axes[0].count) * (axes.size() == 2 ? axes[1].count : 1);
  if (total > kMaxSweepPoints) {
    throw ScenarioError(fmt::format("swept {} x {}: {} points are more than a sweep may have ({}, about 3 GB)",
                                    axes.front().key, axes.back().key, total, kMaxSweepPoints));
  }
  return total;
}

std::vector<SweepPoint> SweepBlock(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::size_t first,
                                   std::size_t count, const SweepOptions& options) {
  return studies::ParallelMap(count, {options.threads, options.progress}, [&](std::size_t i) {
    SweepPoint point;
    point.values = PointValues(axes, first + i);
    SizePoint(scenario, axes, point);
    return point;
  });
}

Sweep AssembleSweep(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::vector<SweepPoint> points) {
  if (std::all_of(points.begin(), points.end(), [](const SweepPoint& p) { return p.refused; })) {
    std::string keys;
    for (const auto& axis : axes) keys += (keys.empty() ? "" : " and ") + axis.key;
    throw ScenarioError(fmt::format("swept {}: every value was refused, e.g.: {}", keys, points.front().error));
  }
  Sweep sweep;
  sweep.scenario = scenario;
  sweep.axes = axes;
  sweep.points = std::move(points);
  return sweep;
}

Sweep SweepDesigns(const Scenario& scenario, const std::vector<SweepAxis>& axes, const SweepOptions& options) {
  const std::size_t total = SweepPointCount(axes, options);
  const auto start = Clock::now();
  Sweep sweep = AssembleSweep(scenario, axes, SweepBlock(scenario, axes, 0, total, options));
  sweep.threads = studies::ThreadsFor(total, options.threads);
  sweep.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return sweep;
}

const SweepPoint* CheapestFeasible(const Sweep& sweep) {
  const SweepPoint* cheapest = nullptr;
  for (const auto& point : sweep.points) {
    if (point.feasible && (cheapest == nullptr || point.design.total_cost < cheapest->design.total_cost)) {
      cheapest = &point;
    }
  }
  return cheapest;
}

}  // namespace coldgas
