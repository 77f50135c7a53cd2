solspace_test(component_tests
  SOURCES cascade_test.cpp optimize_test.cpp
  DEPS solspace::component solspace::problem solspace_test_support)
