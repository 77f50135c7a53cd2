solspace_module(rammer
  SOURCES parameters.cpp parameter_file.cpp mechanism.cpp assembly.cpp static_case.cpp dynamic_case.cpp
          rammer_model.cpp
  DEPS solspace::mbs solspace::vibration solspace::models solspace::core)
