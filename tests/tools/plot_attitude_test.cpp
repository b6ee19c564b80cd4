// tools/plot_attitude.py end to end: the real coldgas binary writes a three-axis result file from
// scenarios/default.toml, the system python3 plots it, and the PNG comes out at the size the
// script promises (9 x 6 in at 100 dpi, read from its IHDR chunk); a missing file exits 2.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace plot_attitude_test {

namespace fs = std::filesystem;

int Shell(const std::string& command) {
  const int raw = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

/// Width and height of a PNG from its IHDR chunk (bytes 16-23, big-endian).
std::pair<std::uint32_t, std::uint32_t> PngSize(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  unsigned char header[24] = {};
  file.read(reinterpret_cast<char*>(header), sizeof header);
  const auto word = [&](int at) {
    return (std::uint32_t{header[at]} << 24) | (std::uint32_t{header[at + 1]} << 16) |
           (std::uint32_t{header[at + 2]} << 8) | std::uint32_t{header[at + 3]};
  };
  return {word(16), word(20)};
}

TEST(PlotAttitude, ThreeAxisResultGivesBothPanels) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("coldgas_plot_attitude_{}", getpid());
  fs::create_directories(dir);
  const std::string source = COLDGAS_SOURCE_DIR;
  const std::string result = (dir / "run.h5").string();
  const std::string image = (dir / "attitude.png").string();
  ASSERT_EQ(Shell(fmt::format("'{}' simulate '{}/scenarios/default.toml' -q -o '{}' --set simulation.attitude=three_axis "
                              "--set simulation.corrections=20 --set "
                              "'satellite.inertia_tensor_kgm2=[[9.7, 0, 0.3], [0, 8, 0], [0.3, 0, 11]]'",
                              COLDGAS_BINARY, source, result)),
            0);
  ASSERT_EQ(Shell(fmt::format("/usr/bin/python3 '{}/tools/plot_attitude.py' '{}' -o '{}'", source, result, image)), 0);
  EXPECT_EQ(PngSize(image), (std::pair<std::uint32_t, std::uint32_t>{900, 600}));
  EXPECT_EQ(Shell(fmt::format("/usr/bin/python3 '{}/tools/plot_attitude.py' '{}'", source, (dir / "none.h5").string())), 2);
  // --describe (issue 26, as the other plots have it): the title, both axes' labels, the legend,
  // then the image's path, on standard output.
  const std::string described = (dir / "described.txt").string();
  ASSERT_EQ(std::system(fmt::format("/usr/bin/python3 '{}/tools/plot_attitude.py' '{}' -o '{}' --describe > '{}'",
                                    source, result, image, described).c_str()),
            0);
  std::ifstream file(described);
  const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  for (const char* line : {"title: INPE-3638 Table 5.1 case 8", "y label: achieved angle [deg]",
                           "y label: cross-axis error [deg]", "x label: correction", "legend: achieved (replay)",
                           "legend: target \u0394\u03c8"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  EXPECT_TRUE(text.ends_with(image + "\n")) << text;
  fs::remove_all(dir);
}

}  // namespace
