# The installed package: `find_package(rotor_aeroelastic)` gives rotor::coupling (participant API),
# rotor::coupling_dds (Cyclone DDS transport) and rotor::config (case schema), for outside solvers.
include(CMakePackageConfigHelpers)
set(ROTOR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rotor_aeroelastic)
install(EXPORT rotor_aeroelastic_targets NAMESPACE rotor:: DESTINATION ${ROTOR_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/rotor_aeroelasticConfig.cmake.in
  ${CMAKE_BINARY_DIR}/rotor_aeroelasticConfig.cmake INSTALL_DESTINATION ${ROTOR_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/rotor_aeroelasticConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/rotor_aeroelasticConfig.cmake ${CMAKE_BINARY_DIR}/rotor_aeroelasticConfigVersion.cmake
  DESTINATION ${ROTOR_CMAKE_DIR})
