# The writers (coldgas::io): what goes out. The HDF5 result, sweep, Monte Carlo and blowdown files,
# the size JSON and report, the HTML report and its SVG plots, output paths that are complete or
# absent (docs/results-format.md).
# HDF5 for the writers (CMakeLists.txt, COLDGAS_STATIC_DEPENDENCIES): the archive where an
# executable links them, the shared library elsewhere (the Python module); with it zlib, which
# io/hdf5_file.cpp (ChunkWriter) calls itself to deflate the chunks HDF5's filter would.
add_library(coldgas_hdf5 INTERFACE)
add_library(coldgas::hdf5 ALIAS coldgas_hdf5)
if(COLDGAS_STATIC_DEPENDENCIES)
  set(coldgas_executable "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  target_link_libraries(coldgas_hdf5 INTERFACE
    "$<${coldgas_executable}:${coldgas_hdf5_archive};${coldgas_sz_archive};${coldgas_aec_archive};${coldgas_z_archive};${CMAKE_DL_LIBS};m>"
    "$<$<NOT:${coldgas_executable}>:hdf5::hdf5;ZLIB::ZLIB>" Threads::Threads)
  target_include_directories(coldgas_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(coldgas_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
else()
  target_link_libraries(coldgas_hdf5 INTERFACE hdf5::hdf5 ZLIB::ZLIB)
endif()

add_library(coldgas_io
  output_file.cpp    # output paths, temporaries renamed into place, their removal on signals
  hdf5_file.cpp      # the HDF5 writing the result and sweep files share
  sweep_file.cpp     # the sweep file, HDF5 or CSV (docs/results-format.md)
  montecarlo_file.cpp # the Monte Carlo file: /runs/ and /summary/ (docs/results-format.md)
  result_file.cpp    # HDF5 result file writer (docs/results-format.md)
  sizing_report.cpp  # the size JSON object and the readable sizing report
  sizing_fields.cpp  # the numeric fields of the sizing, by their names in the formats
  select_report.cpp  # the select JSON and its table
  blowdown_file.cpp  # coldgas blowdown: the measured pressure CSV in, the HDF5 file out
  svg_plot.cpp       # inline SVG line plots (axes, ticks, legend) for the HTML report
  html_report.cpp    # coldgas report: the design report as one self-contained HTML page
  simulate_json.cpp  # the simulate JSON and report, the end of life against the closed forms
  assess_report.cpp  # the assess JSON and its table
  optimize_report.cpp # the optimize JSON and its report
  blowdown_json.cpp  # the blowdown JSON
  sweep_summary.cpp  # the sweep's summary, text and JSON
  montecarlo_json.cpp # the Monte Carlo's JSON summary
  montecarlo_report.cpp # the Monte Carlo's readable report
  properties_json.cpp # the reference equations of state at (p, T), as JSON
  export_text.cpp    # the exports' texts: GMAT script, Basilisk JSON and Python module
)
add_library(coldgas::io ALIAS coldgas_io)
target_include_directories(coldgas_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/coldgas>)
# io sits above app (issue 25): the writers take the jobs' typed outcomes (app/*_run.hpp).
target_link_libraries(coldgas_io PUBLIC coldgas::app coldgas::scenario coldgas::studies coldgas::sim
  nlohmann_json::nlohmann_json coldgas::fmt coldgas::hdf5)
# The JSON library and fmt parsed once for the library, not once per file (a precompiled header:
# measured, they are about a third of a writer's or a command's compile; cli/ and app/ the same).
target_precompile_headers(coldgas_io PRIVATE <nlohmann/json.hpp> <fmt/format.h> <string> <vector>)
# A unity build (app/CMakeLists.txt); the helpers the writers' Impl structs hold are in a namespace
# after their file (result_file, montecarlo_file), not an anonymous one (GCC's -Wsubobject-linkage).
set_target_properties(coldgas_io PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${COLDGAS_LIBRARY_UNITY_BATCH})
