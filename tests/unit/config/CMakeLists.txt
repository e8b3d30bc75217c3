rotor_add_gtest(NAME test_case_file LABEL unit SOURCES test_case_file.cpp LIBS rotor::config)
