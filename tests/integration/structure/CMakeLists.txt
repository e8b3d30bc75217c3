rotor_add_gtest(NAME test_structure_node LABEL integration TIMEOUT 180
  SOURCES test_structure_node.cpp LIBS rotor_app_common)
add_dependencies(test_structure_node rotor-run rotor-coordinator rotor-mock-flow rotor-structure-node rotor-beam)
