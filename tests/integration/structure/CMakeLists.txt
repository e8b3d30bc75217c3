rotor_add_gtest(NAME test_structure_node LABEL integration TIMEOUT 180
  SOURCES test_structure_node.cpp LIBS rotor_app_common)
add_dependencies(test_structure_node rotor-run rotor-coordinator rotor-mock-flow rotor-structure-node rotor-beam)
rotor_add_gtest(NAME test_structure_drivers LABEL integration TIMEOUT 180
  SOURCES test_structure_drivers.cpp LIBS rotor::coupling rotor::config)
add_dependencies(test_structure_drivers rotor-modes rotor-beam)
