// The rammer as a problem-file model: the example problem, the paper's
// reference values, the mapping of design variables, and determinism over
// thread counts.
#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/rammer/rammer_model.hpp"

namespace solspace::rammer {
namespace {

const std::string kExample = std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer";

const LoadedProblem& example() {
  static const LoadedProblem lp = load_problem(kExample + "/problem.toml");
  return lp;
}

std::size_t qoi(const std::string& name) { return *example().problem.qoi_index(name); }

TEST(RammerModel, ExampleProblemLoads) {
  const Problem& p = example().problem;
  EXPECT_EQ(example().model.name(), "rammer");
  EXPECT_EQ(example().model.thread_safety(), ThreadSafety::constant);
  EXPECT_EQ(p.variables.size(), 9U);
  EXPECT_EQ(p.requirements.size(), 3U);
  EXPECT_EQ(p.qois.size(), rammer_output_names().size());
  EXPECT_EQ(p.qois[qoi("theta")].unit, "deg");
  for (const char* d : {"reference", "final", "layout1", "layout2", "layout3"}) EXPECT_NE(p.find_design(d), nullptr) << d;
  ASSERT_NE(example().model.extract<RammerModel>(), nullptr);
}

// Table 1 and Table 13: a_hv = 14.31 m/s^2, u_z = 0.065 m, theta = 6.56 deg, each within 3 %.
TEST(RammerModel, ReferenceDesignReproducesTheThreeReferenceValues) {
  const Problem& p = example().problem;
  const EvaluationBatch r = example().model.evaluate(Matrix(Eigen::Map<const Matrix>(
      p.find_design("reference")->values.data(), 1, static_cast<Eigen::Index>(p.dims()))));
  ASSERT_TRUE(r.ok(0)) << r.errors[0];
  EXPECT_NEAR(r.values(0, static_cast<Eigen::Index>(qoi("a_hv"))), 14.31, 0.03 * 14.31);
  EXPECT_NEAR(r.values(0, static_cast<Eigen::Index>(qoi("u_z"))), 0.065, 0.03 * 0.065);
  EXPECT_NEAR(r.values(0, static_cast<Eigen::Index>(qoi("theta"))), 6.56, 0.03 * 6.56);
}

TEST(RammerModel, ResultsDoNotDependOnTheThreadCount) {
  const Problem& p = example().problem;
  Matrix designs(4, static_cast<Eigen::Index>(p.dims()));
  int row = 0;
  for (const char* d : {"reference", "final", "layout2", "layout3"}) {
    const auto& v = p.find_design(d)->values;
    for (std::size_t j = 0; j < v.size(); ++j) designs(row, static_cast<Eigen::Index>(j)) = v[j];
    ++row;
  }
  EvaluatorOptions one, two;
  one.threads = 1;
  two.threads = 2;
  Evaluator e1(example().model, one), e2(example().model, two);
  const EvaluationBatch a = e1.evaluate(designs);
  const EvaluationBatch b = e2.evaluate(designs);
  for (Eigen::Index i = 0; i < designs.rows(); ++i) {
    const auto ui = static_cast<std::size_t>(i);
    ASSERT_TRUE(a.ok(ui)) << a.errors[ui];
    ASSERT_TRUE(b.ok(ui)) << b.errors[ui];
    for (Eigen::Index q = 0; q < a.values.cols(); ++q) EXPECT_EQ(a.values(i, q), b.values(i, q)) << "design " << i;
  }
}

TEST(RammerModel, VariablesMapByNameAndTheRestComesFromTheFile) {
  const std::string toml = R"(
[problem]
name = "two variables"
[model]
type = "rammer"
parameters = "model.toml"
window_cycles = 4
[[variable]]
name = "c_ry"
lower = 3.85
upper = 6.05
reference = 5.12
[[variable]]
name = "x3"
lower = 0.512
upper = 0.612
reference = 0.512
)";
  const LoadedProblem lp = load_problem_from_string(toml, "two.toml", kExample);
  const auto* m = lp.model.extract<RammerModel>();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->parameters().simulation.window_cycles, 4);  // the [model] override
  const std::vector<double> design = {6.0, 0.6};
  const RammerParameters p = m->parameters_for(design);
  EXPECT_DOUBLE_EQ(p.design.c_ry, 6.0);
  EXPECT_DOUBLE_EQ(p.design.x3, 0.6);
  EXPECT_DOUBLE_EQ(p.design.c_x, 0.76);  // from model.toml
}

TEST(RammerModel, UnknownVariableListsTheKnownNames) {
  const std::string toml = R"(
[problem]
name = "typo"
[model]
type = "rammer"
parameters = "model.toml"
[[variable]]
name = "c_y"
lower = 0
upper = 1
reference = 0.5
)";
  try {
    load_problem_from_string(toml, "typo.toml", kExample);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("typo.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("c_y"), std::string::npos) << m;
    EXPECT_NE(m.find("c_x, c_z, c_ry, x1, z1, x2, z2, x3, z3"), std::string::npos) << m;
  }
}

TEST(RammerModel, BadModelTablesAreInputErrors) {
  const std::string head = "[problem]\nname = \"x\"\n[[variable]]\nname = \"c_x\"\nlower = 0.5\nupper = 0.9\nreference = 0.76\n";
  EXPECT_THROW(load_problem_from_string(head + "[model]\ntype = \"rammer\"\nparameters = \"nope.toml\"\n", "a.toml", kExample),
               InputError);
  EXPECT_THROW(load_problem_from_string(head + "[model]\ntype = \"rammer\"\nparameters = \"model.toml\"\ntolerance = 1\n",
                                        "b.toml", kExample),
               InputError);
  EXPECT_THROW(load_problem_from_string(head + "[model]\ntype = \"rammer\"\nparameters = \"model.toml\"\nwindow_cycles = 0\n",
                                        "c.toml", kExample),
               InputError);
}

// A design the model cannot evaluate is a failed evaluation with its reason.
TEST(RammerModel, ImpossibleDesignIsAFailedEvaluation) {
  const Problem& p = example().problem;
  std::vector<double> v = p.find_design("reference")->values;
  v[0] = -0.5;  // negative c_x
  const EvaluationBatch r = example().model.evaluate(Matrix(Eigen::Map<const Matrix>(v.data(), 1, static_cast<Eigen::Index>(v.size()))));
  EXPECT_FALSE(r.ok(0));
  EXPECT_NE(r.errors[0].find("c_x"), std::string::npos) << r.errors[0];
}

}  // namespace
}  // namespace solspace::rammer
