#pragma once
// Builds the rubber of a MountGeometry with gmsh's OpenCASCADE kernel and
// meshes it: the section (rubber, core and housing as faces, fragmented so
// that their shared edges are the bonded lines) is extruded along the mount
// axis with a structured layering, and meshed with tetrahedra. Only the rubber
// is meshed; the metal parts are rigid and enter the FE model as the nodes
// on the bonded surfaces.
//
// Symmetry: the four L-shaped layers are separate pieces of rubber that meet
// only through the rigid core and housing, and mirror images of each other in
// the planes x = 0 and z = 0. So by default only the layer in the quadrant
// x, z > 0 is built, and its stiffness at the centre is mirrored into the
// other three (see stiffness.hpp). And every load case (x, z, rotation about
// y) is symmetric about the mid-plane y = 0, so only the half y >= 0 is built.
// Together one eighth of the rubber; the options can switch either off.
#include <string>
#include <vector>

#include "solspace/fem/mesh.hpp"
#include "solspace/rubber_mount/geometry.hpp"

namespace solspace::rubber_mount {

struct MountMeshOptions {
  double size = 3.0;  // target element edge length in the section, mm
  // Element size at the corners of the section (where bonded lines end and
  // the stress is singular), as a fraction of `size`; 1: no refinement.
  double corner_size_ratio = 0.2;
  // Element layers through each half of the thickness; 0: from `size`, the
  // layers about twice as thick as the section's elements are long (the
  // strain varies slowly along the axis except near the end faces).
  int layers = 0;
  // Each layer towards the free end face is this factor thinner than the one before.
  double layer_grading = 1.5;
  fem::ElementType element = fem::ElementType::tet10;
  bool half_model = true;    // use the mid-plane symmetry (y >= 0 only)
  bool one_quadrant = true;  // use the mirror symmetry of the section (x, z > 0 only)

  bool IsValid(std::string* why = nullptr) const;
  int layer_count(const MountGeometry& g) const;
};

struct MountMesh {
  fem::Mesh mesh;                   // the rubber, in the mount's coordinates (mm)
  std::vector<int> housing_nodes;   // bonded to the housing (held fixed)
  std::vector<int> core_nodes;      // bonded to the core (the loaded part)
  std::vector<int> symmetry_nodes;  // free nodes on the mid-plane y = 0 (half model)
  bool half_model = true;
  bool one_quadrant = true;
  double mesh_seconds = 0.0;        // gmsh time, including waiting for the gmsh lock
  double wait_seconds = 0.0;        // of which waiting for other threads' meshing
};

// Throws MeshError when gmsh fails or the section cannot be built, and
// std::invalid_argument for an invalid geometry or options (check IsValid first).
MountMesh build_mount_mesh(const MountGeometry& geometry, const MountMeshOptions& options);

}  // namespace solspace::rubber_mount
