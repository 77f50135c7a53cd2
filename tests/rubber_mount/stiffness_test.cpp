// The finite-element rubber mount against its own invariants and the
// measurement: the reference reproduces Table 8, the symmetry reductions
// agree with the full model, the mesh converges, linear tetrahedra lock, and
// the stiffness responds to the geometry the way the physics says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "solspace/fem/error.hpp"
#include "solspace/rubber_mount/stiffness.hpp"

using namespace solspace::rubber_mount;
namespace fem = solspace::fem;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

// Paper Table 8, measured: 0.76 kN/mm, 1.10 kN/mm, 5.12 N m/deg.
TEST(MountStiffness, ReferenceReproducesTheMeasurementWithinFivePercent) {
  const auto s = compute_stiffness(MountGeometry::reference());
  std::printf("reference: %s\n", s.BriefReport().c_str());
  EXPECT_LT(rel(s.c_x, 0.76), 0.05);
  EXPECT_LT(rel(s.c_z, 1.10), 0.05);
  EXPECT_LT(rel(s.c_ry, 5.12), 0.05);
  // Mirror symmetry of the section: no coupling between the three motions.
  EXPECT_EQ(s.matrix(0, 1), 0.0);
  EXPECT_EQ(s.matrix(0, 2), 0.0);
  EXPECT_EQ(s.matrix(1, 2), 0.0);
}

// The symmetry reductions against models without them. The mid-plane: the
// half model against both halves meshed (mirror-image meshes), equal to
// round-off. The quadrants: one layer mirrored against the whole section
// meshed (different meshes of the same geometry, so equal to the mesh's
// accuracy); the whole section's matrix is diagonal up to the mesh, so
// holding the other motions or leaving them free gives the same stiffness.
TEST(MountStiffness, SymmetryReductionsMatchTheFullModel) {
  const auto g = MountGeometry::reference();
  MountMeshOptions eighth;
  MountMeshOptions both_halves = eighth;
  both_halves.half_model = false;
  const auto a = compute_stiffness(g, paper_rubber(), eighth);
  const auto h = compute_stiffness(g, paper_rubber(), both_halves);
  EXPECT_EQ(h.elements, 2 * a.elements);
  EXPECT_LT(rel(h.c_x, a.c_x), 1e-9);
  EXPECT_LT(rel(h.c_z, a.c_z), 1e-9);
  EXPECT_LT(rel(h.c_ry, a.c_ry), 1e-9);

  MountMeshOptions whole_section = eighth;
  whole_section.one_quadrant = false;
  const auto b = compute_stiffness(g, paper_rubber(), whole_section);
  EXPECT_GT(b.elements, 3 * a.elements);
  EXPECT_LT(rel(b.c_x, a.c_x), 0.01);
  EXPECT_LT(rel(b.c_z, a.c_z), 0.01);
  EXPECT_LT(rel(b.c_ry, a.c_ry), 0.01);
  const Eigen::Matrix3d& k = b.matrix;
  EXPECT_LT(std::abs(k(0, 1)), 0.01 * std::sqrt(k(0, 0) * k(1, 1)));
  EXPECT_LT(std::abs(k(0, 2)), 0.01 * std::sqrt(k(0, 0) * k(2, 2)));
  EXPECT_LT(std::abs(k(1, 2)), 0.01 * std::sqrt(k(1, 1) * k(2, 2)));
  const Eigen::Matrix3d c = k.inverse();  // loads applied, the other motions free
  EXPECT_LT(rel(1.0 / c(0, 0), k(0, 0)), 1e-3);
  EXPECT_LT(rel(1.0 / c(1, 1), k(1, 1)), 1e-3);
  EXPECT_LT(rel(1.0 / c(2, 2), k(2, 2)), 1e-3);
}

// Refining the mesh (element size times 0.8 each step) until every
// stiffness changes by less than 1 % in two successive steps; the default
// mesh then lies within 3 % of the finest, and above it (the discrete model
// is stiffer than the continuum).
TEST(MountStiffness, MeshRefinementConvergesBelowOnePercent) {
  const auto g = MountGeometry::reference();
  MountMeshOptions o;
  o.size = 4.5;
  MountStiffness previous = compute_stiffness(g, paper_rubber(), o);
  int small_changes = 0, steps = 0;
  while (small_changes < 2 && steps < 7) {
    o.size *= 0.8;
    const auto s = compute_stiffness(g, paper_rubber(), o);
    const double change = std::max({rel(s.c_x, previous.c_x), rel(s.c_z, previous.c_z), rel(s.c_ry, previous.c_ry)});
    small_changes = change < 0.01 ? small_changes + 1 : 0;
    std::printf("size %.2f mm: %s, largest change %.2f %%\n", o.size, s.BriefReport().c_str(), 100 * change);
    previous = s;
    ++steps;
  }
  EXPECT_EQ(small_changes, 2);
  const auto standard = compute_stiffness(g);
  for (auto [coarse, fine] : {std::pair{standard.c_x, previous.c_x}, std::pair{standard.c_z, previous.c_z},
                              std::pair{standard.c_ry, previous.c_ry}}) {
    EXPECT_GT(coarse, fine);
    EXPECT_LT(rel(coarse, fine), 0.03);
  }
}

// Linear tetrahedra are too stiff in the confined layers (volumetric
// locking at nu = 0.422, see also the fem module's Lame test): on the same
// mesh, and still with as many nodes as the quadratic mesh.
TEST(MountStiffness, LinearTetrahedraAreTooStiff) {
  const auto g = MountGeometry::reference();
  const auto quadratic = compute_stiffness(g);
  MountMeshOptions linear;
  linear.element = fem::ElementType::tet4;
  const auto same_mesh = compute_stiffness(g, paper_rubber(), linear);
  linear.size /= 2.5;  // about the quadratic mesh's node count
  const auto same_nodes = compute_stiffness(g, paper_rubber(), linear);
  std::printf("tet10            %s\ntet4, same mesh  %s\ntet4, same nodes %s\n", quadratic.BriefReport().c_str(),
              same_mesh.BriefReport().c_str(), same_nodes.BriefReport().c_str());
  EXPECT_GE(same_nodes.nodes, quadratic.nodes);
  EXPECT_GT(same_mesh.c_z, 1.08 * quadratic.c_z);
  EXPECT_GT(same_nodes.c_z, 1.02 * quadratic.c_z);
  EXPECT_GT(same_nodes.c_x, 1.02 * quadratic.c_x);
}

// Physics of the layers: a larger bore lengthens the layers and their lever,
// so the rotational stiffness grows fastest; a thicker mount is stiffer in
// proportion; a thicker layer on the horizontal arm is softer in z.
TEST(MountStiffness, StiffnessFollowsTheGeometry) {
  const auto ref = compute_stiffness(MountGeometry::reference());
  MountGeometry g = MountGeometry::reference();
  g.D *= 1.04;
  const auto wider = compute_stiffness(g);
  EXPECT_GT(wider.c_ry / ref.c_ry, wider.c_x / ref.c_x);
  EXPECT_GT(wider.c_ry / ref.c_ry, 1.04);
  g = MountGeometry::reference();
  g.t *= 1.1;
  const auto thicker = compute_stiffness(g);
  for (double r : {thicker.c_x / ref.c_x, thicker.c_z / ref.c_z, thicker.c_ry / ref.c_ry}) {
    EXPECT_GT(r, 1.05);
    EXPECT_LT(r, 1.12);  // the free end faces make it a little less than proportional
  }
  g = MountGeometry::reference();
  g.t_l1 *= 1.2;
  const auto softer = compute_stiffness(g);
  EXPECT_LT(softer.c_z, 0.95 * ref.c_z);
  EXPECT_LT(softer.c_z / ref.c_z, softer.c_x / ref.c_x);  // the horizontal arm's layer carries z
}

// A failure of the solver is an exception the model can record, not a crash.
TEST(MountStiffness, UntrustworthyFactorisationIsAnError) {
  fem::SolverOptions strict;
  strict.min_pivot_ratio = 0.5;  // no real stiffness matrix passes this
  EXPECT_THROW((void)compute_stiffness(MountGeometry::reference(), paper_rubber(), {}, strict), fem::SingularSystemError);
  MountGeometry bad = MountGeometry::reference();
  bad.h1 = 40.0;
  EXPECT_THROW((void)compute_stiffness(bad), std::invalid_argument);
}
