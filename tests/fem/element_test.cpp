// Element-level truths: shape functions interpolate, rigid motions cost no
// energy, the stiffness is symmetric with exactly six zero eigenvalues.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include <Eigen/Eigenvalues>

#include "element.hpp"
#include "solspace/fem/error.hpp"
#include "solspace/fem/material.hpp"
#include "solspace/fem/mesh.hpp"

using namespace solspace::fem;

namespace {

// Reference coordinates of the tet10 nodes, gmsh order.
std::vector<Eigen::Vector3d> reference_nodes() {
  std::vector<Eigen::Vector3d> c = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::array<std::array<int, 2>, 6> edges = {{{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}}};
  for (const auto& e : edges) c.push_back(0.5 * (c[static_cast<std::size_t>(e[0])] + c[static_cast<std::size_t>(e[1])]));
  return c;
}

// A distorted tet10 with curved edges (mid nodes moved off the midpoints).
std::vector<Eigen::Vector3d> curved_tet10(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {2, 0.1, 0}, {0.3, 1.5, 0.2}, {0.2, 0.4, 1.8}};
  const std::array<std::array<int, 2>, 6> edges = {{{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}}};
  for (const auto& e : edges)
    x.push_back(0.5 * (x[static_cast<std::size_t>(e[0])] + x[static_cast<std::size_t>(e[1])]) +
                Eigen::Vector3d(u(rng), u(rng), u(rng)));
  return x;
}

const IsotropicMaterial kRubber{2.06, 0.422};

}  // namespace

TEST(Element, Tet10ShapeFunctionsAreNodalAndSumToOne) {
  const auto nodes = reference_nodes();
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Eigen::VectorXd n = shape_functions(ElementType::tet10, nodes[i]);
    for (Eigen::Index j = 0; j < n.size(); ++j) EXPECT_NEAR(n(j), static_cast<Eigen::Index>(i) == j ? 1.0 : 0.0, 1e-14);
  }
  const Eigen::Vector3d p(0.2, 0.3, 0.1);
  EXPECT_NEAR(shape_functions(ElementType::tet10, p).sum(), 1.0, 1e-14);
  EXPECT_NEAR(shape_derivatives(ElementType::tet10, p).colwise().sum().norm(), 0.0, 1e-13);
}

TEST(Element, ShapeDerivativesMatchFiniteDifferences) {
  const Eigen::Vector3d p(0.17, 0.29, 0.21);
  const double h = 1e-6;
  for (auto type : {ElementType::tet4, ElementType::tet10}) {
    const Eigen::MatrixXd dn = shape_derivatives(type, p);
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[d] = h;
      const Eigen::VectorXd fd = (shape_functions(type, p + step) - shape_functions(type, p - step)) / (2 * h);
      EXPECT_LT((fd - dn.col(d)).norm(), 1e-8) << to_string(type) << " d" << d;
    }
  }
}

TEST(Element, StiffnessIsSymmetricWithSixRigidBodyModes) {
  const auto x = curved_tet10(7);
  const Eigen::MatrixXd k = element_stiffness(ElementType::tet10, x, kRubber.elasticity_matrix());
  ASSERT_EQ(k.rows(), 30);
  EXPECT_LT((k - k.transpose()).norm(), 1e-12 * k.norm());
  // Translations and (linearised) rotations give no nodal forces.
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::VectorXd u(30);
    for (int i = 0; i < 10; ++i) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      if (mode < 3) v[mode] = 1.0;
      else v = Eigen::Vector3d::Unit(mode - 3).cross(x[static_cast<std::size_t>(i)]);
      u.segment<3>(3 * i) = v;
    }
    EXPECT_LT((k * u).norm(), 1e-10 * k.norm() * u.norm()) << "mode " << mode;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k);
  const Eigen::VectorXd ev = eig.eigenvalues();
  const double top = ev.maxCoeff();
  int zero = 0;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    EXPECT_GT(ev(i), -1e-10 * top);
    if (std::abs(ev(i)) < 1e-10 * top) ++zero;
  }
  EXPECT_EQ(zero, 6);
}

TEST(Element, InvertedElementIsAMeshError) {
  auto x = curved_tet10(3);
  for (auto& p : x) p.x() = -p.x();  // mirrored with the node order kept: negative Jacobian
  EXPECT_THROW(element_stiffness(ElementType::tet10, x, kRubber.elasticity_matrix()), MeshError);
  std::vector<Eigen::Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_THROW(element_stiffness(ElementType::tet4, flat, kRubber.elasticity_matrix()), MeshError);
}

TEST(Mesh, BoxMeshesHaveTheBoxVolumeAndAreValid) {
  for (auto type : {ElementType::tet4, ElementType::tet10}) {
    const Mesh m = box_mesh({0, 0, 0}, {2, 3, 0.5}, {3, 2, 2}, type);
    std::string why;
    EXPECT_TRUE(m.IsValid(&why)) << why;
    EXPECT_EQ(m.element_count(), 3u * 2u * 2u * 6u);
    EXPECT_NEAR(m.volume(), 3.0, 1e-12);
  }
  // tet10 node count: vertices plus one node per edge.
  const Mesh one = box_mesh({0, 0, 0}, {1, 1, 1}, {1, 1, 1}, ElementType::tet10);
  EXPECT_EQ(one.node_count(), 8u + 19u);  // a cube cut into 6 tets has 12 + 6 + 1 edges
}

TEST(Material, ModuliOfTheRubber) {
  EXPECT_NEAR(kRubber.shear_modulus(), 2.06 / 2.844, 1e-12);
  EXPECT_NEAR(kRubber.bulk_modulus(), 2.06 / (3 * 0.156), 1e-12);
  // M = K + 4G/3
  EXPECT_NEAR(kRubber.constrained_modulus(), kRubber.bulk_modulus() + 4.0 / 3.0 * kRubber.shear_modulus(), 1e-12);
  std::string why;
  EXPECT_FALSE((IsotropicMaterial{2.06, 0.5}).IsValid(&why));
  EXPECT_NE(why.find("Poisson"), std::string::npos);
  EXPECT_FALSE((IsotropicMaterial{0.0, 0.3}).IsValid());
}

// The closed-form isotropic blocks against the general B^T D B product.
TEST(Element, IsotropicKernelMatchesTheGeneralProduct) {
  const auto x10 = curved_tet10(11);
  const Eigen::MatrixXd fast = element_stiffness(ElementType::tet10, x10, kRubber);
  const Eigen::MatrixXd general = element_stiffness(ElementType::tet10, x10, kRubber.elasticity_matrix());
  EXPECT_LT((fast - general).norm(), 1e-12 * general.norm());
  const std::vector<Eigen::Vector3d> x4(x10.begin(), x10.begin() + 4);
  EXPECT_LT((element_stiffness(ElementType::tet4, x4, kRubber) -
             element_stiffness(ElementType::tet4, x4, kRubber.elasticity_matrix())).norm(),
            1e-12 * element_stiffness(ElementType::tet4, x4, kRubber).norm());
}
