solspace_module(rubber_mount
  SOURCES geometry.cpp mount_mesh.cpp mount_mesh_options.cpp mesher_loader.cpp stiffness.cpp model.cpp
  DEPS solspace::fem solspace::models solspace::core
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
target_compile_definitions(solspace_rubber_mount PRIVATE SOLSPACE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/lib")

# gmsh and its libraries (OpenCASCADE, FLTK, X11) cost about 0.15 s of CPU
# when a process starts, whether it meshes or not. So the meshing that calls
# gmsh is a plugin, loaded when a mount is first meshed (mount_mesh_gmsh.hpp);
# the static library solspace_gmsh_mesher is that code for tests that call gmsh.
add_library(solspace_gmsh_mesher STATIC mount_mesh_gmsh.cpp mount_mesh_options.cpp ${PROJECT_SOURCE_DIR}/src/fem/gmsh_session.cpp)
target_include_directories(solspace_gmsh_mesher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(solspace_gmsh_mesher PUBLIC solspace::fem solspace_gmsh solspace_flags fmt::fmt)
set_target_properties(solspace_gmsh_mesher PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(solspace_gmsh_plugin MODULE gmsh_mesher.cpp)
target_link_libraries(solspace_gmsh_plugin PRIVATE solspace_gmsh_mesher)
target_link_options(solspace_gmsh_plugin PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
set_target_properties(solspace_gmsh_plugin PROPERTIES OUTPUT_NAME solspace_gmsh_mesher PREFIX lib
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib POSITION_INDEPENDENT_CODE ON)
# Every program that can mesh a mount needs the plugin built.
add_dependencies(solspace_rubber_mount solspace_gmsh_plugin)
