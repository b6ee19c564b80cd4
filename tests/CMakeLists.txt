# GoogleTest suites, mirroring the folders they test. COLDGAS_SOURCE_DIR lets tests find what the
# checkout holds: the scenarios and the verification data in tests/data/ (nothing outside it).

# A suite links only its layer and below (issue 25: never a test linking a layer above the one it
# tests). Its layer is its name's (test_sim: sim) or coldgas_suite_layer_<name>'s; what each
# layer reaches is the arrows of docs/architecture.md (tests/layering_test.cpp checks the
# includes). A suite linking a library out of its layer's reach, or a library of the tree linking
# one out of its own, stops the configuration naming both.
set(coldgas_layer_reach_models models)
set(coldgas_layer_reach_sim sim models)
set(coldgas_layer_reach_scenario scenario models)
set(coldgas_layer_reach_studies studies scenario sim models)
set(coldgas_layer_reach_app app studies scenario sim models)
set(coldgas_layer_reach_io io app studies scenario sim models)
set(coldgas_layer_reach_cli cli io app studies scenario sim models)
set(coldgas_suite_layer_test_report cli)  # coldgas report end to end
function(coldgas_require_in_reach what layer libraries)
  foreach(library IN LISTS libraries)
    if(library MATCHES "^coldgas(::|_)(models|sim|scenario|studies|app|io|cli)$")
      if(NOT CMAKE_MATCH_2 IN_LIST coldgas_layer_reach_${layer})
        list(JOIN coldgas_layer_reach_${layer} ", " reach)
        message(FATAL_ERROR "${what} (layer ${layer}) links ${library}, a layer above it: ${layer} reaches only "
                            "${reach} (docs/architecture.md, issue 25)")
      endif()
    endif()
  endforeach()
endfunction()
function(coldgas_require_suite_layer name libraries)
  string(REGEX REPLACE "^test_" "" layer ${name})
  if(DEFINED coldgas_suite_layer_${name})
    set(layer ${coldgas_suite_layer_${name}})
  endif()
  if(NOT libraries)
    return()  # links no layer (test_layering)
  endif()
  if(NOT DEFINED coldgas_layer_reach_${layer})
    message(FATAL_ERROR "test suite ${name}: no layer (name it test_<layer> or set coldgas_suite_layer_${name})")
  endif()
  coldgas_require_in_reach("test suite ${name}" ${layer} "${libraries}")
endfunction()
# The libraries' own link lines (PUBLIC and PRIVATE), so that a suite's transitive links stay in
# its reach too.
foreach(layer models sim scenario studies app io cli)
  get_target_property(coldgas_links coldgas_${layer} LINK_LIBRARIES)
  coldgas_require_in_reach("library coldgas_${layer}" ${layer} "${coldgas_links}")
endforeach()

# coldgas_test(NAME "LIBRARY[;LIBRARY]" source...): a suite that links only the layer it tests.
function(coldgas_test name library)
  coldgas_require_suite_layer(${name} "${library}")
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} coldgas_test_main)
  # The suites' own code is compiled without optimisation; what they test, the libraries, keeps
  # the build's (-O3 in Release, -O1 under the sanitizers). Measured: scenario_test.cpp compiles in
  # 5.0 s instead of 10.4 s (Release) and in 7.5 s instead of 15.6 s (ASan + UBSan); the suites
  # are about half of each CI build.
  target_compile_options(${name} PRIVATE -O0)
  # Unity batches: a suite's files compiled a few at a time as one translation unit, so the
  # headers they share (the layers', GoogleTest's, fmt's, the JSON library's) are parsed and their
  # inline functions and templates instantiated and emitted once per batch, not once per file.
  # A batch is one translation unit: each test file keeps its helpers in a namespace named after
  # the file (`namespace sweep_test {`), not an anonymous one, so that two files' helpers of the
  # same name do not meet. Measured (clean Release tree, no ccache, load ~10): 718 s of CPU
  # before this and the libraries' precompiled headers, 547 s after.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${COLDGAS_TEST_UNITY_BATCH})
  # GoogleTest, fmt, nlohmann_json and Eigen parsed once for every suite, not once per file: a
  # precompiled header, the suites' main's (coldgas_test_main below), which every suite reuses.
  # They are compiled with the same options; the definitions they add (the layers' own, toml++'s
  # TOML_HEADER_ONLY) appear in none of these headers, and the header is made without them (GCC
  # refuses a header made with a definition its user lacks, not one its user adds). Eigen too (the rigid body's headers, the
  # wall's reference solutions): GCC 12 rejects Eigen's SSE intrinsics included after a
  # precompiled header that does not hold them. test_layering, one file that links no layer, is
  # compiled without one. (The first suite, test_models, made it before: every other suite's
  # compile then waited for test_models to be compiled and linked, the end of CI's sanitizer build
  # one compile at a time.)
  if(library)
    target_precompile_headers(${name} REUSE_FROM coldgas_test_main)
  endif()
  target_compile_definitions(${name} PRIVATE
    COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COLDGAS_BINARY="$<TARGET_FILE:coldgas>")
  # The Release-only tests (coldgas_release_only_tests below) as GoogleTest filter patterns, in a
  # sanitizer tree; none elsewhere.
  set(release_only "")
  if(COLDGAS_SANITIZE AND coldgas_release_only_tests)
    list(JOIN coldgas_release_only_tests ":" release_only)
  endif()
  if(COLDGAS_TEST_SHARDS GREATER 0)
    # CI (tools/test_all.sh): the suite's tests in COLDGAS_TEST_SHARDS processes, one ctest entry
    # each (test_sim.shard3), instead of one process per test: an AddressSanitizer process takes
    # ~0.1 s of CPU to start and to check for leaks at its exit, and the two trees start ~1300.
    # A shard runs whole test suites (tests/shard_main.cpp, COLDGAS_TEST_SHARD), so that the tests
    # of a suite share what they make once. Every test still runs; a failing one is named by the
    # shard's output (--output-on-failure; GTEST_BRIEF: only failures printed), and each shard
    # writes its tests' results to tests/gtest/SHARD.xml, which test_all.sh counts. A suite of many
    # test suites or long ones has more shards, one of few fewer (coldgas_test_shards_<name>,
    # below), and its shards a ctest COST (coldgas_test_cost_<name>): ctest -j starts the costliest
    # first, so that the run does not end on one long shard with the other core idle.
    set(shards ${COLDGAS_TEST_SHARDS})
    if(DEFINED coldgas_test_shards_${name})
      math(EXPR shards "(${COLDGAS_TEST_SHARDS} * ${coldgas_test_shards_${name}} + 7) / 8")  # per 8 of the default
    endif()
    set(cost 1)
    if(DEFINED coldgas_test_cost_${name})
      set(cost ${coldgas_test_cost_${name}})
    endif()
    set(excluded "")
    if(release_only)
      set(excluded ";COLDGAS_TEST_EXCLUDE=${release_only}")
    endif()
    math(EXPR last_shard "${shards} - 1")
    foreach(shard RANGE ${last_shard})
      add_test(NAME ${name}.shard${shard} COMMAND ${name})
      set_tests_properties(${name}.shard${shard} PROPERTIES TIMEOUT 1500 COST ${cost} ENVIRONMENT
        "COLDGAS_TEST_SHARD=${shard}/${shards};GTEST_BRIEF=1;GTEST_OUTPUT=xml:${CMAKE_CURRENT_BINARY_DIR}/gtest/${name}.shard${shard}.xml${excluded}")
    endforeach()
  else()
    if(release_only)  # one ctest entry per test, those of the sanitizer tree only
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${release_only}" PROPERTIES TIMEOUT 300)
    else()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
    endif()
  endif()
endfunction()
include(GoogleTest)
# Shards per 8 of COLDGAS_TEST_SHARDS, and the ctest COST of each shard, of the suites whose tests
# are long (measured, tools/test_all.sh on 2 cores at d6f6123, the sanitizer tree: test_cli's 8
# shards took 9-35 s, test_studies' 8-31 s, test_report's 6-14 s, every other suite's under 7 s),
# and of the suites of few test suites: a shard runs whole test suites, so test_report (one test
# suite, ReportTest, whose tests share one report of the default scenario) is one process and
# test_sim (three) three.
set(coldgas_test_shards_test_cli 16)
set(coldgas_test_shards_test_studies 16)
set(coldgas_test_shards_test_report 1)
set(coldgas_test_shards_test_sim 3)
set(coldgas_test_cost_test_cli 20)
set(coldgas_test_cost_test_studies 20)
set(coldgas_test_cost_test_report 40)
# The tests whose subject is not coldgas's C++ but a script of tools/ (the plots, with matplotlib)
# or Debian's chromium run in the Release tree only, as the Python module's pytest, the installed
# package's consumer and compare_builds' self-test do: the sanitizers see nothing of a Python
# process or a browser, and what coldgas writes for them (simulate -o, sweep -o, montecarlo -o,
# report) the other tests write and check under the sanitizers too. In the sanitizer tree they
# were ~60 s of a CI run's test time (GoogleTest filter patterns, tests/shard_main.cpp).
set(coldgas_release_only_tests
  PlotTest.*                  # tests/tools/plot_test.cpp: tools/plot_*.py
  PlotAttitude.*              # tests/tools/plot_attitude_test.cpp: tools/plot_attitude.py
  MonteCarloPlot.*            # tests/cli/montecarlo_cli_test.cpp: tools/plot_montecarlo.py
  OutputTest.PlotImagesFollowTheSameRules  # tools/plot_common.py's file rules
  OptimizeCommand.TheSweepPlotMarksTheOptimumOfTheSameKeysOnly  # tools/plot_sweep.py --optimum
  ReportTest.ChromiumRendersItNotBlank     # chromium's render of the report
)
set(COLDGAS_TEST_UNITY_BATCH 8 CACHE STRING "Test files per unity batch (0: a suite in one)")
set(COLDGAS_TEST_SHARDS 0 CACHE STRING
  "Processes per test suite, one ctest entry each (0: one ctest entry and process per test)")
set(coldgas_test_headers <gtest/gtest.h> <fmt/format.h> <nlohmann/json.hpp>
  <algorithm> <cmath> <filesystem> <fstream> <sstream> <string> <vector>)
# Every suite's main: GoogleTest's, with CI's shards of whole test suites (tests/shard_main.cpp),
# and the suites' precompiled header (coldgas_test above), made with the suites' options.
add_library(coldgas_test_main OBJECT shard_main.cpp)
target_link_libraries(coldgas_test_main PUBLIC GTest::gtest PRIVATE Eigen3::Eigen)
target_compile_options(coldgas_test_main PRIVATE -O0)
target_precompile_headers(coldgas_test_main PRIVATE ${coldgas_test_headers} <Eigen/Dense>)

# models/ alone: pure functions on plain structs.
coldgas_test(test_models coldgas::models
  models/gas_test.cpp
  models/nozzle_test.cpp
  models/feed_line_test.cpp
  models/tank_test.cpp
  models/maneuver_test.cpp
  models/cost_test.cpp
  models/thruster_selection_test.cpp  # the explicit layout's thruster selection and its budget (issue 21)
  models/rigid_coast_test.cpp    # the three-axis hold's coast as Taylor series (issue 21)
  models/helmholtz_test.cpp
  models/transport_test.cpp      # helium and argon viscosity and conductivity against their data files (issue 23)
  models/replay_blocks_test.cpp
  models/reference_gas_test.cpp   # the reference gas in the replay: first law, isenthalpic regulator
  models/reference_table_test.cpp # gas.reference_evaluation = "tabulated" against the direct equation
  models/wall_heat_test.cpp       # inner natural convection, lumped wall (issue 9)
  models/wall_conduction_test.cpp # a wall of layers: series resistance, step change against Carslaw & Jaeger (issue 23)
  models/blowdown_model_test.cpp  # vessel geometry, orifice, perfect gas of the blowdown (issue 9)
  models/real_gas_nozzle_test.cpp  # the real gas's isentropic nozzle: ideal limit, dense throat, dome (issue 23)
  models/critical_point_test.cpp  # rho(p, T) around each critical point (issue 20 item 9)
)
# sim/ alone: the blocks and a plant composed by hand on plain parameter structs, the rigid body
# through the integrator. (The replays of scenario files are in test_studies: they read the file.)
coldgas_test(test_sim coldgas::sim
  sim/blocks_test.cpp             # the blocks on plain structs, a plant composed by hand (issue 25)
  sim/rigid_body_test.cpp     # the three-axis rigid body through the integrator
)
# scenario/: the loader, the key table, the rules; and the sizing of the report's cases and of
# scenario files read through the loader (Table 5.3 / 5.1, the requirements, budgets, the COPV),
# tests/models/ files that read a scenario file, so a suite of the loader's layer.
coldgas_test(test_scenario coldgas::scenario
  scenario/scenario_test.cpp
  scenario/scenario_schema_test.cpp
  scenario/toml_input_test.cpp
  scenario/real_gas_input_test.cpp   # gas.model, feed_line.regulator, tank.fill
  scenario/blowdown_scenario_test.cpp  # [blowdown]: each vessel's rules, the sized sphere (issue 9)
  scenario/scenario_three_axis_test.cpp  # the keys of the attitude in three axes (arrays)
  scenario/wall_heat_input_test.cpp   # tank.heat_transfer and the wall's keys (issue 9 sec. 3)
  scenario/timeline_input_test.cpp    # [[maneuver]]: the fields, each rejection rule, the doc's table (issue 21)
  scenario/scenario_rules_test.cpp    # the rules joining keys once; the choice tables (issue 25)
  models/requirements_test.cpp  # p_i given, a correction-time requirement, a gas margin (issue 14)
  models/budget_test.cpp         # a mission timeline's budget and sizing (issue 21)
  models/copv_test.cpp           # tank.construction = "copv": netting analysis, its cost, its optimum (issue 23)
  models/sizing_test.cpp
  models/table53_test.cpp
)
# studies/ (declared in the layers' order, before io/ and cli/: Ninja starts the compiles it can in
# the order the build file declares them, and this suite's are the longest; last, they ended
# CI's sanitizer build one at a time): the optimiser, the Monte Carlo engine, assess; and the replays of scenario files
# (tests/sim/ files that size and fly a scenario file read through the loader: scenario and sim,
# which studies joins), so a suite of the studies layer, not sim's.
coldgas_test(test_studies coldgas::studies
  studies/optimize_test.cpp        # the optimiser on a closed-form problem
  studies/montecarlo_test.cpp      # the Monte Carlo engine and the as-built design
  studies/assess_test.cpp          # coldgas assess: the report row, the load for exactly N_c, the JSON
  sim/report_cases_golden_test.cpp  # the ten report cases to the bit as the one-file replay gave them
  sim/timeline_replay_test.cpp    # [[maneuver]]: one slew entry is the report's mission to the bit; several slews
  sim/mission_test.cpp
  sim/real_gas_mission_test.cpp   # the replay with a Helmholtz fluid's energy balance
  sim/blowdown_test.cpp  # balances, the isentrope, Haque et al. (1992) I1 (issue 9)
  sim/blowdown_wall_test.cpp  # the conducting wall, its integrators and grid, the KIT Type IV blowdown (issue 23)
  sim/mission_three_axis_test.cpp  # the replay in three axes against the single-axis one
  sim/mission_nozzles_test.cpp     # thrusters.layout = "explicit": nozzles, a tilted one
  sim/mission_closed_loop_test.cpp # simulation.control = "closed_loop" past the dropout
  sim/mission_free_rest_test.cpp   # simulation.rest_attitude = "free"
  sim/wall_heat_mission_test.cpp  # tank.heat_transfer = "wall": energy, the limits (issue 9 sec. 3)
  sim/wall_conduction_mission_test.cpp  # tank.wall_model = "conduction": the lumped limit, energy, grid order, COPV (issue 23 sec. 2)
  sim/valve_leak_test.cpp         # valve ramps, the minimum impulse bit, the leak (issue 22)
  sim/one_step_phase_test.cpp     # the integrator's one-step phase: ARKODE's own replay, to the bit
  sim/mission_hold_test.cpp       # a timeline's hold in a deadband against its closed forms (issue 21)
  sim/hold_budget_test.cpp        # the hold's closed form (HoldExcessGas) against the replay over the regimes (issue 21)
  sim/mission_detumble_test.cpp   # a timeline's detumble, one axis and three, against its closed form (issue 21)
  sim/mission_explicit_test.cpp   # a hold and a detumble with explicit nozzles: the thruster selection (issue 21)
)
# io/: the writers; every numeric key at both ends of its range through the size JSON and the replay.
coldgas_test(test_io coldgas::io
  scenario/scenario_bounds_test.cpp  # every key at both ends: finite size JSON and replay, or no solution
  io/result_file_test.cpp
  io/chunk_writer_test.cpp  # ChunkWriter's chunks against HDF5's own shuffle and deflate
  io/output_file_test.cpp
  io/sizing_report_test.cpp  # warnings (unit slips, real gas, thin wall) and criterion drivers
  io/result_file_three_axis_test.cpp  # /timeseries/quaternion and body_rate_rad_per_s
  io/svg_plot_test.cpp  # the SVG plot writer of the HTML report
)
coldgas_test(test_cli coldgas::cli
  cli/cli_test.cpp
  cli/size_command_test.cpp
  cli/sweep_test.cpp
  cli/output_test.cpp
  cli/real_gas_cli_test.cpp   # simulate with gas.model, tank.fill: the initial tank, exit 2 and 4
  cli/blowdown_command_test.cpp  # coldgas blowdown: file, JSON, --calibrate, bad input (issue 9)
  cli/properties_command_test.cpp  # coldgas properties: the library's values, validity, bad input (issue 9)
  cli/command_line_numbers_test.cpp  # integers parsed strictly, numbers echoed as given (issue 20 item 13)
  cli/arguments_test.cpp  # the integer arguments' table, ParallelMap's stop (issue 20 items 17, 20)
  cli/timeline_cli_test.cpp  # coldgas size of a [[maneuver]] timeline; the other commands' not yet (issue 21)
  tools/plot_test.cpp
  tools/plot_attitude_test.cpp  # tools/plot_attitude.py: angle and cross-axis error per correction
  cli/optimize_command_test.cpp  # optimize on the default scenario (app/optimize_study.hpp) and the command
  cli/montecarlo_cli_test.cpp  # coldgas montecarlo: files, threads, MPI processes, bad input
  cli/montecarlo_run_test.cpp  # app/montecarlo_run.hpp, app/sweep_run.hpp: a split handed in is one process's result
)
# coldgas report (issue 14 sec. 6): the command end to end with a headless chromium render (a suite
# of its own, so that it builds without the other CLI suites).
coldgas_test(test_report coldgas::cli
  cli/report_command_test.cpp
)
add_dependencies(test_report coldgas)  # it runs the binary
# The layers' arrows (docs/architecture.md, issue 25): every file's #include lines read as text,
# a forbidden arrow named by file:line. It links no layer of coldgas, and reads the same text in
# either tree: in the Release tree only (coldgas_release_only_tests above).
if(NOT COLDGAS_SANITIZE)
  coldgas_test(test_layering ""
    layering_test.cpp
  )
endif()
# tools/compare_builds.py, the comparison of two builds' outputs (issues 24, 25): its self-test,
# synthetic files and this build's own simulate -o / size --json outputs run twice (the same) and
# perturbed by one element and one number in a copy (reported). A few seconds.
# A Python script's test: in the Release tree only (coldgas_release_only_tests above).
if(NOT COLDGAS_SANITIZE)
  add_test(NAME compare_builds_self_test
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/compare_builds.py --self-test $<TARGET_FILE:coldgas>)
  set_tests_properties(compare_builds_self_test PROPERTIES TIMEOUT 120)
endif()
