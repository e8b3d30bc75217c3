# Pure coupling library: protocol types, transport interface, in-memory transport, participant API,
# relaxation, coordinator, test participants. No DDS, no protobuf.
# Shared, installed and exported: outside solvers link these (tests/external_structure).
add_library(rotor_coupling SHARED
  src/messages.cpp src/memory_transport.cpp src/participant.cpp src/acceleration.cpp
  src/coordinator.cpp src/mock_flow.cpp src/linear_structure.cpp src/nodes.cpp src/motion_sampling.cpp)
add_library(rotor::coupling ALIAS rotor_coupling)
target_include_directories(rotor_coupling PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(rotor_coupling PROPERTIES EXPORT_NAME coupling)
target_link_libraries(rotor_coupling PUBLIC Threads::Threads)

# The Cyclone DDS transport: the only code that includes Cyclone headers.
add_library(rotor_coupling_dds SHARED dds/src/dds_transport.cpp)
add_library(rotor::coupling_dds ALIAS rotor_coupling_dds)
target_include_directories(rotor_coupling_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/dds/include>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(rotor_coupling_dds PROPERTIES EXPORT_NAME coupling_dds)
target_link_libraries(rotor_coupling_dds PUBLIC rotor_coupling PRIVATE rotor_wire_idl CycloneDDS::ddsc)

install(TARGETS rotor_coupling rotor_coupling_dds EXPORT rotor_aeroelastic_targets)
install(DIRECTORY include/ dds/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_subdirectory(app)
