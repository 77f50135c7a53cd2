solspace_test(store_tests
  SOURCES store_test.cpp
  DEPS solspace::store solspace::models solspace::problem solspace_test_support SQLite::SQLite3)
solspace_test(store_cli_tests
  SOURCES store_cli_test.cpp
  DEPS solspace::core solspace_test_support)
