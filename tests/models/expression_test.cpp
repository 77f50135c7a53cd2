#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/models/expression.hpp"

using namespace solspace;

namespace {
ExpressionSpec spec() {
  ExpressionSpec s;
  s.variables = {"x", "y"};
  s.constants = {{"k", 3.0}};
  s.qois = {{"f", "k*x + y^2"}, {"g", "f/2 - sin(x)"}};
  return s;
}
}  // namespace

TEST(ExpressionModel, EvaluatesFormulasOverVariablesConstantsAndEarlierQois) {
  ExpressionModel m(spec());
  Matrix x(2, 2);
  x << 1.0, 2.0, -0.5, 0.25;
  EvaluationBatch out;
  out.resize(2, 2);
  m.evaluate(x, out);
  EXPECT_DOUBLE_EQ(out.values(0, 0), 3.0 * 1.0 + 4.0);
  EXPECT_DOUBLE_EQ(out.values(0, 1), 3.5 - std::sin(1.0));
  EXPECT_DOUBLE_EQ(out.values(1, 0), -1.5 + 0.0625);
  EXPECT_DOUBLE_EQ(out.values(1, 1), (-1.5 + 0.0625) / 2 - std::sin(-0.5));
}

TEST(ExpressionModel, CopiesEvaluateIndependently) {
  const ExpressionModel a(spec());
  const ExpressionModel b(a);  // must not share muparser variable storage
  Matrix x1(1, 2), x2(1, 2);
  x1 << 1.0, 0.0;
  x2 << 2.0, 0.0;
  EvaluationBatch o1, o2;
  o1.resize(1, 2);
  o2.resize(1, 2);
  a.evaluate(x1, o1);
  b.evaluate(x2, o2);
  a.evaluate(x1, o1);
  EXPECT_DOUBLE_EQ(o1.values(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(o2.values(0, 0), 6.0);
}

TEST(ExpressionModel, SyntaxErrorNamesTheQoiAndPosition) {
  ExpressionSpec s = spec();
  s.qois.emplace_back("h", "x + * y");
  try {
    ExpressionModel m(s);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'h'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("position 5"), std::string::npos) << msg;
  }
}

TEST(ExpressionModel, UnknownNameIsReported) {
  ExpressionSpec s = spec();
  s.qois = {{"f", "x + w"}};
  const auto errors = ExpressionModel::check(s);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].qoi, "f");
  EXPECT_NE(errors[0].describe().find("w"), std::string::npos) << errors[0].describe();
}

TEST(ExpressionModel, DivisionByZeroFailsTheDesignThroughTheEvaluator) {
  ExpressionSpec s;
  s.variables = {"x"};
  s.qois = {{"f", "1/x"}};
  Evaluator ev{Model(ExpressionModel(s))};
  Matrix x(3, 1);
  x << 1.0, 0.0, 2.0;
  const auto r = ev.evaluate(x);
  EXPECT_TRUE(r.ok(0));
  EXPECT_FALSE(r.ok(1));
  EXPECT_NE(r.errors[1].find("infinite"), std::string::npos) << r.errors[1];
  EXPECT_DOUBLE_EQ(r.values(2, 0), 0.5);
}

TEST(ConstantExpression, EvaluatesOverConstants) {
  EXPECT_DOUBLE_EQ(evaluate_constant_expression("32*g", {{"g", 9.81}}), 32 * 9.81);
  EXPECT_THROW(evaluate_constant_expression("32*h", {{"g", 9.81}}), ExpressionError);
}
