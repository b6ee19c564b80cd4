// The HDF5 writing shared by the result file and the sweep file (io/hdf5_file.hpp).
#include "io/hdf5_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <chrono>
#include <ctime>
#include <utility>

#include <fmt/format.h>
#include <zlib.h>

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

Hdf5File::Hdf5File(const std::string& path, hid_t access, hid_t create)
    : transfer_(TransferProperties()),
      file_(Check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, create, access), "H5Fcreate", "create the file"),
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

hid_t Hdf5File::scalar_space() {
  if (scalar_space_.get() < 0) {
    scalar_space_ = Handle(Check(H5Screate(H5S_SCALAR), "H5Screate", "create a scalar space"), H5Sclose);
  }
  return scalar_space_.get();
}

hid_t Hdf5File::string_type(std::size_t size) {
  for (const auto& [bytes, type] : string_types_) {
    if (bytes == size) return type.get();
  }
  Handle type(Check(H5Tcopy(H5T_C_S1), "H5Tcopy", "copy a string type"), H5Tclose);
  Check(H5Tset_size(type.get(), size), "H5Tset_size", "size a string type");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", "set UTF-8");
  return string_types_.emplace_back(size, std::move(type)).second.get();
}

bool Hdf5File::Close() {
  const bool released = file_.Close();  // deferred while the keeper is open
  return keeper_.Close() && released;   // the real close
}

namespace {

/// HDF5's shuffle filter (H5Zshuffle.c) on `count` elements of `size` bytes: byte j of element i
/// goes to j * count + i.
void Shuffle(const unsigned char* from, std::size_t count, std::size_t size, unsigned char* to) {
  if (size == 8) {  // the float64 and int64 columns: a word read, its bytes spread
    for (std::size_t i = 0; i < count; ++i) {
      std::uint64_t word;
      std::memcpy(&word, from + i * 8, 8);
      for (std::size_t j = 0; j < 8; ++j) to[j * count + i] = static_cast<unsigned char>(word >> (8 * j));
    }
    return;
  }
  for (std::size_t j = 0; j < size; ++j) {
    for (std::size_t i = 0; i < count; ++i) to[j * count + i] = from[i * size + j];
  }
}

/// The output HDF5's deflate filter gives compress2 for `bytes` bytes (H5Z_DEFLATE_SIZE_ADJUST).
std::size_t DeflateRoom(std::size_t bytes) {
  return static_cast<std::size_t>(std::ceil(static_cast<double>(bytes) * static_cast<double>(1.001F))) + 12;
}

}  // namespace

struct ChunkWriter::Stream {
  z_stream z{};
};

ChunkWriter::ChunkWriter(int deflate_level) : level_(deflate_level) {}

ChunkWriter::~ChunkWriter() {
  if (stream_ != nullptr) deflateEnd(&stream_->z);
  delete stream_;
}

std::size_t ChunkWriter::Deflate(const unsigned char* chunk, std::size_t bytes, const std::string& name) {
  if (stream_ == nullptr) {
    auto stream = std::make_unique<Stream>();
    if (deflateInit(&stream->z, level_) != Z_OK) throw FileWriteError("zlib could not start to compress " + name);
    stream_ = stream.release();
  } else if (deflateReset(&stream_->z) != Z_OK) {
    throw FileWriteError("zlib could not restart to compress " + name);
  }
  deflated_.resize(DeflateRoom(bytes));
  z_stream& z = stream_->z;
  z.next_in = const_cast<unsigned char*>(chunk);  // zlib's API: not written to
  z.avail_in = static_cast<uInt>(bytes);
  z.next_out = deflated_.data();
  z.avail_out = static_cast<uInt>(deflated_.size());
  const int status = deflate(&z, Z_FINISH);
  if (status == Z_STREAM_END) return z.total_out;
  if (status == Z_OK || status == Z_BUF_ERROR) return 0;  // no room: compress2's Z_BUF_ERROR
  throw FileWriteError("zlib failed to compress " + name);
}

void ChunkWriter::Write(hid_t dataset, hid_t file_type, hid_t memory_type, const hsize_t* offset,
                        std::size_t chunk_elements, const void* values, std::size_t count, bool compressed,
                        const std::string& name) {
  const std::size_t file_size = H5Tget_size(file_type);
  const std::size_t memory_size = H5Tget_size(memory_type);
  const std::size_t bytes = chunk_elements * file_size;
  // Converted in place, in a buffer that holds either type; then the elements past `count` are zero.
  converted_.assign(chunk_elements * std::max(file_size, memory_size), 0);
  std::memcpy(converted_.data(), values, count * memory_size);
  Check(H5Tconvert(memory_type, file_type, count, converted_.data(), nullptr, H5P_DEFAULT), "H5Tconvert",
        "convert " + name);
  std::fill(converted_.begin() + static_cast<std::ptrdiff_t>(count * file_size), converted_.end(), 0);
  const unsigned char* chunk = converted_.data();
  std::size_t chunk_bytes = bytes;
  std::uint32_t skipped = 0;  // the chunk's filter mask: bit i set where filter i was not applied
  if (compressed) {
    if (file_size > 1) {  // filter 0, shuffle: nothing to do on bytes
      shuffled_.resize(bytes);
      Shuffle(converted_.data(), chunk_elements, file_size, shuffled_.data());
      chunk = shuffled_.data();
    }
    // Filter 1, deflate, which H5Pset_deflate makes optional: HDF5 skips it where its output
    // does not fit.
    if (const std::size_t deflated = Deflate(chunk, bytes, name); deflated > 0) {
      chunk = deflated_.data();
      chunk_bytes = deflated;
    } else {
      skipped |= 1u << 1;
    }
  }
  Check(H5Dwrite_chunk(dataset, H5P_DEFAULT, skipped, offset, chunk_bytes, chunk), "H5Dwrite_chunk",
        "write " + name);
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

void SkipHdf5CloseAtExit() { H5dont_atexit(); }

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

/// The string size of `values`: the longest, at least 1 byte.
std::size_t TextSize(const std::vector<std::string>& values) {
  std::size_t size = 1;
  for (const auto& value : values) size = std::max(size, value.size());
  return size;
}

Handle StringType(std::size_t size) {
  Handle type(Check(H5Tcopy(H5T_C_S1), "H5Tcopy", "copy a string type"), H5Tclose);
  Check(H5Tset_size(type.get(), size), "H5Tset_size", "size a string type");
  Check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "H5Tset_cset", "set UTF-8");
  return type;
}

/// Fixed-length UTF-8 strings of `type` (TextSize bytes), each padded with NULs.
void WriteTexts(hid_t object, const std::string& name, const std::vector<std::string>& values, hid_t type, hid_t space) {
  const std::size_t size = H5Tget_size(type);
  std::string buffer(values.size() * size, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) buffer.replace(i * size, values[i].size(), values[i]);
  WriteAttribute(object, name, type, type, space, buffer.data());
}

}  // namespace

void WriteStringAttribute(hid_t object, const std::string& name, const std::string& value) {
  const std::vector<std::string> values{value};
  WriteTexts(object, name, values, StringType(TextSize(values)).get(), ScalarSpace().get());
}

void WriteStringAttribute(Hdf5File& file, hid_t object, const std::string& name, const std::string& value) {
  const std::vector<std::string> values{value};
  WriteTexts(object, name, values, file.string_type(TextSize(values)), file.scalar_space());
}

void WriteStringsAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values) {
  WriteTexts(object, name, values, StringType(TextSize(values)).get(), ListSpace(values.size()).get());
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
