#pragma once
/// What the two HDF5 files of docs/results-format.md (the result file,
/// tools/result_file.hpp, and the sweep file, tools/sweep.hpp) write the same way: a handle that
/// closes itself, a check that names the failed HDF5 call, string and integer attributes, the
/// root attributes, and a temporary file renamed into place, so a file is complete or absent.
/// Strings are fixed-length UTF-8. Everything here throws FileWriteError.

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace coldgas {

/// A file could not be written: names the HDF5 call or the rename that failed.
class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An HDF5 identifier closed by its destructor.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept;
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { Close(); }
  hid_t get() const { return id_; }
  /// Closes now and reports whether HDF5 accepted it.
  bool Close();

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

/// Silences HDF5's own error-stack printing while it lives.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors();
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;
  ~QuietHdf5Errors();

 private:
  H5E_auto2_t handler_ = nullptr;
  void* data_ = nullptr;
};

/// Returns `result`; throws "HDF5: cannot <what> (<call> failed)" when it is negative.
hid_t Check(hid_t result, const char* call, const std::string& what);

Handle MakeGroup(hid_t parent, const std::string& name);
void WriteStringAttribute(hid_t object, const std::string& name, const std::string& value);
void WriteStringsAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values);
void WriteIntAttribute(hid_t object, const std::string& name, std::int64_t value);  // 64-bit scalar
/// 32-bit; a single value as a scalar.
void WriteIntsAttribute(hid_t object, const std::string& name, const std::vector<int>& values);

/// Now, as 2026-12-14T19:00:00Z.
std::string NowUtc();

/// The root attributes of both files: coldgas_version, scenario_text, created_utc, schema_version.
void WriteRootAttributes(hid_t file, const std::string& scenario_text, int schema_version);

/// A temporary name beside `target` (.NAME.PID.N.tmp) to write to; Commit() renames it onto the
/// target, and the destructor removes it unless committed.
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& target);
  ~TemporaryFile() { Remove(); }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  const std::string& path() const { return path_; }
  /// Renames the temporary onto the target; if that fails, removes it and throws.
  void Commit();
  /// Removes the temporary now, unless committed.
  void Remove();

 private:
  std::string target_;
  std::string path_;
  bool done_ = false;
};

}  // namespace coldgas
