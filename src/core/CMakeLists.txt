solspace_module(core
  SOURCES box.cpp clock.cpp problem.cpp evaluation.cpp classification.cpp toml_reader.cpp csv.cpp files.cpp interrupt.cpp parallel.cpp samples.cpp box_file.cpp json.cpp
  DEPS Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(solspace_core PROPERTIES POSITION_INDEPENDENT_CODE ON)  # it is also inside the gmsh plugin (src/rubber_mount)
