solspace_test(cli_tests
  SOURCES foundation_cli_test.cpp
  DEPS solspace::core solspace_test_support nlohmann_json::nlohmann_json)
