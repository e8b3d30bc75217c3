# The coupler's programs: coordinator, built-in participants, launcher.
add_library(rotor_app_common STATIC app_common.cpp participant_main.cpp)
target_include_directories(rotor_app_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(rotor_app_common PUBLIC rotor::coupling rotor::coupling_dds rotor::config)
target_compile_definitions(rotor_app_common PRIVATE ROTOR_VERSION="${PROJECT_VERSION}"
                           ROTOR_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")

foreach(prog coordinator mock-flow test-structure run)
  string(REPLACE "-" "_" src ${prog})
  if(prog STREQUAL "run")
    set(src launcher)
  endif()
  add_executable(rotor-${prog} ${src}_main.cpp)
  target_link_libraries(rotor-${prog} PRIVATE rotor_app_common)
endforeach()
install(TARGETS rotor-coordinator rotor-mock-flow rotor-test-structure rotor-run)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/scripts/plot_history.py ${CMAKE_SOURCE_DIR}/scripts/plot_fan.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/rotor_aeroelastic)
