solspace_module(workflow
  SOURCES spec.cpp run.cpp steps_basic.cpp
  DEPS solspace::core solspace::sampling solspace::models solspace::problem solspace::report)
target_compile_definitions(solspace_workflow PRIVATE SOLSPACE_VERSION="${PROJECT_VERSION}")
