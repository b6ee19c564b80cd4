#pragma once
/// What the two HDF5 files of docs/results-format.md (the result file,
/// tools/result_file.hpp, and the sweep file, tools/sweep.hpp) write the same way: a handle that
/// closes itself, a check that names the failed HDF5 call, string and integer attributes, the
/// root attributes, and a temporary file renamed into place, so a file is complete or absent.
/// Strings are fixed-length UTF-8. Everything here throws FileWriteError.

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "io/output_file.hpp"

namespace coldgas {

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

/// An HDF5 file being written, closed so that a failing disk cannot crash the process.
/// HDF5 1.10 (Debian 12) frees a file whose last flush fails but keeps its identifier, and then
/// dies at exit (SIGSEGV in H5F__close_cb) closing it again. So the file's identifier is released
/// while a second identifier of its first dataset is still open, which defers the real close to
/// that dataset's close; and a dataset's identifier is released whether or not its close
/// succeeds. Create every dataset with CreateDataset, and Close() after every other object.
class Hdf5File {
 public:
  /// Creates `path`, which must not exist (a temporary), with the file access properties `access`
  /// and the file creation properties `create`.
  explicit Hdf5File(const std::string& path, hid_t access = H5P_DEFAULT, hid_t create = H5P_DEFAULT);
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;
  ~Hdf5File() { Close(); }
  hid_t get() const { return file_.get(); }
  /// H5Dcreate2 at `location`; the first dataset is also kept open to the end (see above).
  Handle CreateDataset(hid_t location, const std::string& name, hid_t type, hid_t space,
                       hid_t create = H5P_DEFAULT, hid_t access = H5P_DEFAULT);
  /// The transfer properties of every H5Dwrite into this file: a type-conversion buffer of
  /// kConversionBufferBytes instead of HDF5's 1 MiB, which HDF5 allocates and clears for every
  /// write whose memory and file types differ (an int64 column stored as int32, a scalar): 256
  /// pages touched for a few bytes (issue 24). What is written is the same; a larger write is
  /// converted in strips of this size.
  hid_t transfer() const { return transfer_.get(); }
  static constexpr std::size_t kConversionBufferBytes = 64 * 1024;
  /// A scalar dataspace, and the fixed-length UTF-8 string type of `size` bytes, made once for
  /// the file's many scalar datasets and attributes (each made anew was 1.4 M of the default
  /// mission's 48 M instructions, issue 24). Not file objects: they may outlive the file.
  hid_t scalar_space();
  hid_t string_type(std::size_t size);
  /// Closes the file; false when HDF5 could not write all of it.
  bool Close();

 private:
  Handle transfer_;
  Handle scalar_space_;
  std::vector<std::pair<std::size_t, Handle>> string_types_;  // by size
  Handle file_;
  Handle keeper_;  // the first dataset, again: its close is the file's real close
};

/// Writes whole chunks of chunked datasets with H5Dwrite_chunk, each chunk made here as HDF5's
/// filter pipeline makes it (issue 24): the values converted to the file type by HDF5 (H5Tconvert,
/// as H5Dwrite converts them), the elements past the end filled with zero bytes (HDF5's default
/// fill value), then, for a compressed dataset, byte-shuffled as HDF5's shuffle filter does
/// (H5Zshuffle.c) and deflated as its deflate filter does (H5Zdeflate.c: zlib's compress2 at the
/// dataset's level, into ceil(1.001 n) + 12 bytes, the filter skipped where that is too small).
/// The same bytes reach the file; what changes is the cost: one zlib stream, reset for each chunk
/// (deflateReset: "equivalent to deflateEnd followed by deflateInit", zlib.h), instead of
/// compress2's 256 KiB allocated and cleared for each chunk, and no pass through HDF5's chunk
/// cache and filter pipeline. Throws FileWriteError.
class ChunkWriter {
 public:
  /// `deflate_level`: the level the compressed datasets' creation properties give H5Pset_deflate.
  explicit ChunkWriter(int deflate_level);
  ~ChunkWriter();
  ChunkWriter(const ChunkWriter&) = delete;
  ChunkWriter& operator=(const ChunkWriter&) = delete;
  /// Writes `count` values of `memory_type` at `values` as the chunk of `chunk_elements` elements
  /// (in row-major order) at `offset` (a chunk's first element) of `dataset`, whose type is
  /// `file_type`, whose extent already takes them in, and whose filters are shuffle then deflate
  /// at this writer's level (`compressed`) or none.
  void Write(hid_t dataset, hid_t file_type, hid_t memory_type, const hsize_t* offset, std::size_t chunk_elements,
             const void* values, std::size_t count, bool compressed, const std::string& name);

 private:
  struct Stream;
  /// Deflates `bytes` bytes at `chunk` into deflated_: the size, or 0 where they do not fit.
  std::size_t Deflate(const unsigned char* chunk, std::size_t bytes, const std::string& name);
  int level_;
  Stream* stream_ = nullptr;  // zlib's, made at the first compressed chunk
  std::vector<unsigned char> converted_, shuffled_, deflated_;
};

/// Silences HDF5's own error-stack printing while it lives, and for good when it ends by an
/// exception: a file whose close failed stays open inside HDF5 1.10, and the library's exit
/// handler prints "infinite loop closing library ..." unless the printing is off.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors();
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;
  ~QuietHdf5Errors();

 private:
  H5E_auto2_t handler_ = nullptr;
  void* data_ = nullptr;
  int exceptions_ = 0;  // std::uncaught_exceptions() at construction
};

/// Why the HDF5 call that just failed failed, from HDF5's error stack: the system's text of the
/// errno its file driver saw ("File too large", "No space left on device"), else HDF5's own
/// innermost description.
std::string Hdf5FailureReason();

/// "REASON (HDF5 could not <what>: <call> failed)", the reason from Hdf5FailureReason().
FileWriteError Hdf5Failure(const char* call, const std::string& what);

/// Returns `result`; throws Hdf5Failure(call, what) when it is negative.
hid_t Check(hid_t result, const char* call, const std::string& what);

Handle MakeGroup(hid_t parent, const std::string& name);
void WriteStringAttribute(hid_t object, const std::string& name, const std::string& value);
/// The same, with the scalar space and the string type of `file` (Hdf5File::string_type).
void WriteStringAttribute(Hdf5File& file, hid_t object, const std::string& name, const std::string& value);
void WriteStringsAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values);
void WriteIntAttribute(hid_t object, const std::string& name, std::int64_t value);  // 64-bit scalar
void WriteRealAttribute(hid_t object, const std::string& name, double value);  // 64-bit IEEE scalar
/// 32-bit; a single value as a scalar.
void WriteIntsAttribute(hid_t object, const std::string& name, const std::vector<int>& values);

/// Now, as 2026-12-14T19:00:00Z.
std::string NowUtc();

/// The root attributes of both files: coldgas_version, scenario_text, created_utc, schema_version.
void WriteRootAttributes(hid_t file, const std::string& scenario_text, int schema_version);
/// The root attributes and the scenario's `scenario_path` and `title` (the simulate, Monte Carlo
/// and blowdown files).
void WriteScenarioAttributes(hid_t file, const std::string& scenario_text, const std::string& scenario_path,
                             const std::string& title, int schema_version);

}  // namespace coldgas
