solspace_module(vibration
  SOURCES wh.cpp hav.cpp signal_csv.cpp
  DEPS solspace::core fmt::fmt)
