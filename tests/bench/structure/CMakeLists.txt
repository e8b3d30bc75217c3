# Google Benchmark programs of the structure solver (not timed tests; run by hand or scripts/bench).
add_executable(bench_structure structure_bench.cpp)
target_link_libraries(bench_structure PRIVATE rotor::structure benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(bench_structure PRIVATE ROTOR_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
