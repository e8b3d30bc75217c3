rotor_add_gtest(NAME test_coupling_unit LABEL unit
  SOURCES test_acceleration.cpp test_coupling_memory.cpp LIBS rotor::coupling)
