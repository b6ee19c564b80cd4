#pragma once
/// The continuous state the replay integrates and the discrete mode it switches between.
/// Only what the integrator integrates is state: the tank gas mass and temperature, the attitude
/// angle and rate about the maneuver axis. Pressure, thrust and mass flow are derived from it
/// (p = m R T / V) when asked, never integrated.

#include <cstdint>

namespace coldgas::sim {

/// Named indices into the state vector.
struct StateIndex {
  static constexpr int kGasMass = 0;         // m, tank gas mass [kg]
  static constexpr int kGasTemperature = 1;  // T, tank gas temperature [K]
  static constexpr int kAngle = 2;           // psi, attitude angle from the correction's start [rad]
  static constexpr int kRate = 3;            // omega, attitude rate [rad/s]
  static constexpr int kSize = 4;
};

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

/// How a jet is fed: through the regulator at p_0b, straight from the tank once the regulator
/// has dropped out (p_tank < p_f), or not at all once the tank is exhausted.
enum class Feed : std::int8_t { kRegulated = 0, kUnregulated = 1, kExhausted = 2 };

/// The discrete state: phase and feed.
struct Mode {
  Phase phase = Phase::kRest;
  Feed feed = Feed::kRegulated;
};

}  // namespace coldgas::sim
