solspace_test(example_tests
  SOURCES step1_test.cpp
  DEPS solspace::core solspace_test_support)
add_dependencies(example_tests step-1)
