// The HDF5 writing shared by the result file and the sweep file (io/hdf5_file.hpp).
#include "io/hdf5_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <chrono>
#include <ctime>
#include <utility>

#include <fmt/format.h>

namespace coldgas {

Handle::Handle(Handle&& other) noexcept
    : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Close();
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
    close_ = other.close_;
  }
  return *this;
}

bool Handle::Close() {
  const bool ok = id_ < 0 || close_(id_) >= 0;
  id_ = H5I_INVALID_HID;
  return ok;
}

namespace {
Handle TransferProperties() {
  Handle transfer(Check(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate", "create transfer properties"), H5Pclose);
  Check(H5Pset_buffer(transfer.get(), Hdf5File::kConversionBufferBytes, nullptr, nullptr), "H5Pset_buffer",
        "set the conversion buffer");
  return transfer;
}
}  // namespace

Hdf5File::Hdf5File(const std::string& path, hid_t access)
    : transfer_(TransferProperties()),
      file_(Check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, access), "H5Fcreate", "create " + path),
            H5Fclose) {}

Handle Hdf5File::CreateDataset(hid_t location, const std::string& name, hid_t type, hid_t space, hid_t create,
                               hid_t access) {
  Handle dataset(Check(H5Dcreate2(location, name.c_str(), type, space, H5P_DEFAULT, create, access), "H5Dcreate2",
                       "create dataset " + name),
                 H5Dclose);
  if (keeper_.get() < 0) {
    keeper_ = Handle(Check(H5Dopen2(dataset.get(), ".", H5P_DEFAULT), "H5Dopen2", "open dataset " + name), H5Dclose);
  }
  return dataset;
}

bool Hdf5File::Close() {
  const bool released = file_.Close();  // deferred while the keeper is open
  return keeper_.Close() && released;   // the real close
}

QuietHdf5Errors::QuietHdf5Errors() : exceptions_(std::uncaught_exceptions()) {
  H5Eget_auto2(H5E_DEFAULT, &handler_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietHdf5Errors::~QuietHdf5Errors() {
  if (std::uncaught_exceptions() > exceptions_) return;  // a failed write: quiet to the exit handler
  H5Eset_auto2(H5E_DEFAULT, handler_, data_);
}

namespace {

/// What the walk of the error stack found: the first errno a file driver reported (its message
/// reads "..., errno = 28, error message = 'No space left on device', ..."), and the innermost
/// description.
struct StackReason {
  int system_error = 0;
  std::string innermost;
};

herr_t ReadStackEntry(unsigned position, const H5E_error2_t* entry, void* data) {
  auto& reason = *static_cast<StackReason*>(data);
  if (entry->desc == nullptr) return 0;
  const std::string desc = entry->desc;
  if (position == 0) reason.innermost = desc;
  const std::size_t at = desc.find("errno = ");
  if (reason.system_error == 0 && at != std::string::npos) {
    reason.system_error = std::atoi(desc.c_str() + at + 8);
  }
  return 0;
}

}  // namespace

std::string Hdf5FailureReason() {
  StackReason reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, ReadStackEntry, &reason);
  if (reason.system_error > 0) return std::strerror(reason.system_error);
  return reason.innermost.empty() ? "HDF5 failed" : "HDF5: " + reason.innermost;
}

FileWriteError Hdf5Failure(const char* call, const std::string& what) {
  return FileWriteError(fmt::format("{} (HDF5 could not {}: {} failed)", Hdf5FailureReason(), what, call));
}

hid_t Check(hid_t result, const char* call, const std::string& what) {
  if (result < 0) throw Hdf5Failure(call, what);
  return result;
}

Handle MakeGroup(hid_t parent, const std::string& name) {
  return Handle(Check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2",
                      "create group " + name),
                H5Gclose);
}

namespace {

void WriteAttribute(hid_t object, const std::string& name, hid_t file_type, hid_t memory_type, hid_t space,
                    const void* data) {
  Handle attribute(Check(H5Acreate2(object, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2",
                         "create attribute " + name),
                   H5Aclose);
  Check(H5Awrite(attribute.get(), memory_type, data), "H5Awrite", "write attribute " + name);
}

Handle ScalarSpace() { return Handle(Check(H5Screate(H5S_SCALAR), "H5Screate", "create a scalar space"), H5Sclose); }

Handle ListSpace(std::size_t count) {
  const hsize_t size = count;
  return Handle(Check(H5Screate_simple(1, &size, nullptr), "H5Screate_simple", "create a space"), H5Sclose);
}

/// Fixed-length UTF-8 strings, each padded with NULs to the longest (at least 1 byte).
void WriteTexts(hid_t object, const std::string& name, const std::vector<std::string>& values, hid_t space) {
  std::size_t size = 1;
  for (const auto& value : values) size = std::max(size, value.size());
  Handle type(Check(H5Tcopy(H5T_C_S1), "H5Tcopy", "copy a string type"), H5Tclose);
  Check(H5Tset_size(type.get(), size), "H5Tset_size", "size a string type");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", "set UTF-8");
  std::string buffer(values.size() * size, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) buffer.replace(i * size, values[i].size(), values[i]);
  WriteAttribute(object, name, type.get(), type.get(), space, buffer.data());
}

}  // namespace

void WriteStringAttribute(hid_t object, const std::string& name, const std::string& value) {
  WriteTexts(object, name, {value}, ScalarSpace().get());
}

void WriteStringsAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values) {
  WriteTexts(object, name, values, ListSpace(values.size()).get());
}

void WriteIntAttribute(hid_t object, const std::string& name, std::int64_t value) {
  WriteAttribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, ScalarSpace().get(), &value);
}

void WriteRealAttribute(hid_t object, const std::string& name, double value) {
  WriteAttribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, ScalarSpace().get(), &value);
}

void WriteIntsAttribute(hid_t object, const std::string& name, const std::vector<int>& values) {
  const Handle space = values.size() == 1 ? ScalarSpace() : ListSpace(values.size());
  WriteAttribute(object, name, H5T_STD_I32LE, H5T_NATIVE_INT, space.get(), values.data());
}

std::string NowUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

void WriteRootAttributes(hid_t file, const std::string& scenario_text, int schema_version) {
  WriteStringAttribute(file, "coldgas_version", COLDGAS_VERSION);
  WriteStringAttribute(file, "scenario_text", scenario_text);
  WriteStringAttribute(file, "created_utc", NowUtc());
  WriteIntAttribute(file, "schema_version", schema_version);
}

void WriteScenarioAttributes(hid_t file, const std::string& scenario_text, const std::string& scenario_path,
                             const std::string& title, int schema_version) {
  WriteRootAttributes(file, scenario_text, schema_version);
  WriteStringAttribute(file, "scenario_path", scenario_path);
  WriteStringAttribute(file, "title", title);
}

}  // namespace coldgas
