solspace_test(surrogate_tests
  SOURCES test_training_data.cpp test_gp.cpp test_mlp.cpp test_accuracy.cpp test_surrogate_file.cpp test_surrogate_model.cpp
  DEPS solspace::surrogate)
