solspace_module(models
  SOURCES registry.cpp evaluator.cpp
  DEPS solspace::core Threads::Threads)
