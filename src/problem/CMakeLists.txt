# The problem loader sits above every model module, because it knows every
# built-in model type.
solspace_module(problem
  SOURCES load.cpp builtin_models.cpp store.cpp
  DEPS solspace::core solspace::models solspace::mbs_model solspace::surrogate solspace::rubber_mount)
target_compile_definitions(solspace_problem PRIVATE SOLSPACE_VERSION="${PROJECT_VERSION}")
