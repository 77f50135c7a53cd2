solspace_module(fem
  SOURCES material.cpp element.cpp mesh.cpp static_problem.cpp gmsh_session.cpp
  DEPS solspace::core Eigen3::Eigen fmt::fmt
  PRIVATE_DEPS solspace_gmsh)
