solspace_test(frugal_tests
  SOURCES frugal_box_test.cpp
  DEPS solspace::frugal solspace::box solspace::problem solspace_test_support nlohmann_json::nlohmann_json)
target_include_directories(frugal_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/box)
