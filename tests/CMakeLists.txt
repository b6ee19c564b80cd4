# GoogleTest suites, mirroring the folders they test. COLDGAS_SOURCE_DIR and COLDGAS_SHARED_DIR
# let tests find the scenarios and ../shared/seed/table53_printed.json.
set(COLDGAS_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "The shared folder beside the checkout")

function(coldgas_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE coldgas::io GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COLDGAS_SHARED_DIR="${COLDGAS_SHARED_DIR}"
    COLDGAS_BINARY="$<TARGET_FILE:coldgas>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
include(GoogleTest)

coldgas_test(test_models
  models/gas_test.cpp
  models/nozzle_test.cpp
  models/feed_line_test.cpp
  models/tank_test.cpp
  models/maneuver_test.cpp
  models/cost_test.cpp
  models/sizing_test.cpp
  models/table53_test.cpp
)
coldgas_test(test_sim
  sim/mission_test.cpp
  tools/result_file_test.cpp
)
coldgas_test(test_tools
  tools/scenario_test.cpp
  tools/cli_test.cpp
  tools/size_command_test.cpp
  tools/sweep_test.cpp
  tools/plot_test.cpp
)
