# The outside world: scenario loading, reports, result files, the coldgas command line.
add_library(coldgas_io
  scenario.cpp          # TOML scenario loader and --set overrides (scenario-format.md)
  size_command.cpp      # coldgas size / select: readable and JSON reports of the sizing
  simulate_command.cpp  # coldgas simulate: replay, comparison, JSON
  hdf5_file.cpp         # the HDF5 writing the result and sweep files share
  result_file.cpp       # HDF5 result file writer (results-format.md)
  sweep_command.cpp     # coldgas sweep
)
add_library(coldgas::io ALIAS coldgas_io)
target_include_directories(coldgas_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(coldgas_io PUBLIC coldgas::models coldgas::sim
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt hdf5::hdf5
  Threads::Threads)
target_compile_definitions(coldgas_io PUBLIC COLDGAS_VERSION="${PROJECT_VERSION}")

add_executable(coldgas main.cpp)
target_link_libraries(coldgas PRIVATE coldgas::io CLI11::CLI11)
