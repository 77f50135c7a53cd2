solspace_test(vibration_tests
  SOURCES wh_test.cpp hav_test.cpp signal_csv_test.cpp
  DEPS solspace::vibration fmt::fmt)

# Runs the solspace binary, so it must be built first.
solspace_test(vibration_cli_tests
  SOURCES hav_cli_test.cpp
  DEPS solspace::vibration solspace_test_support fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(vibration_cli_tests solspace)
