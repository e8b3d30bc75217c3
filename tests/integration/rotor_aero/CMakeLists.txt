if(TARGET rotor-structure-node)
  rotor_add_gtest(NAME test_blade_element_hover LABEL integration TIMEOUT 180
    SOURCES test_blade_element_hover.cpp LIBS rotor::coupling)
  add_dependencies(test_blade_element_hover rotor-run rotor-coordinator rotor-blade-element-node rotor-structure-node)
  rotor_add_gtest(NAME test_blade_element_trim LABEL integration TIMEOUT 180
    SOURCES test_blade_element_trim.cpp LIBS rotor::coupling rotor_aero_case)
  add_dependencies(test_blade_element_trim rotor-run rotor-coordinator rotor-blade-element-node rotor-structure-node)
endif()
