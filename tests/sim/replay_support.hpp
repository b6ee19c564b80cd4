#pragma once
// What the replay suites share: a scenario of the checkout, a recorder that keeps everything the
// replay streams, and a scenario file sized and replayed.
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"

namespace coldgas::sim::replay_support {

using sim::MemoryRecorder;

inline std::string ScenarioPath(const std::string& name) {
  return std::string(COLDGAS_SOURCE_DIR) + "/scenarios/" + name;
}

struct Replayed {
  Scenario scenario;
  SizingResult design;
  MemoryRecorder recorder;
  MissionResult result;
};

/// scenarios/NAME with the overrides, sized and replayed.
inline Replayed Replay(const std::string& name, const std::vector<std::string>& overrides = {},
                       const ReplayOptions& options = {}) {
  Replayed r;
  r.scenario = LoadScenario(ScenarioPath(name), overrides);
  r.design = SizeDesign(r.scenario);
  r.result = ReplayMission(r.scenario, r.scenario.simulation, r.design, r.recorder, options);
  return r;
}

}  // namespace coldgas::sim::replay_support
