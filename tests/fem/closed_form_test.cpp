// Closed-form truth for the finite-element solver: uniaxial compression with
// lubricated ends (E A / L), a thin bonded layer in simple shear (G A / t),
// mesh convergence of a bonded block, and the absence of volumetric locking
// of the quadratic tetrahedron at the rubber's nu = 0.422.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "solspace/fem/mesh.hpp"
#include "solspace/fem/static_problem.hpp"

using namespace solspace::fem;

namespace {

const IsotropicMaterial kRubber{2.06, 0.422};  // the paper's fitted rubber, MPa

std::vector<int> nodes_at(const Mesh& m, int axis, double value) {
  return select_nodes(m, [&](const Eigen::Vector3d& x) { return std::abs(x[axis] - value) < 1e-9; });
}

// Stiffness of a block [0,a/2] x [0,a/2] x [0,h] (a quarter of an a x a x h
// block, by symmetry) bonded to a rigid base and a rigid plate, compressed by
// the plate; scaled back to the whole block.
double bonded_block_stiffness(double a, double h, const std::array<int, 3>& cells, ElementType type,
                              const IsotropicMaterial& material) {
  const Mesh m = box_mesh({0, 0, 0}, {a / 2, a / 2, h}, cells, type);
  StaticProblem p(m, material);
  p.fix(nodes_at(m, 2, 0.0));
  // Symmetry planes x = 0 and y = 0; the plate's nodes follow the plate,
  // whose symmetric motion keeps them on the planes.
  for (int axis = 0; axis < 2; ++axis)
    for (int n : nodes_at(m, axis, 0.0))
      if (std::abs(m.nodes[static_cast<std::size_t>(n)].z() - h) > 1e-9) p.prescribe(n, axis, 0.0);
  const int plate = p.add_rigid_body("plate", Eigen::Vector3d(0, 0, h), nodes_at(m, 2, h));
  p.fix_rigid(plate);
  const std::array<RigidDof, 1> uz = {RigidDof::uz};
  return 4.0 * p.rigid_body_stiffness(plate, uz)(0, 0);
}

}  // namespace

// Lubricated (frictionless) ends: the stress is uniaxial and uniform, which
// both elements represent exactly, so even a coarse mesh gives E A / L and
// the lateral expansion nu * strain.
TEST(ClosedForm, LubricatedBlockInCompressionGivesEAOverL) {
  const double w = 10.0, length = 25.0, delta = 0.1;  // mm
  for (auto type : {ElementType::tet4, ElementType::tet10}) {
    const Mesh m = box_mesh({0, 0, 0}, {w / 2, w / 2, length}, {2, 2, 5}, type);
    StaticProblem p(m, kRubber);
    p.prescribe(nodes_at(m, 2, 0.0), 2, 0.0);  // lubricated: only the normal component held
    p.prescribe(nodes_at(m, 0, 0.0), 0, 0.0);  // symmetry planes
    p.prescribe(nodes_at(m, 1, 0.0), 1, 0.0);
    const auto top = nodes_at(m, 2, length);
    p.prescribe(top, 2, -delta);
    const auto s = p.solve();
    double force = 0.0;
    for (int n : top) force += s.node_reaction(n).z();
    const double area = w * w / 4.0;
    const double expected = kRubber.youngs_modulus * area * delta / length;
    EXPECT_NEAR(-force, expected, 1e-9 * expected) << to_string(type);
    for (int n : nodes_at(m, 0, w / 2))
      EXPECT_NEAR(s.node_displacement(n).x(), kRubber.poisson_ratio * delta / length * (w / 2), 1e-12);
  }
}

// A thin layer of thickness t bonded between a fixed base and a rigid plate
// that slides parallel to it (plane strain, plate held against rotation and
// normal motion). Away from the free ends the shear is exactly simple shear;
// the ends, where the shear stress must vanish, lose a strip of width ~t, so
// k = G A / t (1 - c t/a). Two aspect ratios extrapolate to G A / t.
TEST(ClosedForm, ThinBondedLayerInSimpleShearGivesGAOverT) {
  const double t = 2.0, depth = 1.0;
  auto shear_stiffness = [&](double a) {
    const int nx = static_cast<int>(std::lround(2.0 * a / t));
    const Mesh m = box_mesh({-a / 2, 0, 0}, {a / 2, depth, t}, {nx, 1, 2}, ElementType::tet10);
    StaticProblem p(m, kRubber);
    p.fix(nodes_at(m, 2, 0.0));
    const auto top = nodes_at(m, 2, t);
    for (int n : select_nodes(m, [&](const Eigen::Vector3d& x) { return std::abs(x.z() - t) > 1e-9 && x.z() > 1e-9; }))
      p.prescribe(n, 1, 0.0);  // plane strain
    const int plate = p.add_rigid_body("plate", Eigen::Vector3d(0, depth / 2, t), top);
    p.fix_rigid(plate);
    const std::array<RigidDof, 1> ux = {RigidDof::ux};
    return p.rigid_body_stiffness(plate, ux)(0, 0);
  };
  auto closed_form = [&](double a) { return kRubber.shear_modulus() * a * depth / t; };
  const double r20 = shear_stiffness(20 * t) / closed_form(20 * t);
  const double r40 = shear_stiffness(40 * t) / closed_form(40 * t);
  std::printf("k / (GA/t): a/t = 20: %.5f, a/t = 40: %.5f, extrapolated %.5f\n", r20, r40, 2 * r40 - r20);
  EXPECT_LT(std::abs(r40 - 1.0), 0.03);
  EXPECT_LT(std::abs(r20 - 1.0), 2.0 * std::abs(r40 - 1.0) + 0.002);  // the end effect scales with t/a
  EXPECT_NEAR(2.0 * r40 - r20, 1.0, 0.003);
}

// A bonded block (shape factor 0.5) in compression: refining the mesh
// changes the stiffness by less than 1 % once the elements are half the
// block height.
TEST(ClosedForm, BondedBlockStiffnessConvergesUnderRefinement) {
  const double a = 20.0, h = 10.0;
  double previous = 0.0, change = 1.0;
  int level = 1;
  for (; level <= 4 && change >= 0.01; ++level) {
    const double k = bonded_block_stiffness(a, h, {level, level, level}, ElementType::tet10, kRubber);
    if (previous > 0.0) change = std::abs(k - previous) / k;
    std::printf("tet10, %d cells per side: k = %.4f N/mm (change %.3f %%)\n", level, k, 100 * change);
    previous = k;
  }
  EXPECT_LT(change, 0.01);
  // Bonding makes the block stiffer than E A / h, less than the fully confined M A / h.
  EXPECT_GT(previous, kRubber.youngs_modulus * a * a / h);
  EXPECT_LT(previous, kRubber.constrained_modulus() * a * a / h);
}

// Volumetric locking, on Lame's thick cylinder in plane strain: the inner
// surface is pushed out by u0 and the outer one is free; the closed form
// gives the pressure p = u0 E (b^2 - a^2) / ((1 + nu) a ((1 - 2 nu) a^2 + b^2)).
// Linear tetrahedra grow too stiff as nu -> 1/2; the quadratic ones stay
// accurate at the rubber's nu = 0.422 (and still at 0.499).
namespace {
// Quarter cylinder a <= r <= b, 0 <= theta <= pi/2, one layer of height h,
// from a box mesh in (r, theta, z) mapped to (x, y, z).
double cylinder_pressure_error(ElementType type, int nr, int nt, const IsotropicMaterial& material) {
  const double a = 10.0, b = 20.0, h = 2.0, u0 = 0.01;
  Mesh m = box_mesh({a, 0, 0}, {b, M_PI / 2, h}, {nr, nt, 1}, type);
  for (auto& x : m.nodes) x = Eigen::Vector3d(x.x() * std::cos(x.y()), x.x() * std::sin(x.y()), x.z());
  StaticProblem p(m, material);
  const auto all = select_nodes(m, [](const Eigen::Vector3d&) { return true; });
  p.prescribe(all, 2, 0.0);  // plane strain
  p.prescribe(select_nodes(m, [](const Eigen::Vector3d& x) { return std::abs(x.x()) < 1e-9; }), 0, 0.0);
  p.prescribe(select_nodes(m, [](const Eigen::Vector3d& x) { return std::abs(x.y()) < 1e-9; }), 1, 0.0);
  const auto inner = select_nodes(m, [&](const Eigen::Vector3d& x) { return std::abs(x.head<2>().norm() - a) < 1e-9; });
  for (int n : inner) {
    const Eigen::Vector3d er = Eigen::Vector3d(m.nodes[static_cast<std::size_t>(n)].x(), m.nodes[static_cast<std::size_t>(n)].y(), 0).normalized();
    p.prescribe(n, 0, u0 * er.x());
    p.prescribe(n, 1, u0 * er.y());
  }
  const auto s = p.solve();
  double radial_force = 0.0;  // the pressure times the quarter's inner area
  for (int n : inner)
    radial_force += s.node_reaction(n).head<2>().dot(m.nodes[static_cast<std::size_t>(n)].head<2>().normalized());
  const double e = material.youngs_modulus, nu = material.poisson_ratio;
  const double pressure = u0 * e * (b * b - a * a) / ((1 + nu) * a * ((1 - 2 * nu) * a * a + b * b));
  return radial_force / (pressure * a * M_PI / 2 * h) - 1.0;
}
}  // namespace

TEST(ClosedForm, QuadraticTetrahedraDoNotLockAtTheRubbersPoissonRatio) {
  struct Row { double nu, tet10, tet4; };
  std::vector<Row> rows;
  for (double nu : {0.3, 0.422, 0.499}) {
    const IsotropicMaterial m{2.06, nu};
    // Same nodes: the linear mesh has twice the cells per direction.
    rows.push_back({nu, cylinder_pressure_error(ElementType::tet10, 2, 4, m), cylinder_pressure_error(ElementType::tet4, 4, 8, m)});
    std::printf("nu = %.3f: error tet10 %+.2f %%, tet4 (same nodes) %+.2f %%\n", nu, 100 * rows.back().tet10, 100 * rows.back().tet4);
  }
  // At the rubber's nu the quadratic element is accurate, the linear one is
  // several times worse, and its error grows sharply towards incompressibility.
  EXPECT_LT(std::abs(rows[1].tet10), 0.01);
  EXPECT_GT(rows[1].tet4, 3.0 * std::abs(rows[1].tet10));
  EXPECT_GT(rows[2].tet4, 3.0 * rows[1].tet4);
  EXPECT_LT(std::abs(rows[2].tet10), 0.05);
}
