solspace_test(models_tests
  SOURCES expression_test.cpp evaluator_test.cpp command_test.cpp
  DEPS solspace::models solspace::problem solspace::sampling solspace_test_support)
