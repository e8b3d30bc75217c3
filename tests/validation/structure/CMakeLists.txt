rotor_add_gtest(NAME structure_mr1_validation_test LABEL validation SOURCES mr1_frequencies_test.cpp
                LIBS rotor::structure TIMEOUT 120)
target_include_directories(structure_mr1_validation_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/structure)
