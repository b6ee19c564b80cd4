// The HDF5 result file (C API). See result_file.hpp and docs/results-format.md.
#include "io/result_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <span>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "models/tank.hpp"
#include "sim/mission.hpp"
#include "io/hdf5_file.hpp"
#include "io/json_text.hpp"

namespace coldgas {

namespace {

constexpr hsize_t kCorrectionChunkRows = 4096;  // at most; see CorrectionChunkRows
constexpr hsize_t kTimeseriesChunkRows = 16384;
// zlib's fastest level: on the per-correction tables (shuffled float64) it compresses to 18.7 % of
// the raw size against 17.8 % at level 4, for half the instructions (4.9 k a correction instead
// of 9.7 k, callgrind, simulate -o of the default mission; bench/mission_bench.cpp).
constexpr unsigned kDeflateLevel = 1;

template <typename T>
void WriteScalar(Hdf5File& file, hid_t group, const std::string& name, hid_t file_type, hid_t memory_type, T value,
                 const std::string& unit) {
  Handle space(Check(H5Screate(H5S_SCALAR), "H5Screate", "create a scalar space"), H5Sclose);
  Handle dataset = file.CreateDataset(group, name, file_type, space.get());
  Check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, file.transfer(), &value), "H5Dwrite", "write dataset " + name);
  WriteStringAttribute(dataset.get(), "unit", unit);
}

/// The chunk of the per-correction tables: the power of two at or above the scheduled
/// corrections, from 256 to 4096 rows. HDF5 compresses whole chunks, the unwritten rows of the
/// last one as fill: a 4096-row chunk for the default 1000 corrections was 3/4 fill, and
/// compressing it 18 % of the whole process's instructions (bench/process_bench.sh).
hsize_t CorrectionChunkRows(int scheduled_corrections) {
  hsize_t rows = 256;
  while (rows < kCorrectionChunkRows && rows < static_cast<hsize_t>(std::max(scheduled_corrections, 1))) rows *= 2;
  return rows;
}

/// One extendible 1-D column, appended a chunk at a time.
class Column {
 public:
  /// `create` and `access`: the table's dataset creation (chunks, filters) and access properties.
  Column(Hdf5File& file, hid_t group, const std::string& name, hid_t file_type, bool integer, const std::string& unit,
         hsize_t chunk_rows, hid_t create, hid_t access)
      : name_(name), integer_(integer), chunk_rows_(chunk_rows), transfer_(file.transfer()) {
    const hsize_t initial = 0;
    const hsize_t maximum = H5S_UNLIMITED;
    Handle space(Check(H5Screate_simple(1, &initial, &maximum), "H5Screate_simple", "create a space"), H5Sclose);
    dataset_ = file.CreateDataset(group, name, file_type, space.get(), create, access);
    WriteStringAttribute(dataset_.get(), "unit", unit);
    if (integer_) integers_.reserve(chunk_rows_); else reals_.reserve(chunk_rows_);
  }

  hid_t id() const { return dataset_.get(); }
  void Push(double value) {
    reals_.push_back(value);
    if (reals_.size() >= chunk_rows_) Flush();
  }
  void PushInteger(std::int64_t value) {
    integers_.push_back(value);
    if (integers_.size() >= chunk_rows_) Flush();
  }

  /// Throws FileWriteError: it runs inside OnCorrection, OnEvent and OnSample too.
  void Flush() {
    const hsize_t count = integer_ ? integers_.size() : reals_.size();
    if (count == 0) return;
    const hsize_t size = written_ + count;
    Check(H5Dset_extent(dataset_.get(), &size), "H5Dset_extent", "extend " + name_);
    Handle file_space(Check(H5Dget_space(dataset_.get()), "H5Dget_space", "get the space of " + name_), H5Sclose);
    Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &written_, nullptr, &count, nullptr),
          "H5Sselect_hyperslab", "select in " + name_);
    Handle memory_space(Check(H5Screate_simple(1, &count, nullptr), "H5Screate_simple", "create a space"), H5Sclose);
    const herr_t status =
        integer_ ? H5Dwrite(dataset_.get(), H5T_NATIVE_INT64, memory_space.get(), file_space.get(), transfer_, integers_.data())
                 : H5Dwrite(dataset_.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), transfer_, reals_.data());
    Check(status, "H5Dwrite", "write " + name_);
    written_ = size;
    integers_.clear();
    reals_.clear();
  }
  bool Close() { return dataset_.Close(); }

 private:
  std::string name_;
  bool integer_;
  hsize_t chunk_rows_;
  hid_t transfer_;  // the file's (Hdf5File::transfer)
  hsize_t written_ = 0;
  Handle dataset_;
  std::vector<double> reals_;
  std::vector<std::int64_t> integers_;
};

/// One extendible N x width dataset of reals (the samples' vector fields), a chunk at a time.
class MatrixColumn {
 public:
  MatrixColumn(Hdf5File& file, hid_t group, const sim::RecordVectorField<sim::Sample>& field, hsize_t chunk_rows)
      : name_(field.name), width_(static_cast<hsize_t>(field.width)), chunk_rows_(chunk_rows) {
    const hsize_t initial[2] = {0, width_};
    const hsize_t maximum[2] = {H5S_UNLIMITED, width_};
    Handle space(Check(H5Screate_simple(2, initial, maximum), "H5Screate_simple", "create a space"), H5Sclose);
    Handle create(Check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", "create properties"), H5Pclose);
    const hsize_t chunk[2] = {chunk_rows_, width_};
    Check(H5Pset_chunk(create.get(), 2, chunk), "H5Pset_chunk", "chunk " + name_);
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      Check(H5Pset_shuffle(create.get()), "H5Pset_shuffle", "shuffle " + name_);
      Check(H5Pset_deflate(create.get(), kDeflateLevel), "H5Pset_deflate", "compress " + name_);
    }
    dataset_ = file.CreateDataset(group, name_, H5T_IEEE_F64LE, space.get(), create.get());
    WriteStringAttribute(dataset_.get(), "unit", field.unit);
    if (field.description != nullptr) WriteStringAttribute(dataset_.get(), "description", field.description);
    values_.reserve(chunk_rows_ * width_);
  }
  void Push(const sim::RecordVectorField<sim::Sample>& field, const sim::Sample& sample) {
    values_.resize(values_.size() + width_);
    field.values(sample, values_.data() + values_.size() - width_);
    if (values_.size() >= chunk_rows_ * width_) Flush();
  }
  void Flush() {
    const hsize_t rows = values_.size() / width_;
    if (rows == 0) return;
    const hsize_t size[2] = {written_ + rows, width_};
    Check(H5Dset_extent(dataset_.get(), size), "H5Dset_extent", "extend " + name_);
    Handle file_space(Check(H5Dget_space(dataset_.get()), "H5Dget_space", "get the space of " + name_), H5Sclose);
    const hsize_t start[2] = {written_, 0};
    const hsize_t count[2] = {rows, width_};
    Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), "H5Sselect_hyperslab",
          "select in " + name_);
    Handle memory_space(Check(H5Screate_simple(2, count, nullptr), "H5Screate_simple", "create a space"), H5Sclose);
    Check(H5Dwrite(dataset_.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, values_.data()),
          "H5Dwrite", "write " + name_);
    written_ += rows;
    values_.clear();
  }
  bool Close() { return dataset_.Close(); }

 private:
  std::string name_;
  hsize_t width_;
  hsize_t chunk_rows_;
  hsize_t written_ = 0;
  Handle dataset_;
  std::vector<double> values_;
};

hid_t IntegerFileType(sim::ColumnType type) {
  switch (type) {
    case sim::ColumnType::kInt8: return H5T_STD_I8LE;
    case sim::ColumnType::kInt32: return H5T_STD_I32LE;
    default: return H5T_STD_I64LE;
  }
}

/// Appends one record's row: each field's value to its column.
template <typename Record>
void Append(const std::vector<Column*>& columns, std::span<const sim::RecordField<Record>> fields, const Record& record) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const double value = fields[i].value(record);
    if (fields[i].type == sim::ColumnType::kReal) {
      columns[i]->Push(value);
    } else {
      columns[i]->PushInteger(static_cast<std::int64_t>(value));
    }
  }
}

/// A group of equal-length columns.
class Table {
 public:
  Table(Hdf5File& file, const std::string& group, hsize_t chunk_rows, bool compress)
      : file_(file), group_(MakeGroup(file.get(), group)), chunk_rows_(chunk_rows) {
    // One set of properties for all the table's columns.
    Check(H5Pset_chunk(create_.get(), 1, &chunk_rows), "H5Pset_chunk", "chunk " + group);
    if (compress && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      Check(H5Pset_shuffle(create_.get()), "H5Pset_shuffle", "shuffle " + group);
      Check(H5Pset_deflate(create_.get(), kDeflateLevel), "H5Pset_deflate", "compress " + group);
    }
    // Every chunk is written once, whole: a chunk cache would only hold memory (1 MB a dataset).
    Check(H5Pset_chunk_cache(access_.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0, H5D_CHUNK_CACHE_W0_DEFAULT),
          "H5Pset_chunk_cache", "set the chunk cache of " + group);
  }
  Column& Real(const std::string& name, const std::string& unit) {
    return columns_.emplace_back(file_, group_.get(), name, H5T_IEEE_F64LE, false, unit, chunk_rows_, create_.get(),
                                 access_.get());
  }
  Column& Integer(const std::string& name, hid_t file_type, const std::string& unit) {
    return columns_.emplace_back(file_, group_.get(), name, file_type, true, unit, chunk_rows_, create_.get(),
                                 access_.get());
  }
  /// One column per field of a record, in the table's order (sim/records.hpp).
  template <typename Record>
  std::vector<Column*> Columns(std::span<const sim::RecordField<Record>> fields) {
    std::vector<Column*> columns;
    for (const auto& field : fields) {
      Column& column = field.type == sim::ColumnType::kReal
                           ? Real(field.name, field.unit)
                           : Integer(field.name, IntegerFileType(field.type), field.unit);
      if (field.codes != nullptr) WriteStringAttribute(column.id(), "codes", field.codes);
      if (field.description != nullptr) WriteStringAttribute(column.id(), "description", field.description);
      columns.push_back(&column);
    }
    return columns;
  }
  hid_t group() const { return group_.get(); }
  void Flush() {
    for (auto& column : columns_) column.Flush();
  }
  bool Close() {
    bool ok = true;
    for (auto& column : columns_) ok = column.Close() && ok;
    return group_.Close() && ok;
  }

 private:
  Hdf5File& file_;
  Handle group_;
  hsize_t chunk_rows_;
  Handle create_{Check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", "create properties"), H5Pclose};
  Handle access_{Check(H5Pcreate(H5P_DATASET_ACCESS), "H5Pcreate", "create properties"), H5Pclose};
  std::deque<Column> columns_;  // a deque: the Column& handed out stay valid as it grows
};

/// The unit of a criterion's value and limit, from the criteria table (models/criteria.hpp).
std::string CriterionUnit(const std::string& criterion) {
  const CriterionSpec* spec = FindCriterionSpec(criterion);
  return spec != nullptr ? std::string(spec->unit) : "1";
}

/// /sizing/: one scalar dataset per number (and boolean, as 0/1) of the size JSON; nested objects
/// become subgroups (stations/tank/pressure_Pa), each criterion a subgroup named by it; strings
/// and lists of strings become attributes of their group.
void WriteJsonGroup(Hdf5File& file, hid_t group, const nlohmann::json& object, const std::string& unit_context) {
  for (const auto& [key, value] : object.items()) {
    if (value.is_object()) {
      Handle child = MakeGroup(group, key);
      WriteJsonGroup(file, child.get(), value, unit_context);
    } else if (value.is_array() && key == "criteria") {
      Handle criteria = MakeGroup(group, key);
      for (const auto& criterion : value) {
        const std::string name = criterion.value("name", std::string("criterion"));
        Handle child = MakeGroup(criteria.get(), name);
        nlohmann::json numbers = criterion;
        numbers.erase("name");
        WriteJsonGroup(file, child.get(), numbers, CriterionUnit(name));
      }
    } else if (value.is_array()) {
      std::string joined;
      for (const auto& item : value) {
        if (!joined.empty()) joined.push_back('\n');
        joined.append(item.is_string() ? item.get<std::string>() : JsonText(item));
      }
      WriteStringAttribute(group, key, joined);
    } else if (value.is_string()) {
      WriteStringAttribute(group, key, value.get<std::string>());
    } else if (value.is_boolean()) {
      WriteScalar<std::int8_t>(file, group, key, H5T_STD_I8LE, H5T_NATIVE_INT8, value.get<bool>() ? 1 : 0, "1");
    } else if (value.is_number_integer()) {
      WriteScalar<std::int64_t>(file, group, key, H5T_STD_I64LE, H5T_NATIVE_INT64, value.get<std::int64_t>(), UnitFromName(key));
    } else if (value.is_number()) {
      const bool criterion_value = !unit_context.empty() && (key == "value" || key == "limit" || key == "lower_limit" || key == "upper_limit");
      WriteScalar<double>(file, group, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value.get<double>(),
                          criterion_value ? unit_context : UnitFromName(key));
    } else if (value.is_null()) {
      WriteScalar<double>(file, group, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, std::numeric_limits<double>::quiet_NaN(),
                          UnitFromName(key));
    }
  }
}

}  // namespace

std::string UnitFromName(const std::string& name) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_kg_per_s", "kg/s"},     {"_m_per_s", "m/s"},   {"_kg_per_m3", "kg/m^3"}, {"_J_per_kgK", "J/(kg K)"},
      {"_deg_per_s", "deg/s"},   {"_kgm2", "kg m^2"},   {"_Nm", "N m"},           {"_Pa", "Pa"},
      {"_K", "K"},               {"_m2", "m^2"},        {"_m3", "m^3"},           {"_kg", "kg"},
      {"_deg", "deg"},           {"_rad", "rad"},       {"_days", "d"},           {"_s", "s"},
      {"_N", "N"},               {"_m", "m"},           {"_Ns", "N s"},
  };
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) return unit;
  }
  if (name == "total_cost") return "cost unit of [costs] (ORTN in the report)";
  return "1";
}

struct ResultFileWriter::Impl {
  explicit Impl(const std::string& path) : temporary(path) {}
  // Destroyed from the last: the tables' objects are closed first, then the file (its real close
  // last, see Hdf5File), then the temporary is removed unless committed.
  TemporaryFile temporary;
  std::unique_ptr<Hdf5File> file;
  std::unique_ptr<Table> corrections, closed_form, timeseries, events;
  std::unique_ptr<Table> hold, detumble;  // a timeline with a hold, with a detumble ([[maneuver]])
  std::unique_ptr<Table> hold_trace;      // simulation.hold_trace_day
  // Closed-form inputs (eq. 2.35-2.39)
  double initial_mass_kg = 0, mass_per_correction_kg = 0, initial_pressure_Pa = 0, initial_temperature_K = 0, k = 0;
  // One column per field of each record, in the order of its field table.
  std::vector<Column*> correction_columns, closed_form_columns, sample_columns, event_columns;
  std::vector<Column*> hold_columns, detumble_columns, hold_trace_columns;
  std::vector<Column*> slew_columns;  // a timeline: /corrections/entry, closed_form_gas_kg
  std::deque<MatrixColumn> sample_vectors;  // three axes: /timeseries/quaternion, body_rate_rad_per_s
  bool leak = false;  // tank.leak_rate_scc_per_s > 0: /corrections/leaked_gas_kg too
  bool conducting_wall = false;  // tank.wall_model = "conduction": the wall's surfaces too

  bool CloseVectors() {
    bool ok = true;
    for (auto& column : sample_vectors) ok = column.Close() && ok;
    return ok;
  }

  /// Closes every table, then the file; false when any close failed.
  bool CloseAll() {
    bool ok = CloseVectors();
    for (auto* table : {corrections.get(), closed_form.get(), timeseries.get(), events.get(), hold.get(), detumble.get(),
                        hold_trace.get()}) {
      if (table) ok = table->Close() && ok;
    }
    return (!file || file->Close()) && ok;
  }
};

ResultFileWriter::ResultFileWriter(const std::string& path, const Scenario& scenario, const SizingResult& design,
                                   const nlohmann::json& sizing_json)
{
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become FileWriteError, not stderr noise
  if (std::filesystem::path(path).filename().empty()) {
    throw FileWriteError(fmt::format("result file '{}': not a file name", path));
  }
  impl_ = std::make_unique<Impl>(path);  // on a throw below, its destructor removes the temporary
  try {
    Create(scenario, design, sizing_json);
  } catch (const FileWriteError& error) {
    impl_->CloseAll();
    throw impl_->temporary.Failure(error.what());
  }
}

void ResultFileWriter::Create(const Scenario& scenario, const SizingResult& design, const nlohmann::json& sizing_json) {
  Impl& m = *impl_;
  m.file = std::make_unique<Hdf5File>(m.temporary.path());
  m.initial_mass_kg = design.initial_gas_mass_kg;
  m.mass_per_correction_kg = design.gas_per_correction_kg;
  m.initial_pressure_Pa = design.initial_pressure_Pa;
  m.initial_temperature_K = scenario.satellite.temperature_K;
  m.k = scenario.gas.heat_capacity_ratio;
  Hdf5File& file = *m.file;
  WriteScenarioAttributes(file.get(), scenario.text, scenario.path, scenario.title, kResultSchemaVersion);
  {
    Handle sizing = MakeGroup(file.get(), "sizing");
    WriteJsonGroup(file, sizing.get(), sizing_json, "");
  }

  const hsize_t chunk_rows = CorrectionChunkRows(sim::ScheduledCorrections(scenario, scenario.simulation));
  m.corrections = std::make_unique<Table>(file, "corrections", chunk_rows, true);
  m.leak = scenario.tank.leak_rate_scc_per_s > 0.0;
  m.conducting_wall = HasConductingWall(scenario.tank);
  m.correction_columns = m.corrections->Columns(sim::CorrectionFields(m.leak, m.conducting_wall));
  if (!scenario.timeline.empty()) m.slew_columns = m.corrections->Columns(sim::TimelineSlewFields());
  m.closed_form = std::make_unique<Table>(file, "closed_form", chunk_rows, true);
  m.closed_form_columns = m.closed_form->Columns(sim::ClosedFormFields());
  WriteStringAttribute(m.closed_form->group(), "equations",
                       "eq. 2.35-2.39 of INPE-3638 at each n; NaN where m_i - n m_s <= 0 (no gas left in the closed form)");
  if (scenario.simulation.output == OutputLevel::kFull) {
    m.timeseries = std::make_unique<Table>(file, "timeseries", kTimeseriesChunkRows, true);
    m.sample_columns = m.timeseries->Columns(sim::SampleFields(m.conducting_wall));
    if (scenario.simulation.attitude == AttitudeModel::kThreeAxis) {
      for (const auto& field : sim::SampleVectorFields()) {
        m.sample_vectors.emplace_back(file, m.timeseries->group(), field, kTimeseriesChunkRows);
      }
    }
  }
  m.events = std::make_unique<Table>(file, "events", 256, false);
  m.event_columns = m.events->Columns(sim::EventFields());
  // A timeline's holds and detumbles (docs/results-format.md): only when it has them.
  const auto has = [&](ManeuverKind kind) {
    return std::any_of(scenario.timeline.begin(), scenario.timeline.end(), [&](const Maneuver& m) { return m.kind == kind; });
  };
  if (has(ManeuverKind::kHold)) {
    m.hold = std::make_unique<Table>(file, "hold", 1024, true);
    m.hold_columns = m.hold->Columns(sim::HoldDayFields(m.leak));
    if (scenario.simulation.hold_trace_day) {
      m.hold_trace = std::make_unique<Table>(file, "hold_trace", 1024, true);
      m.hold_trace_columns = m.hold_trace->Columns(sim::HoldTraceFields());
    }
  }
  if (has(ManeuverKind::kDetumble)) {
    m.detumble = std::make_unique<Table>(file, "detumble", 16, false);
    m.detumble_columns = m.detumble->Columns(sim::DetumbleFields(m.leak));
  }
}

ResultFileWriter::~ResultFileWriter() = default;  // Impl closes everything, then removes the temporary

const std::string& ResultFileWriter::temporary_path() const { return impl_->temporary.path(); }

void ResultFileWriter::OnCorrection(const sim::CorrectionRecord& row) {
  Impl& m = *impl_;
  try {
    Append(m.correction_columns, sim::CorrectionFields(m.leak, m.conducting_wall), row);
    if (!m.slew_columns.empty()) Append(m.slew_columns, sim::TimelineSlewFields(), row);
    Append(m.closed_form_columns, sim::ClosedFormFields(),
           sim::ClosedFormRow(row.index, m.initial_mass_kg, m.mass_per_correction_kg, m.initial_pressure_Pa,
                              m.initial_temperature_K, m.k));
  } catch (const FileWriteError& error) {
    throw m.temporary.Failure(error.what());
  }
}

void ResultFileWriter::OnEvent(const sim::EventRecord& event) {
  try {
    Append(impl_->event_columns, sim::EventFields(), event);
  } catch (const FileWriteError& error) {
    throw impl_->temporary.Failure(error.what());
  }
}

void ResultFileWriter::OnActivity(const sim::ActivityOutcome& outcome) {
  Impl& m = *impl_;
  try {
    if (outcome.kind == ManeuverKind::kHold && m.hold) {
      for (const sim::HoldDayRow& day : outcome.days) Append(m.hold_columns, sim::HoldDayFields(m.leak), day);
      if (m.hold_trace) {
        for (const sim::HoldTraceRow& row : outcome.trace) Append(m.hold_trace_columns, sim::HoldTraceFields(), row);
      }
    }
    if (outcome.kind == ManeuverKind::kDetumble && m.detumble) Append(m.detumble_columns, sim::DetumbleFields(m.leak), outcome);
  } catch (const FileWriteError& error) {
    throw m.temporary.Failure(error.what());
  }
}

void ResultFileWriter::OnSample(const sim::Sample& sample) {
  if (!impl_->timeseries) return;
  try {
    Append(impl_->sample_columns, sim::SampleFields(impl_->conducting_wall), sample);
    const auto fields = sim::SampleVectorFields();
    for (std::size_t i = 0; i < impl_->sample_vectors.size(); ++i) impl_->sample_vectors[i].Push(fields[i], sample);
  } catch (const FileWriteError& error) {
    throw impl_->temporary.Failure(error.what());
  }
}

void ResultFileWriter::Commit(const nlohmann::json& summary) {
  Impl& m = *impl_;
  try {
    for (auto* table : {m.corrections.get(), m.closed_form.get(), m.timeseries.get(), m.events.get(), m.hold.get(),
                        m.detumble.get(), m.hold_trace.get()}) {
      if (table) table->Flush();
    }
    for (auto& column : m.sample_vectors) column.Flush();
    WriteStringAttribute(m.file->get(), "simulation_summary", JsonText(summary));
    // The tank as the replay filled it (tank.fill, gas.model; docs/results-format.md).
    if (summary.contains("initial") && summary["initial"].is_object()) {
      const nlohmann::json& initial = summary["initial"];
      WriteRealAttribute(m.file->get(), "initial_pressure_Pa", initial.value("pressure_Pa", std::nan("")));
      WriteRealAttribute(m.file->get(), "initial_temperature_K", initial.value("temperature_K", std::nan("")));
      WriteRealAttribute(m.file->get(), "initial_gas_mass_kg", initial.value("gas_mass_kg", std::nan("")));
      for (const char* key : {"gas_model", "regulator", "tank_fill"}) {
        if (summary.contains(key)) WriteStringAttribute(m.file->get(), key, summary[key].get<std::string>());
      }
    }
    if (!m.CloseAll()) throw Hdf5Failure("H5Fclose", "close the file");
  } catch (const FileWriteError& error) {
    m.CloseAll();
    m.temporary.Remove();  // now, not when the writer goes
    throw m.temporary.Failure(error.what());
  }
  m.temporary.Commit();  // removes the temporary itself when it fails
}

}  // namespace coldgas
