# Standalone drivers of the structure solver and its coupling participant. These read the case file
# (protobuf) and link the coupler; the rotor::structure library itself never does.
add_library(rotor_structure_driver STATIC blade_from_case.cpp structure_io.cpp)
target_include_directories(rotor_structure_driver PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rotor_structure_driver PUBLIC rotor::structure rotor_app_common)

foreach(prog modes beam structure-node)
  string(REPLACE "-" "_" src ${prog})
  add_executable(rotor-${prog} ${src}_main.cpp)
  target_link_libraries(rotor-${prog} PRIVATE rotor_structure_driver)
endforeach()
install(TARGETS rotor-modes rotor-beam rotor-structure-node)
