solspace_test(rammer_test
  SOURCES parameters_test.cpp mechanism_test.cpp static_case_test.cpp dynamic_case_test.cpp model_test.cpp
  DEPS solspace::rammer solspace::problem)
