// The integrator's one-step phase (sim/ode_integrator.hpp): the phases crossed in their first
// step taken by the wrapper with ERKStep's own table, kernels and acceptance test, handing the
// phase to ARKODE wherever that step would not stand. It must change nothing: every replay here
// is compared with the same replay with every step taken by ARKODE itself
// (ReplayOptions::every_step_by_arkode), bit for bit in every field of every row, event and
// sample (the field tables of sim/records.hpp, as the files write them), in the result's
// numbers and in the integrator's counters. The variants cover what the replay does in a
// phase: the report's ten cases, the events through end of life (dropout inside a jet and at a
// jet's start, exhaustion), the stagnation mass flow, the disturbance torque, closed loop (its
// braking shadow), three axes with a free rest, and the reference gas with the isenthalpic
// regulator and the wall (a Newton start kept between right-hand sides: the scratch a phase
// handed back to ARKODE restores).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "tests/sim/replay_support.hpp"

namespace coldgas::sim {
namespace one_step_phase_test {

using replay_support::Replay;
using replay_support::Replayed;

/// The bits of a double (NaN patterns and the sign of zero included).
std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

template <typename Record>
void ExpectSameRecords(const std::vector<Record>& a, const std::vector<Record>& b,
                       std::span<const RecordField<Record>> fields, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const RecordField<Record>& field : fields) {
      ASSERT_EQ(Bits(field.value(a[i])), Bits(field.value(b[i])))
          << what << " " << i << " " << field.name << ": " << field.value(a[i]) << " vs " << field.value(b[i]);
    }
  }
}

/// Replays `name` with the overrides both ways; returns the default (one-step phases) replay.
Replayed ExpectTheSameReplay(const std::string& name, const std::vector<std::string>& overrides) {
  SCOPED_TRACE(name);
  ReplayOptions every_step;
  every_step.every_step_by_arkode = true;
  Replayed shortcut = Replay(name, overrides);
  const Replayed arkode = Replay(name, overrides, every_step);
  ExpectSameRecords(shortcut.recorder.rows, arkode.recorder.rows, CorrectionFields(), "row");
  ExpectSameRecords(shortcut.recorder.events, arkode.recorder.events, EventFields(), "event");
  ExpectSameRecords(shortcut.recorder.samples, arkode.recorder.samples, SampleFields(), "sample");
  const MissionResult& a = shortcut.result;
  const MissionResult& b = arkode.result;
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.corrections_simulated, b.corrections_simulated);
  EXPECT_EQ(a.corrections_supported, b.corrections_supported);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(Bits(a.max_correction_error_deg), Bits(b.max_correction_error_deg));
  EXPECT_EQ(Bits(a.end_of_life.pressure_Pa), Bits(b.end_of_life.pressure_Pa));
  EXPECT_EQ(Bits(a.wall.heat_to_gas_J), Bits(b.wall.heat_to_gas_J));
  EXPECT_EQ(Bits(a.wall.final_state.temperature_K), Bits(b.wall.final_state.temperature_K));
  EXPECT_EQ(a.counters.steps, b.counters.steps);
  EXPECT_EQ(a.counters.rhs_evaluations, b.counters.rhs_evaluations);
  EXPECT_EQ(a.counters.root_evaluations, b.counters.root_evaluations);
  EXPECT_EQ(a.counters.reinitialisations, b.counters.reinitialisations);
  EXPECT_EQ(b.counters.one_step_phases, 0);
  return shortcut;
}

TEST(OneStepPhase, TheReportCasesAreArkodesReplayToTheBit) {
  for (int n = 1; n <= 10; ++n) {
    const std::string name = "inpe3638/case" + std::string(n < 10 ? "0" : "") + std::to_string(n) + ".toml";
    const Replayed r = ExpectTheSameReplay(name, {});
    // The shortcut is taken: all but each ERKStep memory's first phase (jets, coasts) and the
    // single-correction cases' own (3 phases a correction, 2 memories).
    EXPECT_GE(r.result.counters.one_step_phases, 3 * r.result.corrections_simulated - 2) << name;
  }
}

// Through end of life: the regulator drops out inside a jet and at a jet's start, the tank runs
// out; those phases (a witness crossing) are ARKODE's, the others the shortcut's.
TEST(OneStepPhase, EventsThroughEndOfLifeAreArkodesReplay) {
  const Replayed r = ExpectTheSameReplay("default.toml", {"simulation.continue_until_depleted=true",
                                                          "simulation.disturbance_torque_Nm=1e-4"});
  EXPECT_FALSE(r.recorder.events.empty());
  EXPECT_GT(r.result.counters.one_step_phases, 0);
  ExpectTheSameReplay("default.toml", {"simulation.mass_flow=\"stagnation\"", "simulation.continue_until_depleted=true",
                                       "simulation.rewarming=\"relaxation\""});
}

TEST(OneStepPhase, ClosedLoopThreeAxesAndFreeRestAreArkodesReplay) {
  ExpectTheSameReplay("default.toml", {"simulation.control=\"closed_loop\"", "simulation.corrections=20",
                                       "simulation.disturbance_torque_Nm=1e-4"});
  // (A free rest of the default's interval is integrated for ~1e5 s: 100 s rests keep it short.)
  ExpectTheSameReplay("default.toml", {"simulation.attitude=\"three_axis\"", "simulation.rest_attitude=\"free\"",
                                       "simulation.corrections=5", "simulation.correction_interval_s=100",
                                       "simulation.disturbance_torque_Nm=1e-4"});
  ExpectTheSameReplay("default.toml", {"simulation.output=\"full\"", "simulation.corrections=5"});
}

TEST(OneStepPhase, ReferenceGasIsenthalpicWithTheWallIsArkodesReplay) {
  const Replayed r = ExpectTheSameReplay(
      "default.toml", {"gas.model=\"reference\"", "feed_line.regulator=\"isenthalpic\"",
                       "simulation.mass_flow=\"stagnation\"", "tank.heat_transfer=\"wall\"", "simulation.corrections=30"});
  EXPECT_GT(r.result.counters.one_step_phases, 0);
}

}  // namespace
}  // namespace coldgas::sim
