rotor_add_gtest(NAME test_rotor_flow LABEL integration TIMEOUT 120
  SOURCES test_rotor_flow.cpp LIBS rotor::config rotor::rotor_aero)
add_dependencies(test_rotor_flow rotor-flow)
