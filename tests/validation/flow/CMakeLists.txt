rotor_add_gtest(NAME flow_validation_tests LABEL validation
  SOURCES airfoil_validation_test.cpp
  LIBS rotor::flow TIMEOUT 300)
