solspace_test(cli_tests
  SOURCES foundation_cli_test.cpp
  DEPS solspace::core solspace_test_support nlohmann_json::nlohmann_json)
solspace_test(rammer_cli_tests
  SOURCES rammer_cli_test.cpp
  DEPS solspace::core solspace_test_support nlohmann_json::nlohmann_json)
