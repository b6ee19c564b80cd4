// The result file of a replay in three axes: /timeseries/quaternion (N x 4) and
// /timeseries/body_rate_rad_per_s (N x 3) beside the 1-D series, their units, and their values
// equal to what the replay streamed; the new /corrections/ columns.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/recorders.hpp"
#include "io/result_file.hpp"
#include "scenario/scenario.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {
namespace result_file_three_axis_test {

/// The dims of a dataset, and its values as doubles (row-major).
std::vector<hsize_t> Dims(hid_t file, const char* path, std::vector<double>* values = nullptr) {
  const hid_t dataset = H5Dopen2(file, path, H5P_DEFAULT);
  if (dataset < 0) return {};
  const hid_t space = H5Dget_space(dataset);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  if (values != nullptr) {
    hsize_t count = 1;
    for (hsize_t d : dims) count *= d;
    values->resize(count);
    H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values->data());
  }
  H5Sclose(space);
  H5Dclose(dataset);
  return dims;
}

TEST(ResultFileThreeAxis, TimeseriesHoldsTheQuaternionAndTheBodyRate) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("coldgas_three_axis_" + std::to_string(::getpid()) + ".h5");
  const Scenario scenario =
      LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml",
                   {"simulation.attitude=three_axis", "simulation.output=full", "simulation.corrections=2500",
                    "satellite.inertia_tensor_kgm2=[[9.7, 0, 0.3], [0, 8, 0], [0.3, 0, 11]]"});
  const SizingResult design = SizeDesign(scenario);
  std::vector<sim::Sample> samples;
  {
    ResultFileWriter writer(path.string(), scenario, design, SizingJson(scenario, design));
    sim::TeeRecorder kept(writer);
    sim::ReplayMission(scenario, scenario.simulation, design, kept);
    writer.Commit({});
    samples = kept.samples;
  }
  ASSERT_GT(samples.size(), 16384U * 2);  // more than two chunks of the series
  const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hsize_t rows = samples.size();
  EXPECT_EQ(Dims(file, "/timeseries/time_s"), std::vector<hsize_t>{rows});
  std::vector<double> quaternion, rate;
  EXPECT_EQ(Dims(file, "/timeseries/quaternion", &quaternion), (std::vector<hsize_t>{rows, 4}));
  EXPECT_EQ(Dims(file, "/timeseries/body_rate_rad_per_s", &rate), (std::vector<hsize_t>{rows, 3}));
  // Bit for bit what was streamed, row by row.
  std::size_t mismatches = 0;
  double largest_x = 0.0;  // the product of inertia I_xz couples x into the turn about z
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t k = 0; k < 4; ++k) mismatches += quaternion[4 * i + k] != samples[i].quaternion[k];
    for (std::size_t k = 0; k < 3; ++k) mismatches += rate[3 * i + k] != samples[i].body_rate_rad_per_s[k];
    largest_x = std::max(largest_x, std::abs(rate[3 * i]));
  }
  EXPECT_EQ(mismatches, 0U);
  EXPECT_GT(largest_x, 0.0);
  for (const char* name : {"/corrections/cross_axis_error_deg", "/corrections/end_body_rate_deg_per_s",
                           "/corrections/delta_v_m_per_s", "/corrections/supported"}) {
    EXPECT_EQ(Dims(file, name), std::vector<hsize_t>{2500}) << name;
  }
  H5Fclose(file);
  std::filesystem::remove(path);
}

TEST(ResultFileThreeAxis, SingleAxisFilesHaveNoVectorSeries) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("coldgas_single_axis_" + std::to_string(::getpid()) + ".h5");
  const Scenario scenario = LoadScenario(std::string(COLDGAS_SOURCE_DIR) + "/scenarios/default.toml",
                                         {"simulation.output=full", "simulation.corrections=2"});
  const SizingResult design = SizeDesign(scenario);
  {
    ResultFileWriter writer(path.string(), scenario, design, SizingJson(scenario, design));
    sim::ReplayMission(scenario, scenario.simulation, design, writer);
    writer.Commit({});
  }
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_TRUE(Dims(file, "/timeseries/quaternion").empty());
  EXPECT_FALSE(Dims(file, "/timeseries/time_s").empty());
  H5Fclose(file);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace coldgas
