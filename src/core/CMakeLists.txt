solspace_module(core
  SOURCES box.cpp clock.cpp problem.cpp evaluation.cpp classification.cpp toml_reader.cpp csv.cpp files.cpp interrupt.cpp parallel.cpp samples.cpp box_file.cpp json.cpp
  DEPS Eigen3::Eigen fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Threads::Threads)
