#pragma once
// Analytic test functions, small problems and sample tables for the surrogate tests.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/surrogate/training_data.hpp"
#include "temp_dir.hpp"

namespace solspace::test {

// The message of the InputError thrown by `fn`, or "" when none is thrown.
template <typename Fn>
std::string input_error(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A smooth function on the unit square (range about [-1, 1.5]).
inline double smooth2d(double x, double y) { return std::sin(3.0 * x) * std::cos(2.0 * y) + 0.5 * x * y; }

// Uniform random points in [lower, upper]^d, rows are points.
inline Eigen::MatrixXd random_points(Eigen::Index n, Eigen::Index d, unsigned seed, double lower = 0.0, double upper = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lower, upper);
  Eigen::MatrixXd X(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < d; ++k) X(i, k) = u(rng);
  return X;
}

inline Eigen::VectorXd smooth2d_values(const Eigen::MatrixXd& X) {
  Eigen::VectorXd y(X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i) y[i] = smooth2d(X(i, 0), X(i, 1));
  return y;
}

inline Requirement requirement(std::string qoi, std::size_t index, std::optional<double> min, std::optional<double> max,
                               double scale = 1.0) {
  Requirement r;
  r.id = qoi;
  r.qoi = std::move(qoi);
  r.qoi_index = index;
  r.min = min;
  r.max = max;
  r.scale = scale;
  r.group = r.id;
  return r;
}

// Variables x1 in [0, 2], x2 in [-1, 1]; QoIs f (with f <= 0.5) and g (no requirement).
inline Problem two_variable_problem() {
  Problem p;
  p.name = "test";
  p.variables = {{"x1", "m", "", 0.0, 2.0, 1.0}, {"x2", "m", "", -1.0, 1.0, 0.0}};
  p.qois = {{"f", "", ""}, {"g", "", ""}};
  p.requirements = {requirement("f", 0, std::nullopt, 0.5)};
  return p;
}

// Training data for two_variable_problem(): f = smooth2d of the unit-cube
// coordinates, g = a linear function of x1 and x2.
inline TrainingData two_variable_data(Eigen::Index n, unsigned seed) {
  const Problem p = two_variable_problem();
  TrainingData d;
  d.source = "generated";
  d.input_names = {"x1", "x2"};
  d.lower = {0.0, -1.0};
  d.upper = {2.0, 1.0};
  d.output_names = {"f", "g"};
  d.requirements = p.requirements;
  const Eigen::MatrixXd U = random_points(n, 2, seed);
  d.inputs.resize(n, 2);
  d.outputs.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    d.inputs(i, 0) = 2.0 * U(i, 0);
    d.inputs(i, 1) = 2.0 * U(i, 1) - 1.0;
    d.outputs(i, 0) = smooth2d(U(i, 0), U(i, 1));
    d.outputs(i, 1) = 3.0 * d.inputs(i, 0) - 2.0 * d.inputs(i, 1) + 1.0;
    d.lines.push_back(static_cast<std::size_t>(i) + 2);
  }
  return d;
}

}  // namespace solspace::test
