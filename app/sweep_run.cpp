// The sweep pipeline of every front end (app/sweep_run.hpp).
#include "app/sweep_run.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "studies/parallel_map.hpp"
#include "scenario/scenario_schema.hpp"

namespace coldgas {

std::vector<SweepPoint> SizeSweepPoints(const SweepStudy& study, std::size_t first, std::size_t count) {
  return SweepBlock(study.scenario, study.axes, first, count, study.options);
}

std::vector<SweepAxis> SweepAxesOf(const std::vector<std::string>& vary) {
  if (vary.empty() || vary.size() > 2) throw ScenarioError("coldgas sweep: give one or two --vary KEY=LO:HI:N");
  std::vector<SweepAxis> axes;
  for (const std::string& spec : vary) axes.push_back(ParseSweepAxis(spec));
  return axes;
}

SweepOutcome SweepScenario(const SweepRequest& request, const SweepSplit& split) {
  const std::vector<SweepAxis> axes = SweepAxesOf(request.vary);
  const Scenario scenario = LoadScenarioFrom(request.source);
  RequireNoTimeline(scenario, request.command);
  SweepStudy study{scenario, axes, SweepOptions{request.threads, request.progress}, 0};
  study.points = SweepPointCount(axes, study.options);
  const auto start = std::chrono::steady_clock::now();
  SweepOutcome outcome;
  std::vector<SweepPoint> points;
  if (split.size_all) {
    outcome.abandoned = !split.size_all(study, points);
    if (outcome.abandoned || !split.assembles) return outcome;
  } else {
    points = SizeSweepPoints(study, 0, study.points);
  }
  Sweep& sweep = outcome.sweep.emplace(AssembleSweep(scenario, axes, std::move(points)));
  sweep.threads = studies::ThreadsFor(std::max<std::size_t>(split.own_points ? split.own_points(study.points) : study.points, 1), request.threads);
  sweep.processes = split.processes;
  sweep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace coldgas
