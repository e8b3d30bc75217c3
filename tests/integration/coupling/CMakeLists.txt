rotor_add_gtest(NAME test_coupling_dds_inprocess LABEL integration TIMEOUT 120
  SOURCES test_coupling_dds_inprocess.cpp LIBS rotor::coupling_dds)
