#pragma once
/// The recorder interface: what the replay reports, row by row, as it goes. The replay pushes
/// records (sim/records.hpp) into a MissionRecorder and keeps nothing itself, so memory does not
/// grow with the number of corrections; a sink that writes a file (io/result_file.*)
/// appends them in chunks. The recorders every caller needs (Null, Memory, Tee) are in
/// sim/recorders.hpp.

#include "sim/profiles/activity.hpp"
#include "sim/records.hpp"

namespace coldgas::sim {

/// The sink the replay streams into. Every method may throw (a full disk); the replay lets it through.
class MissionRecorder {
 public:
  virtual ~MissionRecorder() = default;
  virtual void OnCorrection(const CorrectionRecord& row) = 0;
  virtual void OnEvent(const EventRecord& /*event*/) {}
  /// Called only when the scenario asks for output = "full".
  virtual void OnSample(const Sample& /*sample*/) {}
  /// A timeline's hold or detumble over one window (sim/profiles/activity.hpp): its /hold/ days
  /// or its /detumble/ row.
  virtual void OnActivity(const ActivityOutcome& /*outcome*/) {}
};

}  // namespace coldgas::sim
