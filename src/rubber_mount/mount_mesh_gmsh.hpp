#pragma once
// The mount's mesh from gmsh, and how the static library reaches it: gmsh
// lives in the plugin libsolspace_gmsh_mesher.so, loaded on first use.
#include "solspace/rubber_mount/mount_mesh.hpp"

namespace solspace::rubber_mount {

// In the plugin (and in the static library solspace_gmsh_mesher that tests
// link): meshes a valid geometry with valid options.
MountMesh build_mount_mesh_with_gmsh(const MountGeometry& geometry, const MountMeshOptions& options);

using MountMesher = MountMesh (*)(const MountGeometry&, const MountMeshOptions&);
// The plugin's mesher, loaded once (thread-safe); MeshError naming the file
// when the plugin cannot be loaded.
MountMesher gmsh_mesher();

}  // namespace solspace::rubber_mount
