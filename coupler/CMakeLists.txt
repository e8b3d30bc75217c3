# Pure coupling library: protocol types, transport interface, in-memory transport, participant API,
# relaxation, coordinator, test participants. No DDS, no protobuf.
add_library(rotor_coupling
  src/messages.cpp src/memory_transport.cpp src/participant.cpp src/acceleration.cpp
  src/coordinator.cpp src/mock_flow.cpp src/linear_structure.cpp src/nodes.cpp)
add_library(rotor::coupling ALIAS rotor_coupling)
target_include_directories(rotor_coupling PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(rotor_coupling PUBLIC Threads::Threads)

# The Cyclone DDS transport: the only code that includes Cyclone headers.
add_library(rotor_coupling_dds dds/src/dds_transport.cpp)
add_library(rotor::coupling_dds ALIAS rotor_coupling_dds)
target_include_directories(rotor_coupling_dds PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/dds/include")
target_link_libraries(rotor_coupling_dds PUBLIC rotor_coupling PRIVATE rotor_wire_idl CycloneDDS::ddsc)

add_subdirectory(app)
