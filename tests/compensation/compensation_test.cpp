// Solution-compensation spaces against closed forms: the 3-D ball with x3
// late (early box area 2 = 1.5 x the best box's face), admissible late
// intervals, early designs with no good late value, failed evaluations,
// thread-count invariance, the evaluation count and the problem file's `late`.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "analytic.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/compensation/compensation.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/core/error.hpp"
#include "solspace/problem/load.hpp"

using namespace solspace;
using namespace solspace::test;

namespace {

// x1..x3 in [-1, 1], x3 late; `qoi` an expression of them, required <= `max`.
LoadedProblem late_problem(const std::string& qoi, double max, const std::string& extra_variable_keys = "late = true") {
  std::string toml = "[problem]\nname = \"late\"\n[model]\ntype = \"expression\"\n";
  for (const char* v : {"x1", "x2", "x3"}) {
    toml += fmt::format("[[variable]]\nname = \"{}\"\nlower = -1\nupper = 1\nreference = 0\n", v);
    if (std::string(v) == "x3") toml += extra_variable_keys + "\n";
  }
  toml += fmt::format("[[qoi]]\nname = \"q\"\nexpression = \"{}\"\n[[requirement]]\nqoi = \"q\"\nmax = {}\nscale = 1\n", qoi, max);
  return load_problem_from_string(toml, "late.toml");
}

LateSearch search_of(const LoadedProblem& lp, LateSearchOptions o = {}) { return LateSearch(lp.problem, lp.model, 2, o); }

BoxOptions certified(std::uint64_t seed) {
  BoxOptions o;
  o.mode = BoxMode::certified;
  o.seed = seed;
  o.max_evaluations = 4000;
  return o;
}

double area(const Box& b) { return b.width(0) * b.width(1); }

}  // namespace

TEST(Compensation, BallEarlyBoxReachesOneAndAHalfTimesTheBestBoxFace) {
  const LoadedProblem lp = load_problem(std::string(SOLSPACE_SOURCE_DIR) + "/examples/ball-3d-late/problem.toml");
  ASSERT_EQ(late_variable(lp.problem), std::size_t{2});
  const double face = 4.0 / 3.0, early_optimum = 2.0;

  // The plain box of all three variables: the cube of half-edge 1/sqrt(3).
  Evaluator plain_ev(lp.model, threads(1));
  const BoxResult plain = optimize_box(lp.problem, plain_ev, certified(1));
  ASSERT_TRUE(plain.certified) << plain.message;
  // Its face is about 4/3 (a slightly narrower x3 lets the face grow a little), its volume at most the cube's.
  EXPECT_NEAR(area(plain.box), face, 0.05 * face);
  EXPECT_LE(plain.box.volume(), 8.0 / (3.0 * std::sqrt(3.0)) * (1 + 1e-9));

  const CompensationResult r = compensated_box(lp.problem, lp.model, certified(1), LateSearchOptions{}, threads(1));
  ASSERT_TRUE(r.box.certified) << r.box.message;
  ASSERT_EQ(r.early.dims(), 2u);
  const double a = area(r.box.box);
  EXPECT_GE(a / area(plain.box), 0.95 * 1.5) << "early box " << a << ", plain face " << area(plain.box);
  EXPECT_GE(a, 0.95 * early_optimum);
  // Every corner of the early box lies in the unit disc (up to the search's tolerance on x3 = 0, exact here).
  for (std::uint64_t m = 0; m < 4; ++m) {
    const auto c = r.box.box.corner(m);
    EXPECT_LE(c[0] * c[0] + c[1] * c[1], 1.0 + 1e-9);
  }
  // The counts: the late search tries x3 = 1, -1, then 0 first; the ends are bad
  // for every early design off the axis, so each costs at least three.
  EXPECT_GE(r.model_evaluations, 3 * r.box.evaluations);
  // The centre (about 0, 0) admits |x3| <= sqrt(1 - |centre|^2): nearly all of [-1, 1].
  ASSERT_EQ(r.centre_intervals.size(), 1u);
  const double half = std::sqrt(1.0 - r.centre[0] * r.centre[0] - r.centre[1] * r.centre[1]);
  EXPECT_NEAR(r.centre_intervals[0].lower, -half, 2e-3);
  EXPECT_NEAR(r.centre_intervals[0].upper, half, 2e-3);

  // Independent check on the true model: every sampled early design has a good late value.
  const CompensatedModel compensated(lp.problem, lp.model, 2, LateSearchOptions{});
  Evaluator ev(Model(compensated), threads(1));
  VerifyOptions v;
  v.samples = 2000;
  v.seed = 7;
  const Verification check = verify_box(r.early, ev, r.box.box, v);
  EXPECT_EQ(check.good, check.samples);
  EXPECT_FALSE(check.violates);
}

TEST(Compensation, AdmissibleLateIntervalsMatchTheClosedForm) {
  // Good when 0.25 <= x1^2 + x3^2 <= 1: at x1 = 0 the late values 0.5 <= |x3| <= 1, two intervals.
  const LoadedProblem lp = late_problem("abs(x1^2 + x3^2 - 0.625) + x2 * 0", 0.375);
  const LateSearch s = search_of(lp);
  std::size_t evaluations = 0;
  const double early[] = {0.0, 0.3};
  const auto intervals = s.admissible(early, &evaluations);
  ASSERT_EQ(intervals.size(), 2u);
  const double tol = s.options().tolerance * 2.0;
  EXPECT_NEAR(intervals[0].lower, -1.0, 1e-12);
  EXPECT_NEAR(intervals[0].upper, -0.5, tol);
  EXPECT_NEAR(intervals[1].lower, 0.5, tol);
  EXPECT_NEAR(intervals[1].upper, 1.0, 1e-12);
  // Each end is a good late value, each within the tolerance of the true edge.
  EXPECT_LE(intervals[0].upper, -0.5 + 1e-12);
  EXPECT_GE(intervals[1].lower, 0.5 - 1e-12);
  EXPECT_GT(evaluations, s.options().interval_grid);

  // At x1 = 0.8: 0 <= x3^2 <= 0.36, one interval [-0.6, 0.6].
  const double early2[] = {0.8, 0.0};
  const auto one = s.admissible(early2);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].lower, -0.6, tol);
  EXPECT_NEAR(one[0].upper, 0.6, tol);
}

TEST(Compensation, AnEarlyDesignWithoutAGoodLateValueIsBadWithItsBestMargin) {
  const LoadedProblem lp = late_problem("x1^2 + x2^2 + x3^2", 1.0);
  const LateSearch s = search_of(lp);
  const double early[] = {0.9, 0.9};  // x1^2 + x2^2 = 1.62 > 1 for every x3
  const LateChoice c = s.choose(early);
  EXPECT_FALSE(c.good);
  EXPECT_FALSE(c.failed);
  EXPECT_NEAR(c.late, 0.0, 1e-12);  // the best late value (on the grid)
  EXPECT_NEAR(c.worst_margin, 1.0 - 1.62, 1e-12);
  EXPECT_TRUE(s.admissible(early).empty());

  // Found only by the refinement: good for x3 in [0.3, 0.33] (between grid points 0.25 and 0.5).
  const LoadedProblem narrow = late_problem("abs(x3 - 0.315) + 0 * x1 * x2", 0.015);
  const LateChoice found = search_of(narrow).choose(early);
  EXPECT_TRUE(found.good);
  EXPECT_NEAR(found.late, 0.315, 0.0151);
  EXPECT_GE(search_of(narrow).admissible(early).size(), 1u);

  // Through the model and the classification: bad, with the truthful margin.
  const CompensatedModel m(lp.problem, lp.model, 2);
  Matrix x(2, 2);
  x << 0.9, 0.9, 0.1, 0.2;
  const EvaluationBatch b = Model(m).evaluate(x);
  const ClassifiedBatch cls = classify(early_problem(lp.problem, 2), b);
  EXPECT_EQ(cls.classes[0], DesignClass::bad);
  EXPECT_NEAR(cls.worst_margin[0], -0.62, 1e-12);
  EXPECT_EQ(cls.classes[1], DesignClass::good);
  // The second design is good at the third grid value tried: x3 = 1 and -1 are bad, x3 = 0 is good.
  EXPECT_EQ(m.model_evaluations(), c.evaluations + 3);
}

TEST(Compensation, FailedLateEvaluationsNeverCountAsGood) {
  // The model fails (NaN) for x3 < 0.5, where x3 = 0 would be the best late value.
  const LoadedProblem lp = late_problem("x3 < 0.5 ? sqrt(-1) : x1^2 + x2^2 + x3^2", 1.0);
  const LateSearch s = search_of(lp);
  const double needs_small_x3[] = {0.9, 0.0};  // good only for |x3| <= 0.436: all of those fail
  const LateChoice c = s.choose(needs_small_x3);
  EXPECT_FALSE(c.good);
  EXPECT_FALSE(c.failed);
  EXPECT_LT(c.worst_margin, 0.0);
  EXPECT_GE(c.late, 0.5);
  EXPECT_TRUE(s.admissible(needs_small_x3).empty());

  const double fine[] = {0.0, 0.0};  // good for x3 in [0.5, 1]
  EXPECT_TRUE(s.choose(fine).good);
  const auto intervals = s.admissible(fine);
  ASSERT_EQ(intervals.size(), 1u);
  EXPECT_GE(intervals[0].lower, 0.5);
  EXPECT_NEAR(intervals[0].lower, 0.5, 2e-3);

  // Every late value fails: the early design fails, with the reason.
  const LoadedProblem broken = late_problem("sqrt(-1) + x1 + x2 + x3", 1.0);
  const CompensatedModel m(broken.problem, broken.model, 2);
  Evaluator ev(Model(m), threads(1));
  const double early[] = {0.0, 0.0};
  const EvaluationBatch b = ev.evaluate_one(early);
  ASSERT_FALSE(b.ok(0));
  EXPECT_NE(b.errors[0].find("every late value evaluated failed"), std::string::npos) << b.errors[0];
  EXPECT_EQ(classify(early_problem(broken.problem, 2), b).classes[0], DesignClass::failed);
}

TEST(Compensation, TheCompensatedBoxDoesNotDependOnTheThreadCount) {
  const LoadedProblem lp = late_problem("x1^2 + 2 * x2^2 + x3^2 - 0.5 * x1 * x3", 0.8);
  BoxOptions o = certified(3);
  o.max_evaluations = 2500;
  const CompensationResult one = compensated_box(lp.problem, lp.model, o, LateSearchOptions{}, threads(1));
  const CompensationResult two = compensated_box(lp.problem, lp.model, o, LateSearchOptions{}, threads(2));
  EXPECT_EQ(one.box.box, two.box.box);
  EXPECT_EQ(one.box.evaluations, two.box.evaluations);
  EXPECT_EQ(one.model_evaluations, two.model_evaluations);
  EXPECT_EQ(one.centre_intervals.size(), two.centre_intervals.size());
}

TEST(Compensation, EveryModelEvaluationIsCounted) {
  // Good everywhere: each early design costs the first grid value (first-good)
  // or exactly the grid (best).
  const LoadedProblem lp = late_problem("x1 + x2 + x3", 10.0);
  BoxOptions o;
  o.mode = BoxMode::probabilistic;
  o.max_evaluations = 600;
  LateSearchOptions lo;
  lo.grid = 5;
  const CompensationResult first = compensated_box(lp.problem, lp.model, o, lo, threads(2));
  EXPECT_EQ(first.model_evaluations, first.box.evaluations);
  lo.stop = LateStop::best;
  const CompensationResult best = compensated_box(lp.problem, lp.model, o, lo, threads(2));
  EXPECT_EQ(best.model_evaluations, 5 * best.box.evaluations);
}

TEST(Compensation, FirstGoodAndBestStopsClassifyEveryEarlyDesignAlike) {
  // Existence needs one good grid value, so stopping at the first changes the
  // cost, never the class; the refinement (no good grid value) is the same.
  const LoadedProblem lp = late_problem("x1^2 + 2 * x2^2 + x3^2 - 0.5 * x1 * x3", 0.8);
  LateSearchOptions first, best;
  best.stop = LateStop::best;
  const LateSearch a = search_of(lp, first), b = search_of(lp, best);
  std::size_t cost_first = 0, cost_best = 0, good = 0;
  for (int i = 0; i < 21; ++i)
    for (int j = 0; j < 21; ++j) {
      const double early[] = {-1.0 + 0.1 * i, -1.0 + 0.1 * j};
      const LateChoice ca = a.choose(early), cb = b.choose(early);
      ASSERT_EQ(ca.good, cb.good) << early[0] << ", " << early[1];
      if (!ca.good) {
        EXPECT_EQ(ca.worst_margin, cb.worst_margin);  // the same refinement, the best margin found
      }
      if (ca.good) {
        ++good;
        EXPECT_GE(ca.worst_margin, 0.0);
        EXPECT_LE(ca.worst_margin, cb.worst_margin);  // best: the largest grid margin
      }
      cost_first += ca.evaluations, cost_best += cb.evaluations;
    }
  EXPECT_GT(good, 50u);
  EXPECT_LT(good, 21u * 21u);
  EXPECT_LT(cost_first, cost_best);
}

TEST(Compensation, BadLateSettingsAreClearErrors) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string not_bool = message([] { late_problem("x1", 1.0, "late = \"yes\""); });
  EXPECT_NE(not_bool.find("late.toml:"), std::string::npos) << not_bool;
  EXPECT_NE(not_bool.find("late"), std::string::npos) << not_bool;
  EXPECT_NE(not_bool.find("expected true or false"), std::string::npos) << not_bool;

  const std::string two = message([] {
    load_problem_from_string(
        "[problem]\nname = \"t\"\n[model]\ntype = \"expression\"\n"
        "[[variable]]\nname = \"a\"\nlower = 0\nupper = 1\nlate = true\n"
        "[[variable]]\nname = \"b\"\nlower = 0\nupper = 1\nlate = true\n"
        "[[qoi]]\nname = \"q\"\nexpression = \"a + b\"\n",
        "two.toml");
  });
  EXPECT_NE(two.find("two.toml:"), std::string::npos) << two;
  EXPECT_NE(two.find("'b'"), std::string::npos) << two;
  EXPECT_NE(two.find("at most one late variable"), std::string::npos) << two;

  const LoadedProblem lp = late_problem("x1 + x2 + x3", 1.0);
  BoxOptions o;
  o.fixed["x3"] = 0.0;
  const std::string fixed = message([&] { compensated_box(lp.problem, lp.model, o, LateSearchOptions{}); });
  EXPECT_NE(fixed.find("'x3' is the late variable"), std::string::npos) << fixed;

  LateSearchOptions lo;
  lo.grid = 1;
  EXPECT_EQ(lo.Validate()->key, "late_grid");
  EXPECT_THROW(with_late_variable(lp.problem, "x9", "--late"), InputError);
}
