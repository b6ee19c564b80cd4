# libFuzzer harnesses (COLDGAS_FUZZ=ON with clang; fuzz/README.md, fuzz/run.sh): one per input
# coldgas reads -- the scenario file's TOML text, --set overrides, --vary axes.
function(coldgas_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

coldgas_fuzzer(scenario_fuzzer coldgas::scenario)
coldgas_fuzzer(set_fuzzer coldgas::scenario)
coldgas_fuzzer(vary_fuzzer coldgas::studies)
