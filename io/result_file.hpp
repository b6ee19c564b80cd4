#pragma once
/// The HDF5 result file of `coldgas simulate -o RESULT.h5` (docs/results-format.md):
/// root attributes, /sizing/ (one scalar dataset per number of the size JSON), /corrections/ and
/// /closed_form/ (one row per correction), /timeseries/ (output = "full"), /events/ (an addition:
/// one row per state event). Every dataset carries a `unit` attribute.
///
/// The writer is a MissionRecorder: the replay streams rows into it and it appends them to
/// chunked, extendible datasets a chunk at a time, so memory stays flat however long the
/// mission. The file is complete or absent: it is written under a temporary name in the same
/// directory and renamed by Commit(); if Commit() is never reached (an exception, a failed write)
/// the destructor removes the temporary.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "scenario/scenario.hpp"
#include "models/sizing.hpp"
#include "sim/recorder.hpp"
#include "io/output_file.hpp"

namespace coldgas {

inline constexpr int kResultSchemaVersion = 1;

class ResultFileWriter final : public sim::MissionRecorder {
 public:
  /// Creates the temporary file and writes the root attributes and /sizing/ (from `sizing_json`,
  /// the `coldgas size --json` object). Throws FileWriteError.
  ResultFileWriter(const std::string& path, const Scenario& scenario, const SizingResult& design,
                   const nlohmann::json& sizing_json);
  ~ResultFileWriter() override;
  ResultFileWriter(const ResultFileWriter&) = delete;
  ResultFileWriter& operator=(const ResultFileWriter&) = delete;

  void OnCorrection(const sim::CorrectionRecord& row) override;
  void OnEvent(const sim::EventRecord& event) override;
  void OnSample(const sim::Sample& sample) override;
  /// A timeline's hold (its days into /hold/) or detumble (a row of /detumble/).
  void OnActivity(const sim::ActivityOutcome& outcome) override;

  /// Flushes every table, stores `summary` (the simulate JSON) as the root attribute
  /// `simulation_summary`, closes the file and renames it into place. Throws FileWriteError
  /// (and then leaves no file).
  void Commit(const nlohmann::json& summary);

  const std::string& temporary_path() const;

 private:
  void Create(const Scenario& scenario, const SizingResult& design, const nlohmann::json& sizing_json);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The unit of a quantity from its name, by the naming convention of the formats
/// (`pressure_Pa` -> "Pa", `velocity_m_per_s` -> "m/s", a bare name -> "1").
std::string UnitFromName(const std::string& name);

}  // namespace coldgas
