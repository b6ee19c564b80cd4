# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DSIZING_CONSUMER_DIR=... -P run_install_test.cmake
# Fails (FATAL_ERROR) at the first step that does not work. Both consumers enable only CXX.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "failed (${status}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(installed bin/coldgas lib/cmake/coldgas/coldgasConfig.cmake lib/cmake/coldgas/coldgasConfigVersion.cmake
        include/coldgas/models/sizing.hpp include/coldgas/scenario/scenario.hpp share/coldgas/scenarios/default.toml)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()

# The consumer sees only the prefix: no path into the source or build tree. No C compiler is given.
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/consumer -j2)
run(${WORK_DIR}/consumer/size_default)
set(from_library "${run_output}")
run(${prefix}/bin/coldgas size ${prefix}/share/coldgas/scenarios/default.toml --json -q)
set(from_command "${run_output}")
if(NOT from_library STREQUAL from_command)
  message(FATAL_ERROR "the consumer's size JSON differs from the installed coldgas's:\n${from_library}\n---\n${from_command}")
endif()
string(LENGTH "${from_library}" length)
message(STATUS "installed package: consumer built, its size JSON (${length} bytes) equals `coldgas size --json`")

# The sizing-only consumer: find_package(coldgas COMPONENTS models) with every other dependency
# made unfindable, so that a search for one fails the configure.
run(${CMAKE_COMMAND} -S ${SIZING_CONSUMER_DIR} -B ${WORK_DIR}/sizing_consumer -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER}
    -DCMAKE_DISABLE_FIND_PACKAGE_HDF5=ON -DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_tomlplusplus=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_Threads=ON)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/sizing_consumer -j2)
run(${WORK_DIR}/sizing_consumer/size_in_code)
set(sized "${run_output}")
# Its numbers against the installed command line's of the default scenario, as doubles (EQUAL
# compares the numbers read from both texts).
string(REGEX MATCHALL "[a-z_A-Z]+=[^\n]+" sized_lines "${sized}")
foreach(entry IN LISTS sized_lines)
  string(REGEX REPLACE "=.*" "" key "${entry}")
  string(REGEX REPLACE "^[^=]+=" "" value "${entry}")
  string(JSON expected GET "${from_command}" ${key})
  if(NOT value EQUAL expected)
    message(FATAL_ERROR "the sizing-only consumer's ${key} = ${value}, the installed coldgas size --json's ${expected}")
  endif()
endforeach()
list(LENGTH sized_lines compared)
if(compared LESS 6)
  message(FATAL_ERROR "the sizing-only consumer printed ${compared} numbers, expected 6:\n${sized}")
endif()
message(STATUS "installed package: the sizing-only consumer (coldgas::models alone, no HDF5, SUNDIALS, NLopt, TOML) "
               "gives ${compared} numbers equal to `coldgas size --json`")
