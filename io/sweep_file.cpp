// The sweep file of `coldgas sweep -o`, HDF5 or CSV (io/sweep_file.hpp).
#include "io/sweep_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>

#include "models/sizing.hpp"
#include "io/hdf5_file.hpp"
#include "io/result_file.hpp"
#include "io/sizing_fields.hpp"

namespace coldgas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The shortest text that reads back as the same double; integral values without an exponent.
std::string FormatValue(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return fmt::format("{:.0f}", value);
  }
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// ---------------------------------------------------------------------------------------------
// Columns




// ---------------------------------------------------------------------------------------------
// Writing (the shared HDF5 pieces are in io/hdf5_file.hpp)

/// One 1-D dataset of the column, with its `unit` (and, for a varied key, `key`) attribute.
/// The text column (`error`) is variable-length UTF-8.
void WriteColumn(Hdf5File& file, hid_t group, const SweepColumn& column) {
  const hsize_t size = column.is_text ? column.texts.size() : column.numbers.size();
  const Handle space(Check(H5Screate_simple(1, &size, nullptr), "H5Screate_simple", "make a dataspace"),
                     H5Sclose);
  const auto create = [&](hid_t file_type) { return file.CreateDataset(group, column.name, file_type, space.get()); };
  const auto write = [&](const Handle& dataset, hid_t memory_type, const void* data) {
    Check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, file.transfer(), data), "H5Dwrite",
          "write " + column.name);
    WriteStringAttribute(dataset.get(), "unit", column.unit);
  };
  if (column.is_text) {
    const Handle type(Check(H5Tcopy(H5T_C_S1), "H5Tcopy", "make a string type"), H5Tclose);
    Check(H5Tset_size(type.get(), H5T_VARIABLE), "H5Tset_size", "make a string type");
    Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", "make a string type");
    std::vector<const char*> texts;
    for (const auto& text : column.texts) texts.push_back(text.c_str());
    write(create(type.get()), type.get(), texts.data());
  } else if (column.is_flag) {
    std::vector<signed char> flags;
    for (double value : column.numbers) flags.push_back(value != 0.0 ? 1 : 0);
    write(create(H5T_STD_I8LE), H5T_NATIVE_SCHAR, flags.data());
  } else {
    const Handle dataset = create(H5T_IEEE_F64LE);
    write(dataset, H5T_NATIVE_DOUBLE, column.numbers.data());
    if (!column.key.empty()) WriteStringAttribute(dataset.get(), "key", column.key);
  }
}

std::string CsvField(const SweepColumn& column, std::size_t row) {
  if (column.is_text) {
    std::string quoted = "\"";
    for (char c : column.texts[row]) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  }
  const double value = column.numbers[row];
  if (column.is_flag) return value != 0.0 ? "1" : "0";
  return std::isnan(value) ? "nan" : FormatValue(value);
}

}  // namespace

std::vector<SweepColumn> SweepColumns(const Sweep& sweep) {
  std::vector<SweepColumn> columns;
  // One numeric column: value(point) for every point.
  const auto add = [&](const std::string& name, const std::string& unit, bool is_flag,
                       auto value) -> SweepColumn& {
    SweepColumn column;
    column.name = name;
    column.unit = unit;
    column.is_flag = is_flag;
    for (const SweepPoint& point : sweep.points) column.numbers.push_back(value(point));
    return columns.emplace_back(std::move(column));
  };

  std::set<std::string> taken;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const SweepAxis& axis = sweep.axes[a];
    const auto value = [a](const SweepPoint& p) { return p.values[a]; };
    add(axis.name, UnitFromName(axis.name), false, value).key = axis.key;
    taken.insert(axis.name);
  }
  add("solved", "1", true, [](const SweepPoint& p) { return p.solved ? 1.0 : 0.0; });
  add("feasible", "1", true, [](const SweepPoint& p) { return p.feasible ? 1.0 : 0.0; });

  // The sized quantities: the numeric fields of the size JSON (sizing_fields.hpp), in the order
  // the JSON object lists them (top level, then the design block, each by name); a varied key
  // keeps its grid value under its own name.
  std::vector<const SizingField*> fields;
  for (const bool design_block : {false, true}) {
    std::vector<const SizingField*> block;
    for (const SizingField& field : SizingFields()) {
      if (field.in_design_block == design_block) block.push_back(&field);
    }
    std::sort(block.begin(), block.end(), [](const SizingField* a, const SizingField* b) {
      return std::string_view(a->name) < std::string_view(b->name);
    });
    for (const SizingField* field : block) {
      if (taken.insert(field->name).second) fields.push_back(field);
    }
  }
  for (const SizingField* field : fields) {
    add(field->name, UnitFromName(field->name), false,
        [field](const SweepPoint& p) { return p.solved ? field->value(p.design) : kNaN; });
  }
  // Every criterion a solved point has, in the order of the sizing's list.
  std::vector<std::string> criteria;
  for (const auto& point : sweep.points) {
    if (!point.solved) continue;
    for (const Criterion& criterion : point.design.criteria) {
      if (std::find(criteria.begin(), criteria.end(), criterion.name) == criteria.end()) {
        criteria.push_back(criterion.name);
      }
    }
  }
  const auto criterion_of = [](const SweepPoint& p, const std::string& name) -> const Criterion* {
    if (!p.solved) return nullptr;
    for (const Criterion& criterion : p.design.criteria) {
      if (criterion.name == name) return &criterion;
    }
    return nullptr;
  };
  for (const auto& name : criteria) {
    add("pass_" + name, "1", true, [&](const SweepPoint& p) {
      const Criterion* criterion = criterion_of(p, name);
      return criterion != nullptr && criterion->pass ? 1.0 : 0.0;
    });
    add("margin_" + name, "1", false, [&](const SweepPoint& p) {
      const Criterion* criterion = criterion_of(p, name);
      return criterion != nullptr ? criterion->margin : kNaN;
    });
  }

  SweepColumn error;
  error.name = "error";
  error.is_text = true;
  for (const auto& point : sweep.points) error.texts.push_back(point.error);
  columns.push_back(std::move(error));
  return columns;
}

void WriteSweepHdf5(const Sweep& sweep, const std::string& path, const std::string& objective) {
  const std::vector<SweepColumn> columns = SweepColumns(sweep);
  const QuietHdf5Errors quiet;  // a failure is reported once, as a FileWriteError
  std::vector<std::string> varied_keys;
  std::vector<int> grid_shape;
  for (const auto& axis : sweep.axes) {
    varied_keys.push_back(axis.key);
    grid_shape.push_back(axis.count);
  }
  TemporaryFile temporary(path);  // removed on a throw, after the file is closed
  try {
    Hdf5File file(temporary.path());
    WriteRootAttributes(file.get(), sweep.scenario.text, kResultSchemaVersion);
    WriteStringsAttribute(file.get(), "varied_keys", varied_keys);
    WriteIntsAttribute(file.get(), "grid_shape", grid_shape);  // the points, row-major
    WriteStringAttribute(file.get(), "objective", objective);   // what ranks the feasible points
    {
      const Handle points = MakeGroup(file.get(), "points");
      for (const auto& column : columns) WriteColumn(file, points.get(), column);
    }
    if (!file.Close()) throw Hdf5Failure("H5Fclose", "close the file");
  } catch (const FileWriteError& error) {  // the file is closed by now
    throw temporary.Failure(error.what());
  }
  temporary.Commit();
}

void WriteSweepCsv(const Sweep& sweep, const std::string& path) {
  const std::vector<SweepColumn> columns = SweepColumns(sweep);
  TemporaryFile temporary(path);
  {
    TextFileWriter file(temporary);
    std::string line;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      line += (c > 0 ? "," : "") + columns[c].name;
    }
    file.Write(line + '\n');
    for (std::size_t row = 0; row < sweep.points.size(); ++row) {
      line.clear();
      for (std::size_t c = 0; c < columns.size(); ++c) {
        line += c > 0 ? "," : "";
        line += CsvField(columns[c], row);
      }
      line += '\n';
      file.Write(line);
    }
    file.Close();
  }
  temporary.Commit();
}

}  // namespace coldgas
