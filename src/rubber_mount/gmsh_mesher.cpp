// The plugin's one entry point: the gmsh mesher of the rubber mount
// (mount_mesh_gmsh.hpp). The symbols of the static libraries inside the
// plugin are hidden (--exclude-libs), so that they never clash with the
// program's own copies.
#include "mount_mesh_gmsh.hpp"

extern "C" __attribute__((visibility("default"))) solspace::rubber_mount::MountMesher solspace_gmsh_mesher() {
  return &solspace::rubber_mount::build_mount_mesh_with_gmsh;
}
