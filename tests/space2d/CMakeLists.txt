solspace_test(space2d_tests
  SOURCES polygon_test.cpp space_test.cpp optimizer_test.cpp cascade_test.cpp worst_case_test.cpp
  DEPS solspace::space2d solspace::problem nlohmann_json::nlohmann_json)
