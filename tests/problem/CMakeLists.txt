solspace_test(problem_tests
  SOURCES load_test.cpp
  DEPS solspace::problem solspace::models solspace_test_support)
