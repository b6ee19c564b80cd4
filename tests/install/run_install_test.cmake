# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -P run_install_test.cmake
# Fails (FATAL_ERROR) at the first step that does not work.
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
        include/coldgas/models/sizing.hpp include/coldgas/tools/io/scenario.hpp share/coldgas/scenarios/default.toml)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()

# The consumer sees only the prefix: no path into the source or build tree.
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/consumer -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_C_COMPILER=${C_COMPILER})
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
