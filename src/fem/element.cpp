#include "element.hpp"

#include <array>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <fmt/format.h>

#include "solspace/fem/error.hpp"

namespace solspace::fem {
namespace {

// Barycentric coordinates L0..L3 of reference point xi and their (constant) gradients.
std::array<double, 4> barycentric(const Eigen::Vector3d& xi) {
  return {1.0 - xi.x() - xi.y() - xi.z(), xi.x(), xi.y(), xi.z()};
}
const std::array<Eigen::Vector3d, 4>& barycentric_gradients() {
  static const std::array<Eigen::Vector3d, 4> g = {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 0, 0),
                                                   Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
  return g;
}
// gmsh's tet10 edge order.
constexpr std::array<std::array<int, 2>, 6> kTet10Edges = {{{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}}};

template <int N>
void fill_derivatives(const Eigen::Vector3d& xi, Eigen::Matrix<double, N, 3>& dn) {
  const auto& g = barycentric_gradients();
  if constexpr (N == 4) {
    for (int i = 0; i < 4; ++i) dn.row(i) = g[static_cast<std::size_t>(i)].transpose();
  } else {
    const auto l = barycentric(xi);
    for (std::size_t i = 0; i < 4; ++i) dn.row(static_cast<int>(i)) = (4.0 * l[i] - 1.0) * g[i].transpose();
    for (std::size_t e = 0; e < 6; ++e) {
      const auto a = static_cast<std::size_t>(kTet10Edges[e][0]);
      const auto b = static_cast<std::size_t>(kTet10Edges[e][1]);
      dn.row(static_cast<int>(4 + e)) = 4.0 * (l[a] * g[b] + l[b] * g[a]).transpose();
    }
  }
}

struct QuadraturePoint {
  Eigen::Vector3d xi;
  double weight;
};
// One point for tet4 (the integrand is constant); the four-point degree-2 rule for tet10.
template <int N>
const std::vector<QuadraturePoint>& quadrature() {
  static const std::vector<QuadraturePoint> rule = [] {
    if constexpr (N == 4) {
      return std::vector<QuadraturePoint>{{Eigen::Vector3d(0.25, 0.25, 0.25), 1.0 / 6.0}};
    } else {
      const double a = 0.5854101966249685;
      const double b = 0.1381966011250105;
      const double w = 1.0 / 24.0;
      return std::vector<QuadraturePoint>{{Eigen::Vector3d(a, b, b), w},
                                          {Eigen::Vector3d(b, a, b), w},
                                          {Eigen::Vector3d(b, b, a), w},
                                          {Eigen::Vector3d(b, b, b), w}};
    }
  }();
  return rule;
}

template <int N>
Eigen::Matrix<double, 3, N> coordinate_matrix(std::span<const Eigen::Vector3d> coords) {
  if (coords.size() != static_cast<std::size_t>(N))
    throw MeshError(fmt::format("element has {} nodes, expected {}", coords.size(), N));
  Eigen::Matrix<double, 3, N> x;
  for (int i = 0; i < N; ++i) x.col(i) = coords[static_cast<std::size_t>(i)];
  return x;
}

// Jacobian determinant and physical shape-function gradients (N x 3) at xi.
template <int N>
double physical_gradients(const Eigen::Matrix<double, 3, N>& x, const Eigen::Vector3d& xi,
                          Eigen::Matrix<double, N, 3>& dndx) {
  Eigen::Matrix<double, N, 3> dn;
  fill_derivatives<N>(xi, dn);
  const Eigen::Matrix3d jac = x * dn;  // d x / d xi
  const double det = jac.determinant();
  // A scale-free degeneracy test: det J relative to the cube of the longest edge of J.
  const double scale = jac.colwise().norm().maxCoeff();
  if (!(det > 1e-12 * scale * scale * scale))
    throw MeshError(fmt::format("inverted or degenerate element (det J = {:.3g})", det));
  dndx = dn * jac.inverse();
  return det;
}

template <int N>
Eigen::MatrixXd stiffness(std::span<const Eigen::Vector3d> coords, const Eigen::Matrix<double, 6, 6>& d) {
  const auto x = coordinate_matrix<N>(coords);
  Eigen::Matrix<double, 3 * N, 3 * N> k = Eigen::Matrix<double, 3 * N, 3 * N>::Zero();
  Eigen::Matrix<double, 6, 3 * N> b = Eigen::Matrix<double, 6, 3 * N>::Zero();
  Eigen::Matrix<double, N, 3> g;
  for (const auto& q : quadrature<N>()) {
    const double det = physical_gradients<N>(x, q.xi, g);
    for (int i = 0; i < N; ++i) {
      const int c = 3 * i;
      b(0, c) = g(i, 0);
      b(1, c + 1) = g(i, 1);
      b(2, c + 2) = g(i, 2);
      b(3, c + 1) = g(i, 2);
      b(3, c + 2) = g(i, 1);
      b(4, c) = g(i, 2);
      b(4, c + 2) = g(i, 0);
      b(5, c) = g(i, 1);
      b(5, c + 1) = g(i, 0);
    }
    const Eigen::Matrix<double, 6, 3 * N> db = d * b;
    k.noalias() += (q.weight * det) * b.transpose() * db;
  }
  return k;
}

// For an isotropic material the 3x3 block of nodes (i, j) is
//   w (lambda g_i g_j^T + mu g_j g_i^T + mu (g_i . g_j) I),
// an order of magnitude cheaper than B^T D B.
template <int N>
void isotropic_stiffness(std::span<const Eigen::Vector3d> coords, double lambda, double mu, Eigen::MatrixXd& k) {
  const auto x = coordinate_matrix<N>(coords);
  k.setZero(3 * N, 3 * N);
  Eigen::Matrix<double, N, 3> g;
  for (const auto& q : quadrature<N>()) {
    const double w = q.weight * physical_gradients<N>(x, q.xi, g);
    const double wl = w * lambda, wm = w * mu;
    for (int j = 0; j < N; ++j) {
      const Eigen::RowVector3d gj = g.row(j);
      for (int i = j; i < N; ++i) {
        const Eigen::RowVector3d gi = g.row(i);
        const double dot = wm * gi.dot(gj);
        auto block = k.block<3, 3>(3 * i, 3 * j);
        block.noalias() += wl * gi.transpose() * gj + wm * gj.transpose() * gi;
        block.diagonal().array() += dot;
      }
    }
  }
  // Fill the upper triangle of blocks from the lower one.
  for (int j = 0; j < N; ++j)
    for (int i = j + 1; i < N; ++i) k.block<3, 3>(3 * j, 3 * i) = k.block<3, 3>(3 * i, 3 * j).transpose();
}

template <int N>
double volume(std::span<const Eigen::Vector3d> coords) {
  const auto x = coordinate_matrix<N>(coords);
  Eigen::Matrix<double, N, 3> g;
  double v = 0.0;
  for (const auto& q : quadrature<N>()) v += q.weight * physical_gradients<N>(x, q.xi, g);
  return v;
}

}  // namespace

Eigen::MatrixXd element_stiffness(ElementType type, std::span<const Eigen::Vector3d> coords,
                                  const Eigen::Matrix<double, 6, 6>& elasticity) {
  return type == ElementType::tet4 ? stiffness<4>(coords, elasticity) : stiffness<10>(coords, elasticity);
}

void element_stiffness(ElementType type, std::span<const Eigen::Vector3d> coords, const IsotropicMaterial& material,
                       Eigen::MatrixXd& k) {
  const double lambda = material.lame_lambda(), mu = material.shear_modulus();
  if (type == ElementType::tet4)
    isotropic_stiffness<4>(coords, lambda, mu, k);
  else
    isotropic_stiffness<10>(coords, lambda, mu, k);
}

Eigen::MatrixXd element_stiffness(ElementType type, std::span<const Eigen::Vector3d> coords,
                                  const IsotropicMaterial& material) {
  Eigen::MatrixXd k;
  element_stiffness(type, coords, material, k);
  return k;
}

double element_volume(ElementType type, std::span<const Eigen::Vector3d> coords) {
  return type == ElementType::tet4 ? volume<4>(coords) : volume<10>(coords);
}

Eigen::VectorXd shape_functions(ElementType type, const Eigen::Vector3d& xi) {
  const auto l = barycentric(xi);
  if (type == ElementType::tet4) return Eigen::Vector4d(l[0], l[1], l[2], l[3]);
  Eigen::VectorXd n(10);
  for (std::size_t i = 0; i < 4; ++i) n(static_cast<int>(i)) = l[i] * (2.0 * l[i] - 1.0);
  for (std::size_t e = 0; e < 6; ++e)
    n(static_cast<int>(4 + e)) =
        4.0 * l[static_cast<std::size_t>(kTet10Edges[e][0])] * l[static_cast<std::size_t>(kTet10Edges[e][1])];
  return n;
}

Eigen::MatrixXd shape_derivatives(ElementType type, const Eigen::Vector3d& xi) {
  if (type == ElementType::tet4) {
    Eigen::Matrix<double, 4, 3> dn;
    fill_derivatives<4>(xi, dn);
    return dn;
  }
  Eigen::Matrix<double, 10, 3> dn;
  fill_derivatives<10>(xi, dn);
  return dn;
}

}  // namespace solspace::fem
