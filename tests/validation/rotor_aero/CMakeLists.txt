rotor_add_gtest(NAME rotor_aero_validation_tests LABEL validation
  SOURCES test_caradonna_tung_bem.cpp test_caradonna_tung_wake_inflow.cpp
  LIBS rotor::rotor_aero rotor::config TIMEOUT 60)
