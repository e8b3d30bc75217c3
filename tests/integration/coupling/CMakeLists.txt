rotor_add_gtest(NAME test_coupling_dds_inprocess LABEL integration TIMEOUT 120
  SOURCES test_coupling_dds_inprocess.cpp LIBS rotor::coupling_dds)
rotor_add_gtest(NAME test_coupling_processes LABEL integration TIMEOUT 180
  SOURCES test_processes.cpp LIBS rotor_app_common)
add_dependencies(test_coupling_processes rotor-run rotor-coordinator rotor-mock-flow rotor-test-structure)
add_test(NAME TwoHostsInNetworkNamespaces
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_two_hosts.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
set_tests_properties(TwoHostsInNetworkNamespaces PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77
  ENVIRONMENT "ROTOR_DDS_DOMAIN=9")
add_test(NAME ExternalStructureAgainstTheInstalledPackage
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_external_structure.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} "${SANITIZER}")
set_tests_properties(ExternalStructureAgainstTheInstalledPackage PROPERTIES LABELS integration TIMEOUT 300
  ENVIRONMENT "CYCLONEDDS_URI=file://${ROTOR_TEST_DDS_CONFIG};ROTOR_DDS_DOMAIN=10")
