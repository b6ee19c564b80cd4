# The physics of the report as pure functions: no I/O, no logging, no SUNDIALS, no HDF5.
add_library(coldgas_models
  gas.cpp
  roots.cpp
  nozzle.cpp
  feed_line.cpp
  tank.cpp
  maneuver.cpp
  cost.cpp
  sizing.cpp
)
add_library(coldgas::models ALIAS coldgas_models)
target_include_directories(coldgas_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(coldgas_models PUBLIC fmt::fmt)  # error messages only
