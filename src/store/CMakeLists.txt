solspace_module(store
  SOURCES store.cpp
  DEPS solspace::core
  PRIVATE_DEPS SQLite::SQLite3)
