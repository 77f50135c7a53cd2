// The Gaussian process against analytic truth: the likelihood gradient
// against finite differences, interpolation with sigma ~ 0 at the training
// points, exact reproduction of a linear function by the linear mean, and
// predictions that do not depend on the batch.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "solspace/surrogate/gp.hpp"

namespace solspace {
namespace {

struct KernelMean {
  GpKernel kernel;
  GpMean mean;
};

class GpLikelihood : public ::testing::TestWithParam<KernelMean> {};

TEST_P(GpLikelihood, GradientMatchesCentralDifferences) {
  const auto X = test::random_points(40, 2, 11);
  Eigen::VectorXd y = test::smooth2d_values(X);
  y = (y.array() - y.mean()) / 0.7;
  Eigen::VectorXd p(3);
  p << std::log(0.3), std::log(0.7), std::log(1e-3);
  Eigen::VectorXd g;
  gp_neg_log_likelihood(GetParam().kernel, GetParam().mean, X, y, p, true, 0.0, &g);
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double h = 1e-5;
    Eigen::VectorXd a = p, b = p;
    a[i] += h;
    b[i] -= h;
    const double fd = (gp_neg_log_likelihood(GetParam().kernel, GetParam().mean, X, y, a, true, 0.0, nullptr) -
                       gp_neg_log_likelihood(GetParam().kernel, GetParam().mean, X, y, b, true, 0.0, nullptr)) /
                      (2.0 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllKernelsAndMeans, GpLikelihood,
                         ::testing::Values(KernelMean{GpKernel::squared_exponential, GpMean::constant},
                                           KernelMean{GpKernel::squared_exponential, GpMean::linear},
                                           KernelMean{GpKernel::matern52, GpMean::constant},
                                           KernelMean{GpKernel::matern52, GpMean::linear}));

TEST(Gp, InterpolatesItsTrainingPointsWithSigmaAboutZeroThere) {
  const auto X = test::random_points(60, 2, 3);
  const Eigen::VectorXd y = test::smooth2d_values(X);
  for (auto kernel : {GpKernel::squared_exponential, GpKernel::matern52}) {
    GpOptions o;
    o.kernel = kernel;
    o.fit_nugget = false;
    o.nugget = 1e-10;
    const auto fit = fit_gp(X, y, o);
    Eigen::VectorXd mean, sd;
    fit.gp.predict(X, mean, &sd);
    EXPECT_LT((mean - y).cwiseAbs().maxCoeff(), 1e-5) << to_string(kernel);
    EXPECT_LT(sd.maxCoeff(), 1e-3) << to_string(kernel);
    // Away from the data sigma is clearly larger: at a corner of the square
    // far outside the sampled points.
    Eigen::MatrixXd far(1, 2);
    far << 3.0, 3.0;
    fit.gp.predict(far, mean, &sd);
    EXPECT_GT(sd[0], 0.1) << to_string(kernel);
  }
}

TEST(Gp, FitsASmooth2dFunction) {
  const auto X = test::random_points(150, 2, 5);
  const Eigen::VectorXd y = test::smooth2d_values(X);
  const auto T = test::random_points(400, 2, 6);
  const Eigen::VectorXd truth = test::smooth2d_values(T);
  GpOptions o;
  const auto fit = fit_gp(X, y, o);
  Eigen::VectorXd mean, sd;
  fit.gp.predict(T, mean, &sd);
  const Eigen::ArrayXd err = (mean - truth).array();
  const double rmse = std::sqrt(err.square().mean());
  EXPECT_LT(rmse, 2e-3);
  // sigma is an honest error scale here: most errors are within 2 sigma.
  const double covered = ((err.abs() <= 2.0 * sd.array()).cast<double>()).mean();
  EXPECT_GT(covered, 0.8);
}

TEST(Gp, LinearMeanReproducesALinearFunctionExactly) {
  const auto X = test::random_points(30, 3, 8);
  auto f = [](const Eigen::MatrixXd& P) {
    Eigen::VectorXd v(P.rows());
    for (Eigen::Index i = 0; i < P.rows(); ++i) v[i] = 2.0 + 3.0 * P(i, 0) - 1.5 * P(i, 1) + 0.25 * P(i, 2);
    return v;
  };
  GpOptions o;
  o.mean = GpMean::linear;
  const auto fit = fit_gp(X, f(X), o);
  EXPECT_NEAR(fit.gp.beta()[0], 2.0, 1e-9);
  EXPECT_NEAR(fit.gp.beta()[1], 3.0, 1e-9);
  EXPECT_NEAR(fit.gp.beta()[2], -1.5, 1e-9);
  EXPECT_NEAR(fit.gp.beta()[3], 0.25, 1e-9);
  const auto T = test::random_points(50, 3, 9, -0.5, 1.5);  // also outside the data
  Eigen::VectorXd mean;
  fit.gp.predict(T, mean);
  EXPECT_LT((mean - f(T)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Gp, APredictionDoesNotDependOnTheBatch) {
  const auto X = test::random_points(80, 2, 12);
  const auto fit = fit_gp(X, test::smooth2d_values(X), GpOptions{});
  const auto T = test::random_points(70, 2, 13);  // more than one block of designs
  Eigen::VectorXd mean, sd, m1, s1;
  fit.gp.predict(T, mean, &sd);
  for (Eigen::Index i = 0; i < T.rows(); ++i) {
    fit.gp.predict(T.row(i), m1, &s1);
    EXPECT_EQ(m1[0], mean[i]) << i;  // bit-identical
    EXPECT_EQ(s1[0], sd[i]) << i;
  }
}

TEST(Gp, SameSeedSameHyperparameters) {
  const auto X = test::random_points(700, 2, 14);  // above fit_points: a random subset fits
  const Eigen::VectorXd y = test::smooth2d_values(X);
  GpOptions o;
  o.fit_points = 100;
  o.starts = 2;
  const auto a = fit_gp(X, y, o), b = fit_gp(X, y, o);
  EXPECT_EQ(a.summary.fit_points, 100u);
  EXPECT_EQ(a.gp.hyperparameters().length_scales, b.gp.hyperparameters().length_scales);
  EXPECT_EQ(a.gp.hyperparameters().nugget, b.gp.hyperparameters().nugget);
  EXPECT_EQ(a.gp.alpha(), b.gp.alpha());
  EXPECT_EQ(a.gp.points(), 700);  // conditioned on every row
}

TEST(Gp, DuplicatePointsRaiseTheNugget) {
  Eigen::MatrixXd X(4, 1);
  X << 0.1, 0.5, 0.5, 0.9;
  Eigen::VectorXd y(4);
  y << 1.0, 2.0, 2.0, 0.0;
  const auto gp = GaussianProcess::condition(GpKernel::squared_exponential, GpMean::constant, X, y, {{0.3}, 0.0});
  EXPECT_TRUE(gp.nugget_raised());
  EXPECT_GT(gp.hyperparameters().nugget, 0.0);
  Eigen::VectorXd mean;
  gp.predict(X, mean);
  EXPECT_NEAR(mean[1], 2.0, 1e-3);
}

TEST(Gp, RestoreChecksShapes) {
  Eigen::MatrixXd X(3, 2);
  X.setRandom();
  EXPECT_THROW(GaussianProcess::restore(GpKernel::matern52, GpMean::constant, X, {{0.5}, 1e-6}, Eigen::VectorXd::Zero(1), 1.0,
                                        Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  EXPECT_THROW(GaussianProcess::restore(GpKernel::matern52, GpMean::linear, X, {{0.5, 0.5}, 1e-6}, Eigen::VectorXd::Zero(1), 1.0,
                                        Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  EXPECT_THROW(GaussianProcess::restore(GpKernel::matern52, GpMean::constant, X, {{0.5, 0.5}, 1e-6}, Eigen::VectorXd::Zero(1), 1.0,
                                        Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

TEST(Gp, OptionsValidate) {
  GpOptions o;
  EXPECT_TRUE(o.IsValid());
  std::string why;
  o.nugget = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("nugget"), std::string::npos);
  o = GpOptions{};
  o.min_length_scale = 2.0;
  o.max_length_scale = 1.0;
  EXPECT_FALSE(o.IsValid());
  o = GpOptions{};
  o.starts = 0;
  EXPECT_FALSE(o.IsValid());
  EXPECT_EQ(parse_gp_kernel("se"), GpKernel::squared_exponential);
  EXPECT_EQ(parse_gp_kernel("matern52"), GpKernel::matern52);
  EXPECT_FALSE(parse_gp_kernel("rbf"));
  EXPECT_EQ(parse_gp_mean("linear"), GpMean::linear);
}

}  // namespace
}  // namespace solspace
