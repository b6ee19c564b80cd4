# Google Benchmark binaries: speed is measured here, never in timed tests.
add_executable(bench_mission mission_bench.cpp)
target_link_libraries(bench_mission PRIVATE coldgas::io benchmark::benchmark)

add_executable(bench_sizing sizing_bench.cpp)
target_link_libraries(bench_sizing PRIVATE coldgas::models benchmark::benchmark)
