# Google Benchmark programs of the structure solver (not timed tests; run by hand or scripts/bench).
add_executable(structure_bench structure_bench.cpp)
target_link_libraries(structure_bench PRIVATE rotor::structure benchmark::benchmark benchmark::benchmark_main)
