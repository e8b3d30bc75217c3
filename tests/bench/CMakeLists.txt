# Google Benchmark programs (bench_*), run by scripts/bench; never part of ctest.
rotor_add_component_dirs(${CMAKE_CURRENT_SOURCE_DIR})
