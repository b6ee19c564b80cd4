# GoogleTest suites, mirroring the folders they test. COLDGAS_SOURCE_DIR lets tests find what the
# checkout holds: the scenarios and the verification data in tests/data/ (nothing outside it).

# coldgas_test(NAME "LIBRARY[;LIBRARY]" source...): a suite that links only the layer it tests.
function(coldgas_test name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COLDGAS_BINARY="$<TARGET_FILE:coldgas>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
include(GoogleTest)

# models/ alone, and the Table 5.3 / 5.1 verification (which reads the report's scenario files
# through the loader).
coldgas_test(test_models coldgas::scenario
  models/gas_test.cpp
  models/nozzle_test.cpp
  models/feed_line_test.cpp
  models/tank_test.cpp
  models/maneuver_test.cpp
  models/cost_test.cpp
  models/sizing_test.cpp
  models/table53_test.cpp
  models/helmholtz_test.cpp
  models/replay_blocks_test.cpp
)
coldgas_test(test_sim "coldgas::scenario;coldgas::sim"
  sim/mission_test.cpp
  sim/rigid_body_test.cpp     # the three-axis rigid body through the integrator
  sim/mission_three_axis_test.cpp  # the replay in three axes against the single-axis one
  sim/mission_nozzles_test.cpp     # thrusters.layout = "explicit": nozzles, a tilted one
  sim/mission_closed_loop_test.cpp # simulation.control = "closed_loop" past the dropout
  sim/mission_free_rest_test.cpp   # simulation.rest_attitude = "free"
)
coldgas_test(test_io coldgas::io
  tools/io/scenario_test.cpp
  tools/io/scenario_schema_test.cpp
  tools/io/scenario_bounds_test.cpp
  tools/io/result_file_test.cpp
  tools/io/output_file_test.cpp
  tools/io/toml_input_test.cpp
  tools/io/scenario_three_axis_test.cpp  # the keys of the attitude in three axes (arrays)
  tools/io/result_file_three_axis_test.cpp  # /timeseries/quaternion and body_rate_rad_per_s
)
coldgas_test(test_cli coldgas::cli
  tools/cli/cli_test.cpp
  tools/cli/size_command_test.cpp
  tools/cli/sweep_test.cpp
  tools/cli/output_test.cpp
  tools/plot_test.cpp
  tools/plot_attitude_test.cpp  # tools/plot_attitude.py: angle and cross-axis error per correction
)
# studies/ (coldgas optimize): the optimiser, and the command against sweeps and moved limits.
coldgas_test(test_studies coldgas::cli
  studies/optimize_test.cpp
  studies/montecarlo_test.cpp      # the Monte Carlo engine and the as-built design
  studies/montecarlo_cli_test.cpp  # coldgas montecarlo: files, threads, MPI processes, bad input
)
