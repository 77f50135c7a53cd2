solspace_test(core_tests
  SOURCES box_test.cpp requirement_test.cpp csv_test.cpp files_test.cpp toml_reader_test.cpp parallel_test.cpp enum_names_test.cpp
  DEPS solspace::core solspace_test_support)
