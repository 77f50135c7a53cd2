solspace_test(surrogate_tests
  SOURCES test_training_data.cpp test_gp.cpp test_mlp.cpp test_accuracy.cpp test_surrogate_file.cpp test_surrogate_model.cpp
  DEPS solspace::surrogate solspace_test_support)
# Through the solspace binary: train, check, and a problem file with type = "surrogate".
solspace_test(surrogate_cli_tests
  SOURCES test_surrogate_cli.cpp
  DEPS solspace::core solspace_test_support nlohmann_json::nlohmann_json)
