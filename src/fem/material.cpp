#include "solspace/fem/material.hpp"

#include <cmath>

#include <fmt/format.h>

namespace solspace::fem {

bool IsotropicMaterial::IsValid(std::string* why) const {
  if (!(std::isfinite(youngs_modulus) && youngs_modulus > 0.0)) {
    if (why) *why = fmt::format("Young's modulus must be positive (got {})", youngs_modulus);
    return false;
  }
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5)) {
    if (why) *why = fmt::format("Poisson's ratio must lie in (-1, 0.5) (got {})", poisson_ratio);
    return false;
  }
  return true;
}

double IsotropicMaterial::shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
double IsotropicMaterial::bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
double IsotropicMaterial::lame_lambda() const {
  return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
}
double IsotropicMaterial::constrained_modulus() const { return lame_lambda() + 2.0 * shear_modulus(); }

Eigen::Matrix<double, 6, 6> IsotropicMaterial::elasticity_matrix() const {
  const double lambda = lame_lambda();
  const double mu = shear_modulus();
  Eigen::Matrix<double, 6, 6> d = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) d(i, j) = lambda;
    d(i, i) = lambda + 2.0 * mu;
    d(3 + i, 3 + i) = mu;
  }
  return d;
}

}  // namespace solspace::fem
