#pragma once
// The rubber mount's three load cases: the housing held fixed, the core moved
// in x, in z, and rotated about y (the mount axis) about the mount's centre,
// each with the core's other motions held. The reactions give the 3x3
// stiffness matrix at the centre; its diagonal is c_x, c_z and c_ry. (The
// section is symmetric about x = 0 and z = 0, so the matrix is diagonal up to
// the mesh and holding the other motions or leaving them free gives the same
// numbers.) One factorisation serves the three load cases.
#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "solspace/fem/material.hpp"
#include "solspace/fem/static_problem.hpp"
#include "solspace/rubber_mount/geometry.hpp"
#include "solspace/rubber_mount/mount_mesh.hpp"

namespace solspace::rubber_mount {

// The paper's fitted rubber (section 3.4.1): E = 2.06 MPa, nu = 0.422.
inline fem::IsotropicMaterial paper_rubber() { return {2.06, 0.422}; }

struct MountStiffness {
  double c_x = 0.0;   // kN/mm
  double c_z = 0.0;   // kN/mm
  double c_ry = 0.0;  // N m / deg
  // At the centre, in (u_x [mm], u_z [mm], theta_y [rad]); N/mm, N/rad, N mm/rad.
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Zero();
  std::size_t nodes = 0, elements = 0;
  fem::SolveSummary solve;
  double mesh_seconds = 0.0;   // gmsh, including waiting for its lock
  double solve_seconds = 0.0;  // assembly, factorisation, load cases
  std::string BriefReport() const;
};

// Throws fem::MeshError or fem::SingularSystemError (RuntimeError) when the
// design cannot be meshed or solved, std::invalid_argument for an invalid
// geometry or options.
MountStiffness compute_stiffness(const MountGeometry& geometry, const fem::IsotropicMaterial& material = paper_rubber(),
                                 const MountMeshOptions& mesh = {}, const fem::SolverOptions& solver = {});
// The same on a mesh already built.
MountStiffness compute_stiffness(const MountMesh& mesh, const fem::IsotropicMaterial& material,
                                 const fem::SolverOptions& solver = {});

}  // namespace solspace::rubber_mount
