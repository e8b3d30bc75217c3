add_executable(bench_exchange bench_exchange.cpp)
target_link_libraries(bench_exchange PRIVATE rotor::coupling_dds benchmark::benchmark)
