#include "solspace/fem/static_problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include "element.hpp"
#include "solspace/core/clock.hpp"
#include "solspace/core/enum_names.hpp"
#include "solspace/fem/error.hpp"

namespace solspace::fem {

namespace {
constexpr EnumName<RigidDof> kRigidDofs[] = {{RigidDof::ux, "ux"}, {RigidDof::uy, "uy"}, {RigidDof::uz, "uz"},
                                             {RigidDof::rx, "rx"}, {RigidDof::ry, "ry"}, {RigidDof::rz, "rz"}};
}  // namespace

std::string to_string(RigidDof dof) { return std::string(name_of(kRigidDofs, dof)); }

bool SolverOptions::IsValid(std::string* why) const {
  if (!(min_pivot_ratio > 0.0 && min_pivot_ratio < 1.0)) {
    if (why) *why = fmt::format("min_pivot_ratio must lie in (0, 1) (got {})", min_pivot_ratio);
    return false;
  }
  if (!(max_relative_residual > 0.0)) {
    if (why) *why = fmt::format("max_relative_residual must be positive (got {})", max_relative_residual);
    return false;
  }
  return true;
}

std::string SolveSummary::BriefReport() const {
  return fmt::format("{} unknowns, {} nonzeros, pivot ratio {:.2e}, residual {:.1e}, assembly {:.3f} s, factorisation {:.3f} s",
                     unknowns, matrix_nonzeros, pivot_ratio, relative_residual, assembly_seconds,
                     factorization_seconds);
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Triplet = Eigen::Triplet<double, int>;
using Clock = std::chrono::steady_clock;

// A nodal degree of freedom expressed in the unknowns: u = constant + sum coef * q[index].
struct Term {
  int index;
  double coef;
};
struct Expansion {
  std::array<Term, 3> terms{};
  int count = 0;
  double constant = 0.0;
  void add(int index, double coef) { terms[static_cast<std::size_t>(count++)] = {index, coef}; }
};

// Who an unknown is, for error messages.
struct UnknownLabel {
  int node = -1;  // >= 0 for a nodal dof
  int body = -1;  // >= 0 for a rigid-body motion
  int component = 0;
};

}  // namespace

// Builds the reduced system of a StaticProblem: the numbering of the unknowns,
// the expansion of every nodal dof, and the assembled matrix.
class SystemBuilder {
 public:
  // `condensed`: motions of one body kept as the last unknowns (for a
  // condensed stiffness); the system is then homogeneous (no prescribed
  // values, no loads).
  SystemBuilder(const StaticProblem& p, int condensed_body, std::span<const RigidDof> condensed)
      : p_(p), homogeneous_(condensed_body >= 0) {
    const auto& mesh = *p.mesh_;
    const std::size_t nodes = mesh.node_count();
    std::vector<int> owner(nodes, -1);
    for (std::size_t b = 0; b < p.bodies_.size(); ++b)
      for (int n : p.bodies_[b].nodes) {
        if (owner[static_cast<std::size_t>(n)] >= 0 && owner[static_cast<std::size_t>(n)] != static_cast<int>(b))
          throw ConstraintError(fmt::format("node {} is tied to two rigid bodies, '{}' and '{}'", n,
                                            p.bodies_[static_cast<std::size_t>(owner[static_cast<std::size_t>(n)])].name,
                                            p.bodies_[b].name));
        owner[static_cast<std::size_t>(n)] = static_cast<int>(b);
      }
    // Unknowns: free nodal dofs, then free rigid motions, then the condensed motions.
    nodal_.resize(3 * nodes);
    for (std::size_t n = 0; n < nodes; ++n) {
      for (int c = 0; c < 3; ++c) {
        const std::size_t d = 3 * n + static_cast<std::size_t>(c);
        if (owner[n] >= 0) {
          if (p.prescribed_[d])
            throw ConstraintError(fmt::format("node {} is tied to rigid body '{}' and also has a prescribed {} displacement",
                                              n, p.bodies_[static_cast<std::size_t>(owner[n])].name, "xyz"[c]));
          continue;  // expanded below, once the body's motions are numbered
        }
        if (p.prescribed_[d]) {
          nodal_[d].constant = homogeneous_ ? 0.0 : p.prescribed_value_[d];
        } else {
          nodal_[d].add(new_unknown({static_cast<int>(n), -1, c}), 1.0);
        }
      }
    }
    body_index_.assign(p.bodies_.size(), {-1, -1, -1, -1, -1, -1});
    body_value_.assign(p.bodies_.size(), {});
    auto is_condensed = [&](std::size_t b, int k) {
      if (static_cast<int>(b) != condensed_body) return false;
      for (auto dof : condensed)
        if (static_cast<int>(dof) == k) return true;
      return false;
    };
    for (std::size_t b = 0; b < p.bodies_.size(); ++b)
      for (int k = 0; k < 6; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        if (is_condensed(b, k)) continue;
        if (p.bodies_[b].prescribed[kk])
          body_value_[b][kk] = homogeneous_ ? 0.0 : p.bodies_[b].value[kk];
        else
          body_index_[b][kk] = new_unknown({-1, static_cast<int>(b), k});
      }
    interior_ = unknowns_;
    if (condensed_body >= 0)
      for (auto dof : condensed) {
        auto& slot = body_index_[static_cast<std::size_t>(condensed_body)][static_cast<std::size_t>(dof)];
        if (slot >= static_cast<int>(interior_))
          throw std::invalid_argument("rigid_body_stiffness: motion " + to_string(dof) + " listed twice");
        slot = new_unknown({-1, condensed_body, static_cast<int>(dof)});
      }
    // Nodes on rigid bodies: u = u0 + theta x (x - x0).
    for (std::size_t n = 0; n < nodes; ++n) {
      if (owner[n] < 0) continue;
      const auto b = static_cast<std::size_t>(owner[n]);
      const Eigen::Vector3d d = mesh.nodes[n] - p.bodies_[b].reference;
      // coefficients of (u0x, u0y, u0z, rx, ry, rz) for each component
      const double rows[3][6] = {{1, 0, 0, 0, d.z(), -d.y()}, {0, 1, 0, -d.z(), 0, d.x()}, {0, 0, 1, d.y(), -d.x(), 0}};
      for (int c = 0; c < 3; ++c) {
        auto& e = nodal_[3 * n + static_cast<std::size_t>(c)];
        for (int k = 0; k < 6; ++k) {
          const double coef = rows[c][k];
          if (coef == 0.0) continue;
          const int idx = body_index_[b][static_cast<std::size_t>(k)];
          if (idx >= 0)
            e.add(idx, coef);
          else
            e.constant += coef * body_value_[b][static_cast<std::size_t>(k)];
        }
      }
    }
  }

  std::size_t unknowns() const { return unknowns_; }
  std::size_t interior() const { return interior_; }
  const Expansion& expansion(std::size_t dof) const { return nodal_[dof]; }
  int body_index(std::size_t b, int k) const { return body_index_[b][static_cast<std::size_t>(k)]; }
  double body_value(std::size_t b, int k) const { return body_value_[b][static_cast<std::size_t>(k)]; }

  std::string describe(int unknown) const {
    const auto& l = labels_[static_cast<std::size_t>(unknown)];
    if (l.node >= 0) {
      const auto& x = p_.mesh_->nodes[static_cast<std::size_t>(l.node)];
      return fmt::format("node {} at ({:.4g}, {:.4g}, {:.4g}), {} displacement", l.node, x.x(), x.y(), x.z(),
                         "xyz"[l.component]);
    }
    return fmt::format("rigid body '{}', motion {}", p_.bodies_[static_cast<std::size_t>(l.body)].name,
                       to_string(static_cast<RigidDof>(l.component)));
  }

  // Assembles the lower triangle: interior block, the condensed rows against
  // the interior, and the condensed block; and the right-hand side of the interior.
  void assemble(SparseMatrix& kii, Eigen::MatrixXd& kci, Eigen::MatrixXd& kcc, Eigen::VectorXd& rhs) const {
    const auto& mesh = *p_.mesh_;
    const int npe = nodes_per_element(mesh.type);
    const int ndof = 3 * npe;
    const auto n = static_cast<int>(interior_);
    const auto k = static_cast<int>(unknowns_ - interior_);
    std::vector<Triplet> triplets;
    triplets.reserve(mesh.element_count() * static_cast<std::size_t>(ndof * (ndof + 1) / 2));
    kci = Eigen::MatrixXd::Zero(k, n);
    kcc = Eigen::MatrixXd::Zero(k, k);
    rhs = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::Vector3d> x(static_cast<std::size_t>(npe));
    std::vector<const Expansion*> e(static_cast<std::size_t>(ndof));
    Eigen::MatrixXd ke(ndof, ndof);
    for (std::size_t el = 0; el < mesh.element_count(); ++el) {
      const auto conn = mesh.element(el);
      for (int a = 0; a < npe; ++a) {
        const auto node = static_cast<std::size_t>(conn[static_cast<std::size_t>(a)]);
        x[static_cast<std::size_t>(a)] = mesh.nodes[node];
        for (int c = 0; c < 3; ++c) e[static_cast<std::size_t>(3 * a + c)] = &nodal_[3 * node + static_cast<std::size_t>(c)];
      }
      try {
        element_stiffness(mesh.type, x, p_.material_, ke);
      } catch (const MeshError& err) {
        throw MeshError(fmt::format("element {}: {}", el, err.what()));
      }
      for (int a = 0; a < ndof; ++a) {
        const Expansion& ea = *e[static_cast<std::size_t>(a)];
        for (int ta = 0; ta < ea.count; ++ta) {
          const Term& ra = ea.terms[static_cast<std::size_t>(ta)];
          for (int b = 0; b < ndof; ++b) {
            const Expansion& eb = *e[static_cast<std::size_t>(b)];
            const double kab = ke(a, b);
            if (eb.constant != 0.0 && ra.index < n) rhs(ra.index) -= ra.coef * kab * eb.constant;
            for (int tb = 0; tb < eb.count; ++tb) {
              const Term& rb = eb.terms[static_cast<std::size_t>(tb)];
              if (rb.index > ra.index) continue;  // lower triangle only
              const double v = ra.coef * rb.coef * kab;
              if (ra.index < n)
                triplets.emplace_back(ra.index, rb.index, v);
              else if (rb.index < n)
                kci(ra.index - n, rb.index) += v;
              else
                kcc(ra.index - n, rb.index - n) += v;
            }
          }
        }
      }
    }
    kii.resize(n, n);
    kii.setFromTriplets(triplets.begin(), triplets.end());
    // kcc holds its lower triangle: complete it.
    for (int i = 0; i < k; ++i)
      for (int j = i + 1; j < k; ++j) kcc(i, j) = kcc(j, i);
    if (homogeneous_) return;
    // Loads.
    for (std::size_t dof = 0; dof < nodal_.size(); ++dof) {
      const double f = p_.nodal_force_[dof];
      if (f == 0.0) continue;
      const auto& ex = nodal_[dof];
      for (int t = 0; t < ex.count; ++t) rhs(ex.terms[static_cast<std::size_t>(t)].index) += ex.terms[static_cast<std::size_t>(t)].coef * f;
    }
    for (std::size_t b = 0; b < p_.bodies_.size(); ++b)
      for (int kk = 0; kk < 6; ++kk) {
        const int idx = body_index_[b][static_cast<std::size_t>(kk)];
        if (idx >= 0 && idx < n) rhs(idx) += p_.bodies_[b].load[static_cast<std::size_t>(kk)];
      }
  }

 private:
  int new_unknown(UnknownLabel label) {
    labels_.push_back(label);
    return static_cast<int>(unknowns_++);
  }

  const StaticProblem& p_;
  bool homogeneous_;
  std::vector<Expansion> nodal_;
  std::vector<std::array<int, 6>> body_index_;
  std::vector<std::array<double, 6>> body_value_;
  std::vector<UnknownLabel> labels_;
  std::size_t unknowns_ = 0;
  std::size_t interior_ = 0;
};

namespace {

// Factorises K (lower triangle), checks that the factorisation can be
// trusted, and solves K X = B.
template <class Solver>
Eigen::MatrixXd factor_and_solve(const SparseMatrix& k, const Eigen::MatrixXd& rhs, const SystemBuilder& sys,
                                 const SolverOptions& options, SolveSummary& summary) {
  Solver ldlt;
  const auto t0 = Clock::now();
  ldlt.compute(k);
  summary.factorization_seconds = seconds_since(t0);
  if (ldlt.info() != Eigen::Success)
    throw SingularSystemError(
        "the stiffness matrix is singular (a zero pivot in the LDL^T factorisation): the model is not supported "
        "against rigid-body motion, or part of it is disconnected");
  const Eigen::VectorXd dvec = ldlt.vectorD();
  Eigen::Index worst = 0;
  const double dmin = dvec.minCoeff(&worst);
  const double dmax = dvec.cwiseAbs().maxCoeff();
  summary.pivot_ratio = dmax > 0.0 ? dmin / dmax : 0.0;
  if (!(dmin > options.min_pivot_ratio * dmax)) {
    const int original = ldlt.permutationPinv().indices()(worst);
    throw SingularSystemError(fmt::format(
        "the stiffness matrix is singular or ill-conditioned (smallest/largest pivot {:.2e}, limit {:.0e}; weakest "
        "unknown: {}): the model is not supported against rigid-body motion, or part of it is disconnected",
        summary.pivot_ratio, options.min_pivot_ratio, sys.describe(original)));
  }
  Eigen::MatrixXd x = ldlt.solve(rhs);
  if (!x.allFinite()) throw SingularSystemError("the linear solve produced non-finite displacements");
  const Eigen::MatrixXd r = k.selfadjointView<Eigen::Lower>() * x - rhs;
  const double norm = rhs.norm();
  summary.relative_residual = norm > 0.0 ? r.norm() / norm : r.norm();
  if (!(summary.relative_residual <= options.max_relative_residual))
    throw SingularSystemError(fmt::format(
        "the linear solve is inaccurate (relative residual {:.2e}, limit {:.0e}): the stiffness matrix is too "
        "ill-conditioned",
        summary.relative_residual, options.max_relative_residual));
  return x;
}

// Eigen's simplicial LDL^T with approximate-minimum-degree ordering: no
// random numbers anywhere (METIS's ordering draws from the C library's rand(),
// which gmsh's meshing also uses, so concurrent use made meshes depend on timing).
Eigen::MatrixXd factor_and_solve(const SparseMatrix& k, const Eigen::MatrixXd& rhs, const SystemBuilder& sys,
                                 const SolverOptions& options, SolveSummary& summary) {
  return factor_and_solve<Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>>(k, rhs, sys,
                                                                                                     options, summary);
}

void check_options(const SolverOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SolverOptions: " + why);
}

}  // namespace

StaticProblem::StaticProblem(const Mesh& mesh, IsotropicMaterial material)
    : mesh_(&mesh),
      material_(material),
      prescribed_(3 * mesh.node_count(), 0),
      prescribed_value_(3 * mesh.node_count(), 0.0),
      nodal_force_(3 * mesh.node_count(), 0.0) {
  std::string why;
  if (!material_.IsValid(&why)) throw std::invalid_argument("StaticProblem: " + why);
}

void StaticProblem::prescribe(int node, int component, double value) {
  if (node < 0 || static_cast<std::size_t>(node) >= mesh_->node_count() || component < 0 || component > 2)
    throw std::out_of_range(fmt::format("prescribe: no node {} component {}", node, component));
  const auto d = 3 * static_cast<std::size_t>(node) + static_cast<std::size_t>(component);
  prescribed_[d] = 1;
  prescribed_value_[d] = value;
}

void StaticProblem::prescribe(std::span<const int> nodes, int component, double value) {
  for (int n : nodes) prescribe(n, component, value);
}

void StaticProblem::fix(std::span<const int> nodes) {
  for (int n : nodes)
    for (int c = 0; c < 3; ++c) prescribe(n, c, 0.0);
}

int StaticProblem::add_rigid_body(std::string name, const Eigen::Vector3d& reference_point, std::vector<int> nodes) {
  for (int n : nodes)
    if (n < 0 || static_cast<std::size_t>(n) >= mesh_->node_count())
      throw std::out_of_range(fmt::format("add_rigid_body '{}': no node {}", name, n));
  std::sort(nodes.begin(), nodes.end());  // a node listed twice would count twice in the reactions
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  RigidBody b;
  b.name = std::move(name);
  b.reference = reference_point;
  b.nodes = std::move(nodes);
  bodies_.push_back(std::move(b));
  return static_cast<int>(bodies_.size() - 1);
}

void StaticProblem::prescribe_rigid(int body, RigidDof dof, double value) {
  auto& b = bodies_.at(static_cast<std::size_t>(body));
  b.prescribed[static_cast<std::size_t>(dof)] = true;
  b.value[static_cast<std::size_t>(dof)] = value;
}

void StaticProblem::fix_rigid(int body) {
  for (int k = 0; k < 6; ++k) prescribe_rigid(body, static_cast<RigidDof>(k), 0.0);
}

void StaticProblem::load_rigid(int body, const Eigen::Vector3d& force, const Eigen::Vector3d& moment) {
  auto& b = bodies_.at(static_cast<std::size_t>(body));
  for (int k = 0; k < 3; ++k) {
    b.load[static_cast<std::size_t>(k)] += force[k];
    b.load[static_cast<std::size_t>(k + 3)] += moment[k];
  }
}

void StaticProblem::add_nodal_force(int node, int component, double value) {
  if (node < 0 || static_cast<std::size_t>(node) >= mesh_->node_count() || component < 0 || component > 2)
    throw std::out_of_range(fmt::format("add_nodal_force: no node {} component {}", node, component));
  nodal_force_[3 * static_cast<std::size_t>(node) + static_cast<std::size_t>(component)] += value;
}

StaticSolution StaticProblem::solve(const SolverOptions& options) const {
  check_options(options);
  StaticSolution out;
  auto t0 = Clock::now();
  SystemBuilder sys(*this, -1, {});
  SparseMatrix k;
  Eigen::MatrixXd kci, kcc;
  Eigen::VectorXd rhs;
  sys.assemble(k, kci, kcc, rhs);
  out.summary.assembly_seconds = seconds_since(t0);
  out.summary.unknowns = sys.unknowns();
  out.summary.matrix_nonzeros = static_cast<std::size_t>(k.nonZeros());

  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sys.unknowns()));
  if (sys.unknowns() > 0) q = factor_and_solve(k, rhs, sys, options, out.summary).col(0);

  // Nodal displacements.
  const std::size_t nodes = mesh_->node_count();
  out.displacement.resize(static_cast<Eigen::Index>(3 * nodes));
  for (std::size_t dof = 0; dof < 3 * nodes; ++dof) {
    const auto& e = sys.expansion(dof);
    double u = e.constant;
    for (int t = 0; t < e.count; ++t) u += e.terms[static_cast<std::size_t>(t)].coef * q(e.terms[static_cast<std::size_t>(t)].index);
    out.displacement(static_cast<Eigen::Index>(dof)) = u;
  }

  // Internal nodal forces K u, element by element; the reaction is K u - f.
  out.reaction = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(3 * nodes));
  const int npe = nodes_per_element(mesh_->type);
  std::vector<Eigen::Vector3d> x(static_cast<std::size_t>(npe));
  Eigen::VectorXd ue(3 * npe);
  Eigen::MatrixXd ke(3 * npe, 3 * npe);
  for (std::size_t el = 0; el < mesh_->element_count(); ++el) {
    const auto conn = mesh_->element(el);
    for (int a = 0; a < npe; ++a) {
      const auto node = conn[static_cast<std::size_t>(a)];
      x[static_cast<std::size_t>(a)] = mesh_->nodes[static_cast<std::size_t>(node)];
      ue.segment<3>(3 * a) = out.displacement.segment<3>(3 * node);
    }
    element_stiffness(mesh_->type, x, material_, ke);
    const Eigen::VectorXd fe = ke * ue;
    for (int a = 0; a < npe; ++a) out.reaction.segment<3>(3 * conn[static_cast<std::size_t>(a)]) += fe.segment<3>(3 * a);
  }
  for (std::size_t dof = 0; dof < 3 * nodes; ++dof) out.reaction(static_cast<Eigen::Index>(dof)) -= nodal_force_[dof];

  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    RigidBodyResult r;
    r.name = bodies_[b].name;
    for (int kk = 0; kk < 6; ++kk) {
      const int idx = sys.body_index(b, kk);
      const double v = idx >= 0 ? q(idx) : sys.body_value(b, kk);
      if (kk < 3) r.translation[kk] = v;
      else r.rotation[kk - 3] = v;
    }
    for (int n : bodies_[b].nodes) {
      const Eigen::Vector3d f = out.reaction.segment<3>(3 * n);
      r.force += f;
      r.moment += (mesh_->nodes[static_cast<std::size_t>(n)] - bodies_[b].reference).cross(f);
    }
    out.bodies.push_back(std::move(r));
  }
  return out;
}

Eigen::MatrixXd StaticProblem::rigid_body_stiffness(int body, std::span<const RigidDof> dofs,
                                                    const SolverOptions& options, SolveSummary* summary) const {
  check_options(options);
  if (body < 0 || static_cast<std::size_t>(body) >= bodies_.size())
    throw std::out_of_range(fmt::format("rigid_body_stiffness: no rigid body {}", body));
  if (dofs.empty()) throw std::invalid_argument("rigid_body_stiffness: no motions given");
  SolveSummary s;
  auto t0 = Clock::now();
  SystemBuilder sys(*this, body, dofs);
  SparseMatrix kii;
  Eigen::MatrixXd kci, kcc;
  Eigen::VectorXd rhs;
  sys.assemble(kii, kci, kcc, rhs);
  s.assembly_seconds = seconds_since(t0);
  s.unknowns = sys.unknowns();
  s.matrix_nonzeros = static_cast<std::size_t>(kii.nonZeros());
  Eigen::MatrixXd kc = kcc;
  if (sys.interior() > 0) {
    const Eigen::MatrixXd kic = kci.transpose();
    kc -= kci * factor_and_solve(kii, kic, sys, options, s);
  }
  kc = 0.5 * (kc + kc.transpose()).eval();
  if (summary) *summary = s;
  return kc;
}

}  // namespace solspace::fem
