# The installable CMake package (issue 13 item 2): `cmake --install build --prefix P` puts
#   P/bin/coldgas                          the command line
#   P/lib/libcoldgas_*.a                   the libraries
#   P/include/coldgas/{models,sim,studies,tools/io}/*.hpp  their headers, included as in the tree
#                                          ("models/sizing.hpp", "tools/io/scenario.hpp")
#   P/lib/cmake/coldgas/coldgasConfig.cmake (+ ConfigVersion, Targets) for find_package(coldgas)
#   P/share/coldgas/scenarios/             the scenario files (default.toml, inpe3638/)
# exporting coldgas::models, coldgas::sim, coldgas::scenario (the loader), coldgas::studies and
# coldgas::io (the writers). The libraries are static, so their private dependencies (SUNDIALS,
# NLopt, HDF5, ...) are found again by coldgasConfig.cmake.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(coldgas_exported_libraries coldgas_models coldgas_sim coldgas_scenario coldgas_studies coldgas_io)
foreach(library IN LISTS coldgas_exported_libraries)
  string(REPLACE "coldgas_" "" export_name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${export_name})  # coldgas::models, ...
endforeach()

install(TARGETS coldgas RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${coldgas_exported_libraries} EXPORT coldgasTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(folder models sim studies tools/io)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coldgas/${folder}
    FILES_MATCHING PATTERN "*.hpp" PATTERN "data" EXCLUDE)
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coldgas/scenarios)

set(coldgas_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/coldgas)
install(EXPORT coldgasTargets NAMESPACE coldgas:: DESTINATION ${coldgas_config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coldgasConfig.cmake.in
  ${PROJECT_BINARY_DIR}/coldgasConfig.cmake INSTALL_DESTINATION ${coldgas_config_dir}
  PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a minor version may break the interface, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coldgasConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/coldgasConfig.cmake ${PROJECT_BINARY_DIR}/coldgasConfigVersion.cmake
  DESTINATION ${coldgas_config_dir})

# The consumer test links the installed libraries without the sanitizer or fuzzer runtimes, so
# it runs only in plain builds.
if(BUILD_TESTING AND NOT COLDGAS_SANITIZE AND NOT COLDGAS_FUZZ)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/install ${PROJECT_BINARY_DIR}/tests/install)
endif()
