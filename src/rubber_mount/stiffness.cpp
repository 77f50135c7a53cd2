#include "solspace/rubber_mount/stiffness.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace solspace::rubber_mount {

std::string MountStiffness::BriefReport() const {
  return fmt::format("c_x = {:.4f} kN/mm, c_z = {:.4f} kN/mm, c_ry = {:.4f} N m/deg ({} nodes, {} elements; mesh {:.3f} s, solve {:.3f} s)",
                     c_x, c_z, c_ry, nodes, elements, mesh_seconds, solve_seconds);
}

MountStiffness compute_stiffness(const MountMesh& m, const fem::IsotropicMaterial& material,
                                 const fem::SolverOptions& solver) {
  const auto t0 = std::chrono::steady_clock::now();
  fem::StaticProblem problem(m.mesh, material);
  problem.fix(m.housing_nodes);
  if (m.half_model) problem.prescribe(m.symmetry_nodes, 1, 0.0);
  const int core = problem.add_rigid_body("core", Eigen::Vector3d::Zero(), m.core_nodes);
  problem.fix_rigid(core);  // motions out of the xz-plane held (zero by symmetry)
  const std::array<fem::RigidDof, 3> in_plane = {fem::RigidDof::ux, fem::RigidDof::uz, fem::RigidDof::ry};
  MountStiffness s;
  const Eigen::Matrix3d k = problem.rigid_body_stiffness(core, in_plane, solver, &s.solve);
  if (m.one_quadrant) {
    // Mirroring in x = 0 flips u_x and theta_y, in z = 0 flips u_z and theta_y.
    s.matrix.setZero();
    for (double sx : {1.0, -1.0})
      for (double sz : {1.0, -1.0}) {
        const Eigen::Vector3d mirror(sx, sz, sx * sz);
        s.matrix += mirror.asDiagonal() * k * mirror.asDiagonal();
      }
  } else {
    s.matrix = k;
  }
  if (m.half_model) s.matrix *= 2.0;  // both halves
  s.c_x = s.matrix(0, 0) / 1000.0;
  s.c_z = s.matrix(1, 1) / 1000.0;
  s.c_ry = s.matrix(2, 2) / 1000.0 * std::numbers::pi / 180.0;  // N mm/rad -> N m/deg
  s.nodes = m.mesh.node_count();
  s.elements = m.mesh.element_count();
  s.mesh_seconds = m.mesh_seconds;
  s.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

MountStiffness compute_stiffness(const MountGeometry& geometry, const fem::IsotropicMaterial& material,
                                 const MountMeshOptions& mesh, const fem::SolverOptions& solver) {
  return compute_stiffness(build_mount_mesh(geometry, mesh), material, solver);
}

}  // namespace solspace::rubber_mount
