solspace_module(workflow
  SOURCES spec.cpp run.cpp steps_basic.cpp steps_surrogate.cpp
  DEPS solspace::core solspace::sampling solspace::models solspace::problem solspace::report solspace::surrogate)
target_compile_definitions(solspace_workflow PRIVATE SOLSPACE_VERSION="${PROJECT_VERSION}")
