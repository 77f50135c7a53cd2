// Accuracy metrics and cross-validation against cases with known answers.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "solspace/core/error.hpp"
#include "solspace/surrogate/accuracy.hpp"
#include "solspace/surrogate/surrogate.hpp"

namespace solspace {
namespace {

TEST(Accuracy, MetricsOfAConstructedExample) {
  Eigen::VectorXd truth(4), pred(4);
  truth << 1.0, 2.0, 3.0, 4.0;
  pred << 1.0, 2.0, 3.0, 5.0;
  const auto a = qoi_accuracy("q", truth, pred);
  EXPECT_DOUBLE_EQ(a.rmse, 0.5);        // sqrt(1 / 4)
  EXPECT_DOUBLE_EQ(a.max_error, 1.0);
  EXPECT_DOUBLE_EQ(a.r2, 1.0 - 1.0 / 5.0);  // SS_tot = 2.25 + 0.25 + 0.25 + 2.25
  EXPECT_EQ(a.rows, 4u);
  const auto perfect = qoi_accuracy("q", truth, truth);
  EXPECT_EQ(perfect.rmse, 0.0);
  EXPECT_EQ(perfect.r2, 1.0);
  Eigen::VectorXd flat = Eigen::VectorXd::Constant(3, 2.0);
  EXPECT_TRUE(std::isnan(qoi_accuracy("q", flat, flat).r2));
}

TEST(Accuracy, MisclassificationOfAConstructedExample) {
  // q0 <= 1 and q1 >= 0; five designs.
  const std::vector<Requirement> reqs{test::requirement("q0", 0, std::nullopt, 1.0), test::requirement("q1", 1, 0.0, std::nullopt)};
  Matrix truth(5, 2), pred(5, 2);
  truth << 0.5, 1.0,   // good
      1.5, 1.0,        // bad (q0)
      0.5, -1.0,       // bad (q1)
      0.5, 1.0,        // good
      2.0, -1.0;       // bad (both)
  pred << 0.6, 0.9,    // good: right
      0.9, 1.0,        // good: wrong (false good), q0 wrong
      0.5, -0.5,       // bad: right
      1.2, 1.0,        // bad: wrong (false bad), q0 wrong
      2.0, 0.5;        // bad (q0 only): class right, q1 wrong
  const auto m = misclassification(reqs, truth, pred);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->rows, 5u);
  EXPECT_EQ(m->wrong, 2u);
  EXPECT_EQ(m->false_good, 1u);
  EXPECT_EQ(m->false_bad, 1u);
  EXPECT_DOUBLE_EQ(m->rate, 0.4);
  EXPECT_EQ(m->requirement_ids, (std::vector<std::string>{"q0", "q1"}));
  EXPECT_DOUBLE_EQ(m->requirement_rates[0], 0.4);
  EXPECT_DOUBLE_EQ(m->requirement_rates[1], 0.2);
  EXPECT_FALSE(misclassification({}, truth, pred));
}

TEST(CrossValidation, ALinearFunctionWithALinearMeanGpIsPredictedExactly) {
  auto data = test::two_variable_data(40, 31);
  data.output_names = {"g"};  // g = 3 x1 - 2 x2 + 1
  data.outputs = Matrix(data.outputs.col(1));
  data.requirements = {test::requirement("g", 0, std::nullopt, 2.0)};
  SurrogateOptions o;
  o.kind = SurrogateKind::gp;
  o.gp.mean = GpMean::linear;
  o.gp.starts = 1;
  CrossValidationOptions cv;
  cv.folds = 4;
  const auto r = cross_validate(data, o, cv);
  ASSERT_EQ(r.accuracy.qois.size(), 1u);
  const double range = data.outputs.maxCoeff() - data.outputs.minCoeff();
  EXPECT_LT(r.accuracy.qois[0].rmse, 1e-9 * range);
  EXPECT_LT(r.accuracy.qois[0].max_error, 1e-8 * range);
  EXPECT_GT(r.accuracy.qois[0].r2, 1.0 - 1e-12);
  ASSERT_TRUE(r.accuracy.misclassification);
  EXPECT_EQ(r.accuracy.misclassification->wrong, 0u);
  // A constant-mean GP cannot be exact out of sample: the check can fail.
  o.gp.mean = GpMean::constant;
  const auto c = cross_validate(data, o, cv);
  EXPECT_GT(c.accuracy.qois[0].rmse, 1e-6 * range);
}

TEST(CrossValidation, EveryRowIsHeldOutOnceInBalancedFolds) {
  const auto data = test::two_variable_data(23, 32);
  SurrogateOptions o;
  o.gp.starts = 1;
  CrossValidationOptions cv;
  cv.folds = 5;
  const auto r = cross_validate(data, o, cv);
  ASSERT_EQ(r.fold.size(), 23u);
  std::vector<int> sizes(5, 0);
  for (auto f : r.fold) ++sizes.at(f);
  for (int s : sizes) EXPECT_TRUE(s == 4 || s == 5) << s;
  EXPECT_EQ(r.predicted.rows(), 23);
  EXPECT_TRUE(r.predicted.allFinite());
  // The pooled metrics are those of the out-of-fold predictions.
  const auto a = qoi_accuracy("f", data.outputs.col(0), r.predicted.col(0));
  EXPECT_EQ(a.rmse, r.accuracy.qois[0].rmse);
}

TEST(CrossValidation, ResultsDoNotDependOnTheThreadCount) {
  const auto data = test::two_variable_data(40, 33);
  SurrogateOptions o;
  o.kind = SurrogateKind::mlp;
  o.mlp.hidden_layers = {8};
  o.mlp.max_iterations = 150;
  o.mlp.restarts = 1;
  CrossValidationOptions cv;
  cv.folds = 3;
  o.threads = 1;
  const auto one = cross_validate(data, o, cv);
  o.threads = 3;
  const auto three = cross_validate(data, o, cv);
  EXPECT_EQ(one.predicted, three.predicted);
  EXPECT_EQ(one.fold, three.fold);
}

TEST(CrossValidation, TooManyFoldsForTheRowsIsAnInputError) {
  const auto data = test::two_variable_data(6, 34);
  CrossValidationOptions cv;
  cv.folds = 3;  // training parts of 4 rows: enough for 2 inputs
  SurrogateOptions o;
  o.gp.starts = 1;
  EXPECT_NO_THROW(cross_validate(data, o, cv));
  cv.folds = 7;
  EXPECT_THROW(cross_validate(data, o, cv), InputError);
  cv.folds = 1;
  EXPECT_THROW(cross_validate(data, o, cv), InputError);
}

TEST(Surrogate, TrainsOneRegressorPerQoiInPhysicalUnits) {
  const auto data = test::two_variable_data(120, 35);
  SurrogateOptions o;
  const auto s = train_surrogate(data, o);
  EXPECT_EQ(s.output_names(), (std::vector<std::string>{"f", "g"}));
  EXPECT_EQ(s.input_names(), (std::vector<std::string>{"x1", "x2"}));
  const auto fresh = test::two_variable_data(200, 36);
  Matrix mean, sd;
  s.predict(fresh.inputs, mean, &sd);
  EXPECT_LT(qoi_accuracy("f", fresh.outputs.col(0), mean.col(0)).rmse, 5e-3);
  EXPECT_LT(qoi_accuracy("g", fresh.outputs.col(1), mean.col(1)).rmse, 1e-4);
  EXPECT_EQ(s.provenance().rows, 120u);
  EXPECT_EQ(s.requirements().size(), 1u);
  // A QoI's regressor does not change when other QoIs are trained with it.
  auto only_f = data;
  only_f.output_names = {"f"};
  only_f.outputs = Matrix(data.outputs.col(0));
  const auto sf = train_surrogate(only_f, o);
  EXPECT_EQ(std::get<GaussianProcess>(sf.outputs()[0].regressor).alpha(),
            std::get<GaussianProcess>(s.outputs()[0].regressor).alpha());
}

TEST(Surrogate, MlpTrainingDoesNotDependOnTheThreadCount) {
  const auto data = test::two_variable_data(60, 37);
  SurrogateOptions o;
  o.kind = SurrogateKind::mlp;
  o.mlp.hidden_layers = {8, 8};
  o.mlp.max_iterations = 200;
  o.threads = 1;
  const auto a = train_surrogate(data, o);
  o.threads = 2;
  const auto b = train_surrogate(data, o);
  for (std::size_t j = 0; j < 2; ++j)
    for (std::size_t l = 0; l < 3; ++l)
      EXPECT_EQ(std::get<MlpNetwork>(a.outputs()[j].regressor).weights()[l], std::get<MlpNetwork>(b.outputs()[j].regressor).weights()[l]);
}

}  // namespace
}  // namespace solspace
