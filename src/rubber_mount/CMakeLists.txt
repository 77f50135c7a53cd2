solspace_module(rubber_mount
  SOURCES geometry.cpp mount_mesh.cpp stiffness.cpp model.cpp
  DEPS solspace::fem solspace::models solspace::core
  PRIVATE_DEPS solspace_gmsh)
