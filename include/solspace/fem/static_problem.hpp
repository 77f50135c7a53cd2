#pragma once
// Static linear elasticity on a tetrahedral mesh: assembly into an Eigen
// sparse matrix, Dirichlet conditions, rigid bodies, a direct sparse solve and
// the recovery of reaction forces and moments.
//
// Constraints are eliminated exactly, not by penalty: a prescribed degree of
// freedom moves to the right-hand side, and the nodes tied to a rigid body
// follow its six motions u = u0 + theta x (x - x0) (small rotations), so the
// unknowns are the free nodal displacements and the free rigid-body motions.
// This is how a bonded metal part is modelled: the rubber nodes on its
// surface are tied to one reference point.
//
// The problem is a description (mesh, material, constraints, loads); solve()
// builds and factorises the system each time and keeps no state, so one
// problem can be solved from several threads.
#include <array>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "solspace/fem/material.hpp"
#include "solspace/fem/mesh.hpp"

namespace solspace::fem {

// The six motions of a rigid body at its reference point.
enum class RigidDof { ux = 0, uy = 1, uz = 2, rx = 3, ry = 4, rz = 5 };
std::string to_string(RigidDof dof);

// The direct solver is Eigen's SimplicialLDLT with approximate-minimum-degree
// ordering.
struct SolverOptions {
  // The LDL^T factorisation is rejected when its smallest pivot is below this
  // fraction of the largest (or not positive): the system is singular or too
  // ill-conditioned to trust.
  double min_pivot_ratio = 1e-10;
  // Relative residual |K u - f| / |f| accepted after the solve.
  double max_relative_residual = 1e-8;

  bool IsValid(std::string* why = nullptr) const;
};

// What the solver did, for reports and benchmarks.
struct SolveSummary {
  std::size_t unknowns = 0;        // size of the reduced system
  std::size_t matrix_nonzeros = 0; // lower triangle of the reduced matrix
  double pivot_ratio = 0.0;        // smallest / largest LDL^T pivot
  double relative_residual = 0.0;
  double assembly_seconds = 0.0;
  double factorization_seconds = 0.0;
  std::string BriefReport() const;
};

struct RigidBodyResult {
  std::string name;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // of the reference point
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();     // small rotation vector, rad
  // The resultant of the nodal forces the body transmits into the mesh, about
  // its reference point: the load its support or actuator carries.
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

struct StaticSolution {
  Eigen::VectorXd displacement;  // 3 per node (x, y, z)
  // K u - f per node: nonzero only where the mesh is held (prescribed
  // components and rigid-body nodes), up to the solver residual.
  Eigen::VectorXd reaction;
  std::vector<RigidBodyResult> bodies;  // in the order they were added
  SolveSummary summary;

  Eigen::Vector3d node_displacement(int node) const { return displacement.segment<3>(3 * node); }
  Eigen::Vector3d node_reaction(int node) const { return reaction.segment<3>(3 * node); }
};

class StaticProblem {
 public:
  // The mesh must outlive the problem.
  StaticProblem(const Mesh& mesh, IsotropicMaterial material);

  const Mesh& mesh() const { return *mesh_; }
  const IsotropicMaterial& material() const { return material_; }

  // Dirichlet conditions on nodal components (0 = x, 1 = y, 2 = z).
  void prescribe(int node, int component, double value = 0.0);
  void prescribe(std::span<const int> nodes, int component, double value = 0.0);
  void fix(std::span<const int> nodes);  // all three components zero

  // Ties `nodes` to a rigid body with reference point x0; returns its index.
  // Its six motions are unknowns until prescribed.
  int add_rigid_body(std::string name, const Eigen::Vector3d& reference_point, std::vector<int> nodes);
  void prescribe_rigid(int body, RigidDof dof, double value = 0.0);
  void fix_rigid(int body);  // all six motions zero
  // A force and a moment (about the reference point) on a body's free motions.
  void load_rigid(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& moment);

  void add_nodal_force(int node, int component, double value);

  // Throws SingularSystemError when the system is singular or ill-conditioned,
  // MeshError for a bad element, ConstraintError for contradicting constraints.
  StaticSolution solve(const SolverOptions& options = {}) const;

  // The stiffness of rigid body `body` at its reference point in the motions
  // `dofs`: column j holds the forces/moments at those motions when motion j
  // is 1 and the others 0. Everything else is as in the problem, held at zero
  // where prescribed and free where not, without loads. One factorisation and
  // dofs.size() back-substitutions.
  Eigen::MatrixXd rigid_body_stiffness(int body, std::span<const RigidDof> dofs,
                                       const SolverOptions& options = {},
                                       SolveSummary* summary = nullptr) const;

 private:
  struct RigidBody {
    std::string name;
    Eigen::Vector3d reference;
    std::vector<int> nodes;
    std::array<bool, 6> prescribed{};
    std::array<double, 6> value{};
    std::array<double, 6> load{};
  };
  friend class SystemBuilder;

  const Mesh* mesh_;
  IsotropicMaterial material_;
  std::vector<signed char> prescribed_;  // per nodal dof: 1 when prescribed
  std::vector<double> prescribed_value_;
  std::vector<double> nodal_force_;
  std::vector<RigidBody> bodies_;
};

}  // namespace solspace::fem
