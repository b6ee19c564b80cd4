#pragma once
/// The discrete mode the replay switches between: the phase of the correction and the feed.
/// The continuous state is the system's (sim/mission.cpp declares it from its blocks: the tank
/// gas mass and temperature, the attitude angle and rate about the maneuver axis, or in three axes
/// the rotation vector of the phase and the body rate, and with explicit nozzles the impulse); pressure,
/// thrust and mass flow are derived from it when asked, never integrated.

#include <cstdint>

#include "models/feed.hpp"

namespace coldgas::sim {

/// The phase of a correction (report sec. 2.1). The numeric codes are those of the HDF5
/// `/timeseries/phase` dataset (docs/results-format.md): never renumber.
enum class Phase : std::int8_t {
  kRest = 0,        // between corrections: the tank re-warms at constant volume
  kFirstJet = 1,    // +alpha for t_1: N_b/2 nozzles flow, the tank expands isentropically
  kCoast = 2,       // t_d: valves shut, nothing changes but the attitude
  kSecondJet = 3,   // -alpha for t_1
};

inline const char* PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kRest: return "rest";
    case Phase::kFirstJet: return "first_jet";
    case Phase::kCoast: return "coast";
    case Phase::kSecondJet: return "second_jet";
  }
  return "unknown";
}

/// How a jet is fed (models/feed.hpp).
using Feed = coldgas::Feed;

/// The discrete state: phase and feed.
struct Mode {
  Phase phase = Phase::kRest;
  Feed feed = Feed::kRegulated;
};

}  // namespace coldgas::sim
