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
#include "app/simulate_run.hpp"
#include "io/hdf5_file.hpp"
#include "io/json_text.hpp"

namespace coldgas {

namespace result_file {

constexpr hsize_t kCorrectionChunkRows = 4096;  // at most; see CorrectionChunkRows
constexpr hsize_t kTimeseriesChunkRows = 16384;
// zlib's fastest level: on the per-correction tables (shuffled float64) it compresses to 18.7 % of
// the raw size against 17.8 % at level 4, for half the instructions (4.9 k a correction instead
// of 9.7 k, callgrind, simulate -o of the default mission; bench/mission_bench.cpp).
constexpr unsigned kDeflateLevel = 1;
constexpr std::size_t kMetadataCacheBytes = 32 * 1024;  // see FileAccess
// The chunk index's B-tree nodes hold 2 x 4 chunks instead of HDF5's 2 x 32 (H5Pset_istore_k): a
// table of the default mission has one chunk, and each node is allocated, cleared and kept at its
// full size (~10 KiB at 32). A 10^5-correction table (25 chunks of 4096 rows) is two levels deep.
constexpr unsigned kChunkIndexHalfNode = 4;
constexpr int kInMemoryCorrections = 20000;            // see InMemory
constexpr std::size_t kInMemoryIncrementBytes = 256 * 1024;  // the core driver's growth step

template <typename T>
void WriteScalar(Hdf5File& file, hid_t group, const std::string& name, hid_t file_type, hid_t memory_type, T value,
                 const std::string& unit) {
  Handle dataset = file.CreateDataset(group, name, file_type, file.scalar_space());
  Check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, file.transfer(), &value), "H5Dwrite", "write dataset " + name);
  WriteStringAttribute(file, dataset.get(), "unit", unit);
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
         hsize_t chunk_rows, hid_t create, ChunkWriter& chunks, bool compressed)
      : name_(name), file_type_(file_type), integer_(integer), compressed_(compressed), chunk_rows_(chunk_rows),
        chunks_(chunks) {
    const hsize_t initial = 0;
    const hsize_t maximum = H5S_UNLIMITED;
    Handle space(Check(H5Screate_simple(1, &initial, &maximum), "H5Screate_simple", "create a space"), H5Sclose);
    dataset_ = file.CreateDataset(group, name, file_type, space.get(), create);
    WriteStringAttribute(file, dataset_.get(), "unit", unit);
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

  /// Writes the rows pushed since the last flush as one chunk (a whole one but for the last).
  /// Throws FileWriteError: it runs inside OnCorrection, OnEvent and OnSample too.
  void Flush() {
    const hsize_t count = integer_ ? integers_.size() : reals_.size();
    if (count == 0) return;
    const hsize_t size = written_ + count;
    Check(H5Dset_extent(dataset_.get(), &size), "H5Dset_extent", "extend " + name_);
    if (integer_) {
      chunks_.Write(dataset_.get(), file_type_, H5T_NATIVE_INT64, &written_, chunk_rows_, integers_.data(), count,
                    compressed_, name_);
    } else {
      chunks_.Write(dataset_.get(), file_type_, H5T_NATIVE_DOUBLE, &written_, chunk_rows_, reals_.data(), count,
                    compressed_, name_);
    }
    written_ = size;
    integers_.clear();
    reals_.clear();
  }
  bool Close() { return dataset_.Close(); }

 private:
  std::string name_;
  hid_t file_type_;
  bool integer_;
  bool compressed_;  // shuffle + deflate
  hsize_t chunk_rows_;
  ChunkWriter& chunks_;
  hsize_t written_ = 0;  // always a multiple of chunk_rows_ until the last flush
  Handle dataset_;
  std::vector<double> reals_;
  std::vector<std::int64_t> integers_;
};

/// One extendible N x width dataset of reals (the samples' vector fields), a chunk at a time.
class MatrixColumn {
 public:
  MatrixColumn(Hdf5File& file, ChunkWriter& chunks, hid_t group, const sim::RecordVectorField<sim::Sample>& field,
               hsize_t chunk_rows)
      : name_(field.name), width_(static_cast<hsize_t>(field.width)), chunk_rows_(chunk_rows), chunks_(chunks) {
    const hsize_t initial[2] = {0, width_};
    const hsize_t maximum[2] = {H5S_UNLIMITED, width_};
    Handle space(Check(H5Screate_simple(2, initial, maximum), "H5Screate_simple", "create a space"), H5Sclose);
    Handle create(Check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", "create properties"), H5Pclose);
    const hsize_t chunk[2] = {chunk_rows_, width_};
    Check(H5Pset_chunk(create.get(), 2, chunk), "H5Pset_chunk", "chunk " + name_);
    compressed_ = H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0;
    if (compressed_) {
      Check(H5Pset_shuffle(create.get()), "H5Pset_shuffle", "shuffle " + name_);
      Check(H5Pset_deflate(create.get(), kDeflateLevel), "H5Pset_deflate", "compress " + name_);
    }
    dataset_ = file.CreateDataset(group, name_, H5T_IEEE_F64LE, space.get(), create.get());
    WriteStringAttribute(file, dataset_.get(), "unit", field.unit);
    if (field.description != nullptr) WriteStringAttribute(file, dataset_.get(), "description", field.description);
    values_.reserve(chunk_rows_ * width_);
  }
  void Push(const sim::RecordVectorField<sim::Sample>& field, const sim::Sample& sample) {
    values_.resize(values_.size() + width_);
    field.values(sample, values_.data() + values_.size() - width_);
    if (values_.size() >= chunk_rows_ * width_) Flush();
  }
  /// The rows pushed since the last flush as one chunk, as Column::Flush.
  void Flush() {
    const hsize_t rows = values_.size() / width_;
    if (rows == 0) return;
    const hsize_t size[2] = {written_ + rows, width_};
    Check(H5Dset_extent(dataset_.get(), size), "H5Dset_extent", "extend " + name_);
    const hsize_t offset[2] = {written_, 0};
    chunks_.Write(dataset_.get(), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, offset, chunk_rows_ * width_, values_.data(),
                  values_.size(), compressed_, name_);
    written_ += rows;
    values_.clear();
  }
  bool Close() { return dataset_.Close(); }

 private:
  std::string name_;
  hsize_t width_;
  hsize_t chunk_rows_;
  ChunkWriter& chunks_;
  bool compressed_ = false;  // shuffle + deflate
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
  Table(Hdf5File& file, ChunkWriter& chunks, const std::string& group, hsize_t chunk_rows, bool compress)
      : file_(file), chunks_(chunks), group_(MakeGroup(file.get(), group)), chunk_rows_(chunk_rows),
        compressed_(compress && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    // One set of properties for all the table's columns.
    Check(H5Pset_chunk(create_.get(), 1, &chunk_rows), "H5Pset_chunk", "chunk " + group);
    if (compressed_) {
      Check(H5Pset_shuffle(create_.get()), "H5Pset_shuffle", "shuffle " + group);
      Check(H5Pset_deflate(create_.get(), kDeflateLevel), "H5Pset_deflate", "compress " + group);
    }
  }
  Column& Real(const std::string& name, const std::string& unit) {
    return columns_.emplace_back(file_, group_.get(), name, H5T_IEEE_F64LE, false, unit, chunk_rows_, create_.get(),
                                 chunks_, compressed_);
  }
  Column& Integer(const std::string& name, hid_t file_type, const std::string& unit) {
    return columns_.emplace_back(file_, group_.get(), name, file_type, true, unit, chunk_rows_, create_.get(), chunks_,
                                 compressed_);
  }
  /// One column per field of a record, in the table's order (sim/records.hpp).
  template <typename Record>
  std::vector<Column*> Columns(std::span<const sim::RecordField<Record>> fields) {
    std::vector<Column*> columns;
    for (const auto& field : fields) {
      Column& column = field.type == sim::ColumnType::kReal
                           ? Real(field.name, field.unit)
                           : Integer(field.name, IntegerFileType(field.type), field.unit);
      if (field.codes != nullptr) WriteStringAttribute(file_, column.id(), "codes", field.codes);
      if (field.description != nullptr) WriteStringAttribute(file_, column.id(), "description", field.description);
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
  ChunkWriter& chunks_;
  Handle group_;
  hsize_t chunk_rows_;
  bool compressed_;
  Handle create_{Check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", "create properties"), H5Pclose};
  std::deque<Column> columns_;  // a deque: the Column& handed out stay valid as it grows
};

/// Whether a result file is small enough to assemble in memory (FileAccess): the corrections
/// level of a mission of at most kInMemoryCorrections scheduled corrections and no [[maneuver]]
/// timeline (whose /hold/ rows grow with the years held): ~100 bytes a correction compressed, so
/// at most ~2 MiB.
bool InMemory(const Scenario& scenario, int scheduled_corrections) {
  return scenario.simulation.output == OutputLevel::kCorrections && scenario.timeline.empty() &&
         scheduled_corrections <= kInMemoryCorrections;
}

/// The file access properties (issue 24: each measured by bench/process_bench.sh). A reader sees
/// the same file; what changes is what HDF5 keeps in memory while writing it, whose first touch
/// of each page is a page fault:
/// - A metadata cache of kMetadataCacheBytes, fixed, instead of HDF5's adaptive one of 2 MiB: with
///   that, every object header, B-tree node and local heap written stays in memory, decoded, until
///   the file closes (some 3 MiB for the default mission's ~180 objects). A /sizing/ dataset is
///   written once and never read back, so it can leave the cache as soon as the next ones need
///   the room; 32 KiB still holds every table's header and chunk index between two chunks (a
///   10^5-correction replay reads none back).
/// - No chunk cache (0 bytes): every chunk is written once, whole, by ChunkWriter.
/// - `in_memory`: the file assembled in memory and written at its close (HDF5's core driver with a
///   backing store): the default mission's ~380 small pwrites become a few, -1.7 ms of system
///   time and -1.1 ms of the whole `simulate -o` for ~1 M more instructions (bench/process_bench.sh).
///   Only for a file known to be small (InMemory); a long or full-output replay streams.
Handle FileAccess(bool in_memory) {
  Handle access(Check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "make access properties"), H5Pclose);
  if (in_memory) {
    Check(H5Pset_fapl_core(access.get(), kInMemoryIncrementBytes, true), "H5Pset_fapl_core", "keep the file in memory");
  }
  Check(H5Pset_cache(access.get(), 0, 0, 0, 0.75), "H5Pset_cache", "set the chunk cache");
  H5AC_cache_config_t cache{};
  cache.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  Check(H5Pget_mdc_config(access.get(), &cache), "H5Pget_mdc_config", "read the metadata cache");
  cache.set_initial_size = true;
  cache.initial_size = kMetadataCacheBytes;
  cache.min_size = kMetadataCacheBytes;
  cache.max_size = kMetadataCacheBytes;
  cache.incr_mode = H5C_incr__off;
  cache.flash_incr_mode = H5C_flash_incr__off;
  cache.decr_mode = H5C_decr__off;
  Check(H5Pset_mdc_config(access.get(), &cache), "H5Pset_mdc_config", "size the metadata cache");
  return access;
}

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
      WriteStringAttribute(file, group, key, joined);
    } else if (value.is_string()) {
      WriteStringAttribute(file, group, key, value.get<std::string>());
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

}  // namespace result_file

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
  ChunkWriter chunks{result_file::kDeflateLevel};  // every table's chunks
  std::unique_ptr<result_file::Table> corrections, closed_form, timeseries, events;
  std::unique_ptr<result_file::Table> hold, detumble;  // a timeline with a hold, with a detumble ([[maneuver]])
  std::unique_ptr<result_file::Table> hold_trace;      // simulation.hold_trace_day
  ClosedFormStart closed_form_start;  // the /closed_form/ rows' inputs (eq. 2.35-2.39, app/simulate_run.hpp)
  // One column per field of each record, in the order of its field table.
  std::vector<result_file::Column*> correction_columns, closed_form_columns, sample_columns, event_columns;
  std::vector<result_file::Column*> hold_columns, detumble_columns, hold_trace_columns;
  std::vector<result_file::Column*> slew_columns;  // a timeline: /corrections/entry, closed_form_gas_kg
  std::deque<result_file::MatrixColumn> sample_vectors;  // three axes: /timeseries/quaternion, body_rate_rad_per_s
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
  const int scheduled = sim::ScheduledCorrections(scenario, scenario.simulation);
  {
    const Handle access = result_file::FileAccess(result_file::InMemory(scenario, scheduled));
    const Handle create(Check(H5Pcreate(H5P_FILE_CREATE), "H5Pcreate", "make creation properties"), H5Pclose);
    Check(H5Pset_istore_k(create.get(), result_file::kChunkIndexHalfNode), "H5Pset_istore_k", "set the chunk index");
    m.file = std::make_unique<Hdf5File>(m.temporary.path(), access.get(), create.get());
  }
  m.closed_form_start = ClosedFormStartOf(scenario, design);
  Hdf5File& file = *m.file;
  WriteScenarioAttributes(file.get(), scenario.text, scenario.path, scenario.title, kResultSchemaVersion);
  {
    Handle sizing = MakeGroup(file.get(), "sizing");
    result_file::WriteJsonGroup(file, sizing.get(), sizing_json, "");
  }

  const hsize_t chunk_rows = result_file::CorrectionChunkRows(scheduled);
  m.corrections = std::make_unique<result_file::Table>(file, m.chunks, "corrections", chunk_rows, true);
  m.leak = scenario.tank.leak_rate_scc_per_s > 0.0;
  m.conducting_wall = HasConductingWall(scenario.tank);
  m.correction_columns = m.corrections->Columns(sim::CorrectionFields(m.leak, m.conducting_wall));
  if (!scenario.timeline.empty()) m.slew_columns = m.corrections->Columns(sim::TimelineSlewFields());
  m.closed_form = std::make_unique<result_file::Table>(file, m.chunks, "closed_form", chunk_rows, true);
  m.closed_form_columns = m.closed_form->Columns(sim::ClosedFormFields());
  WriteStringAttribute(file, m.closed_form->group(), "equations",
                       "eq. 2.35-2.39 of INPE-3638 at each n; NaN where m_i - n m_s <= 0 (no gas left in the closed form)");
  if (scenario.simulation.output == OutputLevel::kFull) {
    m.timeseries = std::make_unique<result_file::Table>(file, m.chunks, "timeseries", result_file::kTimeseriesChunkRows, true);
    m.sample_columns = m.timeseries->Columns(sim::SampleFields(m.conducting_wall));
    if (scenario.simulation.attitude == AttitudeModel::kThreeAxis) {
      for (const auto& field : sim::SampleVectorFields()) {
        m.sample_vectors.emplace_back(file, m.chunks, m.timeseries->group(), field, result_file::kTimeseriesChunkRows);
      }
    }
  }
  m.events = std::make_unique<result_file::Table>(file, m.chunks, "events", 256, false);
  m.event_columns = m.events->Columns(sim::EventFields());
  // A timeline's holds and detumbles (docs/results-format.md): only when it has them.
  const auto has = [&](ManeuverKind kind) {
    return std::any_of(scenario.timeline.begin(), scenario.timeline.end(), [&](const Maneuver& m) { return m.kind == kind; });
  };
  if (has(ManeuverKind::kHold)) {
    m.hold = std::make_unique<result_file::Table>(file, m.chunks, "hold", 1024, true);
    m.hold_columns = m.hold->Columns(sim::HoldDayFields(m.leak));
    if (scenario.simulation.hold_trace_day) {
      m.hold_trace = std::make_unique<result_file::Table>(file, m.chunks, "hold_trace", 1024, true);
      m.hold_trace_columns = m.hold_trace->Columns(sim::HoldTraceFields());
    }
  }
  if (has(ManeuverKind::kDetumble)) {
    m.detumble = std::make_unique<result_file::Table>(file, m.chunks, "detumble", 16, false);
    m.detumble_columns = m.detumble->Columns(sim::DetumbleFields(m.leak));
  }
}

ResultFileWriter::~ResultFileWriter() = default;  // Impl closes everything, then removes the temporary

const std::string& ResultFileWriter::temporary_path() const { return impl_->temporary.path(); }

void ResultFileWriter::OnCorrection(const sim::CorrectionRecord& row) {
  Impl& m = *impl_;
  try {
    result_file::Append(m.correction_columns, sim::CorrectionFields(m.leak, m.conducting_wall), row);
    if (!m.slew_columns.empty()) result_file::Append(m.slew_columns, sim::TimelineSlewFields(), row);
    result_file::Append(m.closed_form_columns, sim::ClosedFormFields(), m.closed_form_start.Row(row.index));
  } catch (const FileWriteError& error) {
    throw m.temporary.Failure(error.what());
  }
}

void ResultFileWriter::OnEvent(const sim::EventRecord& event) {
  try {
    result_file::Append(impl_->event_columns, sim::EventFields(), event);
  } catch (const FileWriteError& error) {
    throw impl_->temporary.Failure(error.what());
  }
}

void ResultFileWriter::OnActivity(const sim::ActivityOutcome& outcome) {
  Impl& m = *impl_;
  try {
    if (outcome.kind == ManeuverKind::kHold && m.hold) {
      for (const sim::HoldDayRow& day : outcome.days) result_file::Append(m.hold_columns, sim::HoldDayFields(m.leak), day);
      if (m.hold_trace) {
        for (const sim::HoldTraceRow& row : outcome.trace) result_file::Append(m.hold_trace_columns, sim::HoldTraceFields(), row);
      }
    }
    if (outcome.kind == ManeuverKind::kDetumble && m.detumble) result_file::Append(m.detumble_columns, sim::DetumbleFields(m.leak), outcome);
  } catch (const FileWriteError& error) {
    throw m.temporary.Failure(error.what());
  }
}

void ResultFileWriter::OnSample(const sim::Sample& sample) {
  if (!impl_->timeseries) return;
  try {
    result_file::Append(impl_->sample_columns, sim::SampleFields(impl_->conducting_wall), sample);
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
