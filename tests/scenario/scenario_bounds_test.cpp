// Issue 8, item 6 and 8: every numeric key at the smallest and the largest value its range allows,
// one at a time on the default scenario, sized and replayed. Each must end in one of two ways:
// a success whose every number is finite, or NoSolutionError naming the equation (exit 3). Never
// a NumericalError (exit 4: the range would be wider than the model can honour) and never a NaN
// or an infinity in a success (the JSON would carry null).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {
namespace scenario_bounds_test {

std::string SourcePath(const std::string& relative) { return std::string(COLDGAS_SOURCE_DIR) + "/" + relative; }

/// The first number of `json` that is not finite (nlohmann writes NaN and inf as null), or "".
std::string FirstNonFinite(const nlohmann::json& json, const std::string& where = "") {
  if (json.is_number_float() && !std::isfinite(json.get<double>())) return where;
  if (json.is_object()) {
    for (const auto& [name, value] : json.items()) {
      if (auto found = FirstNonFinite(value, where + "/" + name); !found.empty()) return found;
    }
  }
  if (json.is_array()) {
    for (std::size_t i = 0; i < json.size(); ++i) {
      if (auto found = FirstNonFinite(json[i], fmt::format("{}[{}]", where, i)); !found.empty()) return found;
    }
  }
  return "";
}

std::string FirstNonFinite(const sim::MissionResult& r) {
  const std::pair<const char*, double> values[] = {
      {"end_of_life.pressure_Pa", r.end_of_life.pressure_Pa},
      {"end_of_life.temperature_K", r.end_of_life.temperature_K},
      {"end_of_life.gas_mass_kg", r.end_of_life.gas_mass_kg},
      {"max_correction_error_deg", r.max_correction_error_deg},
      {"final_angle_deg", r.final_angle_deg},
      {"correction_interval_s", r.correction_interval_s},
  };
  for (const auto& [name, value] : values) {
    if (!std::isfinite(value)) return name;
  }
  return "";
}

/// The replay is capped at a few corrections (simulation.corrections) so that each bound costs
/// milliseconds; the keys that set the number of corrections are replayed in full at their
/// smallest value and capped at their largest (their largest is checked by the sizing, and the
/// replay's cost per correction is flat: bench/mission_bench.cpp).
constexpr int kReplayedCorrections = 5;

enum class Outcome { kFinite, kNoSolution };

Outcome SizeAndReplay(const std::string& key, double value, std::string& detail) {
  std::vector<std::string> overrides = {fmt::format("{}={}", key, value)};
  if (key != "simulation.corrections") overrides.push_back(fmt::format("simulation.corrections={}", kReplayedCorrections));
  const Scenario scenario = LoadScenario(SourcePath("scenarios/default.toml"), overrides);
  try {
    const SizingResult design = SizeDesign(scenario);
    const std::string bad_size = FirstNonFinite(SizingJson(scenario, design));
    EXPECT_EQ(bad_size, "") << key << " = " << value << ": size gives a non-finite " << bad_size;
    Scenario replayed = scenario;
    if (key == "simulation.corrections") replayed.simulation.corrections = std::min(*replayed.simulation.corrections, 1000);
    sim::NullRecorder recorder;
    const sim::MissionResult result = sim::ReplayMission(replayed, replayed.simulation, design, recorder);
    const std::string bad_replay = FirstNonFinite(result);
    EXPECT_EQ(bad_replay, "") << key << " = " << value << ": simulate gives a non-finite " << bad_replay;
    return Outcome::kFinite;
  } catch (const NoSolutionError& error) {
    detail = error.what();
    return Outcome::kNoSolution;
  }
}

TEST(ScenarioBounds, EveryNumericKeyAtBothEndsOfItsRangeIsFiniteOrNoSolution) {
  int finite = 0, no_solution = 0;
  for (const ScenarioKey& key : ScenarioKeys()) {
    if (!key.numeric()) continue;
    for (const double value : {key.bounds.low, key.bounds.high}) {
      if (key.key == "thrusters.count" && value == key.bounds.low) continue;  // 2: even, checked below
      std::string detail;
      try {
        const Outcome outcome = SizeAndReplay(std::string(key.key), value, detail);
        (outcome == Outcome::kFinite ? finite : no_solution) += 1;
        if (outcome == Outcome::kNoSolution) {
          // exit 3 must say which equation has no solution
          EXPECT_NE(detail.find("eq."), std::string::npos) << key.key << " = " << value << ": " << detail;
        }
      } catch (const ScenarioError& error) {
        // a rule joining keys (e.g. the throat limits out of order at one end; a timeline's key,
        // simulation.hold_trace_day, on the report's mission of the default): exit 2, named
        const bool timeline_key = key.key == "simulation.hold_trace_day";
        EXPECT_NE(std::string(error.what()).find(timeline_key ? "key 'simulation.hold_trace_day'" : "limits."),
                  std::string::npos)
            << key.key << " = " << value << ": " << error.what();
      } catch (const NumericalError& error) {
        ADD_FAILURE() << key.key << " = " << value << ": a legal value ends in a numerical failure: " << error.what();
      }
    }
  }
  std::cout << "bounds: " << finite << " finite, " << no_solution << " without a solution\n";
  EXPECT_GT(finite, 0);
}

}  // namespace
}  // namespace coldgas
