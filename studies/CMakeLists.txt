# Design studies over the sizing: the cheapest design of a box (studies/optimize.hpp). Pure:
# the caller's evaluator sizes each point, so nothing here reads a scenario or prints.
add_library(coldgas_studies
  optimize.cpp  # coarse grid, NLopt COBYLA from its best points, polish, shadow prices
)
add_library(coldgas::studies ALIAS coldgas_studies)
target_include_directories(coldgas_studies PUBLIC ${PROJECT_SOURCE_DIR})
# NLopt::nlopt_cxx: libnlopt-cxx-dev (nlopt.hpp), found by the top-level find_package(NLopt).
target_link_libraries(coldgas_studies PUBLIC coldgas::models PRIVATE NLopt::nlopt_cxx Threads::Threads)
