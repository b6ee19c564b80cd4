# The application layer: the jobs both front ends call, one function each with a typed outcome,
# the exports and the integer arguments' ranges (issue 26). The command line (coldgas::cli) and
# the Python module (python/) link it and the writers above it (coldgas::io: the JSON objects, the
# reports, the files), so neither can drift from the other; what a job writes goes through a
# recorder or callback it is handed; nothing here includes io/ or cli/ (tests/layering_test.cpp).
add_library(coldgas_app
  simulate_run.cpp      # load, size, check the interval, replay the as-built system (simulate, montecarlo --run, Python)
  size_run.cpp          # load, size, refuse what the sizing alone can tell (coldgas size, Python's size)
  select_run.cpp        # load, size and rank several designs (coldgas select)
  assess_run.cpp        # load, size, assess (studies/assess.hpp)
  montecarlo_run.cpp    # load, size, the nominal run, every run into the summary (coldgas montecarlo, Python's montecarlo)
  sweep_run.cpp         # the axes, load, size every grid point (coldgas sweep, Python's sweep)
  report_run.cpp        # the design report's results (coldgas report, Python's report; the page: io/html_report.hpp)
  optimize_study.cpp    # optimize's study: the free keys, the evaluator, the shadow prices in limit units
  optimize_run.cpp      # load, free the box's keys, optimise (coldgas optimize, Python's optimize)
  blowdown_run.cpp      # a [blowdown] run, calibrated or not
  exports.cpp           # GMAT and Basilisk thruster models with fitted polynomials (their texts: io/export_text.cpp)
  arguments.cpp         # the integer arguments' ranges and the tank states, for the commands and Python
)
add_library(coldgas::app ALIAS coldgas_app)
target_include_directories(coldgas_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/coldgas>)
target_link_libraries(coldgas_app PUBLIC coldgas::studies coldgas::scenario coldgas::sim coldgas::models coldgas::fmt
  PRIVATE coldgas::spdlog Threads::Threads)
target_compile_definitions(coldgas_app PUBLIC COLDGAS_VERSION="${PROJECT_VERSION}")
# fmt and spdlog parsed once for the library (io/CMakeLists.txt); no JSON here (io/ writes it).
target_precompile_headers(coldgas_app PRIVATE <fmt/format.h> <spdlog/spdlog.h> <string> <vector>)
# A unity build: the files compiled COLDGAS_LIBRARY_UNITY_BATCH at a time as one translation unit,
# so the layers' headers are parsed and instantiated once per batch (CMakeLists.txt). A file's
# helpers of the same name as another's are named apart.
set_target_properties(coldgas_app PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${COLDGAS_LIBRARY_UNITY_BATCH})
