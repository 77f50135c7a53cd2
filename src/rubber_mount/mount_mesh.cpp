#include "solspace/rubber_mount/mount_mesh.hpp"

#include <stdexcept>
#include <string>

#include "mount_mesh_gmsh.hpp"

namespace solspace::rubber_mount {

// The checks here, the meshing in the gmsh plugin (mount_mesh_gmsh.hpp).
MountMesh build_mount_mesh(const MountGeometry& g, const MountMeshOptions& options) {
  std::string why;
  if (!g.IsValid(&why)) throw std::invalid_argument("build_mount_mesh: invalid geometry: " + why);
  if (!options.IsValid(&why)) throw std::invalid_argument("build_mount_mesh: " + why);
  return gmsh_mesher()(g, options);
}

}  // namespace solspace::rubber_mount
