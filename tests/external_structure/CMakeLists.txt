# An outside structural code: a standalone project built against the INSTALLED rotor_aeroelastic package,
# as a user would build their own. It is not part of the project's build; the test
# tests/integration/coupling/test_external_structure.sh installs the project, builds this and runs it.
cmake_minimum_required(VERSION 3.25)
project(rigid_blade_structure LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(rotor_aeroelastic REQUIRED CONFIG)
add_executable(rigid-blade-structure rigid_blade_structure.cpp)
target_link_libraries(rigid-blade-structure PRIVATE rotor::coupling rotor::coupling_dds rotor::config)
