rotor_add_gtest(NAME test_coupling_dds_inprocess LABEL integration TIMEOUT 120
  SOURCES test_coupling_dds_inprocess.cpp LIBS rotor::coupling_dds)
rotor_add_gtest(NAME test_coupling_processes LABEL integration TIMEOUT 180
  SOURCES test_processes.cpp LIBS rotor_app_common)
add_dependencies(test_coupling_processes rotor-run rotor-coordinator rotor-mock-flow rotor-test-structure)
