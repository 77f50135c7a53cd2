// The multilayer perceptron: a hand-computed forward pass, a fit of a smooth
// 2-D function within a stated RMSE, and seeded determinism.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "solspace/surrogate/mlp.hpp"

namespace solspace {
namespace {

TEST(Mlp, ForwardPassMatchesAHandComputation) {
  // 2 inputs -> 2 tanh units -> 1 linear output.
  Eigen::MatrixXd W1(2, 2), W2(1, 2);
  W1 << 0.5, -1.0, 2.0, 0.25;
  W2 << 1.5, -0.5;
  Eigen::VectorXd b1(2), b2(1);
  b1 << 0.1, -0.2;
  b2 << 0.3;
  const std::vector<double> x{0.4, 0.8};
  const double h1 = std::tanh(0.5 * 0.4 - 1.0 * 0.8 + 0.1), h2 = std::tanh(2.0 * 0.4 + 0.25 * 0.8 - 0.2);
  EXPECT_DOUBLE_EQ(MlpNetwork(Activation::tanh, {W1, W2}, {b1, b2}).predict(x), 1.5 * h1 - 0.5 * h2 + 0.3);
  const double r1 = std::max(0.0, 0.5 * 0.4 - 1.0 * 0.8 + 0.1), r2 = std::max(0.0, 2.0 * 0.4 + 0.25 * 0.8 - 0.2);
  EXPECT_DOUBLE_EQ(MlpNetwork(Activation::relu, {W1, W2}, {b1, b2}).predict(x), 1.5 * r1 - 0.5 * r2 + 0.3);
  const double s1 = 1.0 / (1.0 + std::exp(-(0.5 * 0.4 - 1.0 * 0.8 + 0.1))), s2 = 1.0 / (1.0 + std::exp(-(2.0 * 0.4 + 0.25 * 0.8 - 0.2)));
  EXPECT_DOUBLE_EQ(MlpNetwork(Activation::sigmoid, {W1, W2}, {b1, b2}).predict(x), 1.5 * s1 - 0.5 * s2 + 0.3);
}

TEST(Mlp, RejectsShapesThatDoNotFit) {
  EXPECT_THROW(MlpNetwork(Activation::tanh, {Eigen::MatrixXd(2, 2), Eigen::MatrixXd(1, 3)}, {Eigen::VectorXd(2), Eigen::VectorXd(1)}),
               std::invalid_argument);
  EXPECT_THROW(MlpNetwork(Activation::tanh, {Eigen::MatrixXd(2, 2)}, {Eigen::VectorXd(2)}), std::invalid_argument);
}

double test_rmse(const MlpNetwork& net, unsigned seed) {
  const auto T = test::random_points(500, 2, seed);
  double se = 0.0;
  for (Eigen::Index i = 0; i < T.rows(); ++i) {
    const std::vector<double> x{T(i, 0), T(i, 1)};
    const double e = net.predict(x) - test::smooth2d(x[0], x[1]);
    se += e * e;
  }
  return std::sqrt(se / static_cast<double>(T.rows()));
}

// The function's range is about 2.4; the stated accuracy is an RMSE of at most
// 0.02 on fresh points (under 1 % of the range) from 200 training points.
TEST(Mlp, LbfgsFitsASmooth2dFunctionWithinTheStatedRmse) {
  const auto X = test::random_points(200, 2, 21);
  MlpOptions o;
  o.restarts = 1;
  const auto fit = train_mlp(X, test::smooth2d_values(X), o);
  EXPECT_LT(test_rmse(fit.network, 22), 0.02);
  EXPECT_LT(fit.summary.validation_rmse, 0.02);
  EXPECT_EQ(fit.network.layer_sizes(), (std::vector<int>{2, 32, 32, 1}));
}

TEST(Mlp, AdamWithReluFitsToo) {
  const auto X = test::random_points(200, 2, 23);
  MlpOptions o;
  o.solver = MlpSolver::adam;
  o.activation = Activation::relu;
  o.restarts = 1;
  o.learning_rate = 3e-3;
  o.max_iterations = 800;
  o.patience = 100;
  const auto fit = train_mlp(X, test::smooth2d_values(X), o);
  EXPECT_LT(test_rmse(fit.network, 24), 0.05);
}

TEST(Mlp, SigmoidWithoutValidationSplitFits) {
  const auto X = test::random_points(200, 2, 25);
  MlpOptions o;
  o.activation = Activation::sigmoid;
  o.validation_fraction = 0.0;
  o.restarts = 1;
  o.max_iterations = 1500;
  o.hidden_layers = {16, 16};
  const auto fit = train_mlp(X, test::smooth2d_values(X), o);
  EXPECT_FALSE(fit.summary.stopped_early);
  EXPECT_TRUE(std::isnan(fit.summary.validation_rmse));
  EXPECT_LT(test_rmse(fit.network, 26), 0.05);
}

TEST(Mlp, SameSeedGivesIdenticalWeightsAndAnotherSeedDoesNot) {
  const auto X = test::random_points(80, 2, 27);
  const Eigen::VectorXd y = test::smooth2d_values(X);
  MlpOptions o;
  o.hidden_layers = {8};
  o.max_iterations = 200;
  const auto a = train_mlp(X, y, o), b = train_mlp(X, y, o);
  ASSERT_EQ(a.network.weights().size(), b.network.weights().size());
  for (std::size_t l = 0; l < a.network.weights().size(); ++l) {
    EXPECT_EQ(a.network.weights()[l], b.network.weights()[l]);
    EXPECT_EQ(a.network.biases()[l], b.network.biases()[l]);
  }
  o.seed = 2;
  const auto c = train_mlp(X, y, o);
  EXPECT_NE(a.network.weights()[0], c.network.weights()[0]);
}

TEST(Mlp, WeightDecayShrinksTheWeights) {
  const auto X = test::random_points(100, 2, 28);
  const Eigen::VectorXd y = test::smooth2d_values(X);
  MlpOptions o;
  o.hidden_layers = {16};
  o.restarts = 1;
  o.validation_fraction = 0.0;
  o.max_iterations = 500;
  auto norm = [](const MlpNetwork& n) {
    double s = 0.0;
    for (const auto& W : n.weights()) s += W.squaredNorm();
    return s;
  };
  o.weight_decay = 0.0;
  const double free = norm(train_mlp(X, y, o).network);
  o.weight_decay = 1e-2;
  const double decayed = norm(train_mlp(X, y, o).network);
  EXPECT_LT(decayed, 0.5 * free);
}

TEST(Mlp, OptionsValidate) {
  MlpOptions o;
  EXPECT_TRUE(o.IsValid());
  std::string why;
  o.hidden_layers = {};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("hidden"), std::string::npos);
  o = MlpOptions{};
  o.validation_fraction = 0.95;
  EXPECT_FALSE(o.IsValid());
  o = MlpOptions{};
  o.weight_decay = -1.0;
  EXPECT_FALSE(o.IsValid());
  EXPECT_EQ(parse_activation("relu"), Activation::relu);
  EXPECT_FALSE(parse_activation("gelu"));
  EXPECT_EQ(parse_mlp_solver("adam"), MlpSolver::adam);
  EXPECT_THROW(train_mlp(Eigen::MatrixXd(3, 2), Eigen::VectorXd(2), MlpOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace solspace
