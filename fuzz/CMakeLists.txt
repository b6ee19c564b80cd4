# libFuzzer harnesses (COLDGAS_FUZZ=ON with clang; fuzz/README.md, fuzz/run.sh): one per input
# coldgas reads -- the scenario file's TOML text, --set overrides, --vary axes, optimize's --free
# boxes, a ground test's [blowdown] section. `cmake --build BUILD --target fuzzers` builds them
# (CI: in build-sanitize/, tools/test_all.sh).

# The fuzzer's coverage (fuzz/instrument.cmake) in the libraries the harnesses link, and only
# there: the command line's and the writers' libraries, the suites and the coldgas executable of
# the same tree are compiled without it, and so are fmt's and spdlog's compiled parts
# (deps/CMakeLists.txt: outside the sanitizers too).
foreach(library coldgas_toml coldgas_models coldgas_sim coldgas_scenario coldgas_studies)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(coldgas_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link)  # the harness itself too
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

coldgas_fuzzer(scenario_fuzzer coldgas::scenario)
coldgas_fuzzer(set_fuzzer coldgas::scenario)
coldgas_fuzzer(vary_fuzzer coldgas::studies)
coldgas_fuzzer(blowdown_fuzzer coldgas::scenario)
# The --free parser and its checks (app/optimize_study.cpp) without the rest of the command
# line: the application library's objects it calls, not coldgas::cli (every command linked for one
# parser). Those four files carry the fuzzer's coverage in coldgas_app itself, so they are compiled
# once in this tree (the tests link the same objects, the coverage hooks no-ops there), not a
# second time for the harness; the linker takes from the archive only the objects they reach.
# (Compiled without the library's precompiled header, which is not instrumented.)
set(coldgas_free_fuzzer_app_sources optimize_study.cpp arguments.cpp optimize_run.cpp simulate_run.cpp)
list(TRANSFORM coldgas_free_fuzzer_app_sources PREPEND ${PROJECT_SOURCE_DIR}/app/)
set_source_files_properties(${coldgas_free_fuzzer_app_sources} TARGET_DIRECTORY coldgas_app
  PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link SKIP_PRECOMPILE_HEADERS ON)
coldgas_fuzzer(free_fuzzer coldgas::app)
add_custom_target(fuzzers DEPENDS scenario_fuzzer set_fuzzer vary_fuzzer blowdown_fuzzer free_fuzzer)
