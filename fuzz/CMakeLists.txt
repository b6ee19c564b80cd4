# libFuzzer harnesses (COLDGAS_FUZZ=ON with clang; fuzz/README.md, fuzz/run.sh): one per input
# coldgas reads -- the scenario file's TOML text, --set overrides, --vary axes, optimize's --free
# boxes, a ground test's [blowdown] section. `cmake --build BUILD --target fuzzers` builds them
# (CI: in build-sanitize/, tools/test_all.sh).

# The fuzzer's coverage (fuzz/instrument.cmake) in the libraries the harnesses link, and only
# there: the command line's and the writers' libraries, the suites and the coldgas executable of
# the same tree are compiled without it.
foreach(library coldgas_fmt coldgas_spdlog coldgas_toml coldgas_models coldgas_sim coldgas_scenario coldgas_studies)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(coldgas_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)  # its own sources too (free_fuzzer's)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

coldgas_fuzzer(scenario_fuzzer coldgas::scenario)
coldgas_fuzzer(set_fuzzer coldgas::scenario)
coldgas_fuzzer(vary_fuzzer coldgas::studies)
coldgas_fuzzer(blowdown_fuzzer coldgas::scenario)
# The --free parser and its checks (app/optimize_study.cpp) without the rest of the command
# line: its two sources and what they call, not coldgas::cli (HDF5, MPI and every command compiled
# instrumented for one parser).
coldgas_fuzzer(free_fuzzer coldgas::studies coldgas::spdlog nlohmann_json::nlohmann_json)
target_sources(free_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/app/optimize_study.cpp
               ${PROJECT_SOURCE_DIR}/app/arguments.cpp ${PROJECT_SOURCE_DIR}/io/sizing_report.cpp
               ${PROJECT_SOURCE_DIR}/io/sizing_fields.cpp ${PROJECT_SOURCE_DIR}/app/optimize_run.cpp
               ${PROJECT_SOURCE_DIR}/app/simulate_run.cpp)
target_compile_definitions(free_fuzzer PRIVATE COLDGAS_VERSION="${PROJECT_VERSION}")
add_custom_target(fuzzers DEPENDS scenario_fuzzer set_fuzzer vary_fuzzer blowdown_fuzzer free_fuzzer)
