cmake_minimum_required(VERSION 3.25)
# C is required: idlc emits C11 sources for the DDS wire types.
project(rotor_aeroelastic VERSION 0.1.0 LANGUAGES C CXX)

option(ROTOR_BUILD_TESTS "Build unit, integration and validation tests" ON)
option(ROTOR_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(SANITIZER "" CACHE STRING "Comma-separated -fsanitize= list, e.g. address,undefined")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RotorOptions)
include(RotorDependencies)
include(RotorTesting)

add_subdirectory(idl)
add_subdirectory(structure_solver)
add_subdirectory(flow_solver)
add_subdirectory(coupler)
if(ROTOR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
