// The HDF5 result file (C API). See result_file.hpp and ../shared/docs/results-format.md.
#include "tools/io/result_file.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "models/tank.hpp"
#include "tools/io/hdf5_file.hpp"

namespace coldgas {

namespace {

constexpr hsize_t kCorrectionChunkRows = 4096;
constexpr hsize_t kTimeseriesChunkRows = 16384;
constexpr unsigned kDeflateLevel = 4;

/// Runs `write`, reporting a failure of the shared HDF5 code as a ResultFileError.
template <typename Write>
void Reporting(Write write) {
  try {
    write();
  } catch (const FileWriteError& error) {
    throw ResultFileError(error.what());
  }
}

template <typename T>
void WriteScalar(hid_t group, const std::string& name, hid_t file_type, hid_t memory_type, T value,
                 const std::string& unit) {
  Handle space(Check(H5Screate(H5S_SCALAR), "H5Screate", "create a scalar space"), H5Sclose);
  Handle dataset(Check(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       "H5Dcreate2", "create dataset " + name),
                 H5Dclose);
  Check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value), "H5Dwrite", "write dataset " + name);
  WriteStringAttribute(dataset.get(), "unit", unit);
}

/// One extendible 1-D column, appended a chunk at a time.
class Column {
 public:
  Column(hid_t group, const std::string& name, hid_t file_type, bool integer, const std::string& unit, hsize_t chunk_rows,
         bool compress)
      : name_(name), integer_(integer), chunk_rows_(chunk_rows) {
    const hsize_t initial = 0;
    const hsize_t maximum = H5S_UNLIMITED;
    Handle space(Check(H5Screate_simple(1, &initial, &maximum), "H5Screate_simple", "create a space"), H5Sclose);
    Handle properties(Check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", "create properties"), H5Pclose);
    Check(H5Pset_chunk(properties.get(), 1, &chunk_rows), "H5Pset_chunk", "chunk " + name);
    if (compress && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
      Check(H5Pset_shuffle(properties.get()), "H5Pset_shuffle", "shuffle " + name);
      Check(H5Pset_deflate(properties.get(), kDeflateLevel), "H5Pset_deflate", "compress " + name);
    }
    // Every chunk is written once, whole: a chunk cache would only hold memory (1 MB a dataset).
    Handle access(Check(H5Pcreate(H5P_DATASET_ACCESS), "H5Pcreate", "create properties"), H5Pclose);
    Check(H5Pset_chunk_cache(access.get(), H5D_CHUNK_CACHE_NSLOTS_DEFAULT, 0, H5D_CHUNK_CACHE_W0_DEFAULT),
          "H5Pset_chunk_cache", "set the chunk cache of " + name);
    dataset_ = Handle(Check(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, properties.get(),
                                       access.get()),
                            "H5Dcreate2", "create dataset " + name),
                      H5Dclose);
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

  /// Throws ResultFileError: it runs inside OnCorrection, OnEvent and OnSample too.
  void Flush() {
    const hsize_t count = integer_ ? integers_.size() : reals_.size();
    if (count == 0) return;
    const hsize_t size = written_ + count;
    Reporting([&] {
      Check(H5Dset_extent(dataset_.get(), &size), "H5Dset_extent", "extend " + name_);
      Handle file_space(Check(H5Dget_space(dataset_.get()), "H5Dget_space", "get the space of " + name_), H5Sclose);
      Check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &written_, nullptr, &count, nullptr),
            "H5Sselect_hyperslab", "select in " + name_);
      Handle memory_space(Check(H5Screate_simple(1, &count, nullptr), "H5Screate_simple", "create a space"), H5Sclose);
      const herr_t status =
          integer_ ? H5Dwrite(dataset_.get(), H5T_NATIVE_INT64, memory_space.get(), file_space.get(), H5P_DEFAULT, integers_.data())
                   : H5Dwrite(dataset_.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, reals_.data());
      Check(status, "H5Dwrite", "write " + name_);
    });
    written_ = size;
    integers_.clear();
    reals_.clear();
  }
  bool Close() { return dataset_.Close(); }

 private:
  std::string name_;
  bool integer_;
  hsize_t chunk_rows_;
  hsize_t written_ = 0;
  Handle dataset_;
  std::vector<double> reals_;
  std::vector<std::int64_t> integers_;
};

/// A group of equal-length columns.
class Table {
 public:
  Table(hid_t file, const std::string& group, hsize_t chunk_rows, bool compress)
      : group_(MakeGroup(file, group)), chunk_rows_(chunk_rows), compress_(compress) {}
  Column& Real(const std::string& name) {
    return columns_.emplace_back(group_.get(), name, H5T_IEEE_F64LE, false, UnitFromName(name), chunk_rows_, compress_);
  }
  Column& Real(const std::string& name, const std::string& unit) {
    return columns_.emplace_back(group_.get(), name, H5T_IEEE_F64LE, false, unit, chunk_rows_, compress_);
  }
  Column& Integer(const std::string& name, hid_t file_type, const std::string& unit) {
    return columns_.emplace_back(group_.get(), name, file_type, true, unit, chunk_rows_, compress_);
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
  Handle group_;
  hsize_t chunk_rows_;
  bool compress_;
  std::deque<Column> columns_;  // a deque: the Column& handed out stay valid as it grows
};

std::string CriterionUnit(const std::string& criterion) {
  if (criterion == "max_initial_pressure") return "Pa";
  if (criterion == "min_firing_time") return "s";
  if (criterion == "max_tank_diameter" || criterion == "throat_diameter") return "m";
  return "1";
}

/// /sizing/: one scalar dataset per number (and boolean, as 0/1) of the size JSON; nested objects
/// become subgroups (stations/tank/pressure_Pa), each criterion a subgroup named by it; strings
/// and lists of strings become attributes of their group.
void WriteJsonGroup(hid_t group, const nlohmann::json& object, const std::string& unit_context) {
  for (const auto& [key, value] : object.items()) {
    if (value.is_object()) {
      Handle child = MakeGroup(group, key);
      WriteJsonGroup(child.get(), value, unit_context);
    } else if (value.is_array() && key == "criteria") {
      Handle criteria = MakeGroup(group, key);
      for (const auto& criterion : value) {
        const std::string name = criterion.value("name", std::string("criterion"));
        Handle child = MakeGroup(criteria.get(), name);
        nlohmann::json numbers = criterion;
        numbers.erase("name");
        WriteJsonGroup(child.get(), numbers, CriterionUnit(name));
      }
    } else if (value.is_array()) {
      std::string joined;
      for (const auto& item : value) {
        if (!joined.empty()) joined.push_back('\n');
        joined.append(item.is_string() ? item.get<std::string>() : item.dump());
      }
      WriteStringAttribute(group, key, joined);
    } else if (value.is_string()) {
      WriteStringAttribute(group, key, value.get<std::string>());
    } else if (value.is_boolean()) {
      WriteScalar<std::int8_t>(group, key, H5T_STD_I8LE, H5T_NATIVE_INT8, value.get<bool>() ? 1 : 0, "1");
    } else if (value.is_number_integer()) {
      WriteScalar<std::int64_t>(group, key, H5T_STD_I64LE, H5T_NATIVE_INT64, value.get<std::int64_t>(), UnitFromName(key));
    } else if (value.is_number()) {
      const bool criterion_value = !unit_context.empty() && (key == "value" || key == "limit" || key == "lower_limit" || key == "upper_limit");
      WriteScalar<double>(group, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value.get<double>(),
                          criterion_value ? unit_context : UnitFromName(key));
    } else if (value.is_null()) {
      WriteScalar<double>(group, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, std::numeric_limits<double>::quiet_NaN(),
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
      {"_N", "N"},               {"_m", "m"},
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
  TemporaryFile temporary;  // first, so it is removed after everything below is closed
  Handle file;
  std::unique_ptr<Table> corrections, closed_form, timeseries, events;
  // Closed-form inputs (eq. 2.35-2.39)
  double initial_mass_kg = 0, mass_per_correction_kg = 0, initial_pressure_Pa = 0, initial_temperature_K = 0, k = 0;
  // Columns, in the order of results-format.md
  struct CorrectionColumns {
    Column *index, *start_time, *start_p, *start_T, *start_m, *end_p, *end_T, *end_m, *firing, *coast, *angle, *regulated,
        *end_rate, *gas_used;
  } c{};
  struct ClosedFormColumns { Column *index, *start_p, *start_m, *end_p, *end_T, *end_m; } f{};
  struct SampleColumns { Column *time, *p, *T, *m, *angle, *rate, *thrust, *phase, *correction; } s{};
  struct EventColumns {
    Column *kind, *correction, *phase, *time, *local_time;
    Column *before[7], *after[7];
  } e{};

  void CloseAll() {
    for (auto* table : {corrections.get(), closed_form.get(), timeseries.get(), events.get()}) {
      if (table) table->Close();
    }
    file.Close();
  }
};

ResultFileWriter::ResultFileWriter(const std::string& path, const Scenario& scenario, const SizingResult& design,
                                   const nlohmann::json& sizing_json)
{
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become ResultFileError, not stderr noise
  if (std::filesystem::path(path).filename().empty()) {
    throw ResultFileError(fmt::format("result file '{}': not a file name", path));
  }
  impl_ = std::make_unique<Impl>(path);  // on a throw below, its destructor removes the temporary
  Impl& m = *impl_;
  const std::string& temporary = m.temporary.path();
  m.file = Handle(H5Fcreate(temporary.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (m.file.get() < 0) throw ResultFileError(fmt::format("HDF5: cannot create '{}' (for '{}')", temporary, path));
  m.initial_mass_kg = design.initial_gas_mass_kg;
  m.mass_per_correction_kg = design.gas_per_correction_kg;
  m.initial_pressure_Pa = design.initial_pressure_Pa;
  m.initial_temperature_K = scenario.satellite.temperature_K;
  m.k = scenario.gas.heat_capacity_ratio;
  Reporting([&] {
    const hid_t file = m.file.get();
    WriteRootAttributes(file, scenario.text, kResultSchemaVersion);
    WriteStringAttribute(file, "scenario_path", scenario.path);
    WriteStringAttribute(file, "title", scenario.title);
    {
      Handle sizing = MakeGroup(file, "sizing");
      WriteJsonGroup(sizing.get(), sizing_json, "");
    }

    m.corrections = std::make_unique<Table>(file, "corrections", kCorrectionChunkRows, true);
    Table& c = *m.corrections;
    m.c.index = &c.Integer("index", H5T_STD_I64LE, "1");
    m.c.start_time = &c.Real("start_time_s");
    m.c.start_p = &c.Real("start_pressure_Pa");
    m.c.start_T = &c.Real("start_temperature_K");
    m.c.start_m = &c.Real("start_gas_mass_kg");
    m.c.end_p = &c.Real("end_pressure_Pa");
    m.c.end_T = &c.Real("end_temperature_K");
    m.c.end_m = &c.Real("end_gas_mass_kg");
    m.c.firing = &c.Real("firing_time_s");
    m.c.coast = &c.Real("coast_time_s");
    m.c.angle = &c.Real("achieved_angle_deg");
    m.c.regulated = &c.Integer("regulated", H5T_STD_I8LE, "1");
    m.c.end_rate = &c.Real("end_rate_deg_per_s");
    m.c.gas_used = &c.Real("gas_used_kg");
    WriteStringAttribute(m.c.regulated->id(), "description", "1 while the regulator held p_0b through both jets");

    m.closed_form = std::make_unique<Table>(file, "closed_form", kCorrectionChunkRows, true);
    Table& f = *m.closed_form;
    m.f.index = &f.Integer("index", H5T_STD_I64LE, "1");
    m.f.start_p = &f.Real("start_pressure_Pa");
    m.f.start_m = &f.Real("start_gas_mass_kg");
    m.f.end_p = &f.Real("end_pressure_Pa");
    m.f.end_T = &f.Real("end_temperature_K");
    m.f.end_m = &f.Real("end_gas_mass_kg");
    WriteStringAttribute(f.group(), "equations",
                         "eq. 2.35-2.39 of INPE-3638 at each n; NaN where m_i - n m_s <= 0 (no gas left in the closed form)");

    if (scenario.simulation.output == OutputLevel::kFull) {
      m.timeseries = std::make_unique<Table>(file, "timeseries", kTimeseriesChunkRows, true);
      Table& t = *m.timeseries;
      m.s.time = &t.Real("time_s");
      m.s.p = &t.Real("tank_pressure_Pa");
      m.s.T = &t.Real("tank_temperature_K");
      m.s.m = &t.Real("tank_gas_mass_kg");
      m.s.angle = &t.Real("attitude_angle_deg");
      m.s.rate = &t.Real("attitude_rate_deg_per_s");
      m.s.thrust = &t.Real("thrust_N");
      m.s.phase = &t.Integer("phase", H5T_STD_I8LE, "1");
      WriteStringAttribute(m.s.phase->id(), "codes", "0 rest, 1 first jet, 2 coast, 3 second jet");
      m.s.correction = &t.Integer("correction", H5T_STD_I32LE, "1");  // n of each sample (an addition)
    }

    m.events = std::make_unique<Table>(file, "events", 256, false);
    Table& e = *m.events;
    m.e.kind = &e.Integer("kind", H5T_STD_I8LE, "1");
    WriteStringAttribute(m.e.kind->id(), "codes", "0 regulator_dropout, 1 tank_exhausted");
    m.e.correction = &e.Integer("correction", H5T_STD_I64LE, "1");
    m.e.phase = &e.Integer("phase", H5T_STD_I8LE, "1");
    WriteStringAttribute(m.e.phase->id(), "codes", "0 rest, 1 first jet, 2 coast, 3 second jet");
    m.e.time = &e.Real("time_s");
    m.e.local_time = &e.Real("local_time_s");
    static const char* kFields[7] = {"pressure_Pa", "temperature_K", "gas_mass_kg", "angle_deg",
                                     "rate_deg_per_s", "thrust_N", "mass_flow_kg_per_s"};
    for (int i = 0; i < 7; ++i) m.e.before[i] = &e.Real(std::string("before_") + kFields[i]);
    for (int i = 0; i < 7; ++i) m.e.after[i] = &e.Real(std::string("after_") + kFields[i]);
  });
}

ResultFileWriter::~ResultFileWriter() = default;  // Impl closes everything, then removes the temporary

const std::string& ResultFileWriter::temporary_path() const { return impl_->temporary.path(); }

void ResultFileWriter::OnCorrection(const sim::CorrectionRecord& row) {
  auto& c = impl_->c;
  c.index->PushInteger(row.index);
  c.start_time->Push(row.start_time_s);
  c.start_p->Push(row.start_pressure_Pa);
  c.start_T->Push(row.start_temperature_K);
  c.start_m->Push(row.start_gas_mass_kg);
  c.end_p->Push(row.end_pressure_Pa);
  c.end_T->Push(row.end_temperature_K);
  c.end_m->Push(row.end_gas_mass_kg);
  c.firing->Push(row.firing_time_s);
  c.coast->Push(row.coast_time_s);
  c.angle->Push(row.achieved_angle_deg);
  c.regulated->PushInteger(row.regulated ? 1 : 0);
  c.end_rate->Push(row.end_rate_deg_per_s);
  c.gas_used->Push(row.gas_used_kg);

  // The same correction in the closed forms, eq. 2.35-2.39.
  const Impl& m = *impl_;
  auto& f = impl_->f;
  f.index->PushInteger(row.index);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (m.initial_mass_kg - row.index * m.mass_per_correction_kg > 0.0) {
    const TankClosedForm cf = TankAfterCorrections(row.index, m.initial_mass_kg, m.mass_per_correction_kg,
                                                   m.initial_pressure_Pa, m.initial_temperature_K, m.k);
    f.start_p->Push(cf.start_pressure_Pa);
    f.start_m->Push(cf.start_gas_mass_kg);
    f.end_p->Push(cf.end_pressure_Pa);
    f.end_T->Push(cf.end_temperature_K);
    f.end_m->Push(cf.end_gas_mass_kg);
  } else {
    for (Column* column : {f.start_p, f.start_m, f.end_p, f.end_T, f.end_m}) column->Push(nan);
  }
}

void ResultFileWriter::OnEvent(const sim::EventRecord& event) {
  auto& e = impl_->e;
  e.kind->PushInteger(static_cast<int>(event.kind));
  e.correction->PushInteger(event.correction);
  e.phase->PushInteger(static_cast<int>(event.phase));
  e.time->Push(event.time_s);
  e.local_time->Push(event.local_time_s);
  const auto push = [](Column* const* columns, const sim::EventState& state) {
    const double values[7] = {state.pressure_Pa, state.temperature_K, state.gas_mass_kg, state.angle_deg,
                              state.rate_deg_per_s, state.thrust_N, state.mass_flow_kg_per_s};
    for (int i = 0; i < 7; ++i) columns[i]->Push(values[i]);
  };
  push(e.before, event.before);
  push(e.after, event.after);
}

void ResultFileWriter::OnSample(const sim::Sample& sample) {
  if (!impl_->timeseries) return;
  auto& s = impl_->s;
  s.time->Push(sample.time_s);
  s.p->Push(sample.tank_pressure_Pa);
  s.T->Push(sample.tank_temperature_K);
  s.m->Push(sample.tank_gas_mass_kg);
  s.angle->Push(sample.attitude_angle_deg);
  s.rate->Push(sample.attitude_rate_deg_per_s);
  s.thrust->Push(sample.thrust_N);
  s.phase->PushInteger(static_cast<int>(sample.phase));
  s.correction->PushInteger(sample.correction);
}

void ResultFileWriter::Commit(const nlohmann::json& summary) {
  Impl& m = *impl_;
  try {
    Reporting([&] {
      for (auto* table : {m.corrections.get(), m.closed_form.get(), m.timeseries.get(), m.events.get()}) {
        if (table) table->Flush();
      }
      WriteStringAttribute(m.file.get(), "simulation_summary", summary.dump());
      bool ok = true;
      for (auto* table : {m.corrections.get(), m.closed_form.get(), m.timeseries.get(), m.events.get()}) {
        if (table) ok = table->Close() && ok;
      }
      if (!m.file.Close() || !ok) throw ResultFileError(fmt::format("HDF5: cannot close '{}'", m.temporary.path()));
      m.temporary.Commit();
    });
  } catch (...) {
    m.CloseAll();
    m.temporary.Remove();  // now, not when the writer goes
    throw;
  }
}

}  // namespace coldgas
