#pragma once
/// The feed in the time domain: the pressure regulator and the feed line between the tank and the
/// nozzles (report sec. 2.3, ch. 4.1). The regulator holds the nozzle inlet at p_0b while the tank
/// is at or above p_f, the pressure the line needs to deliver p_0b (eq. 4.9: p_f/p_0b is the
/// line's stagnation-pressure ratio). Below p_f it has dropped out: the nozzles are fed straight
/// from the tank through the line, p_0 = p_tank / (p_f/p_0b).

#include <cstdint>

namespace coldgas {

/// How a jet is fed: through the regulator at p_0b, straight from the tank once the regulator
/// has dropped out, or not at all once the tank is exhausted. The codes are never renumbered.
enum class Feed : std::int8_t { kRegulated = 0, kUnregulated = 1, kExhausted = 2 };

struct FeedSystem {
  double regulated_pressure_Pa = 0.0;  // p_0b, held by the regulator
  double final_pressure_Pa = 0.0;      // p_f: the lowest tank pressure it holds p_0b from
  double line_ratio = 0.0;             // p_f/p_0b = p_0sr/p_0e of the line (eq. 4.9)
};

/// The nozzle inlet stagnation pressure p_0: p_0b regulated, p_tank/(p_f/p_0b) unregulated, 0 exhausted.
inline double NozzleInletPressure(const FeedSystem& feed, Feed state, double tank_pressure_Pa) {
  switch (state) {
    case Feed::kRegulated: return feed.regulated_pressure_Pa;
    case Feed::kUnregulated: return tank_pressure_Pa / feed.line_ratio;
    case Feed::kExhausted: return 0.0;
  }
  return 0.0;
}

/// How the feed can serve a jet from the tank's state: exhausted when the tank is empty or the
/// unregulated p_0 would be at or below the nozzle's cutoff pressure (no thrust), regulated at
/// p_tank >= p_f, otherwise unregulated.
inline Feed FeedFor(const FeedSystem& feed, double tank_pressure_Pa, bool tank_empty, double cutoff_pressure_Pa) {
  if (tank_empty) return Feed::kExhausted;
  if (tank_pressure_Pa >= feed.final_pressure_Pa) return Feed::kRegulated;
  if (tank_pressure_Pa / feed.line_ratio <= cutoff_pressure_Pa) return Feed::kExhausted;
  return Feed::kUnregulated;
}

/// The regulator's margin, p_tank/p_f - 1: it drops out where this falls through 0.
inline double RegulatorMargin(const FeedSystem& feed, double tank_pressure_Pa) {
  return tank_pressure_Pa / feed.final_pressure_Pa - 1.0;
}

/// The unregulated nozzle's margin to its cutoff, (p_0 - p_0c)/p_0b: the thrust vanishes where this
/// falls through 0.
inline double CutoffMargin(const FeedSystem& feed, double tank_pressure_Pa, double cutoff_pressure_Pa) {
  return (tank_pressure_Pa / feed.line_ratio - cutoff_pressure_Pa) / feed.regulated_pressure_Pa;
}

}  // namespace coldgas
