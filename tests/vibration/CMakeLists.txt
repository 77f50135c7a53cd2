solspace_test(test_vibration
  SOURCES test_wh.cpp test_hav.cpp test_signal_csv.cpp
  DEPS solspace::vibration fmt::fmt)

# Runs the solspace binary, so it must be built first.
solspace_test(test_vibration_cli
  SOURCES test_cli_hav.cpp
  DEPS solspace::vibration fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(test_vibration_cli solspace)
