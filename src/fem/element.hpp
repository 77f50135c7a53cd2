#pragma once
// Element matrices of the tetrahedra. Degrees of freedom are node-major:
// (u0x, u0y, u0z, u1x, ...). Private to fem; tests/fem checks them (rigid-body
// modes, patch tests).
#include <span>

#include <Eigen/Core>

#include "solspace/fem/material.hpp"
#include "solspace/fem/mesh.hpp"

namespace solspace::fem {

// Stiffness matrix K_e = sum_q B^T D B det(J) w_q, 12x12 for tet4 (one point,
// exact) or 30x30 for tet10 (four-point rule, exact for straight edges; the
// same rule as Abaqus C3D10). Throws MeshError when the element is inverted
// or degenerate at an integration point.
//
// The isotropic overloads use the closed form of the node-pair blocks; the
// general one takes any 6x6 elasticity matrix (Voigt order) and serves as the
// cross-check.
Eigen::MatrixXd element_stiffness(ElementType type, std::span<const Eigen::Vector3d> coords,
                                  const IsotropicMaterial& material);
// Into `k` (resized), without allocating when `k` already has the size.
void element_stiffness(ElementType type, std::span<const Eigen::Vector3d> coords, const IsotropicMaterial& material,
                       Eigen::MatrixXd& k);
Eigen::MatrixXd element_stiffness(ElementType type, std::span<const Eigen::Vector3d> coords,
                                  const Eigen::Matrix<double, 6, 6>& elasticity);

// Volume of one element by the same quadrature.
double element_volume(ElementType type, std::span<const Eigen::Vector3d> coords);

// Shape functions and their derivatives in reference coordinates
// (xi, eta, zeta), the reference tetrahedron having corners at the origin and
// at the unit points on the axes.
Eigen::VectorXd shape_functions(ElementType type, const Eigen::Vector3d& xi);
Eigen::MatrixXd shape_derivatives(ElementType type, const Eigen::Vector3d& xi);  // n x 3

}  // namespace solspace::fem
