# The outside world, split by job:
#   io/   the I/O library: the scenario loader (coldgas::scenario, what comes in) and the writers
#         of the results (coldgas::io, what goes out)
#   app/  the jobs the command line and the Python module share (coldgas::app): load, size,
#         replay, study, their JSON objects, the exports
#   cli/  the coldgas command line (coldgas::cli), the only code that writes to standard output
#   *.py, *.sh  the scripts: plots, setup, the default run, the test run
# Data flows one way: coldgas::scenario -> models/sizing, sim/replay, studies/ -> coldgas::io -> app -> cli, python.
add_library(coldgas_scenario
  io/scenario.cpp        # the reader: TOML scenario in, validated Scenario out (docs/scenario-format.md)
  io/scenario_schema.cpp # every key once: type, unit, default, range, meaning, typed access
  io/scenario_text.cpp   # Scenario::text with the --set values written in
  io/suggestions.cpp     # "did you mean"
  io/input_hints.cpp     # warnings for likely unit slips (accepted values engineers rarely mean)
  io/toml_values.cpp     # --set values read as their key's type, TOML text of values
  io/blowdown_scenario.cpp # [blowdown] resolved: the sized sphere or the given vessel
)
add_library(coldgas::scenario ALIAS coldgas_scenario)
target_include_directories(coldgas_scenario PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/coldgas>)
target_link_libraries(coldgas_scenario PUBLIC coldgas::models coldgas::toml PRIVATE coldgas::fmt)

# HDF5 for the writers (CMakeLists.txt, COLDGAS_STATIC_DEPENDENCIES): the archive where an
# executable links them, the shared library elsewhere (the Python module).
add_library(coldgas_hdf5 INTERFACE)
add_library(coldgas::hdf5 ALIAS coldgas_hdf5)
if(COLDGAS_STATIC_DEPENDENCIES)
  set(coldgas_executable "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
  target_link_libraries(coldgas_hdf5 INTERFACE
    "$<${coldgas_executable}:${coldgas_hdf5_archive};${coldgas_sz_archive};${coldgas_aec_archive};${coldgas_z_archive};${CMAKE_DL_LIBS};m>"
    "$<$<NOT:${coldgas_executable}>:hdf5::hdf5>" Threads::Threads)
  target_include_directories(coldgas_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(coldgas_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
else()
  target_link_libraries(coldgas_hdf5 INTERFACE hdf5::hdf5)
endif()

add_library(coldgas_io
  io/output_file.cpp    # output paths, temporaries renamed into place, their removal on signals
  io/hdf5_file.cpp      # the HDF5 writing the result and sweep files share
  io/sweep_file.cpp     # the sweep file, HDF5 or CSV (docs/results-format.md)
  io/montecarlo_file.cpp # the Monte Carlo file: /runs/ and /summary/ (docs/results-format.md)
  io/result_file.cpp    # HDF5 result file writer (docs/results-format.md)
  io/sizing_report.cpp  # the size JSON object and the readable sizing report
  io/sizing_fields.cpp  # the numeric fields of the sizing, by their names in the formats
  io/blowdown_file.cpp  # coldgas blowdown: the measured pressure CSV in, the HDF5 file out
  io/svg_plot.cpp       # inline SVG line plots (axes, ticks, legend) for the HTML report
  io/html_report.cpp    # coldgas report: the design report as one self-contained HTML page
)
add_library(coldgas::io ALIAS coldgas_io)
target_include_directories(coldgas_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/coldgas>)
target_link_libraries(coldgas_io PUBLIC coldgas::scenario coldgas::studies coldgas::sim
  nlohmann_json::nlohmann_json coldgas::fmt coldgas::hdf5)
target_compile_definitions(coldgas_io PUBLIC COLDGAS_VERSION="${PROJECT_VERSION}")

# The application layer: the jobs both front ends call, one function each with a typed outcome,
# their JSON objects and reports, the exports and the integer arguments' ranges (issue 26). The
# command line (coldgas::cli) and the Python module (python/) link it, so neither can drift from
# the other; nothing here includes cli/ (tests/layering_test.cpp).
add_library(coldgas_app
  app/simulate_run.cpp      # load, size, check the interval, replay the as-built system (simulate, montecarlo --run, Python)
  app/simulate_json.cpp     # the simulate JSON and report, the end of life against the closed forms
  app/assess_run.cpp        # load, size, assess (studies/assess.hpp): the table, its JSON and report
  app/report_run.cpp        # the design report's page (coldgas report, Python's report)
  app/optimize_study.cpp    # optimize's study: the free keys, the evaluator, the shadow prices in limit units, the JSON
  app/optimize_run.cpp      # load, free the box's keys, optimise (coldgas optimize, Python's optimize)
  app/sweep_summary.cpp     # the sweep's summary, text and JSON
  app/montecarlo_json.cpp   # the Monte Carlo's JSON summary
  app/blowdown_run.cpp      # a [blowdown] run, calibrated or not, and its JSON
  app/properties_json.cpp   # the reference equations of state at (p, T), as JSON
  app/exports.cpp           # GMAT and Basilisk thruster models with fitted polynomials
  app/arguments.cpp         # the integer arguments' ranges and the tank states, for the commands and Python
)
add_library(coldgas::app ALIAS coldgas_app)
target_link_libraries(coldgas_app PUBLIC coldgas::io coldgas::studies coldgas::spdlog Threads::Threads)

# The command line: its subcommands as a library (the tests call them), and the executable.
add_library(coldgas_cli
  cli/size_command.cpp      # coldgas size / select: readable and JSON reports of the sizing
  cli/simulate_command.cpp  # coldgas simulate: replay, comparison, JSON
  cli/sweep_command.cpp     # coldgas sweep
  cli/optimize_command.cpp  # coldgas optimize (tools/app/optimize_run.hpp)
  cli/export_command.cpp    # coldgas export gmat|basilisk (tools/app/exports.hpp)
  cli/montecarlo_command.cpp  # coldgas montecarlo (studies/montecarlo.hpp), over MPI processes when built with it
  cli/processes.cpp         # the processes of an MPI launch: blocks, gathers (montecarlo, sweep)
  cli/sweep_wire.cpp        # sweep points as bytes between processes (CBOR)
  cli/assess_command.cpp    # coldgas assess (studies/assess.hpp): what each of the report's assumptions costs
  cli/blowdown_command.cpp  # coldgas blowdown: a vessel through an orifice, --calibrate C_d
  cli/properties_command.cpp  # coldgas properties: the reference equations of state at (p, T)
  cli/report_command.cpp    # coldgas report: the design report, one self-contained HTML file
  cli/progress_bar.cpp      # the progress bar on a terminal (simulate, blowdown)
)
add_library(coldgas::cli ALIAS coldgas_cli)
target_link_libraries(coldgas_cli PUBLIC coldgas::app coldgas::io coldgas::studies coldgas::spdlog Threads::Threads)
target_link_libraries(coldgas_cli PRIVATE ${CMAKE_DL_LIBS})

add_executable(coldgas cli/main.cpp)
target_link_libraries(coldgas PRIVATE coldgas::cli CLI11::CLI11)
# The C++ runtime linked in (issue 24): no C++ shared library is left (deps/CMakeLists.txt), so
# a process maps and relocates none (libstdc++'s ~1700 symbol look-ups at every start); the MPI
# plugin is plain C.
if(COLDGAS_STATIC_DEPENDENCIES AND NOT COLDGAS_SANITIZE AND NOT COLDGAS_FUZZ)
  target_link_options(coldgas PRIVATE -static-libstdc++ -static-libgcc)
endif()

# MPI in a plugin (issue 24): coldgas_mpi.so beside the executable, the only code that links
# OpenMPI, loaded by cli/processes.cpp only when a launcher (mpirun, srun) started the process;
# no other command loads or initialises OpenMPI. `cmake --install` puts it in LIBDIR/coldgas/.
if(COLDGAS_MPI)
  include(GNUInstallDirs)
  add_library(coldgas_mpi MODULE cli/mpi_plugin.c)
  target_link_libraries(coldgas_mpi PRIVATE MPI::MPI_C)
  set_target_properties(coldgas_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_dependencies(coldgas coldgas_mpi)
  file(RELATIVE_PATH coldgas_mpi_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/coldgas)
  target_compile_definitions(coldgas_cli PUBLIC COLDGAS_HAVE_MPI)
  set_source_files_properties(cli/processes.cpp PROPERTIES
    COMPILE_DEFINITIONS "COLDGAS_MPI_PLUGIN_FROM_BINDIR=\"${coldgas_mpi_from_bindir}\"")
endif()
