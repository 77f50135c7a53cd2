#include <gtest/gtest.h>

#include <cmath>

#include "solspace/component/doe.hpp"
#include "solspace/component/optimize.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"

using namespace solspace;
using namespace solspace::component;

namespace {
const std::string kTopModule = std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/top-module.toml";

// Two properties of two details with a known inverse: p = a + b, q = a - 2b.
const char* kLinear = R"(
[problem]
name = "linear component"
[model]
type = "expression"
[[variable]]
name = "a"
lower = 0
upper = 10
reference = 1
[[variable]]
name = "b"
lower = 0
upper = 10
reference = 1
[[qoi]]
name = "p"
expression = "a + b"
[[qoi]]
name = "q"
expression = "a - 2*b"
[[requirement]]
qoi = "p"
min = 9
max = 11
[[requirement]]
qoi = "q"
min = -1
max = 1
)";
}  // namespace

TEST(Optimize, TopModuleReproducesThePapersTankPosition) {
  // Paper eq. 7: for the target CoG [0.14, 0.23] m the tank goes to [-0.1660, 0.0158] m.
  const auto lp = load_problem(kTopModule);
  Evaluator ev(lp.model);
  const auto r = optimize_design(lp.problem, ev, OptimizeOptions{});
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.design[0], ((1.6 + 8.16) * 0.14 - 8.16 * 0.2) / 1.6, 1e-4);
  EXPECT_NEAR(r.design[1], ((1.6 + 8.16) * 0.23 - 8.16 * 0.272) / 1.6, 1e-4);
  EXPECT_NEAR(r.design[0], -0.1660, 1e-4);
  EXPECT_NEAR(r.design[1], 0.0158, 1e-4);
  // And the paper's position, evaluated forward, gives the target.
  const auto f = ev.evaluate_one(lp.problem.find_design("paper")->values);
  EXPECT_NEAR(f.values(0, 0), 0.14, 1e-4);
  EXPECT_NEAR(f.values(0, 1), 0.23, 1e-4);
}

TEST(Optimize, CentreObjectiveFindsTheMiddleOfEveryRange) {
  // p = 10, q = 0 -> a = 20/3, b = 10/3.
  const auto lp = load_problem_from_string(kLinear, "linear.toml");
  for (auto alg : {Algorithm::cobyla, Algorithm::slsqp, Algorithm::neldermead}) {
    Evaluator ev(lp.model);
    OptimizeOptions o;
    o.algorithm = alg;
    o.max_evaluations = 600;
    o.xtol_rel = 1e-7;
    const auto r = optimize_design(lp.problem, ev, o);
    EXPECT_TRUE(r.feasible) << to_string(alg);
    EXPECT_NEAR(r.design[0], 20.0 / 3.0, 0.02) << to_string(alg);
    EXPECT_NEAR(r.design[1], 10.0 / 3.0, 0.02) << to_string(alg);
    EXPECT_LT(r.objective, 0.02) << to_string(alg);
    EXPECT_EQ(r.evaluations, r.history.size());
    EXPECT_LE(r.evaluations, 600U + 4U * 2U);
  }
}

TEST(Optimize, CentreObjectiveIsTheLargestNormalisedDistance) {
  const auto lp = load_problem_from_string(kLinear, "linear.toml");
  // p is off its middle (10) by half its half width (1), q (middle 0, half width 1) by a quarter.
  const std::vector<double> q = {10.5, -0.25};
  EXPECT_DOUBLE_EQ(centre_objective(lp.problem, q), 0.5);
  const std::vector<double> far = {12.0, 0.0};
  EXPECT_DOUBLE_EQ(centre_objective(lp.problem, far), 2.0);  // outside: above 1
}

TEST(Doe, ListsExactlyTheSamplesThatMeetTheRequirements) {
  const auto lp = load_problem_from_string(kLinear, "linear.toml");
  Evaluator ev(lp.model);
  DoeOptions o;
  o.samples = 2000;
  o.seed = 4;
  const auto r = run_doe(lp.problem, ev, o);
  std::size_t expected = 0;
  for (Eigen::Index i = 0; i < r.designs.rows(); ++i) {
    const double a = r.designs(i, 0), b = r.designs(i, 1);
    expected += (a + b >= 9 && a + b <= 11 && a - 2 * b >= -1 && a - 2 * b <= 1);
  }
  EXPECT_EQ(r.admissible.size(), expected);
  EXPECT_GT(expected, 0U);
  for (std::size_t k = 1; k < r.admissible.size(); ++k)
    EXPECT_GE(r.classes.worst_margin[r.admissible[k - 1]], r.classes.worst_margin[r.admissible[k]]);
}
