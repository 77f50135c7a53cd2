# gmsh_session.cpp is built into solspace_gmsh_mesher (src/rubber_mount), the
# code behind the gmsh plugin: fem itself does not link gmsh.
solspace_module(fem
  SOURCES material.cpp element.cpp mesh.cpp static_problem.cpp
  DEPS solspace::core Eigen3::Eigen fmt::fmt)
set_target_properties(solspace_fem PROPERTIES POSITION_INDEPENDENT_CODE ON)
