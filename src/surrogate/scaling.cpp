#include "solspace/surrogate/scaling.hpp"

#include <cmath>
#include <stdexcept>

namespace solspace {

AffineScaling AffineScaling::unit_cube(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != upper.size()) throw std::invalid_argument("AffineScaling::unit_cube: sizes differ");
  AffineScaling s;
  s.offset = lower;
  s.scale = upper - lower;
  for (Eigen::Index i = 0; i < s.scale.size(); ++i)
    if (!(s.scale[i] > 0.0) || !std::isfinite(s.scale[i]))
      throw std::invalid_argument("AffineScaling::unit_cube: every upper bound must exceed its lower bound");
  return s;
}

AffineScaling AffineScaling::z_score(const Matrix& data) {
  const Eigen::Index n = data.rows(), q = data.cols();
  if (n < 2) throw std::invalid_argument("AffineScaling::z_score: needs at least two rows");
  AffineScaling s;
  s.offset.resize(q);
  s.scale.resize(q);
  for (Eigen::Index j = 0; j < q; ++j) {
    double mean = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) mean += data(i, j);
    mean /= static_cast<double>(n);
    double ss = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) ss += (data(i, j) - mean) * (data(i, j) - mean);
    const double sd = std::sqrt(ss / static_cast<double>(n - 1));
    if (!(sd > 0.0)) throw std::invalid_argument("AffineScaling::z_score: a column is constant");
    s.offset[j] = mean;
    s.scale[j] = sd;
  }
  return s;
}

Eigen::MatrixXd AffineScaling::apply(const Matrix& x) const {
  if (x.cols() != size()) throw std::invalid_argument("AffineScaling::apply: wrong number of columns");
  Eigen::MatrixXd z(x.rows(), x.cols());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < x.cols(); ++j) z(i, j) = (x(i, j) - offset[j]) / scale[j];
  return z;
}

}  // namespace solspace
