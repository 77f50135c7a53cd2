#pragma once
// Affine normalisation of surrogate inputs and outputs: z = (x - offset) / scale.
// Inputs go to the design space's unit cube, outputs are z-scored; both are
// stored in the model file so that predictions never depend on the data again.
#include <Eigen/Core>
#include <span>

#include "solspace/core/matrix.hpp"

namespace solspace {

struct AffineScaling {
  Eigen::VectorXd offset;  // subtracted first
  Eigen::VectorXd scale;   // then divided by; every entry > 0

  // Maps [lower, upper] to [0, 1] per column.
  static AffineScaling unit_cube(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  // Per column mean and sample standard deviation of `data` (rows are points).
  static AffineScaling z_score(const Matrix& data);

  Eigen::Index size() const { return offset.size(); }
  // Rows are points.
  Eigen::MatrixXd apply(const Matrix& x) const;
  double apply(Eigen::Index column, double x) const { return (x - offset[column]) / scale[column]; }
  double invert(Eigen::Index column, double z) const { return z * scale[column] + offset[column]; }
};

}  // namespace solspace
