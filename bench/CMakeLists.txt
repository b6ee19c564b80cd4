# Google Benchmark binaries: speed is measured here, never in timed tests.
add_executable(bench_mission mission_bench.cpp)
target_link_libraries(bench_mission PRIVATE coldgas::io benchmark::benchmark)
target_compile_definitions(bench_mission PRIVATE COLDGAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_sizing sizing_bench.cpp)
target_link_libraries(bench_sizing PRIVATE coldgas::models benchmark::benchmark)

add_executable(bench_eos eos_bench.cpp)
target_link_libraries(bench_eos PRIVATE coldgas::models benchmark::benchmark)
