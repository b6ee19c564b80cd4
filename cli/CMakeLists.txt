# The command line: its subcommands as a library (the tests call them), and the executable.
add_library(coldgas_cli
  size_command.cpp      # coldgas size / select: readable and JSON reports of the sizing
  simulate_command.cpp  # coldgas simulate: replay, comparison, JSON
  sweep_command.cpp     # coldgas sweep (app/sweep_run.hpp), over MPI processes when built with it
  optimize_command.cpp  # coldgas optimize (app/optimize_run.hpp)
  export_command.cpp    # coldgas export gmat|basilisk (app/exports.hpp)
  montecarlo_command.cpp  # coldgas montecarlo (app/montecarlo_run.hpp), over MPI processes when built with it
  processes.cpp         # the processes of an MPI launch: blocks, gathers (montecarlo, sweep)
  sweep_wire.cpp        # sweep points as bytes between processes (CBOR)
  assess_command.cpp    # coldgas assess (app/assess_run.hpp): what each of the report's assumptions costs
  blowdown_command.cpp  # coldgas blowdown: a vessel through an orifice, --calibrate C_d
  properties_command.cpp  # coldgas properties: the reference equations of state at (p, T)
  report_command.cpp    # coldgas report: the design report, one self-contained HTML file
  progress_bar.cpp      # the progress bar on a terminal (simulate, blowdown)
)
add_library(coldgas::cli ALIAS coldgas_cli)
# The studies come through app (the front ends include app/, io/ and their types: tests/layering_test.cpp).
target_link_libraries(coldgas_cli PUBLIC coldgas::app coldgas::io coldgas::spdlog Threads::Threads)
target_link_libraries(coldgas_cli PRIVATE ${CMAKE_DL_LIBS})
# The JSON library, fmt and spdlog parsed once for the library (io/CMakeLists.txt).
target_precompile_headers(coldgas_cli PRIVATE <nlohmann/json.hpp> <fmt/format.h> <spdlog/spdlog.h> <string> <vector>)
# A unity build (app/CMakeLists.txt); processes.cpp, with a definition of its own, is compiled alone.
set_target_properties(coldgas_cli PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${COLDGAS_LIBRARY_UNITY_BATCH})

add_executable(coldgas main.cpp)
target_link_libraries(coldgas PRIVATE coldgas::cli CLI11::CLI11)
# build/tools/coldgas, where it was before the move to cli/ (README, the scripts, compare_builds.py).
set_target_properties(coldgas PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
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
  add_library(coldgas_mpi MODULE mpi_plugin.c)
  target_link_libraries(coldgas_mpi PRIVATE MPI::MPI_C)
  set_target_properties(coldgas_mpi PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
  add_dependencies(coldgas coldgas_mpi)
  file(RELATIVE_PATH coldgas_mpi_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/coldgas)
  target_compile_definitions(coldgas_cli PUBLIC COLDGAS_HAVE_MPI)
  set_source_files_properties(processes.cpp PROPERTIES
    COMPILE_DEFINITIONS "COLDGAS_MPI_PLUGIN_FROM_BINDIR=\"${coldgas_mpi_from_bindir}\"")
endif()
