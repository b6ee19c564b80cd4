// ChunkWriter (io/hdf5_file.hpp) against HDF5's own filter pipeline: the same column written by
// H5Dwrite through the dataset's shuffle and deflate filters (H5Zshuffle.c, H5Zdeflate.c) and by
// ChunkWriter must give the same chunk, byte for byte and with the same filter mask (read back
// with H5Dread_chunk), and HDF5's decoder must read ChunkWriter's chunk back as the values given.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "io/hdf5_file.hpp"

namespace coldgas {
namespace chunk_writer_test {

namespace fs = std::filesystem;

struct ChunkRead {
  std::uint32_t mask = 0;
  std::vector<unsigned char> bytes;
};

ChunkRead ReadChunk(hid_t dataset, hsize_t first) {
  ChunkRead chunk;
  hsize_t size = 0;
  EXPECT_GE(H5Dget_chunk_storage_size(dataset, &first, &size), 0);
  chunk.bytes.resize(size);
  EXPECT_GE(H5Dread_chunk(dataset, H5P_DEFAULT, &first, &chunk.mask, chunk.bytes.data()), 0);
  return chunk;
}

/// Writes `values` (`memory_type`) as `file_type` into two 1-D datasets of `chunk_rows`-row
/// chunks, one by H5Dwrite, one by ChunkWriter, and compares their chunks and values.
template <typename T>
void ExpectSameChunks(const std::string& name, hid_t file_type, hid_t memory_type, const std::vector<T>& values,
                      hsize_t chunk_rows, bool compressed) {
  SCOPED_TRACE(name);
  const fs::path path = fs::temp_directory_path() / ("coldgas_chunk_writer_" + name + std::to_string(::getpid()) + ".h5");
  fs::remove(path);
  {
    Hdf5File file(path.string());
    const hsize_t initial = 0, maximum = H5S_UNLIMITED;
    const Handle space(H5Screate_simple(1, &initial, &maximum), H5Sclose);
    const Handle create(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    ASSERT_GE(H5Pset_chunk(create.get(), 1, &chunk_rows), 0);
    if (compressed) {
      ASSERT_GE(H5Pset_shuffle(create.get()), 0);
      ASSERT_GE(H5Pset_deflate(create.get(), 1), 0);
    }
    Handle by_hdf5 = file.CreateDataset(file.get(), "hdf5", file_type, space.get(), create.get());
    Handle by_writer = file.CreateDataset(file.get(), "writer", file_type, space.get(), create.get());
    const hsize_t count = values.size();
    ASSERT_GE(H5Dset_extent(by_hdf5.get(), &count), 0);
    ASSERT_GE(H5Dset_extent(by_writer.get(), &count), 0);
    ASSERT_GE(H5Dwrite(by_hdf5.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    ChunkWriter writer(1);
    for (hsize_t first = 0; first < count; first += chunk_rows) {
      const std::size_t rows = std::min<hsize_t>(chunk_rows, count - first);
      writer.Write(by_writer.get(), file_type, memory_type, &first, chunk_rows, values.data() + first, rows, compressed,
                   name);
    }
    for (hsize_t first = 0; first < count; first += chunk_rows) {
      const ChunkRead a = ReadChunk(by_hdf5.get(), first);
      const ChunkRead b = ReadChunk(by_writer.get(), first);
      EXPECT_EQ(a.mask, b.mask) << "chunk at " << first;
      EXPECT_EQ(a.bytes, b.bytes) << "chunk at " << first;
    }
    std::vector<T> back(values.size());
    ASSERT_GE(H5Dread(by_writer.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0);
    if constexpr (std::is_floating_point_v<T>) {
      for (std::size_t i = 0; i < values.size(); ++i) {
        EXPECT_EQ(std::memcmp(&back[i], &values[i], sizeof(T)), 0) << i;  // bits, NaN too
      }
    }
    by_hdf5.Close();
    by_writer.Close();
    EXPECT_TRUE(file.Close());
  }
  fs::remove(path);
}

TEST(ChunkWriter, Float64ColumnsMatchHdf5sShuffleAndDeflate) {
  // A smooth column (what the tables hold: compressible high bytes), a last partial chunk of fill,
  // NaN, and two chunks of random bits (incompressible: deflate's stored blocks).
  std::vector<double> smooth(1000);
  for (std::size_t i = 0; i < smooth.size(); ++i) smooth[i] = 1.5e7 * std::exp(-1e-3 * static_cast<double>(i));
  smooth[17] = std::nan("");
  ExpectSameChunks("smooth", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, smooth, 1024, true);
  std::mt19937_64 bits(7);
  std::vector<double> noise(2 * 256);
  for (double& x : noise) {
    const std::uint64_t word = bits() & 0x7fefffffffffffffULL;  // finite
    std::memcpy(&x, &word, sizeof x);
  }
  ExpectSameChunks("noise", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, noise, 256, true);
}

TEST(ChunkWriter, IntegerColumnsConvertAsHdf5Does) {
  std::vector<std::int64_t> codes(300);
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<std::int64_t>(i % 5) - 1;
  codes[3] = std::int64_t{1} << 40;  // past int32: HDF5's conversion saturates, so must ChunkWriter
  ExpectSameChunks("int64", H5T_STD_I64LE, H5T_NATIVE_INT64, codes, 256, true);
  ExpectSameChunks("int32", H5T_STD_I32LE, H5T_NATIVE_INT64, codes, 256, true);
  ExpectSameChunks("int8", H5T_STD_I8LE, H5T_NATIVE_INT64, codes, 256, true);
  ExpectSameChunks("int32_plain", H5T_STD_I32LE, H5T_NATIVE_INT64, codes, 256, false);
}

}  // namespace chunk_writer_test
}  // namespace coldgas
