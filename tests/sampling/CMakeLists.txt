solspace_test(sampling_tests
  SOURCES sampling_test.cpp
  DEPS solspace::sampling)
