rotor_add_gtest(NAME flow_unit_tests LABEL unit
  SOURCES test_grid.cpp test_exact_solutions.cpp test_null.cpp
  LIBS rotor::flow TIMEOUT 300)
