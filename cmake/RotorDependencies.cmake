# Every third-party package, all from Debian 12 (see scripts/setup for the apt names).
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(Spectra 1.0 REQUIRED CONFIG)
find_package(CycloneDDS 0.10 REQUIRED CONFIG)
find_package(Protobuf 3.21 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Debian's SuiteSparse 5.12 ships no CMake config, pkg-config file or Find module.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
if(NOT TARGET SuiteSparse::CHOLMOD)
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${SUITESPARSE_INCLUDE_DIR}")
endif()

if(ROTOR_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
endif()
if(ROTOR_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
