// Model type "surrogate": evaluation like any model, conservative GP mode,
// and the checks that keep a surrogate from being used where it cannot know.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/surrogate/surrogate_file.hpp"
#include "solspace/surrogate/surrogate_model.hpp"

namespace solspace {
namespace {

using test::input_error;

TEST(ConservativeValue, ShiftsTowardsTheViolatingSide) {
  const auto upper = test::requirement("q", 0, std::nullopt, 10.0);
  const auto lower = test::requirement("q", 0, 2.0, std::nullopt);
  const auto both = test::requirement("q", 0, 2.0, 10.0);
  EXPECT_EQ(SurrogateModel::conservative_value(5.0, 1.0, 2.0, {&upper}), 7.0);
  EXPECT_EQ(SurrogateModel::conservative_value(5.0, 1.0, 2.0, {&lower}), 3.0);
  EXPECT_EQ(SurrogateModel::conservative_value(5.0, 1.0, 2.0, {}), 5.0);
  // Two-sided: the end nearer its limit (here the upper one).
  EXPECT_EQ(SurrogateModel::conservative_value(8.0, 1.0, 2.0, {&both}), 10.0);
  EXPECT_EQ(SurrogateModel::conservative_value(3.0, 1.0, 2.0, {&both}), 1.0);
  // Two requirements on one QoI act like one two-sided requirement.
  EXPECT_EQ(SurrogateModel::conservative_value(3.0, 1.0, 2.0, {&upper, &lower}), 1.0);
  // The design is good exactly when the whole interval meets the requirement.
  for (double mean : {1.0, 3.5, 4.0, 6.0, 8.0, 8.5, 11.0}) {
    const double v = SurrogateModel::conservative_value(mean, 1.0, 2.0, {&both});
    EXPECT_EQ(both.holds(v), both.holds(mean - 2.0) && both.holds(mean + 2.0)) << mean;
  }
}

class SurrogateModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = test::two_variable_data(80, 51);
    SurrogateOptions o;
    o.gp.starts = 1;
    gp_ = train_surrogate(data_, o);
    save_surrogate(gp_, dir_.path() / "gp.json");
    o.kind = SurrogateKind::mlp;
    o.mlp.hidden_layers = {8};
    o.mlp.max_iterations = 100;
    o.mlp.restarts = 1;
    save_surrogate(train_surrogate(data_, o), dir_.path() / "mlp.json");
  }

  Model make(const std::string& model_toml, const Problem& problem) {
    table_ = parse_toml_string(model_toml, "problem.toml");
    const ModelContext ctx{problem, *table_["model"].as_table(), nullptr, "problem.toml", dir_.path()};
    return make_surrogate_model(ctx);
  }

  test::TempDir dir_;
  TrainingData data_;
  Surrogate gp_;
  toml::table table_;
};

TEST_F(SurrogateModelTest, EvaluatesLikeTheSurrogateEvenWithVariablesReordered) {
  Problem p = test::two_variable_problem();
  const Model m = make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", p);
  EXPECT_EQ(m.output_names(), (std::vector<std::string>{"f", "g"}));
  EXPECT_EQ(m.thread_safety(), ThreadSafety::constant);
  const auto T = test::two_variable_data(40, 52).inputs;
  const Matrix expected = gp_.predict(T);
  EXPECT_EQ(m.evaluate(T).values, expected);

  std::swap(p.variables[0], p.variables[1]);
  const Model swapped = make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", p);
  Matrix Ts(T.rows(), 2);
  Ts.col(0) = T.col(1);
  Ts.col(1) = T.col(0);
  EXPECT_EQ(swapped.evaluate(Ts).values, expected);
}

TEST_F(SurrogateModelTest, ConservativeModeJudgesMeanPlusKappaSigma) {
  const Problem p = test::two_variable_problem();  // f <= 0.5, g free
  const Model plain = make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", p);
  const Model cons = make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\nconservative = true\nkappa = 2.0\n", p);
  const auto T = test::two_variable_data(200, 53).inputs;
  Matrix mean, sd;
  gp_.predict(T, mean, &sd);
  const auto values = cons.evaluate(T).values;
  for (Eigen::Index i = 0; i < T.rows(); ++i) {
    EXPECT_EQ(values(i, 0), mean(i, 0) + 2.0 * sd(i, 0));  // f has a max requirement
    EXPECT_EQ(values(i, 1), mean(i, 1));                   // g has none
  }
  const auto good_plain = classify(p, plain.evaluate(T)).count(DesignClass::good);
  const auto good_cons = classify(p, cons.evaluate(T)).count(DesignClass::good);
  EXPECT_LE(good_cons, good_plain);
}

TEST_F(SurrogateModelTest, ResultsDoNotDependOnTheThreadCount) {
  const Problem p = test::two_variable_problem();
  const Model m = make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\nconservative = true\n", p);
  const auto T = test::two_variable_data(300, 54).inputs;
  EvaluatorOptions one, two;
  one.threads = 1;
  one.batch_size = 300;
  two.threads = 2;
  two.batch_size = 7;
  EXPECT_EQ(Evaluator(m, one).evaluate(T).values, Evaluator(m, two).evaluate(T).values);
}

TEST_F(SurrogateModelTest, RejectsWhatItCannotDo) {
  const Problem p = test::two_variable_problem();
  auto msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"mlp.json\"\nconservative = true\n", p); });
  EXPECT_NE(msg.find("conservative mode needs a GP surrogate"), std::string::npos) << msg;
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"none.json\"\n", p); });
  EXPECT_NE(msg.find("none.json: cannot open the file"), std::string::npos) << msg;
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\nkapa = 2\n", p); });
  EXPECT_NE(msg.find("kapa"), std::string::npos) << msg;
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\n", p); });
  EXPECT_NE(msg.find("file"), std::string::npos) << msg;
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\nkappa = 2\n", p); });
  EXPECT_NE(msg.find("only used with conservative = true"), std::string::npos) << msg;

  Problem extra = p;
  extra.variables.push_back({"x3", "", "", 0.0, 1.0, 0.5});
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", extra); });
  EXPECT_NE(msg.find("the problem's variable 'x3' is not an input of the surrogate"), std::string::npos) << msg;
  Problem fewer = p;
  fewer.variables.pop_back();
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", fewer); });
  EXPECT_NE(msg.find("the surrogate's input 'x2' is not a variable of the problem"), std::string::npos) << msg;

  Problem wider = p;
  wider.variables[0].upper = 4.0;
  msg = input_error([&] { make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", wider); });
  EXPECT_NE(msg.find("the design space of 'x1' [0, 4] reaches beyond the surrogate's training data"), std::string::npos) << msg;
  EXPECT_NO_THROW(make("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\nextrapolate = true\n", wider));
}

TEST_F(SurrogateModelTest, SurrogateModelForAProblemNeedsNoProblemFile) {
  const Problem p = test::two_variable_problem();
  SurrogateModelOptions o;
  o.conservative = true;
  o.kappa = 1.5;
  const Model m = surrogate_model_for(p, dir_.path() / "gp.json", o);
  const auto T = test::two_variable_data(20, 55).inputs;
  Matrix mean, sd;
  gp_.predict(T, mean, &sd);
  const auto v = m.evaluate(T).values;
  for (Eigen::Index i = 0; i < T.rows(); ++i) EXPECT_EQ(v(i, 0), mean(i, 0) + 1.5 * sd(i, 0));
  Problem none = p;
  none.requirements.clear();
  EXPECT_THROW(surrogate_model_for(none, dir_.path() / "gp.json", o), InputError);
  Problem wider = p;
  wider.variables[1].lower = -3.0;
  EXPECT_THROW(surrogate_model_for(wider, dir_.path() / "gp.json"), InputError);
  EXPECT_NO_THROW(surrogate_model_for(wider, dir_.path() / "gp.json", {}, true));
}

TEST_F(SurrogateModelTest, TheRegistryEntryBuildsTheModel) {
  const auto type = surrogate_model_type();
  EXPECT_EQ(type.name, "surrogate");
  table_ = parse_toml_string("[model]\ntype = \"surrogate\"\nfile = \"gp.json\"\n", "problem.toml");
  const Problem p = test::two_variable_problem();
  const ModelContext ctx{p, *table_["model"].as_table(), nullptr, "problem.toml", dir_.path()};
  EXPECT_EQ(type.factory(ctx).output_names(), (std::vector<std::string>{"f", "g"}));
}

}  // namespace
}  // namespace solspace
