solspace_test(surrogate_tests
  SOURCES training_data_test.cpp gp_test.cpp mlp_test.cpp accuracy_test.cpp surrogate_file_test.cpp surrogate_model_test.cpp
  DEPS solspace::surrogate solspace_test_support)
# Through the solspace binary: train, check, and a problem file with type = "surrogate".
solspace_test(surrogate_cli_tests
  SOURCES surrogate_cli_test.cpp
  DEPS solspace::core solspace_test_support nlohmann_json::nlohmann_json)
