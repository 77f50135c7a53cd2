// The worst-case search: an interior worst point (not at a corner), the
// corner selection and descent in many dimensions, failed evaluations, and
// determinism across thread counts.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "solspace/box/worst_case.hpp"
#include "solspace/problem/load.hpp"

using namespace solspace;
using solspace::test::threads;

namespace {

// A narrow bump: QoI h = exp(-|x - p|^2 / 0.02) must stay <= 0.5. The
// margin (0.5 - h) / 0.5 is smallest at p itself: (0.5 - 1) / 0.5 = -1.
std::string bump_problem(const std::vector<double>& p) {
  std::string vars, expr;
  for (std::size_t i = 0; i < p.size(); ++i) {
    vars += "[[variable]]\nname = \"x" + std::to_string(i + 1) + "\"\nlower = 0\nupper = 1\nreference = 0\n";
    expr += (i ? " + " : "") + std::string("(x") + std::to_string(i + 1) + " - " + std::to_string(p[i]) + ")^2";
  }
  return "[problem]\nname = \"bump\"\n[model]\ntype = \"expression\"\n" + vars + "[[qoi]]\nname = \"h\"\nexpression = \"exp(-(" + expr +
         ") / 0.02)\"\n[[requirement]]\nqoi = \"h\"\nmax = 0.5\nscale = 0.5\n";
}

// A ball |x - c| <= r in [-1,1]^d with an off-centre c; the worst corner of a
// box is the one farthest from c.
std::string ball_problem(std::size_t d, const std::vector<double>& c, double r) {
  std::string vars, expr;
  for (std::size_t i = 0; i < d; ++i) {
    vars += "[[variable]]\nname = \"x" + std::to_string(i + 1) + "\"\nlower = -1\nupper = 1\nreference = 0\n";
    expr += (i ? " + " : "") + std::string("(x") + std::to_string(i + 1) + " - (" + std::to_string(c[i]) + "))^2";
  }
  return "[problem]\nname = \"ball\"\n[model]\ntype = \"expression\"\n" + vars + "[[qoi]]\nname = \"dist\"\nexpression = \"sqrt(" +
         expr + ")\"\n[[requirement]]\nqoi = \"dist\"\nmax = " + std::to_string(r) + "\nscale = " + std::to_string(r) + "\n";
}

}  // namespace

TEST(WorstCase, FindsAWorstPointInsideTheBoxNotAtACorner) {
  for (const std::vector<double>& p : {std::vector<double>{0.3, 0.6}, std::vector<double>{0.3, 0.6, 0.45, 0.7}}) {
    const LoadedProblem lp = load_problem_from_string(bump_problem(p), "bump.toml");
    Evaluator ev(lp.model, threads(1));
    const Box box = lp.problem.design_space();
    const WorstCaseResult w = find_worst_case(lp.problem, ev, box, WorstCaseOptions{});
    ASSERT_TRUE(w.found());
    EXPECT_TRUE(w.violates);
    EXPECT_FALSE(w.failed);
    EXPECT_NEAR(w.worst_margin, -1.0, 1e-6);  // h = 1 at p: margin (0.5 - 1) / 0.5
    for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(w.design[i], p[i], 1e-3) << i;
    // Every corner is far from p and fine: the worst point is not a corner.
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_GT(w.design[i], 0.05);
      EXPECT_LT(w.design[i], 0.95);
    }
    EXPECT_GT(w.local_searches, 0U);
    EXPECT_EQ(w.evaluations, ev.evaluations());
  }
}

TEST(WorstCase, AllCornersInFewDimensionsFindTheFarthestCorner) {
  const std::vector<double> c{0.3, -0.2, 0.1};
  const LoadedProblem lp = load_problem_from_string(ball_problem(3, c, 1.0), "ball.toml");
  Evaluator ev(lp.model, threads(1));
  const Box box({-0.4, -0.6, -0.5}, {0.7, 0.3, 0.5});
  const WorstCaseResult w = find_worst_case(lp.problem, ev, box, WorstCaseOptions{});
  EXPECT_TRUE(w.all_corners);
  // Farthest corner from c: x1 = -0.4 (0.7 away), x2 = 0.3 (0.5), x3 = -0.5 (0.6).
  EXPECT_NEAR(w.design[0], -0.4, 1e-9);
  EXPECT_NEAR(w.design[1], 0.3, 1e-9);
  EXPECT_NEAR(w.design[2], -0.5, 1e-9);
  EXPECT_NEAR(w.worst_margin, 1.0 - std::sqrt(0.49 + 0.25 + 0.36), 1e-9);
  EXPECT_TRUE(w.violates);
}

TEST(WorstCase, CornerSelectionAndDescentFindTheFarthestCornerInManyDimensions) {
  // 12 variables, 4096 corners, at most 16 evaluated at first: the descent
  // must walk to the farthest corner from c, which no known design points to.
  const std::size_t d = 12;
  std::vector<double> c(d);
  for (std::size_t i = 0; i < d; ++i) c[i] = (i % 3 == 0 ? 0.05 : -0.04) * static_cast<double>(i % 5 + 1);
  const LoadedProblem lp = load_problem_from_string(ball_problem(d, c, 1.5), "ball.toml");
  Evaluator ev(lp.model, threads(1));
  const Box box(std::vector<double>(d, -0.5), std::vector<double>(d, 0.5));
  WorstCaseOptions o;
  o.max_corners = 16;
  o.local_starts = 1;
  const WorstCaseResult w = find_worst_case(lp.problem, ev, box, o);
  EXPECT_FALSE(w.all_corners);
  double far2 = 0.0;
  for (std::size_t i = 0; i < d; ++i) {
    const double expected = c[i] > 0 ? -0.5 : 0.5;
    EXPECT_DOUBLE_EQ(w.design[i], expected) << i;
    far2 += (expected - c[i]) * (expected - c[i]);
  }
  EXPECT_NEAR(w.worst_margin, (1.5 - std::sqrt(far2)) / 1.5, 1e-9);
}

TEST(WorstCase, AFailedEvaluationIsAViolation) {
  // sqrt(0.9 - x) fails (NaN) for x > 0.9: the upper corner fails.
  const std::string toml = R"toml([problem]
name = "fails"
[model]
type = "expression"
[[variable]]
name = "x"
lower = 0
upper = 1
reference = 0
[[qoi]]
name = "q"
expression = "sqrt(0.9 - x)"
[[requirement]]
qoi = "q"
max = 10
)toml";
  const LoadedProblem lp = load_problem_from_string(toml, "fails.toml");
  Evaluator ev(lp.model, threads(1));
  const WorstCaseResult w = find_worst_case(lp.problem, ev, lp.problem.design_space(), WorstCaseOptions{});
  EXPECT_TRUE(w.failed);
  EXPECT_TRUE(w.violates);
  EXPECT_GT(w.design[0], 0.9);
  EXPECT_FALSE(w.error.empty());
  // Inside [0, 0.8] nothing fails and the worst margin is at x = 0:
  // (10 - sqrt(0.9)) / 10 (the scale defaults to the limit's magnitude).
  const WorstCaseResult ok = find_worst_case(lp.problem, ev, Box({0.0}, {0.8}), WorstCaseOptions{});
  EXPECT_FALSE(ok.violates);
  EXPECT_NEAR(ok.worst_margin, (10.0 - std::sqrt(0.9)) / 10.0, 1e-9);
  EXPECT_EQ(ok.design[0], 0.0);
}

TEST(WorstCase, SameResultForAnyThreadCount) {
  const LoadedProblem lp = load_problem_from_string(bump_problem({0.3, 0.6, 0.45, 0.7}), "bump.toml");
  Evaluator one(lp.model, threads(1)), two(lp.model, threads(2));
  const Box box = lp.problem.design_space();
  const WorstCaseResult a = find_worst_case(lp.problem, one, box, WorstCaseOptions{});
  const WorstCaseResult b = find_worst_case(lp.problem, two, box, WorstCaseOptions{});
  EXPECT_EQ(a.design, b.design);
  EXPECT_EQ(a.worst_margin, b.worst_margin);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(WorstCase, SlopeByForwardDifferences) {
  // Ball margin (r - |x - c|) / r: slope -(x - c) / (r |x - c|).
  const std::vector<double> c{0.3, -0.2, 0.1};
  const LoadedProblem lp = load_problem_from_string(ball_problem(3, c, 1.0), "ball.toml");
  Evaluator ev(lp.model, threads(1));
  const Box box({-0.4, -0.6, -0.5}, {0.7, 0.3, 0.5});
  const std::vector<double> x{-0.4, 0.3, -0.5};
  const double dist = std::sqrt(0.49 + 0.25 + 0.36);
  const std::vector<double> margins{1.0 - dist};
  const auto g = margin_slope(lp.problem, ev, box, x, margins, 0);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(g[i], -(x[i] - c[i]) / dist, 2e-3) << i;
}

TEST(WorstCase, ASearchTheBudgetCutsShortSaysSo) {
  // The bump's worst point (0.37, 0.61) lies inside the box, away from the
  // corners: only the local searches find it. With a budget that covers the
  // seeds and a little more, the clean-looking result must say that the
  // budget cut the search short (so that it certifies nothing).
  const LoadedProblem lp = load_problem_from_string(bump_problem({0.37, 0.61}), "bump.toml");
  Evaluator ev(lp.model, threads(1));
  const Box box({0.0, 0.0}, {1.0, 1.0});
  const WorstCaseResult full = find_worst_case(lp.problem, ev, box, WorstCaseOptions{});
  EXPECT_FALSE(full.budget_exhausted);
  const std::size_t seeds = full.seeds;
  const WorstCaseResult cut = find_worst_case(lp.problem, ev, box, WorstCaseOptions{}, nullptr, nullptr, seeds + 5);
  EXPECT_TRUE(cut.budget_exhausted);
  EXPECT_LE(cut.evaluations, seeds + 5);
}
