#pragma once
// Isotropic linear elastic material. Units follow the mesh and loads: with
// lengths in mm and forces in N, moduli are in MPa (N/mm^2).
#include <string>

#include <Eigen/Core>

namespace solspace::fem {

struct IsotropicMaterial {
  double youngs_modulus = 0.0;  // E
  double poisson_ratio = 0.0;   // nu, -1 < nu < 0.5

  bool IsValid(std::string* why = nullptr) const;
  double shear_modulus() const;  // G = E / (2 (1 + nu))
  double bulk_modulus() const;   // K = E / (3 (1 - 2 nu))
  double lame_lambda() const;    // lambda = E nu / ((1 + nu)(1 - 2 nu))
  // Constrained (oedometric) modulus M = K + 4G/3: a laterally confined layer.
  double constrained_modulus() const;
  // Stress = D * strain, Voigt order xx, yy, zz, yz, xz, xy, engineering shear strains.
  Eigen::Matrix<double, 6, 6> elasticity_matrix() const;
};

}  // namespace solspace::fem
