#pragma once
// The solspace model type "rubber_mount": the finite-element rubber mount as
// a component model. Its QoIs are c_x, c_z (kN/mm) and c_ry (N m/deg); its
// inputs are the problem's variables, matched by name to the mount's
// geometry parameters (D, t, h1, h2, t_l1, t_l2, g_x, g_z, r_c; mm). A
// parameter that is not a variable of the problem keeps its reference value.
//
// [model]
// type = "rubber_mount"
// mesh_size = 3.0            # mm, element length in the section
// corner_size_ratio = 0.2    # refinement at the section's corners
// layers = 0                 # element layers per half thickness (0: automatic)
// element = "tet10"          # or "tet4" (locks; for comparison only)
// youngs_modulus = 2.06      # MPa
// poisson_ratio = 0.422
// [model.reference]          # override reference values of parameters
// g_z = 2.45
//
// A design whose geometry is invalid, cannot be meshed or gives a singular
// system fails with the reason; the others are unaffected. Thread safety:
// constant — evaluate() keeps no state, the FE solves of concurrent calls run
// in parallel and only their gmsh meshing is serialised (by a process-wide
// lock, see fem/gmsh_session.hpp).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/fem/material.hpp"
#include "solspace/fem/static_problem.hpp"
#include "solspace/models/model.hpp"
#include "solspace/models/registry.hpp"
#include "solspace/rubber_mount/geometry.hpp"
#include "solspace/rubber_mount/mount_mesh.hpp"

namespace solspace::rubber_mount {

struct RubberMountOptions {
  fem::IsotropicMaterial material{2.06, 0.422};
  MountMeshOptions mesh;
  fem::SolverOptions solver;
  MountGeometry reference = MountGeometry::reference();

  bool IsValid(std::string* why = nullptr) const;
};

class RubberMountModel {
 public:
  // `variables`: the names of the design variables, in the order of the
  // columns of the designs to evaluate. Throws InputError naming an unknown
  // variable and listing the parameters.
  RubberMountModel(RubberMountOptions options, const std::vector<std::string>& variables);

  std::vector<std::string> input_names() const { return parameters_; }
  std::vector<std::string> output_names() const { return {"c_x", "c_z", "c_ry"}; }
  void evaluate(const Matrix& designs, EvaluationBatch& out) const;
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::string name() const { return "rubber_mount"; }
  std::size_t preferred_batch_size() const { return 1; }  // seconds per design: balance threads one by one

  const RubberMountOptions& options() const { return options_; }
  // The geometry of one design row.
  MountGeometry geometry(std::span<const double> design) const;

 private:
  RubberMountOptions options_;
  std::vector<std::string> parameters_;  // per column
};

// Factory for `[model] type = "rubber_mount"`.
Model make_rubber_mount_model(const ModelContext& context);
// The registry entry (name, summary, factory), registered by the problem module.
ModelType rubber_mount_model_type();

}  // namespace solspace::rubber_mount
