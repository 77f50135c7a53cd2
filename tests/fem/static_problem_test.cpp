// The solver against invariants: the patch test, equilibrium of reactions,
// the condensed stiffness against a load-controlled solve, and clean errors
// for singular systems and contradicting constraints.
#include <gtest/gtest.h>

#include <array>

#include <Eigen/Eigenvalues>

#include "solspace/fem/error.hpp"
#include "solspace/fem/mesh.hpp"
#include "solspace/fem/static_problem.hpp"

using namespace solspace::fem;

namespace {

const IsotropicMaterial kRubber{2.06, 0.422};

bool on_box_boundary(const Eigen::Vector3d& x, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for (int d = 0; d < 3; ++d)
    if (std::abs(x[d] - lo[d]) < 1e-9 || std::abs(x[d] - hi[d]) < 1e-9) return true;
  return false;
}

std::vector<int> nodes_at(const Mesh& m, int axis, double value) {
  return select_nodes(m, [&](const Eigen::Vector3d& x) { return std::abs(x[axis] - value) < 1e-9; });
}

}  // namespace

// A linear displacement field on the boundary is reproduced exactly inside
// (the patch test), for both element types; the reactions balance.
TEST(StaticProblem, PassesThePatchTest) {
  const Eigen::Vector3d lo(0, 0, 0), hi(2, 1, 1.5);
  Eigen::Matrix3d a;
  a << 0.01, -0.02, 0.005, 0.003, 0.015, -0.01, 0.02, 0.001, -0.012;
  const Eigen::Vector3d c(0.1, -0.2, 0.05);
  for (auto type : {ElementType::tet4, ElementType::tet10}) {
    const Mesh m = box_mesh(lo, hi, {3, 2, 3}, type);
    StaticProblem p(m, kRubber);
    for (int n : select_nodes(m, [&](const Eigen::Vector3d& x) { return on_box_boundary(x, lo, hi); })) {
      const Eigen::Vector3d u = a * m.nodes[static_cast<std::size_t>(n)] + c;
      for (int k = 0; k < 3; ++k) p.prescribe(n, k, u[k]);
    }
    const auto s = p.solve();
    double worst = 0.0;
    for (std::size_t n = 0; n < m.node_count(); ++n)
      worst = std::max(worst, (s.node_displacement(static_cast<int>(n)) - (a * m.nodes[n] + c)).norm());
    EXPECT_LT(worst, 1e-12) << to_string(type);
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (std::size_t n = 0; n < m.node_count(); ++n) total += s.node_reaction(static_cast<int>(n));
    EXPECT_LT(total.norm(), 1e-12) << to_string(type);
  }
}

// A rigid plate carrying a force and a moment: the plate's resultant equals
// the load, the fixed base carries the opposite force, and the moments
// balance about any point.
TEST(StaticProblem, ReactionsBalanceTheLoad) {
  const Mesh m = box_mesh({0, 0, 0}, {4, 3, 2}, {2, 2, 2}, ElementType::tet10);
  StaticProblem p(m, kRubber);
  const auto base = nodes_at(m, 2, 0.0);
  p.fix(base);
  const Eigen::Vector3d ref(2, 1.5, 2);
  auto top = nodes_at(m, 2, 2.0);
  auto twice = top;
  twice.insert(twice.end(), top.begin(), top.end());  // listed twice: must still count once
  const int plate = p.add_rigid_body("plate", ref, twice);
  const Eigen::Vector3d force(3.0, -1.0, 5.0), moment(0.5, 2.0, -1.5);
  p.load_rigid(plate, force, moment);
  const auto s = p.solve();
  ASSERT_EQ(s.bodies.size(), 1u);
  EXPECT_LT((s.bodies[0].force - force).norm(), 1e-9 * force.norm());
  EXPECT_LT((s.bodies[0].moment - moment).norm(), 1e-9 * moment.norm());
  Eigen::Vector3d base_force = Eigen::Vector3d::Zero(), base_moment = Eigen::Vector3d::Zero();
  for (int n : base) {
    base_force += s.node_reaction(n);
    base_moment += (m.nodes[static_cast<std::size_t>(n)] - ref).cross(s.node_reaction(n));
  }
  EXPECT_LT((base_force + force).norm(), 1e-9 * force.norm());
  EXPECT_LT((base_moment + moment).norm(), 1e-9 * (moment.norm() + force.norm()));
  // Nodes on the plate move rigidly with it.
  for (int n : nodes_at(m, 2, 2.0)) {
    const Eigen::Vector3d expected =
        s.bodies[0].translation + s.bodies[0].rotation.cross(m.nodes[static_cast<std::size_t>(n)] - ref);
    EXPECT_LT((s.node_displacement(n) - expected).norm(), 1e-14);
  }
}

// Two methods for the same quantity: the condensed 6x6 stiffness of the
// plate, and the plate's motion under a load solved directly.
TEST(StaticProblem, CondensedStiffnessMatchesLoadControlledSolve) {
  const Mesh m = box_mesh({0, 0, 0}, {3, 2, 1}, {3, 2, 2}, ElementType::tet10);
  StaticProblem p(m, kRubber);
  p.fix(nodes_at(m, 2, 0.0));
  const int plate = p.add_rigid_body("plate", Eigen::Vector3d(1, 1, 1.3), nodes_at(m, 2, 1.0));
  const std::array<RigidDof, 6> all = {RigidDof::ux, RigidDof::uy, RigidDof::uz, RigidDof::rx, RigidDof::ry, RigidDof::rz};
  const Eigen::MatrixXd k = p.rigid_body_stiffness(plate, all);
  EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k).eigenvalues().minCoeff(), 0.0);
  Eigen::Matrix<double, 6, 1> load;
  load << 1.0, -2.0, 0.5, 0.3, -0.7, 0.2;
  p.load_rigid(plate, load.head<3>(), load.tail<3>());
  const auto s = p.solve();
  Eigen::Matrix<double, 6, 1> motion;
  motion << s.bodies[0].translation, s.bodies[0].rotation;
  EXPECT_LT((k * motion - load).norm(), 1e-9 * load.norm());

  // Holding the other motions: the diagonal entry is the reaction to a unit
  // prescribed motion with the rest fixed.
  StaticProblem held(m, kRubber);
  held.fix(nodes_at(m, 2, 0.0));
  const int b = held.add_rigid_body("plate", Eigen::Vector3d(1, 1, 1.3), nodes_at(m, 2, 1.0));
  held.fix_rigid(b);
  held.prescribe_rigid(b, RigidDof::ry, 1e-3);
  const auto h = held.solve();
  EXPECT_NEAR(h.bodies[0].moment.y() / 1e-3, k(4, 4), 1e-9 * k(4, 4));
  EXPECT_NEAR(h.bodies[0].force.x() / 1e-3, k(0, 4), 1e-9 * k(4, 4));
  const std::array<RigidDof, 1> only_ry = {RigidDof::ry};
  EXPECT_NEAR(held.rigid_body_stiffness(b, only_ry)(0, 0), k(4, 4), 1e-9 * k(4, 4));
}

TEST(StaticProblem, UnsupportedModelIsASingularSystemError) {
  const Mesh m = box_mesh({0, 0, 0}, {1, 1, 1}, {2, 2, 2}, ElementType::tet10);
  StaticProblem free_body(m, kRubber);
  free_body.add_nodal_force(0, 0, 1.0);
  try {
    (void)free_body.solve();
    FAIL() << "expected SingularSystemError";
  } catch (const SingularSystemError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid-body motion"), std::string::npos) << e.what();
  }
  // One fixed node still leaves the rotations about it.
  StaticProblem pinned(m, kRubber);
  const std::array<int, 1> corner = {0};
  pinned.fix(corner);
  EXPECT_THROW((void)pinned.solve(), SingularSystemError);
  // A rigid body with a free motion but no nodes has no stiffness in it.
  StaticProblem dangling(m, kRubber);
  dangling.fix(nodes_at(m, 2, 0.0));
  const int body = dangling.add_rigid_body("nothing", Eigen::Vector3d::Zero(), {});
  const std::array<RigidDof, 1> ux = {RigidDof::ux};
  EXPECT_THROW((void)dangling.rigid_body_stiffness(body, ux), SingularSystemError);
}

TEST(StaticProblem, ContradictingConstraintsAreReported) {
  const Mesh m = box_mesh({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, ElementType::tet4);
  StaticProblem twice(m, kRubber);
  twice.add_rigid_body("a", Eigen::Vector3d::Zero(), {0, 1});
  twice.add_rigid_body("b", Eigen::Vector3d::Zero(), {1, 2});
  EXPECT_THROW((void)twice.solve(), ConstraintError);
  StaticProblem both(m, kRubber);
  both.add_rigid_body("a", Eigen::Vector3d::Zero(), {0, 1});
  both.prescribe(1, 2, 0.0);
  EXPECT_THROW((void)both.solve(), ConstraintError);
}
