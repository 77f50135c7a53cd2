solspace_module(models
  SOURCES registry.cpp evaluator.cpp expression.cpp command.cpp
  DEPS solspace::core solspace::store
  PRIVATE_DEPS muparser::muparser)
